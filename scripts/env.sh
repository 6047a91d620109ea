# Source this file (bash): `source scripts/env.sh`.
# It activates the workspace's venv, sources install/setup.bash, sets DDS defaults that
# keep all traffic on this machine, and provides `ros2 run` where ros2cli is missing.

_mc_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

if [ ! -x "$_mc_root/.venv/bin/python" ] || [ ! -f "$_mc_root/install/setup.bash" ]; then
  echo "env.sh: the workspace is not set up; run $_mc_root/scripts/setup first" >&2
  return 1 2>/dev/null || exit 1
fi

# The venv's and colcon's scripts read unset variables: relax `set -u` while sourcing them.
case $- in *u*) _mc_nounset=1; set +u ;; *) _mc_nounset=0 ;; esac
# shellcheck disable=SC1091
source "$_mc_root/.venv/bin/activate"
# colcon's setup.bash chains to the underlay it was built against (a system ROS, if any).
# shellcheck disable=SC1091
source "$_mc_root/install/setup.bash"
[ "$_mc_nounset" = 1 ] && set -u
unset _mc_nounset
# With ROS 2 from PyPI wheels the message packages (geometry_msgs, …) live in the venv's
# prefix; put it on AMENT_PREFIX_PATH after the workspace's install, so that the ament
# index (`ros2 pkg list`, `ros2 interface show` with ros2cli) sees them.
if [ -d "$_mc_root/.venv/share/ament_index" ]; then
  case ":${AMENT_PREFIX_PATH:-}:" in
    *":$_mc_root/.venv:"*) ;;
    *) export AMENT_PREFIX_PATH="${AMENT_PREFIX_PATH:+$AMENT_PREFIX_PATH:}$_mc_root/.venv" ;;
  esac
fi

# Fast DDS: shared memory only, no UDP sockets at all, unless the user chose otherwise.
export FASTDDS_BUILTIN_TRANSPORTS="${FASTDDS_BUILTIN_TRANSPORTS:-SHM}"
# ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST is *not* set alongside SHM: measured with
# rmw_fastrtps_cpp 8.4.3 (Jazzy wheels), LOCALHOST makes it add a UDPv4 transport with
# sockets bound to 0.0.0.0 (ports 7001, 7400+250·domain+..., see README), which is what
# SHM-only is meant to prevent.  With another transport, LOCALHOST is the safe default.
if [ "$FASTDDS_BUILTIN_TRANSPORTS" != "SHM" ]; then
  export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
elif [ "${ROS_AUTOMATIC_DISCOVERY_RANGE:-}" = "LOCALHOST" ]; then
  echo "env.sh: note: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST makes Fast DDS open UDP" \
       "sockets on all interfaces even with FASTDDS_BUILTIN_TRANSPORTS=SHM;" \
       "unset it to keep DDS on shared memory only" >&2
fi

# The ros2 command line is not on PyPI: offer the small stand-in for `ros2 run`, but never
# shadow a real ros2.
_mc_real_ros2=""
if _mc_p=$(command -v ros2 2>/dev/null) && [ "$_mc_p" != "$_mc_root/scripts/shim/ros2" ]; then
  _mc_real_ros2=$_mc_p
fi
if [ -z "$_mc_real_ros2" ]; then
  case ":$PATH:" in
    *":$_mc_root/scripts/shim:"*) ;;
    *) export PATH="$PATH:$_mc_root/scripts/shim" ;;
  esac
fi
unset _mc_p _mc_real_ros2
# The cores work on small matrices: one BLAS thread per process (threads that spin
# between calls cost a core per node on this 2-core machine).
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
export MOTION_CUEING_ROOT="$_mc_root"
unset _mc_root
