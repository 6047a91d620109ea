#!/usr/bin/env bash
# A vehicle model's Odometry through vehicle_input, which sends with each sample what the
# speed tells of a braking's stop (stop_forecast_reach; NaN on every axis when nothing is
# known), to mpc_cueing with config/mpc_standstill.yaml: the pose commands equal the
# offline MPC's fed the forecast from the same speeds (standstill.py), and lie far from
# those fed nothing; a stop forecast asked of an Imu source is one error line.
source "$(dirname "$0")/lib.sh"
geometry="$MC_ROOT/src/hexapod_kinematics/config/hexapod.yaml"
preset="$MC_ROOT/src/motion_cueing/config/mpc_standstill.yaml"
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
for pid in $v $m; do stop "$pid" || fail "a node did not stop cleanly"; done
log "PASS"
