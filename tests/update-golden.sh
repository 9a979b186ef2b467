#!/usr/bin/env bash
# Regenerates the snapshot files tests/out/<target>/ from tests/in/*.facet with the built
# `facet emit` (the same emission the snapshot test, tests/generator/golden_test.cpp, compares
# with), then prints what changed: `git diff --stat`, new files, and the diff itself. Review
# the diff before committing it; the test never writes these files.
#
#   tests/update-golden.sh [FACET_BINARY]      (default: ${FACET_BUILD_DIR:-build}/bin/facet)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
facet=${1:-${FACET_BUILD_DIR:-$root/build}/bin/facet}
if [[ ! -x $facet ]]; then
    echo "update-golden: no facet binary at $facet (build first: cmake --build build --target facet)" >&2
    exit 2
fi
scratch=$(mktemp -d /tmp/facet_golden_XXXXXX)
trap 'rm -rf "$scratch"' EXIT

# Everything is generated first: an input with an error changes nothing in tests/out.
# Each input into a folder of its own (an emit replaces its targets' folders whole), then merged.
for in in "$root"/tests/in/*.facet; do
    stem=$(basename "$in" .facet)
    "$facet" emit "$in" --target glsl,cpp,cpp-double,cpp-bounds -o "$scratch/each/$stem" >/dev/null
    for target in cpp cpp-double cpp-bounds glsl; do
        mkdir -p "$scratch/out/$target"
        cp "$scratch/each/$stem/$target"/* "$scratch/out/$target/"
    done
done
# The targets the snapshot test compares (SPIR-V is not pinned).
for target in cpp cpp-double cpp-bounds glsl; do
    rm -rf "${root:?}/tests/out/$target"
    mkdir -p "$root/tests/out/$target"
    cp "$scratch/out/$target"/* "$root/tests/out/$target/"
done

cd "$root"
new=$(git ls-files --others --exclude-standard -- tests/out)
if git diff --quiet -- tests/out && [[ -z $new ]]; then
    echo "update-golden: tests/out unchanged"
    exit 0
fi
git diff --stat -- tests/out
for f in $new; do echo " $f (new)"; done
git diff -- tests/out
for f in $new; do git diff --no-index -- /dev/null "$f" || true; done
