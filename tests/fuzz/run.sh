#!/usr/bin/env bash
# Fuzzes the generator with libFuzzer under AddressSanitizer and UndefinedBehaviorSanitizer.
#
#   tests/fuzz/run.sh [SECONDS]      (default 600)
#
# Configures its own build folder (build-fuzz, or $FACET_FUZZ_BUILD) with clang and
# -DFACET_FUZZ=ON, builds fuzz_parser (tests/fuzz/CMakeLists.txt compiles an instrumented copy
# of the generator for it), then fuzzes for SECONDS with the seed folders below. New inputs go
# to build-fuzz/fuzz-corpus; crashes, leaks and timeouts to build-fuzz/fuzz-artifacts/. A
# finding: minimize it (fuzz_parser -minimize_crash=1 -runs=20000 FILE), fix the generator,
# and add the minimized input to tests/fuzz/regressions/ (facet_fuzz_smoke replays it).
set -euo pipefail

seconds=${1:-600}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${FACET_FUZZ_BUILD:-$root/build-fuzz}
cxx=${CXX_FUZZ:-$(command -v clang++-14 || command -v clang++)}

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER="$cxx" -DFACET_FUZZ=ON >/dev/null
ninja -C "$build" fuzz_parser

mkdir -p "$build/fuzz-corpus" "$build/fuzz-artifacts"
log=$build/fuzz.log
status=0
# The first folder receives the new inputs; the others are read-only seeds.
"$build/bin/fuzz_parser" "$build/fuzz-corpus" \
    "$root/templates/terms" "$root/tests/in" "$root/tests/errors" \
    "$root/tests/fuzz/seeds" "$root/tests/fuzz/regressions" \
    -dict="$root/tests/fuzz/facet.dict" -max_len=4096 -timeout=10 -rss_limit_mb=4096 \
    -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix="$build/fuzz-artifacts/" 2>&1 | tee "$log" || status=$?

echo
echo "executions: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')"
echo "exec/s:     $(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')"
echo "coverage:   $(grep -E '^#[0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+' || echo '?')"
exit "$status"
