# Sourced by every script that builds or runs the stack.
#
# Debian's ROS Python lives for /usr/bin/python3 only; a pyenv or venv python3 earlier on PATH
# breaks catkin and the ROS tools, so /usr/bin goes first.
export PATH=/usr/bin:/bin:$PATH
IMAV_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export IMAV_ROOT
export IMAV_BUILD=${IMAV_BUILD:-$IMAV_ROOT/build}
# The ROS master has no authentication: stay on loopback unless the caller opened it on purpose
# (set ROS_HOSTNAME / ROS_MASTER_URI yourself to fly a real drone over a network).
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}
export ROS_MASTER_URI=${ROS_MASTER_URI:-http://localhost:11311}
# Reproducible software rendering (softpipe draws different pixels). llvmpipe's vector width is
# pinned to what it picks on an AVX machine, so that it does not follow each host's; what cannot be
# pinned (Mesa's and LLVM's versions, the CPU's extensions) the campaign checks on every worker.
export GALLIUM_DRIVER=llvmpipe
export LP_NATIVE_VECTOR_WIDTH=256
export ROS_PYTHON_VERSION=3
# roslaunch's own lines (ROS_MASTER_URI, process starts) reach a log file as they happen, not when
# Python's buffer fills: the tests read them from mission.log while the stack runs.
export PYTHONUNBUFFERED=1

imav_source_devel() {
  if [ ! -f "$IMAV_BUILD/devel/setup.bash" ]; then
    echo "error: $IMAV_BUILD/devel/setup.bash is missing; run scripts/setup.sh first" >&2
    return 1
  fi
  # ROS's setup files read unset variables: relax `set -u` while sourcing them.
  local flags=$-
  set +u
  # shellcheck disable=SC1091
  source "$IMAV_BUILD/devel/setup.bash"
  [[ $flags == *u* ]] && set -u
  return 0
}
