#!/usr/bin/env bash
# `facet report` opened in a real browser (Debian's chromium, headless): the test fails on any
# console message (a script error, a resource that does not load), and unless the page's own
# check (index.html's script: every <img> complete with naturalWidth > 0) writes its OK marker
# into the DOM. It then removes one picture from a copy of the report and expects the check to
# say so (the test can fail), and saves a screenshot of the report.
# Usage: report_browser.sh FACET FILE.facet WORKDIR        (exit 77: no chromium, skipped)
set -uo pipefail
facet=$1 file=$2 work=$3
chromium=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
if [ -z "$chromium" ]; then echo "SKIP: no chromium (apt-get install chromium)"; exit 77; fi
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

# facet chart's speed against accuracy, which the report copies in (--speed-accuracy), and the
# file's first two models or materials overlaid in the lab's lobe plots (--overlay).
"$facet" chart "$file" -o "$work/chart" --count 2000 --repetitions 1 --quiet > "$work/chart.log" 2>&1 \
  || { cat "$work/chart.log"; fail "facet chart failed"; }
overlay=$("$facet" list "$file" | awk '/^Models:|^Materials:/{on=1; next} /^[A-Z]/{on=0} on && /^  [a-z_0-9]+/{print $1}' | head -2 | paste -sd, -)
[ -n "$overlay" ] || fail "no model in $file to overlay"
"$facet" report "$file" -o "$work/report" --count 2000 --samples-per-region 2 --size 32 \
  --overlay "$overlay" --speed-accuracy "$work/chart" > "$work/report.log" 2>&1
rc=$?
[ "$rc" -eq 0 ] || { cat "$work/report.log"; fail "facet report exited $rc"; }
[ -s "$work/report/index.html" ] || fail "no index.html"
[ -s "$work/report/lab/lobes/overlay_${overlay//,/_}.svg" ] || fail "no overlay lobe plot for $overlay"
ls "$work/report/speed-accuracy/"*.svg > /dev/null 2>&1 || fail "facet chart's charts not copied"
# The lab's table of each backend's transcendentals, and their effect on the file's pow models:
# the term and the model (pow(NoH, n), n a parameter), not the material (n = 60 is lowered to
# multiplications: no transcendental left).
t="$work/report/lab/accuracy/transcendentals.json"
for want in '"backend": "vulkan"' '"backend": "cpu"' '"model": "my_lobe"' '"model": "my_plastic"'; do
  grep -q "$want" "$t" || fail "$t lacks $want"
done
if grep -q '"model": "my_red"' "$t"; then fail "my_red has no transcendental, yet is in $t"; fi
grep -q "Each backend's transcendentals" "$work/report/lab/accuracy/accuracy.md" \
  || fail "accuracy.md lacks the transcendentals table"

# One headless run: the DOM after the load event (virtual time lets the page settle), and the
# console on stderr.
open_page() {  # open_page INDEX DOM LOG
  timeout 60 "$chromium" --headless --disable-gpu --no-sandbox --allow-file-access-from-files \
    --user-data-dir="$work/profile" --virtual-time-budget=5000 --enable-logging=stderr --v=0 \
    --dump-dom "file://$1" > "$2" 2> "$3"
}

open_page "$work/report/index.html" "$work/dom.html" "$work/console.log"
rc=$?
[ "$rc" -eq 0 ] || { cat "$work/console.log"; fail "chromium exited $rc"; }
if grep -a "CONSOLE" "$work/console.log"; then fail "console messages (above)"; fi
# The marker as the script writes it into <p id="facet-images"> (the script's own text, also in
# the DOM, does not match: there a quote follows the word).
marker='<p id="facet-images">FACET-IMAGES-'
grep -ao "${marker}[A-Z]* [^<]*" "$work/dom.html" || true
grep -aq "${marker}OK [0-9]" "$work/dom.html" || fail "the page's picture check did not pass"
n=$(grep -ao "${marker}OK [0-9]*" "$work/dom.html" | grep -o "[0-9]*$")
# The check's chart, the user term's heat map, the material on three backends and two differences,
# three lobe plots per model and material and the overlay, the speed-against-accuracy chart.
[ "${n:-0}" -ge 15 ] || fail "only ${n:-0} pictures on the page"
for src in check/chart.svg lab/stability/report_small/heatmaps/my_lobe.svg \
           gallery/my_red/vulkan.png gallery/my_red/diff_vulkan_cpu.png; do
  grep -aq "src=\"$src\"" "$work/dom.html" || fail "no picture $src on the page"
done

# The check catches a picture that does not load.
cp -r "$work/report" "$work/broken"
victim=$(cd "$work/broken" && ls gallery/*/cpu.png | head -n 1)
rm "$work/broken/$victim"
open_page "$work/broken/index.html" "$work/dom-broken.html" "$work/console-broken.log"
grep -aq "${marker}FAILED" "$work/dom-broken.html" \
  || fail "a missing picture ($victim) was not noticed"
grep -aq "$victim" "$work/dom-broken.html" || fail "the failure does not name $victim"

timeout 60 "$chromium" --headless --disable-gpu --no-sandbox --user-data-dir="$work/profile" \
  --hide-scrollbars --window-size=1280,1600 --virtual-time-budget=5000 \
  --screenshot="$work/screenshot.png" "file://$work/report/index.html" > /dev/null 2>&1 \
  || fail "no screenshot"
[ -s "$work/screenshot.png" ] || fail "empty screenshot"
echo "ok: $n pictures loaded, console clean, a missing one noticed; screenshot $work/screenshot.png"
