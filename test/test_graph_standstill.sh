#!/usr/bin/env bash
# A vehicle model's Odometry through vehicle_input, which sends with each sample what the
# speed tells of a braking's stop (stop_forecast_reach; NaN on every axis when nothing is
# known), to mpc_cueing with config/mpc_standstill.yaml: the pose commands equal the
# offline MPC's fed the forecast from the same speeds (standstill.py), and lie far from
# those fed nothing; a stop forecast asked of an Imu source is one error line; then
# `evaluate --live --forecast-from-speed` on the braking bag, given its initial speed,
# sends the same stop forecasts through the graph at about 700 samples a second, so that a
# forecast and its sample queue together: J within 1 % of offline, the pose commands to
# 1e-5 m (check_live.py; 6.3e-5 when the node took each sample before its forecast),
# and the braking's release in time; and `play --forecast 2.1 --initial-speed 21.7`
# sends them with the bag at its own 100 Hz: the pose commands to 1e-4 m of the offline
# MPC fed the same (check_forecast_play.py). First, the node in this process with its
# callbacks called in a chosen order (forecast_order.py): forecasts in order or a sample
# early plan as offline to 1e-9 (one stamped ahead is held for its sample), a sample late
# as the offline MPC fed them late.
source "$(dirname "$0")/lib.sh"
geometry="$MC_ROOT/src/hexapod_kinematics/config/hexapod.yaml"
preset="$MC_ROOT/src/motion_cueing/config/mpc_standstill.yaml"
python3 "$HELPERS/forecast_order.py" "$MC_ROOT/src/motion_cueing/config/mpc_standstill.yaml" \
  "$MC_ROOT/bags/braking" 21.7 > "$WORK/order.log" 2>&1 \
  || { cat "$WORK/order.log"; fail "the order of forecasts and samples changes the plans"; }
grep -v INFO "$WORK/order.log"
start vehicle_input ros2 run motion_cueing vehicle_input --ros-args -p source:=odometry \
  -p stop_forecast_reach:=2.1
v=$LAST_PID
start mpc ros2 run motion_cueing mpc_cueing --ros-args --params-file "$preset" \
  -p geometry_file:="$geometry" -p input_timeout:=1.0
m=$LAST_PID
wait_log vehicle_input "stop forecast 2.1 s ahead"
wait_log mpc ready
python3 "$HELPERS/odometry_source.py" "$preset" 2e-3 > "$WORK/odometry.log" 2>&1 \
  || { cat "$WORK/odometry.log"; fail "the pose commands differ from the offline MPC fed the stop"; }
cat "$WORK/odometry.log"
grep -q "forecast refused" "$WORK/mpc.log" && { cat "$WORK/mpc.log"; fail "a forecast was refused"; }
rc=0; timeout 60 ros2 run motion_cueing vehicle_input --ros-args -p source:=imu \
  -p stop_forecast_reach:=2.0 > "$WORK/bad.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "vehicle_input: error: parameter stop_forecast_reach needs" "$WORK/bad.log" \
  || { cat "$WORK/bad.log"; fail "a stop forecast from an Imu is not one error line (exit $rc)"; }
log "evaluate --live --forecast-from-speed: the bag's stop forecast through the graph"
start ik ros2 run hexapod_kinematics inverse_kinematics --ros-args -p geometry_file:="$geometry"
k=$LAST_PID
start platform ros2 run platform_sim platform --ros-args -p tier:=linear \
  -p command_timeout:=1.0 -p geometry_file:="$geometry"
p=$LAST_PID
for n in ik platform; do wait_log "$n" "ready"; done
ros2 run washout_tuner evaluate --algorithm mpc --live --params-file "$preset" \
  --bag "$MC_ROOT/bags/braking" --forecast-from-speed --initial-speed braking=21.7 \
  --geometry "$geometry" --out "$WORK/live" > "$WORK/live.log" 2>&1 \
  || { cat "$WORK/live.log"; fail "evaluate --live --forecast-from-speed failed"; }
cat "$WORK/live.log"
python3 "$HELPERS/check_live.py" "$WORK/live/metrics.json" 0.01 \
  || fail "live and offline MPC fed the stop forecast disagree"
python3 - "$WORK/live/metrics.json" <<'PY' || fail "the braking's release is not in time"
import json, sys
x = json.load(open(sys.argv[1]))['bags']['braking']['offline']['axes']['x']
print(f"braking x offline: delay {x['vehicle_delay']:+.3f} s, RMS {x['vehicle_rms_error']:.3f}")
assert abs(x['vehicle_delay']) <= 0.05
PY
log "play --forecast 2.1 --initial-speed 21.7: the stop forecast beside the bag"
sleep 3                                  # past input_timeout: a new time base
start listen python3 "$HELPERS/time_base_probe.py" listen "$WORK/played.json" --seconds 35
l=$LAST_PID
wait_log listen listening
ros2 run washout_tuner play "$MC_ROOT/bags/braking" --forecast 2.1 --initial-speed 21.7 \
  --ros-args -p wait_for_subscribers:=2 > "$WORK/play.log" 2>&1 \
  || { cat "$WORK/play.log"; fail "play --initial-speed"; }
wait "$l" || fail "listener"
python3 "$HELPERS/check_forecast_play.py" "$WORK/played.json" "$MC_ROOT/bags/braking" \
  "$preset" 1e-4 speed 21.7 2.1 || fail "the pose commands differ from the offline MPC fed the stop"
for pid in $v $m $k $p; do stop "$pid" || fail "a node did not stop cleanly"; done
log "PASS"
