#!/usr/bin/env bash
# mpc_cueing in place of washout: `evaluate --algorithm mpc --live` through the running
# graph agrees with the offline MPC within 1 % of J (braking, lane change and road bumps, whose
# heave goes through the feedthrough; comparing raw, then perceived signals,
# the switch set on the running node; then with a 0.3 s preview fed by forecasts; then
# told of an input's noise, input.noise, then estimating it on a noisy bag,
# input.noise_window's default); with
# every solve over its step_budget, the fallbacks are counted on /diagnostics and by
# evaluate --live; composed with inverse_kinematics (cueing_pipeline --algorithm mpc), a
# bag played at its own 100 Hz loses no sample.
source "$(dirname "$0")/lib.sh"
geometry="$MC_ROOT/src/hexapod_kinematics/config/hexapod.yaml"
pids=()
start mpc ros2 run motion_cueing mpc_cueing --ros-args -p input_timeout:=1.0; pids+=("$LAST_PID")
start ik ros2 run hexapod_kinematics inverse_kinematics --ros-args -p geometry_file:="$geometry"; pids+=("$LAST_PID")
start platform ros2 run platform_sim platform --ros-args -p tier:=linear -p command_timeout:=1.0 -p geometry_file:="$geometry"; p=$LAST_PID
for n in mpc ik platform; do wait_log "$n" "ready"; done
ros2 run washout_tuner evaluate --algorithm mpc --live --bag "$MC_ROOT/bags/braking" \
  --bag "$MC_ROOT/bags/lane_change" --bag "$MC_ROOT/bags/road_bumps" --geometry "$geometry" --out "$WORK/live" > "$WORK/live.log" 2>&1 \
  || { cat "$WORK/live.log"; fail "evaluate --algorithm mpc --live failed"; }
cat "$WORK/live.log"
python3 "$HELPERS/check_live.py" "$WORK/live/metrics.json" 0.01 || fail "live and offline MPC disagree"
# live_variant NAME YAML_LINE WHAT: evaluate --live on braking with one parameter set on
# the running node; within 1 % of offline, and braking's J differs from the defaults' run
live_variant() {
  local name=$1 what=$3
  printf 'mpc_cueing:\n  ros__parameters:\n    %s\n' "$2" > "$WORK/$name.yaml"
  ros2 run washout_tuner evaluate --algorithm mpc --live --bag "$MC_ROOT/bags/braking" \
    --params-file "$WORK/$name.yaml" --geometry "$geometry" --out "$WORK/live_$name" \
    > "$WORK/live_$name.log" 2>&1 \
    || { cat "$WORK/live_$name.log"; fail "evaluate --live with $what failed"; }
  cat "$WORK/live_$name.log"
  python3 "$HELPERS/check_live.py" "$WORK/live_$name/metrics.json" 0.01 \
    || fail "live and offline MPC ($what) disagree"
  python3 - "$WORK/live/metrics.json" "$WORK/live_$name/metrics.json" "$what" <<'PY' \
    || fail "$what had no effect"
import json, sys
raw, other = (json.load(open(p))['bags']['braking']['J'] for p in sys.argv[1:3])
print(f'braking J: defaults {raw:.4g}, {sys.argv[3]} {other:.4g}')
assert abs(raw - other) > 1e-3 * raw
PY
}
log "compare:=perceived, set on the running node by evaluate --live"
live_variant perceived "compare: perceived" "compare:=perceived"
log "prediction_preview 0.3 s: evaluate --live sends the bag's next 0.4 s as forecasts"
live_variant preview "prediction_preview: 0.3" "a 0.3 s preview"
log "input.noise 0.3 told (input.noise_window 0): x and y planned on their tracked level, set on the running node"
live_variant noise "input.noise: 0.3
    input.noise_window: 0.0" "input.noise 0.3"
log "a noisy braking bag (make_bags --input-noise 0.3), its noise estimated (input.noise_window 2 s, the default)"
ros2 run washout_tuner make_bags --out "$WORK/noisy" --only braking --input-noise 0.3 \
  > "$WORK/noisy.log" 2>&1 || { cat "$WORK/noisy.log"; fail "make_bags --input-noise failed"; }
printf 'mpc_cueing:\n  ros__parameters:\n    input.noise_window: 0.0\n' > "$WORK/fixed.yaml"
ros2 run washout_tuner evaluate --algorithm mpc --live --bag "$WORK/noisy/braking" \
  --geometry "$geometry" --out "$WORK/live_window" \
  > "$WORK/live_window.log" 2>&1 \
  || { cat "$WORK/live_window.log"; fail "evaluate --live with input.noise_window failed"; }
