#!/usr/bin/env bash
# Installs the Debian packages facet needs, when missing (apt-get as root; otherwise prints the
# exact command), then configures and builds into build/ (or $FACET_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ clang libclang-rt-14-dev glslang-dev glslang-tools spirv-tools
          libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers libglm-dev googletest
          libgtest-dev libbenchmark-dev nlohmann-json3-dev libpng-dev zlib1g-dev libmpfr-dev
          librsvg2-bin chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    echo "facet setup: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "facet setup: missing packages; run:" >&2
    echo "  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi

build=${FACET_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${FACET_BUILD_TYPE:-RelWithDebInfo} ${FACET_CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j "$(nproc)"
