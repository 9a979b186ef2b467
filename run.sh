#!/usr/bin/env bash
# The main job on the built-in default: every standard model run on lavapipe, on the CPU (float)
# and as the double reference, compared (1M samples each), with the report and chart; the lab
# (stability matrix, heat maps, energy); and the library emitted for every target. Installs what is missing and builds first.
# Usage: ./run.sh [OUT_DIR] (default out/); FACET_COUNT overrides the sample count.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
build=${FACET_BUILD_DIR:-build}
out=${1:-out}
mkdir -p "$out"
"$build/bin/facet" emit -o "$out/emit"
"$build/bin/facet" list > "$out/library.txt"
set +e
"$build/bin/facet" check --count "${FACET_COUNT:-1000000}" --json "$out/report.json" --chart "$out/chart.svg" \
  | tee "$out/check.txt"
rc=${PIPESTATUS[0]}
# Lobe overlays: the seed's four cosine lobes, and the microfacet models, each at its defaults.
overlays=(--overlay lambert_phong,lambert_blinn_phong,lambert_phong_normalized,lambert_blinn_phong_normalized
          --overlay standard,cook_torrance_beckmann,dielectric_ggx)
"$build/bin/facet" lab -o "$out/lab" "${overlays[@]}" | tee "$out/lab.txt"
[ "${PIPESTATUS[0]}" -eq 0 ] || rc=1
# Speed against accuracy: every term and model, cost against error (docs/CHART.md).
"$build/bin/facet" chart -o "$out/speed-accuracy" --quiet | tail -1
[ "${PIPESTATUS[0]}" -eq 0 ] || rc=1
# One page linking everything (check at a smaller count, the lab and the chart above, the
# course's gallery).
"$build/bin/facet" report --render examples/gallery.facet -o "$out/report" "${overlays[@]}" \
  --speed-accuracy "$out/speed-accuracy" --lab "$out/lab" | tee "$out/report.txt"
[ "${PIPESTATUS[0]}" -eq 0 ] || rc=1
set -e
echo "facet: report $out/report.json, chart $out/chart.svg, table $out/check.txt, lab $out/lab/, speed against accuracy $out/speed-accuracy/, library $out/library.txt, everything: $out/report/index.html"
exit "$rc"
