#!/usr/bin/env bash
# mpc_cueing with a forecast of the vehicle's acceleration (config/mpc_preview.yaml):
# `play --forecast` sends the bag's next 0.5 s before each sample, and the graph's pose
# commands equal the offline MPC's on the same bag (whose forecast is the bag itself);
# malformed forecasts sent meanwhile (NaN, times backwards, a point without an
# acceleration, 1e6 m/s²) are refused one by one (the node's /diagnostics count), and
# nothing non-finite leaves the node; then again with an imperfect forecast
# (--forecast-gain 0.75), against the offline MPC fed the same.
source "$(dirname "$0")/lib.sh"
geometry="$MC_ROOT/src/hexapod_kinematics/config/hexapod.yaml"
preset="$MC_ROOT/src/motion_cueing/config/mpc_preview.yaml"
start pipeline ros2 run motion_cueing cueing_pipeline --algorithm mpc --ros-args \
  --params-file "$preset" -p geometry_file:="$geometry" -p input_timeout:=1.0
pipe=$LAST_PID
start platform ros2 run platform_sim platform --ros-args -p tier:=linear -p command_timeout:=1.0 -p geometry_file:="$geometry"; p=$LAST_PID
wait_log pipeline "cueing_pipeline ready"
wait_log platform "ready"
start listen python3 "$HELPERS/time_base_probe.py" listen "$WORK/played.json" --seconds 40
l=$LAST_PID
wait_log listen listening
start faults python3 "$HELPERS/forecast_faults.py"; f=$LAST_PID   # it listens to /vehicle/accel too
ros2 run washout_tuner play "$MC_ROOT/bags/braking" --forecast 0.5 --ros-args \
  -p wait_for_subscribers:=3 > "$WORK/play.log" 2>&1 || { cat "$WORK/play.log"; fail "play"; }
wait "$f" || fail "the faults publisher"
wait "$l" || fail "listener"
cat "$WORK/faults.log"
# Within 0.1 mm, as the second pass: the exact forecast overlaps the one before it, so one
# taken after its sample moves a plan too, though less (2026-12-24, the machine loaded by
# two other processes: 465 of 1992 pose commands 1e-6 to 2e-5 m apart from the 15th second;
# quiet, within 1e-6); a node that ignored the forecasts would be 0.48 m off.
python3 "$HELPERS/check_forecast_play.py" "$WORK/played.json" "$MC_ROOT/bags/braking" \
  "$preset" 1e-4 || fail "the graph's pose commands differ from the offline MPC with the forecast"
# The node's own count (its warnings are throttled to one a second, so two refusals that a
# loaded machine handles within a second share a warning).
refused=$(sed -n 's/^refused (\/diagnostics): //p' "$WORK/faults.log")
warned=$(grep -c "forecast refused" "$WORK/pipeline.log" || true)
log "$refused of 4 malformed forecasts refused ($warned warnings)"
[ "$refused" = 4 ] || { cat "$WORK/pipeline.log"; fail "expected 4 refusals, got '$refused'"; }
[ "$warned" -ge 1 ] || fail "no refusal was warned about"
python3 - "$WORK/played.json" <<'PY' || fail "a non-finite pose command"
import json, math, sys
poses = json.load(open(sys.argv[1]))['poses']
assert poses and all(math.isfinite(v) for p in poses for v in p[1:]), 'non-finite pose'
print(f'{len(poses)} pose commands, all finite')
PY
# Again, as an imperfect vehicle model would send it (play --forecast-gain 0.75: the change
# it forecasts three quarters of the bag's; --forecast-axes x: the longitudinal only, the
# other axes NaN in every point, which the node plans on its live prediction: on this
# braking offline as the forecast of every axis to 1e-14, and 0.48 m from no forecast at
# all, so a node that refused such forecasts would fail here; forecast_error.py): the
# same bag on a new time
# base (after the input timeout), the pose commands within 0.1 mm of the offline MPC fed
# the same imperfect forecasts (4.6 cm from the offline MPC fed the exact ones). An
# imperfect forecast differs from the one before it where they overlap, so one taken
# after its sample moves that plan: 0.75 mm here while the node's forecast subscription
# was made after its sample's (rclpy serves a node's ready subscriptions in the order
# made: a forecast and its sample published together were taken sample first); made
# before it, 5e-10 m (the tolerance leaves room for a forecast delivered late).
sleep 3
start listen2 python3 "$HELPERS/time_base_probe.py" listen "$WORK/played2.json" --seconds 35
l2=$LAST_PID
wait_log listen2 listening
ros2 run washout_tuner play "$MC_ROOT/bags/braking" --forecast 0.5 --forecast-gain 0.75 \
  --forecast-axes x --ros-args -p wait_for_subscribers:=2 > "$WORK/play2.log" 2>&1 \
  || { cat "$WORK/play2.log"; fail "play --forecast-gain"; }
wait "$l2" || fail "listener (second pass)"
python3 "$HELPERS/check_forecast_play.py" "$WORK/played2.json" "$MC_ROOT/bags/braking" \
  "$preset" 1e-4 0.75 0.5 x || fail "the pose commands differ from the offline MPC with the imperfect forecast"
stop "$pipe" || fail "cueing_pipeline did not stop cleanly"
stop "$p" || fail "platform did not stop cleanly"
log "PASS"
