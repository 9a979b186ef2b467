#!/usr/bin/env bash
# The main job on the built-in default: the standard model library, emitted for every target.
# Installs what is missing and builds first. Output goes to out/ (or the folder given).
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
build=${FACET_BUILD_DIR:-build}
out=${1:-out}
"$build/bin/facet" emit -o "$out/emit"
"$build/bin/facet" list > "$out/library.txt"
echo "facet: the standard library's terms and models are listed in $out/library.txt"
