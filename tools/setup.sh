#!/usr/bin/env bash
# declutter set-up: installs every Debian 12 package the project needs (toolchain included), then
# configures and builds Release into build/. Idempotent: a second run installs nothing and only
# rebuilds what changed. Run as root (or with sudo) on Debian 12.
#
#   bash tools/setup.sh            # install + build
#   DECLUTTER_SKIP_APT=1 bash tools/setup.sh   # build only
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config git ca-certificates ccache
  libmujoco-dev libosmesa6-dev
  libpcl-dev libfcl-dev libccd-dev libeigen3-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev
  nlohmann-json3-dev libpng-dev catch2
  # clang + compiler-rt for the sanitizer build and the libFuzzer harnesses (tools/sanitize.sh, tools/fuzz.sh)
  clang libclang-rt-dev
  # episode images (cairo + DejaVu), the rollout video (ffmpeg, ffprobe), the report's browser test
  libcairo2-dev fonts-dejavu-core ffmpeg chromium
  # python3: repository checks (tests/repository/, pytest) and the Fast Downward stand-in of the
  # contract tests (tests/pddl/fast_downward_standin.py)
  python3 python3-pytest
  # the Python module (python/) and its tests
  pybind11-dev python3-dev python3-numpy
  # ROS 1 for RosBackend and `declutter sim-bridge` (optional at build time: DECLUTTER_WITH_ROS)
  libroscpp-dev libsensor-msgs-dev libtrajectory-msgs-dev libstd-msgs-dev python3-rosmaster
  # ... and the ROS integration around it (issue 22): tf2 (camera pose lookup, /tf from sim-bridge),
  # RViz markers, rosbag recording and reading, robot_state_publisher and roslaunch (the launch file),
  # rosout (/rosout aggregation under roslaunch)
  libtf2-ros-dev libvisualization-msgs-dev librosbag-dev python3-rosbag ros-robot-state-publisher
  python3-roslaunch rosout
  # Slurm job arrays (tools/slurm/; the CTest test labelled "slurm" brings up a one-node cluster)
  slurm-wlm munge
)

if [ "${DECLUTTER_SKIP_APT:-0}" != "1" ]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ "${#missing[@]}" -gt 0 ]; then
    echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    $SUDO apt-get -o DPkg::Lock::Timeout=900 update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get -o DPkg::Lock::Timeout=900 install -y -qq --no-install-recommends "${missing[@]}"
  fi
fi

jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j "$jobs"
echo "setup: built build/declutter"
