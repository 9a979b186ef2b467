#!/usr/bin/env bash
# Rewrites the generated documentation (docs/terms.md, from the standard library's doc
# comments) and prints what changed. The test Docs.TermReferenceIsCurrent fails until it is run
# after a change to templates/terms/*.facet.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FACET_BUILD_DIR:-build}
cmake --build "$build" --target facet >/dev/null
tmp=$(mktemp docs/terms.md.XXXXXX)
"$build/bin/facet" list --markdown >"$tmp"
if diff -u docs/terms.md "$tmp"; then
  rm -f "$tmp"
  echo "docs/terms.md is current"
else
  mv "$tmp" docs/terms.md
  echo "docs/terms.md rewritten (the diff above)"
fi
