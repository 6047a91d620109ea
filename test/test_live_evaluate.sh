#!/usr/bin/env bash
# `evaluate --live` through the running graph agrees with the offline evaluation of the
# same bag and parameters (linear tier in both), with no sample lost.
source "$(dirname "$0")/lib.sh"
geometry="$MC_ROOT/src/hexapod_kinematics/config/hexapod.yaml"
pids=()
# a 1 s input watchdog: on a loaded machine a 0.2 s stall of the player would make the
# washout (rightly) return to neutral and drop samples; the watchdog has its own tests
start washout ros2 run motion_cueing washout --ros-args -p input_timeout:=1.0; pids+=("$LAST_PID")
start ik ros2 run hexapod_kinematics inverse_kinematics --ros-args -p geometry_file:="$geometry"; pids+=("$LAST_PID")
start platform ros2 run platform_sim platform --ros-args -p tier:=linear -p command_timeout:=1.0 -p geometry_file:="$geometry"; pids+=("$LAST_PID")
for n in washout ik platform; do wait_log "$n" "ready"; done
ros2 run washout_tuner evaluate --live --bag "$MC_ROOT/bags/braking" --bag "$MC_ROOT/bags/lane_change" \
  --geometry "$geometry" --out "$WORK/live" > "$WORK/live.log" 2>&1 || { cat "$WORK/live.log"; fail "evaluate --live failed"; }
cat "$WORK/live.log"
python3 "$HELPERS/check_live.py" "$WORK/live/metrics.json" 0.02 || fail "live and offline disagree"
# tune --live: a tiny genetic run scored through the graph (J, then J_driver)
ros2 run washout_tuner tune --live --bag "$MC_ROOT/bags/lane_change" --geometry "$geometry" \
  --population 4 --generations 1 --elite 1 --out "$WORK/tune_live" > "$WORK/tune_live.log" 2>&1 \
  || { cat "$WORK/tune_live.log"; fail "tune --live failed"; }
grep -v "^gen" "$WORK/tune_live.log"
python3 - "$WORK/tune_live/report.json" <<'PY' || fail "tune --live report"
import json, sys
r = json.load(open(sys.argv[1]))
assert r['evaluations'] >= 4 and r['tuned_J'] <= r['default_J'] + 1e-9, r
print(f"tune --live: {r['evaluations']} live evaluations in {r['seconds']:.0f} s")
PY
# the same on the driver fitness (scored from the live a_out as well)
ros2 run washout_tuner tune --live --fitness driver --bag "$MC_ROOT/bags/lane_change" \
  --geometry "$geometry" --population 4 --generations 1 --elite 1 --out "$WORK/tune_live_driver" \
  > "$WORK/tune_live_driver.log" 2>&1 \
  || { cat "$WORK/tune_live_driver.log"; fail "tune --live --fitness driver failed"; }
grep -v "^gen" "$WORK/tune_live_driver.log"
python3 - "$WORK/tune_live_driver/report.json" <<'PY' || fail "tune --live --fitness driver report"
import json, sys
r = json.load(open(sys.argv[1]))
assert r['fitness'] == 'driver' and r['evaluations'] >= 4, r
assert r['tuned_J_driver'] <= 1.01 * r['default_J_driver'], r
print(f"tune --live --fitness driver: J_driver {r['default_J_driver']:.4g} -> "
      f"{r['tuned_J_driver']:.4g} in {r['evaluations']} live evaluations")
PY
for p in "${pids[@]}"; do stop "$p" || fail "a node did not stop cleanly (pid $p)"; done
log "PASS"
