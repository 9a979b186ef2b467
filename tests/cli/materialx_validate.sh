#!/bin/sh
# Export.MaterialXValidates: the .mtlx export of the standard library and of a user file, read
# and validated by MaterialX itself (the npm package @needle-tools/materialx: MaterialX 1.39
# compiled to WebAssembly), and a broken copy rejected (so the test can fail). The package is
# installed into NPM_DIR (the build folder) on first run. Exit 77 (skipped) without node/npm or
# when the registry cannot be reached.
# usage: materialx_validate.sh FACET NPM_DIR USER_FILE VALIDATE_CJS
set -u
FACET=$1 NPM_DIR=$2 USER_FILE=$3 SCRIPT=$4
PKG=@needle-tools/materialx@1.4.6
CORE=$NPM_DIR/node_modules/@needle-tools/materialx/bin/JsMaterialXCore.js
if ! command -v node >/dev/null 2>&1; then echo "skipped: node is not installed"; exit 77; fi
if [ ! -f "$CORE" ]; then
    if ! command -v npm >/dev/null 2>&1; then echo "skipped: npm is not installed"; exit 77; fi
    mkdir -p "$NPM_DIR"
    if ! timeout 240 npm install --prefix "$NPM_DIR" --no-audit --no-fund --no-save "$PKG" \
            >"$NPM_DIR/install.log" 2>&1; then
        echo "skipped: npm could not install $PKG (offline?); see $NPM_DIR/install.log"
        exit 77
    fi
fi
# The package's core is an ES module that calls require(); Node runs it as CommonJS.
sed 's/^export default MaterialX;$/module.exports = MaterialX;/' "$CORE" >"$NPM_DIR/core.cjs"
cp "${CORE%.js}.wasm" "$NPM_DIR/" || exit 1
WORK=$(mktemp -d /tmp/facet_mtlx_XXXXXX) || exit 1
trap 'rm -rf "$WORK"' EXIT
"$FACET" export --format materialx -o "$WORK/lib" || exit 1
"$FACET" export "$USER_FILE" --format materialx -o "$WORK/user" || exit 1
# A broken copy: a material instance typed float where its nodedef's output is color3.
sed '0,/name="gold" type="color3"/s//name="gold" type="float"/' "$WORK/lib/facet_stdlib.mtlx" \
    >"$WORK/broken.mtlx"
if cmp -s "$WORK/lib/facet_stdlib.mtlx" "$WORK/broken.mtlx"; then
    echo "error: the broken copy is not broken (no material gold?)"; exit 1
fi
node "$SCRIPT" "$NPM_DIR/core.cjs" "$WORK/lib/facet_stdlib.mtlx" "$WORK/user"/*.mtlx \
    --invalid "$WORK/broken.mtlx"
