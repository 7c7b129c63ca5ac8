#!/usr/bin/env bash
# hopslope setup: installs the Debian packages that are missing, builds, and runs.
#
#   ./setup.sh            install what is missing, build (Release), and run the main job:
#                         hopslope compare on the paper's scenario -> table + out/compare/
#   ./setup.sh test       install what is missing, build with warnings as errors and run every
#                         test; then the same under the address/UB sanitizers; then the
#                         scenario and sweep-spec parsers under libFuzzer (clang, ASan/UBSan),
#                         10 000 inputs each;
#                         then the one-node Slurm sweep test (test-cluster), skipped with a
#                         message when Slurm is not installed or this is not root
#   ./setup.sh test-cluster  a one-node Slurm cluster (munged, slurmctld, slurmd as root):
#                         a sharded sweep as a job array + a merge job; stops its daemons
#   ./setup.sh build      install what is missing and build (Release) only
#   ./setup.sh deps       install what is missing only (the main job's packages)
#
# Idempotent: packages already installed are not touched, builds are incremental.
# Needs root or sudo for apt-get (only when something is missing).
set -euo pipefail
cd "$(dirname "$0")"

# The packages per mode: `packages` is what the main job (./setup.sh, build) needs and
# nothing else; `./setup.sh test` adds `test_packages`; `test-cluster` (and the Slurm step of
# `test`) adds `cluster_packages`. One package a line, so additions merge cleanly.
packages=(
  cmake ninja-build g++ pkg-config             # toolchain (CMake >= 3.25: Debian 12 has 3.25.1)
  libbullet-dev libode-dev libmujoco-dev       # the physics engines
  libgtest-dev libbenchmark-dev                # tests and benchmarks (the default build compiles both)
  libcli11-dev nlohmann-json3-dev              # command line, JSON
  libeigen3-dev                                # fixed-size vector types (core)
  python3 python3-matplotlib                   # plots and report.html (tools/*.py run on /usr/bin/python3)
  pybind11-dev python3-dev python3-numpy       # the Python package hopslope (python/, docs/python.md)
  libhdf5-dev python3-h5py                     # --trajectory-format hdf5 (HOPSLOPE_HDF5=AUTO) and its plots
  libsiconos-kernel-dev libsiconos-numerics-dev libboost-dev  # Siconos 4.4, built as the plugin
                                               # libhopslope_siconos.so (engines/siconos)
  libsimbody-dev                               # Simbody 3.7, built as the plugin libhopslope_simbody.so
                                               # (engines/simbody); `compare --engines ...,siconos,simbody`
)
test_packages=(
  libdart-dev libdart-external-ikfast-dev      # DART, for the out-of-tree plugin examples/dart-plugin
                                               # (libdart-dev's headers include ikfast's, which it does not depend on)
  clang libclang-rt-14-dev                     # libFuzzer: the scenario-parser fuzz run of ./setup.sh test
  parallel                                     # GNU parallel: the sharded-sweep test
  chromium                                     # report.html opened headless (tests/report_html_test.sh)
  python3-pil                                  # the screenshot's pixels (tests/report_html_test.sh)
  python3-jsonschema                           # every output kind against docs/schema/ (tests/schema_test.sh)
  python3-pytest                               # the Python package's tests (python/tests)
)
cluster_packages=(
  slurm-wlm munge                              # ./setup.sh test-cluster: a one-node Slurm cluster
)

jobs=$(nproc 2>/dev/null || echo 2)

