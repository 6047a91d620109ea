#!/usr/bin/env bash
# A simulator's lane ahead (nav_msgs/Path on road_topic) and its truck's Odometry through
# vehicle_input, which then sends with each sample the road's lateral ahead on y
# (road_preview.py) beside the stop forecast, to mpc_cueing with config/mpc_standstill.yaml
# (road_source.py): the y forecast is nothing while the road is straight over the reach,
# v²κ where an arc lies within it (an S-bend: +v²/R, then −v²/R), to 0.1 %; the pose
# commands equal the offline MPC's fed the forecasts received, and lie far from those fed
# nothing; the roll's look-ahead binds only once the S-bend's reversal is within the
# reach (the offline MPC without it plans the same before, far apart after); a lane change
# within the arc is cued by the present's deviation from the forecast; a road in another frame
# than the odometry's is not used, and says so, and an empty one, one of one point or
# one with a NaN is refused, and says so; the road sent as a window ahead gives the same
# forecasts; a driver turning 0.4 s before the road
# does is registered (road_preview.road_offset: the exit's forecast is the truck's); a
# road asked of an Imu source or without a reach is one error line.
source "$(dirname "$0")/lib.sh"
geometry="$MC_ROOT/src/hexapod_kinematics/config/hexapod.yaml"
preset="$MC_ROOT/src/motion_cueing/config/mpc_standstill.yaml"
start vehicle_input ros2 run motion_cueing vehicle_input --ros-args -p source:=odometry \
  -p stop_forecast_reach:=2.1 -p road_topic:=/vehicle/road_ahead -p road_forecast_reach:=3.1
v=$LAST_PID
start mpc ros2 run motion_cueing mpc_cueing --ros-args --params-file "$preset" \
  -p geometry_file:="$geometry" -p input_timeout:=1.0
m=$LAST_PID
wait_log vehicle_input "the road from /vehicle/road_ahead"
wait_log mpc ready
python3 "$HELPERS/road_source.py" "$preset" 2e-3 > "$WORK/road.log" 2>&1 \
  || { cat "$WORK/road.log"; fail "the road's forecast or the plans made of it are wrong"; }
cat "$WORK/road.log"
grep -q "forecast refused" "$WORK/mpc.log" && { cat "$WORK/mpc.log"; fail "a forecast was refused"; }
grep -q 'the road is in frame "map", the odometry in "odom": not used' "$WORK/vehicle_input.log" \
  || { cat "$WORK/vehicle_input.log"; fail "a road in another frame went unsaid"; }
grep -q 'road refused (a road needs two distinct points or more)' "$WORK/vehicle_input.log" \
  && grep -q 'road refused (a road is finite x, y points (m))' "$WORK/vehicle_input.log" \
  || { cat "$WORK/vehicle_input.log"; fail "a bad road went unsaid"; }
for args in "-p source:=imu -p stop_forecast_reach:=2.0 -p road_topic:=/r" \
            "-p source:=odometry -p road_topic:=/r"; do
  rc=0; timeout 60 ros2 run motion_cueing vehicle_input --ros-args $args > "$WORK/bad.log" 2>&1 || rc=$?
  [ "$rc" = 2 ] && [ "$(grep -c 'vehicle_input: error: parameter' "$WORK/bad.log")" = 1 ] \
    || { cat "$WORK/bad.log"; fail "vehicle_input $args is not one error line (exit $rc)"; }
done
for pid in $v $m; do stop "$pid" || fail "a node did not stop cleanly"; done
log "PASS"
