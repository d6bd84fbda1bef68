#!/usr/bin/env bash
# Sets Tessera up on Debian 12: installs the Debian packages it needs (as root or through
# sudo; nothing is installed when everything is already there), configures and builds into
# build/, then renders the default sample scene to default.png.
# Safe to run again: on a machine that is already set up it only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake pkg-config git
  libgtest-dev googletest
  mesa-vulkan-drivers libvulkan-dev vulkan-validationlayers vulkan-tools
  glslang-dev glslang-tools spirv-tools
  libglm-dev libopenimageio-dev openimageio-tools libosd-dev zlib1g-dev libtiff-dev
  libdeflate-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
cmake --build build -j"$(nproc)"

build/bin/tessera samples/default.rib
echo "setup: rendered samples/default.rib to default.png"
