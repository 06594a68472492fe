#!/usr/bin/env bash
# Installs the Debian 12 packages that tubewatch's build, tests and benchmarks
# need: only those missing, `apt-get update` first (when something is missing),
# idempotent, and quiet when nothing is missing.
#   scripts/setup-debian.sh          the build, tests and benchmarks
#   scripts/setup-debian.sh --ros    also ROS 1 (ros_comm) for TUBEWATCH_ROS
#   scripts/setup-debian.sh --fuzz   also clang and libFuzzer for TUBEWATCH_FUZZ
#                                    (scripts/fuzz.sh); the options combine
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev libnanoflann-dev libeigen3-dev nlohmann-json3-dev
  libmpfi-dev libmpfr-dev libgmp-dev     # test oracles (MPFI at 256 bits)
  libboost-dev                           # Boost.Interval: benchmark anchor only
  libompl-dev                            # OMPL: benchmark anchor only
  # ... whose CMake config (/usr/share/ompl/cmake/omplConfig.cmake) names
  # libboost_{serialization,filesystem,system}.so, shipped by these and not
  # pulled in by libompl-dev (bench/CMakeLists.txt leaves OMPL out without them)
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  # The Python package (python/, setup.py; issue 16): pybind11, a venv for
  # `pip install .`, NumPy, and pytest and matplotlib for its tests and example;
  # dask.distributed for batches over many logs (tubewatch.batch)
  pybind11-dev python3-dev python3-venv python3-pip python3-setuptools python3-numpy python3-pytest
  python3-matplotlib python3-distributed
)
ros_packages=(                           # ROS 1 (ros_comm 1.15) as Debian 12 ships it
  libroscpp-dev librosbag-dev librosbag-storage-dev        # C++: roscpp, rosbag's C++ API
  libbz2-dev libroslz4-dev                 # bag_structure.cpp decompresses chunks to check them
  libstd-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
  ros-base-dev ros-message-generation
  ros-core rosbash                         # rosmaster, rosout, rosrun (rosbag play/record)
  python3-rosmaster python3-rostopic python3-rosbag python3-roslaunch ros-base-python-dev
  python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-visualization-msgs
)
fuzz_packages=(                          # libFuzzer targets (fuzz/, scripts/fuzz.sh)
  clang                                  # clang++ 14: libFuzzer exists for clang only
  libclang-rt-14-dev                     # libclang_rt.fuzzer-x86_64.a and clang 14's ASan/UBSan
                                         # runtimes: only a Recommends (of libclang-common-14-dev),
                                         # so not pulled in with --no-install-recommends
  llvm-14                                # llvm-symbolizer: function names and lines in reports
)
for arg in "$@"; do
  case "$arg" in
    --ros) packages+=("${ros_packages[@]}") ;;
    --fuzz) packages+=("${fuzz_packages[@]}") ;;
    *) echo "setup-debian.sh: unknown option '$arg' (expected --ros, --fuzz)" >&2; exit 2 ;;
  esac
done

# The 3-D viewer (issue 14): npm installs three.js from the npm registry at
# configure time (web/package-lock.json pins it; cmake/Viewer.cmake), and the
# browser test opens the report in headless Chromium. Checked by command, not by
# package: a machine with Node.js from elsewhere (its own npm) keeps it.
# (ca-certificates: Debian's Node.js trusts the system's CA store, which a minimal root lacks)
if ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm ca-certificates); fi
if ! command -v chromium >/dev/null 2>&1; then packages+=(chromium); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
