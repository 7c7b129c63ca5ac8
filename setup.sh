#!/usr/bin/env bash
# hopslope setup: installs the Debian packages that are missing, builds, and runs.
#
#   ./setup.sh            install what is missing, build (Release), and run the main job:
#                         hopslope compare on the paper's scenario -> table + out/compare/
#   ./setup.sh test       install what is missing, build with warnings as errors and run every
#                         test; then the same under the address/UB sanitizers
#   ./setup.sh build      install what is missing and build (Release) only
#   ./setup.sh deps       install what is missing only
#
# Idempotent: packages already installed are not touched, builds are incremental.
# Needs root or sudo for apt-get (only when something is missing).
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  cmake ninja-build g++ pkg-config             # toolchain (CMake >= 3.25: Debian 12 has 3.25.1)
  libbullet-dev libode-dev libmujoco-dev       # the physics engines
  libgtest-dev libbenchmark-dev                # tests and benchmarks
  libcli11-dev nlohmann-json3-dev              # command line, JSON
  python3 python3-matplotlib                   # plots (tools/plot.py runs on /usr/bin/python3)
)

jobs=$(nproc 2>/dev/null || echo 2)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} packages present"
    return
  fi
  echo "setup: installing ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo > /dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=sudo
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {  # build PRESET
  cmake --preset "$1" > /dev/null
  cmake --build --preset "$1" -j "$jobs"
}

mode=${1:-run}
case "$mode" in
  deps)
    install_missing
    ;;
  build)
    install_missing
    build release
    ;;
  run)
    install_missing
    build release
    echo "setup: build/release/tools/hopslope compare --out out/compare"
    build/release/tools/hopslope compare --out out/compare
    ;;
  test)
    install_missing
    build ci                                   # Release, warnings are errors
    ctest --preset ci -j "$jobs"
    build asan                                 # Debug, address + undefined-behaviour sanitizers
    ctest --preset asan -j "$jobs"
    ;;
  -h|--help|help)
    sed -n '2,12p' "$0"
    ;;
  *)
    echo "setup: unknown mode '$mode' (run | test | build | deps | help)" >&2
    exit 2
    ;;
esac