cat "$WORK/live_window.log"
python3 "$HELPERS/check_live.py" "$WORK/live_window/metrics.json" 0.01 \
  || fail "live and offline MPC (input.noise_window) disagree"
ros2 run washout_tuner evaluate --algorithm mpc --bag "$WORK/noisy/braking" \
  --params-file "$WORK/fixed.yaml" --geometry "$geometry" --out "$WORK/noisy_raw" \
  > "$WORK/noisy_raw.log" 2>&1 \
  || { cat "$WORK/noisy_raw.log"; fail "evaluate of the noisy bag failed"; }
python3 - "$WORK/noisy_raw/metrics.json" "$WORK/live_window/metrics.json" <<'PY' \
  || fail "input.noise_window had no effect on the noisy bag"
import json, sys
raw, est = (json.load(open(p))['bags']['braking']['J'] for p in sys.argv[1:3])
print(f'noisy braking J: on the samples {raw:.4g}, the noise estimated {est:.4g}')
assert abs(raw - est) > 1e-3 * raw
PY
grep -q "forecast refused" "$WORK/mpc.log" && fail "the MPC refused a forecast" || true
python3 - "$WORK"/live*/metrics.json <<'PY'
import json, sys
n = sum(b.get('fallbacks') or 0 for p in sys.argv[1:] for b in json.load(open(p))['bags'].values())
print(f'fallbacks over the live runs: {n} (a solve over step_budget on a loaded machine)')
PY
log "every solve over its budget (step_budget 1 µs): no plan reaches the platform, each counted"
stop "${pids[0]}" || fail "mpc_cueing did not stop cleanly"
start mpc_slow ros2 run motion_cueing mpc_cueing --ros-args -p input_timeout:=1.0 \
  -p step_budget:=0.000001
pids[0]=$LAST_PID
wait_log mpc_slow "ready"
ros2 run washout_tuner evaluate --algorithm mpc --live --bag "$MC_ROOT/bags/lane_change" \
  --geometry "$geometry" --out "$WORK/live_slow" > "$WORK/live_slow.log" 2>&1 \
  || { cat "$WORK/live_slow.log"; fail "evaluate --live with every solve over budget failed"; }
cat "$WORK/live_slow.log"
python3 - "$WORK/live_slow/metrics.json" <<'PY' || fail "the fallbacks were not counted"
import json, sys
b = json.load(open(sys.argv[1]))['bags']['lane_change']
plans = 1501 // 5                   # a plan every 50 ms of the 15 s bag
print(f"{b['fallbacks']} fallbacks counted for the {plans} plans of lane_change")
assert b['fallbacks'] is not None and b['fallbacks'] >= plans - 2
PY
grep -q "solves failed or over step_budget" "$WORK/mpc_slow.log" \
  || fail "mpc_cueing did not warn about its fallbacks"
grep -q "solves failed or over step_budget" "$WORK/mpc.log" \
  && log "note: the first mpc_cueing fell back (a loaded machine): $(grep -c "step_budget" "$WORK/mpc.log") warnings" || true
for pid in "${pids[@]}"; do stop "$pid" || fail "a node did not stop cleanly (pid $pid)"; done
pids=()

log "cueing_pipeline --algorithm mpc with the platform, a bag at 100 Hz"
start pipeline ros2 run motion_cueing cueing_pipeline --algorithm mpc --ros-args \
  -p geometry_file:="$geometry" -p input_timeout:=1.0; pids+=("$LAST_PID")
wait_log pipeline "cueing_pipeline ready"
start listen python3 "$HELPERS/time_base_probe.py" listen "$WORK/played.json" --seconds 26
l=$LAST_PID
wait_log listen listening
ros2 run washout_tuner play "$MC_ROOT/bags/lane_change" --ros-args -p wait_for_subscribers:=2 \
  > "$WORK/play.log" 2>&1 || fail "play"  # the pipeline and the listener
wait "$l" || fail "listener"
python3 "$HELPERS/check_samples.py" "$WORK/played.json" 1501 \
  || fail "samples lost$(grep -ho 'publishing message.*held [0-9.]* s' "$WORK/play.log" \
     | head -1 | sed 's/^/ (the player: /; s/$/, by the middleware)/')"
for pid in "${pids[@]}" $p; do stop "$pid" || fail "a node did not stop cleanly (pid $pid)"; done
log "PASS"
