#!/usr/bin/env bash
# The course's figures: the gallery scene under the default light, and the figures that need
# other lights (facet's scenes have no lights yet). Usage: examples/gallery.sh [OUT] [FACET]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/gallery}
facet=${2:-${FACET_BUILD_DIR:-build}/bin/facet}
# Every set is rendered; the exit status is 1 if any difference was over its bound.
rc=0
"$facet" render examples/gallery.facet -o "$out/scene" || rc=1
# "Lambert diffuse, two lights" and "two lights + albedo".
"$facet" render examples/gallery.facet --material lambert_white,lambert_albedo \
  --light 1,1,2 --light -2,-0.5,1 -o "$out/two-lights" || rc=1
# "Phong specular discontinuity" against "No discontinuity": a light behind the sphere's edge.
"$facet" render examples/gallery.facet --material phong_discontinuity,blinn_phong_no_discontinuity \
  --light 1,0.4,-0.7 -o "$out/back-light" || rc=1
# Normalized against unnormalized lobes: 3 stops darker, so the brighter normalized highlights
# are not clipped to white like the unnormalized ones.
"$facet" render examples/gallery.facet --exposure -3 \
  --material phong_original_8,phong_normalized_8,phong_original_64,phong_normalized_64 \
  --material blinn_phong_original_16,blinn_phong_normalized_16 \
  --material blinn_phong_original_256,blinn_phong_normalized_256 -o "$out/normalization" || rc=1
echo "gallery: $out/normalization/index.html, $out/scene/index.html, $out/two-lights/index.html, $out/back-light/index.html"
exit "$rc"