install_missing() {  # install_missing PACKAGE...
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all $# packages present"
    return
  fi
  echo "setup: installing ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo > /dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=sudo
  fi
  export DEBIAN_FRONTEND=noninteractive
  # No package may start a daemon while it is installed (slurm-wlm and munge would start
  # slurmctld, slurmd and munged on a machine with an init system): a policy-rc.d that
  # refuses every start (exit 101, Debian's invoke-rc.d contract) is in place for the
  # install and removed after it, unless the machine already has one of its own.
  local policy=/usr/sbin/policy-rc.d own_policy=0
  if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' | $sudo tee "$policy" > /dev/null
    $sudo chmod 755 "$policy"
    own_policy=1
  fi
  local rc=0
  { $sudo apt-get update -q && $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"; } || rc=$?
  if [ "$own_policy" -eq 1 ]; then $sudo rm -f "$policy"; fi
  [ "$rc" -eq 0 ] || exit "$rc"
}

# The scenario parser under libFuzzer with ASan/UBSan (tests/fuzz/): 10 000 inputs from the
# embedded scenarios, at most 5 s each (a hang is a failure), bounded to 2 minutes in all;
# then the sweep-spec parser the same way.
fuzz() {
  cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ > /dev/null
  cmake --build build/fuzz -j "$jobs"
  mkdir -p build/fuzz/corpus
  if ! build/fuzz/scenario_libfuzzer -runs=10000 -max_total_time=120 -timeout=5 -seed=1 -print_final_stats=1 \
      -artifact_prefix=build/fuzz/ \
      build/fuzz/corpus scenarios > build/fuzz/last_run.log 2>&1; then
    tail -40 build/fuzz/last_run.log
    echo "setup: the scenario-parser fuzz run failed (build/fuzz/last_run.log)" >&2
    exit 1
  fi
  echo "setup: fuzz: $(grep -m1 '^Done' build/fuzz/last_run.log)"
  # Sweep specs (load_spec + make_plan, core engine only), the same way: 10 000 inputs from
  # sweeps/ and tests/fuzz/spec_seeds/ (about 30 s on 2 cores, build included).
  mkdir -p build/fuzz/spec_corpus
  if ! build/fuzz/spec_libfuzzer -runs=10000 -max_total_time=120 -timeout=5 -seed=1 -print_final_stats=1 \
      -artifact_prefix=build/fuzz/spec- \
      build/fuzz/spec_corpus sweeps tests/fuzz/spec_seeds > build/fuzz/last_spec_run.log 2>&1; then
    tail -40 build/fuzz/last_spec_run.log
    echo "setup: the sweep-spec fuzz run failed (build/fuzz/last_spec_run.log)" >&2
    exit 1
  fi
  echo "setup: fuzz (sweep specs): $(grep -m1 '^Done' build/fuzz/last_spec_run.log)"
}

# The Slurm integration test (tools/cluster/test_cluster.sh) on the release binary.
cluster_test() {  # cluster_test PRESET (the binary of that build)
  tools/cluster/test_cluster.sh "build/$1/tools/hopslope"
}

# In ./setup.sh test: the cluster test when it can run here, else a line saying it was skipped.
cluster_test_or_skip() {
  if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
    echo "setup: SKIPPED the Slurm cluster test: slurm-wlm or munge is not installed"
  elif [ "$(id -u)" -ne 0 ]; then
    echo "setup: SKIPPED the Slurm cluster test: it starts munged and slurmd, which needs root (run ./setup.sh test-cluster as root)"
  else
    cluster_test ci                            # the binary the ci tests just ran
  fi
}

build() {  # build PRESET
  cmake --preset "$1" > /dev/null
  cmake --build --preset "$1" -j "$jobs"
}

mode=${1:-run}
case "$mode" in
  deps)
    install_missing "${packages[@]}"
    ;;
  build)
    install_missing "${packages[@]}"
    build release
    ;;
  run)
    install_missing "${packages[@]}"
    build release
    echo "setup: build/release/tools/hopslope compare --out out/compare"
    build/release/tools/hopslope compare --out out/compare
    ;;
  test)
    install_missing "${packages[@]}" "${test_packages[@]}" "${cluster_packages[@]}"
    build ci                                   # Release, warnings are errors
    ctest --preset ci -j "$jobs"
    build asan                                 # Debug, address + undefined-behaviour sanitizers
    ctest --preset asan -j "$jobs"
    fuzz                                       # libFuzzer + ASan/UBSan on the scenario parser
    cluster_test_or_skip                       # one-node Slurm: job array + merge (root only)
    ;;
  test-cluster)
    install_missing "${packages[@]}" "${cluster_packages[@]}"
    build release
    cluster_test release
    ;;
  -h|--help|help)
    sed -n '2,18p' "$0"
    ;;
  *)
    echo "setup: unknown mode '$mode' (run | test | test-cluster | build | deps | help)" >&2
    exit 2
    ;;
esac
