#!/usr/bin/env bash
# Installs the Debian packages gvdtg needs to build and test. Idempotent; quiet when all is present.
# Usage: scripts/install-deps.sh [--ros] [--fuzz]
set -euo pipefail
pkgs=(cmake g++ make ninja-build pkg-config
      libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
      libnanoflann-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      python3 chromium chromium-driver  # the replay viewer's end-to-end test (tests/viewer/)
      clang-tidy clang-format)          # make check (scripts/lint.sh, .clang-format)
for arg in "$@"; do
  # clang + compiler-rt (libFuzzer, ASan, UBSan, TSan runtimes) for make test-sanitize / fuzz / test-tsan.
  # time: /usr/bin/time for the soak run's peak RSS.
  [[ "$arg" == "--fuzz" ]] && pkgs+=(clang libclang-rt-14-dev time)
done
if [[ " $* " == *" --ros "* ]]; then
  # roscpp + message headers for the nodes, tf2_ros for the pose, python3-roslaunch for roscore;
  # actionlib and move_base_msgs for the move_base action, std_srvs for the explore node's
  # services, rosgraph_msgs (/clock) for the simulator node, python3-rosbag for sim.launch's
  # record option.
  pkgs+=(libroscpp-dev libtf2-ros-dev libnav-msgs-dev libmap-msgs-dev libgeometry-msgs-dev
         libvisualization-msgs-dev libstd-msgs-dev libsensor-msgs-dev libros-rosgraph-msgs-dev
         libactionlib-dev libactionlib-msgs-dev libmove-base-msgs-dev libstd-srvs-dev python3-roslaunch
         python3-rosbag)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
