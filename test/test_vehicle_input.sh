#!/usr/bin/env bash
# A live vehicle model's Imu feeding the graph through vehicle_input: gravity removed with
# the orientation, the lever arm to the driver's head, and the washout cues it (samples no
# sensor sends refused, said in the log, and the stream after them as before); then an
# Odometry whose velocity carries 1 cm/s of noise and its ω a gyro's 0.1 °/s: its
# acceleration and α estimated and tracked through them as odometry_rate.py and
# angular_rate.py do offline, to 1e-9; recorded by `record`, the bag
# read as evaluate reads it sends the cueing what the graph sent, to 1e-9 m/s²
# (check_odometry_bag.py),
# and `evaluate --topic /odom` says it found both noises.
source "$(dirname "$0")/lib.sh"
start vehicle_input ros2 run motion_cueing vehicle_input --ros-args -p source:=imu \
  -p "head_offset:=[0.0, 0.5, 0.0]"
v=$LAST_PID
start washout ros2 run motion_cueing washout; w=$LAST_PID
for n in vehicle_input washout; do wait_log "$n" ready; done
python3 "$HELPERS/imu_source.py" > "$WORK/imu.json" 2> "$WORK/imu.err" \
  || { cat "$WORK/imu.json" "$WORK/imu.err"; fail "Imu → /vehicle/accel → washout"; }
cat "$WORK/imu.json"
grep -q "input sample refused: not a unit quaternion" "$WORK/vehicle_input.log" \
  && grep -q "input sample refused: absurdly large: specific force" "$WORK/vehicle_input.log" \
  || { cat "$WORK/vehicle_input.log"; fail "vehicle_input did not say why it refused"; }
rc=0; timeout 60 ros2 run motion_cueing vehicle_input --ros-args -p source:=gps \
  > "$WORK/bad.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "vehicle_input: error: parameter source" "$WORK/bad.log" \
  || { cat "$WORK/bad.log"; fail "a bad source is not one error line (exit $rc)"; }
for pid in $v $w; do stop "$pid" || fail "a node did not stop cleanly"; done
log "Odometry with 1 cm/s of noise on its velocity, 0.1 °/s on ω: estimated and tracked through"
start odometry ros2 run motion_cueing vehicle_input --ros-args -p source:=odometry
o=$LAST_PID
start record ros2 run washout_tuner record --ros-args -p bag:="$WORK/odom_bag" \
  -p "topics:=[/odom,/vehicle/accel]" \
  -p "types:=[nav_msgs/msg/Odometry,geometry_msgs/msg/AccelStamped]"
r=$LAST_PID
wait_log odometry ready
wait_log record "record: /"
python3 "$HELPERS/odometry_noise.py" 1e-9 2 > "$WORK/noise.log" 2>&1 \
  || { cat "$WORK/noise.log"; fail "a noisy odometry's acceleration is not tracked as offline"; }
cat "$WORK/noise.log"
wait_log odometry "x and y tracked through it"
wait_log odometry "angular velocity noise .* rad/s: tracked through it"
sleep 1
stop "$r" || fail "record did not stop cleanly"
stop "$o" || fail "vehicle_input did not stop cleanly"
python3 "$HELPERS/check_odometry_bag.py" "$WORK/odom_bag" 1e-9 > "$WORK/bag.log" 2>&1 \
  || { cat "$WORK/bag.log"; fail "the recorded odometry is not read as the graph sent it"; }
cat "$WORK/bag.log"
ros2 run washout_tuner evaluate --bag "$WORK/odom_bag" --topic /odom --algorithm mpc \
  --out "$WORK/evaluated" > "$WORK/evaluate.log" 2>&1 \
  || { cat "$WORK/evaluate.log"; fail "evaluate on the recorded odometry"; }
grep "^odom_bag: velocity noise" "$WORK/evaluate.log" || { cat "$WORK/evaluate.log";
  fail "evaluate did not say it found the odometry's noise"; }
grep "^odom_bag: angular velocity noise" "$WORK/evaluate.log" || { cat "$WORK/evaluate.log";
  fail "evaluate did not say it found the gyro's noise"; }
log "PASS"
