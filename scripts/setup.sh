#!/usr/bin/env bash
# Installs (only when missing, non-interactively) every Debian package the
# project needs, then configures and builds it. Idempotent: a second run
# installs nothing and rebuilds only what changed.
#
#   scripts/setup.sh [--deps-only] [--build-dir DIR] [--type Release|Debug]
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$here/build"
build_type=Release
deps_only=0
while (($#)); do
  case "$1" in
    --deps-only) deps_only=1 ;;
    --build-dir) build_dir=$2; shift ;;
    --type) build_type=$2; shift ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done

# Packages: toolchain, libraries (with CMake configs), test/bench frameworks,
# the clang runtime for sanitizers and fuzzers, Xvfb + Mesa for headless GL,
# and libcgal-demo, whose data archive holds the default input meshes.
packages=(
  build-essential cmake pkg-config git ca-certificates
  libglm-dev libopenmesh-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libglfw3-dev libgl-dev libimgui-dev libbullet-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang clang-format libclang-rt-14-dev python3
  xvfb xauth libgl1-mesa-dri mesa-utils
  libcgal-demo
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} missing package(s): ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages present"
fi

# Default input meshes: unpacked once from libcgal-demo's data archive.
data_dir="$here/data"
if [ ! -f "$data_dir/meshes/camel.off" ]; then
  archive=/usr/share/doc/libcgal-dev/data.tar.gz
  [ -f "$archive" ] || archive=$(dpkg -L libcgal-demo | grep -m1 'data.tar.gz$' || true)
  if [ -n "$archive" ] && [ -f "$archive" ]; then
    mkdir -p "$data_dir"
    tar -xzf "$archive" -C "$data_dir" --strip-components=0 data/meshes 2>/dev/null ||
      tar -xzf "$archive" -C "$data_dir"
    [ -d "$data_dir/data/meshes" ] && { rm -rf "$data_dir/meshes"; mv "$data_dir/data/meshes" "$data_dir/meshes"; rm -rf "$data_dir/data"; }
    echo "setup: default meshes in $data_dir/meshes"
  else
    echo "setup: warning: libcgal-demo's data.tar.gz not found; no default meshes" >&2
  fi
fi

((deps_only)) && exit 0

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" >/dev/null
cmake --build "$build_dir" -j "$jobs"
