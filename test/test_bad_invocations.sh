#!/usr/bin/env bash
# Every executable as a new user would meet it: --help works (exit 0, no traceback), and
# bad arguments, files and values give one line `NAME: error: …` on stderr and exit 2.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
bag="$MC_ROOT/bags/step"
printf 'base_joints: [[1, 2\n' > bad_geometry.yaml
printf 'washout: {ros__parameters: [\n' > bad_params.yaml
printf 'washout:\n  ros__parameters:\n    input_timeout: 0.02\n    max_dt: 0.05\n' > inconsistent.yaml
printf 'washout:\n  ros__parameters:\n    tilt:\n      x:\n        omga: 2.0\n' > typo.yaml
mkdir -p truncated empty_bag && cp -r "$bag"/. truncated/
mkdir -p empty_checkpoint && : > empty_checkpoint/checkpoint.pkl   # a full disk's, say
mkdir -p earlier_search && echo '{}' > earlier_search/candidates.jsonl
mkdir -p earlier_eval && echo '{}' > earlier_eval/metrics.json   # a user's evaluation
for f in truncated/*.db3 truncated/*.mcap; do [ -f "$f" ] && head -c 20000 "$f" > cut && mv cut "$f"; done
python3 - "$WORK/no_accel" <<'PY'
import sys
from pathlib import Path
from rosbags.rosbag2 import Writer
from rosbags.typesys import Stores, get_typestore
ts = get_typestore(Stores.ROS2_JAZZY)
with Writer(Path(sys.argv[1]), version=8) as w:
    c = w.add_connection('/chatter', 'std_msgs/msg/String', typestore=ts)
    for k in range(5):
        w.write(c, k, ts.serialize_cdr(ts.types['std_msgs/msg/String'](data='hi'), 'std_msgs/msg/String'))
PY

helps=(
  "motion_cueing washout" "motion_cueing mpc_cueing" "motion_cueing vehicle_input"
  "motion_cueing cueing_pipeline"
  "motion_cueing step_response" "hexapod_kinematics inverse_kinematics" "hexapod_kinematics ik"
  "hexapod_kinematics fk" "hexapod_kinematics workspace" "platform_sim platform"
  "platform_sim identify" "vestibular_monitor monitor" "washout_tuner make_bags"
  "washout_tuner evaluate" "washout_tuner tune" "washout_tuner play" "washout_tuner record"
  "washout_tuner latency" "washout_tuner latency_relay" "washout_tuner variants"
  "washout_tuner preset_search" "washout_tuner variants_diff" "washout_tuner return_margin")
for h in "${helps[@]}"; do
  rc=0; timeout 120 ros2 run $h --help > help.out 2>&1 || rc=$?
  { [ "$rc" = 0 ] && ! grep -q Traceback help.out && grep -qi "usage\|parameters of" help.out; } \
    || { cat help.out; fail "$h --help: exit $rc"; }
done
log "--help: exit 0 and a usage for all ${#helps[@]} executables"
# env.sh puts the venv's ROS prefix on AMENT_PREFIX_PATH: the message packages are indexed
python3 -c "from ament_index_python import get_packages_with_prefixes as g; p = g(); \
assert {'geometry_msgs', 'sensor_msgs', 'nav_msgs', 'motion_cueing'} <= set(p), sorted(p)" \
  || fail "the ament index does not see the message packages"
grep -q "translation.x.a_max = 4.0 \[0.05 .. 20\]" <(ros2 run motion_cueing washout --help) \
  || fail "the washout's help does not list its parameters with ranges"

# name | command line: each must end with exit 2 and exactly 'NAME: error: ' on stderr
bad=(
  "ik|hexapod_kinematics ik"
  "ik|hexapod_kinematics ik 0 0 0"
  "ik|hexapod_kinematics ik --geometry bad_geometry.yaml 0 0 0 0 0 0"
  "fk|hexapod_kinematics fk 5 5 5 5 5 5"
  "fk|hexapod_kinematics fk --geometry missing.yaml 0.3 0.3 0.3 0.3 0.3 0.3"
  "workspace|hexapod_kinematics workspace --samples 0"
  "workspace|hexapod_kinematics workspace --samples 100000000000"
  "step_response|motion_cueing step_response --duration 1e12 --out sr.png"
  "workspace|hexapod_kinematics workspace --out missing/ws.png"
  "step_response|motion_cueing step_response --out sr.txt"
  "step_response|motion_cueing step_response --params-file typo.yaml"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --geometry bad_geometry.yaml"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --params-file inconsistent.yaml"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --params-file typo.yaml"
  "evaluate|washout_tuner evaluate --bag truncated --out ev"
  "tune|washout_tuner tune --bag $bag --validate-bag $bag --out tu"
  "tune|washout_tuner tune --bag $bag --out empty_checkpoint --resume"
  "evaluate|washout_tuner evaluate --bag no_accel --out ev"
  "tune|washout_tuner tune --bag $bag --out tu --population 0"
  "tune|washout_tuner tune --bag $bag --out tu --population 100001"
  "play|washout_tuner play"
  "play|washout_tuner play truncated"
  "play|washout_tuner play no_accel"
  "play|washout_tuner play $bag --start-offset 100"
  "play|washout_tuner play $bag --rate 0"
  "return_margin|washout_tuner return_margin --bag truncated"
  "return_margin|washout_tuner return_margin --bag $bag --geometry bad_geometry.yaml"
  "washout|motion_cueing washout --ros-args --params-file missing.yaml"
  "washout|motion_cueing washout --ros-args --params-file bad_params.yaml"
  "washout|motion_cueing washout --ros-args -p max_dt:=0.5 -p input_timeout:=0.1"
  "washout|motion_cueing washout --ros-args -p frame_id:=3"
  "washout|motion_cueing washout stray_argument"
  "washout|motion_cueing washout --ros-args -p geometry_file:=bad_geometry.yaml"
  "inverse_kinematics|hexapod_kinematics inverse_kinematics --ros-args -p geometry_file:=bad_geometry.yaml"
  "platform|platform_sim platform --ros-args -p tier:=bogus"
  "platform|platform_sim platform --ros-args -p command_timeout:=0.0"
  "monitor|vestibular_monitor monitor --ros-args -p window:=0.1"
  "monitor|vestibular_monitor monitor --ros-args --params-file missing.yaml"
  "record|washout_tuner record"
  "record|washout_tuner record -o $bag /vehicle/accel"
  "record|washout_tuner record -o new_bag --storage zip /vehicle/accel"
  "identify|platform_sim identify --geometry bad_geometry.yaml"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p source:=gps"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p source:=odometry -p stop_forecast_reach:=-1"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p source:=odometry -p stop_forecast_reach:=2.1 -p road_topic:=bad/topic!"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p input_topic:=9lives"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p source:=odometry -p road_topic:=/road"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p source:=odometry -p stop_forecast_reach:=2.1 -p road_forecast_reach:=3.1"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p source:=odometry -p stop_forecast_reach:=2.1 -p road_topic:=/road -p road_forecast_reach:=11"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p source:=odometry -p velocity_noise_window:=-1.0"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p source:=imu -p velocity_noise:=0.01"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p angular_velocity_noise:=-0.001"
  "vehicle_input|motion_cueing vehicle_input --ros-args -p angular_velocity_variability:=0.0"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p tilt.lookahead:=-1"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p false_cue.margin:=0.5"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p false_cue.spurious_share:=1.5"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p prediction_forecast_deviation:=2"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p forecast_topic:=bad~~x"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p solver:=cplex"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p horizon:=0.05"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p prediction_lead:=0.9"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p tilt.max_angle:=level"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p weight.specific_force_rate:=-0.5"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p weight.jerk_forecast.x:=-1.0"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p prediction_persistence_speeding_up:=1.5"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --algorithm mpc --params-file typo.yaml"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --future"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --phases --live"
  "evaluate|washout_tuner evaluate --bag $bag --out earlier_eval"
  "make_bags|washout_tuner make_bags --out typo.yaml --only step"
  "variants|washout_tuner variants missing.yaml"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --rows /"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --rows $MC_ROOT/README.md"
  "variants_diff|washout_tuner variants_diff missing.csv"
  "variants_diff|washout_tuner variants_diff $MC_ROOT/src/motion_cueing/config/washout.yaml"
  "variants_diff|washout_tuner variants_diff --rms-tol -1 missing.csv"
  "variants|washout_tuner variants typo.yaml"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --jobs 0"
  "variants|washout_tuner variants typo.yaml --set unseen"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --set choice,typo"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml default default"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --forecast-gain -1"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --forecast-stretch nan"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --forecast-axes q"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --forecast-reach 0"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --forecast-from-speed --forecast-axes x"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --forecast-from-road --forecast-gain 0.5"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --road-lead 0.3"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --input-noise -0.1"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --speed-noise nan"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --speed-differences"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --judge-smoothed"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p input.noise:=3.0"
  "mpc_cueing|motion_cueing mpc_cueing --ros-args -p input.noise_window:=-1.0"
  "make_bags|washout_tuner make_bags --out noisy_bags --only step --input-noise nan"
  "variants|washout_tuner variants $MC_ROOT/src/motion_cueing/config/washout.yaml --forecast-from-road --road-lead 3"
  "preset_search|washout_tuner preset_search typo.yaml --output ps"
  "preset_search|washout_tuner preset_search $MC_ROOT/src/motion_cueing/config/washout.yaml --bag nope --output ps"
  "preset_search|washout_tuner preset_search $MC_ROOT/src/motion_cueing/config/washout.yaml --base typo.yaml --output ps"
  "preset_search|washout_tuner preset_search $MC_ROOT/src/motion_cueing/config/washout.yaml --samples 0 --output ps"
  "preset_search|washout_tuner preset_search $MC_ROOT/src/motion_cueing/config/washout.yaml --samples 1000000000 --output ps"
  "preset_search|washout_tuner preset_search $MC_ROOT/src/motion_cueing/config/washout.yaml --spread -1 --output ps"
  "preset_search|washout_tuner preset_search $MC_ROOT/src/motion_cueing/config/washout.yaml --output earlier_search"
  "play|washout_tuner play $bag --forecast -1"
  "play|washout_tuner play $bag --forecast 0.5 --forecast-gain -1"
  "play|washout_tuner play $bag --forecast 0.5 --forecast-axes xx"
  "play|washout_tuner play $bag --initial-speed 20"
  "play|washout_tuner play $bag --forecast 2.1 --initial-speed -5"
  "play|washout_tuner play $bag --forecast 2.1 --initial-speed 20 --forecast-gain 0.5"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --algorithm mpc --params-file $MC_ROOT/src/motion_cueing/config/mpc_standstill.yaml --forecast-from-speed"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --algorithm mpc --params-file $MC_ROOT/src/motion_cueing/config/mpc_standstill.yaml --forecast-from-speed --initial-speed step=fast"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --algorithm mpc --forecast-from-speed --initial-speed step=none"
  "tune|washout_tuner tune --bag $bag --out tu --initial-speed step=3"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --head-offset 900,0,0"
  "evaluate|washout_tuner evaluate --bag $bag --out ev --head-offset 0,0.5,1"
)
printf '%-18s %-4s %s\n' "executable" "exit" "what it said" > table.txt
for row in "${bad[@]}"; do
  name=${row%%|*}; cmd=${row#*|}
  rc=0; timeout 120 ros2 run $cmd > out.txt 2> err.txt || rc=$?
  line=$(grep "^$name: error: " err.txt | head -1)
  printf '%-18s %-4s %s\n' "$name" "$rc" "${line:-$(tail -1 err.txt)}" >> table.txt
  if [ "$rc" != 2 ] || [ -z "$line" ] || grep -q Traceback err.txt out.txt; then
    cat table.txt out.txt err.txt; fail "ros2 run $cmd: exit $rc, want 2 and one error line"
  fi
done
cat table.txt
[ ! -e ev ] || [ -z "$(ls -A ev | grep -v '^\.partial' || true)" ] || fail "a failed evaluate left output"
[ ! -e ps ] || fail "a failed preset_search left an output folder"
[ "$(cat earlier_search/candidates.jsonl)" = '{}' ] || fail "preset_search overwrote an earlier search"
log "PASS (${#bad[@]} bad invocations, each one error line and exit 2)"
