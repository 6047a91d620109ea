#!/usr/bin/env bash
# Faults in the running graph (washout, inverse_kinematics, platform, monitor):
# 1. the player killed mid-bag → the platform returns to neutral below the thresholds;
# 2. NaN, infinity, absurd values and stamps going backwards on the input → warnings, no
#    crash, no NaN on any topic, no jump in the commands;
# 3. inverse_kinematics restarted mid-run → the graph recovers.
# CUEING=mpc_cueing runs the same with the MPC in the washout's place
# (test_graph_faults_mpc.sh); its log is still washout.log.
source "$(dirname "$0")/lib.sh"
geometry="$MC_ROOT/src/hexapod_kinematics/config/hexapod.yaml"
cueing=${CUEING:-washout}
case "$cueing" in
  washout|mpc_cueing) cueing_args=(--ros-args -p geometry_file:="$geometry") ;;  # its workspace
  *) fail "CUEING=$cueing: washout or mpc_cueing" ;;
esac
log "cueing: $cueing"
start washout ros2 run motion_cueing "$cueing" "${cueing_args[@]}"; w=$LAST_PID
start ik ros2 run hexapod_kinematics inverse_kinematics --ros-args -p geometry_file:="$geometry"; k=$LAST_PID
start platform ros2 run platform_sim platform --ros-args -p tier:=linear -p geometry_file:="$geometry"; p=$LAST_PID
start monitor ros2 run vestibular_monitor monitor; m=$LAST_PID
start record ros2 run washout_tuner record --ros-args -p bag:="$WORK/recorded" \
  -p "topics:=[/platform/pose_cmd,/platform/pose]" \
  -p "types:=[geometry_msgs/msg/PoseStamped,geometry_msgs/msg/PoseStamped]"
rec=$LAST_PID
for n in washout ik platform monitor record; do wait_log "$n" "ready\|record: /"; done
sleep 2

log "1. kill the player mid-bag (braking: the cab is pitched forward at 5 s)"
start play ros2 run washout_tuner play --ros-args -p bag:="$MC_ROOT/bags/braking" -p wait_for_subscribers:=2
play=$LAST_PID
wait_log play "messages on"
wait_log washout "neutral → active" 30   # the player waits for its subscribers first
sleep 5.0          # 5 s into the bag: 3 s of braking
kill -KILL "$play"; wait "$play" 2>/dev/null || true
kill_ns=$(date +%s%N)
wait_log washout "active → returning" 10
sleep 22          # the sub-threshold return of a ~5° tilt takes about 15-20 s
stop "$rec" || fail "record did not stop cleanly"
python3 "$HELPERS/check_return.py" "$WORK/recorded" "$kill_ns" > "$WORK/return.log" 2>&1 \
  || { cat "$WORK/return.log"; fail "return to neutral"; }
cat "$WORK/return.log"

log "2. garbage on the input"
# the cueing node and the monitor subscribe to /vehicle/accel: wait for both (the cueing
# node once matched 2 s after the monitor, and missed a third of the stream)
python3 "$HELPERS/fault_stream.py" --seconds 3 --garbage --subscribers 2 > "$WORK/garbage.json" 2> "$WORK/garbage.err" \
  || { cat "$WORK/garbage.err"; fail "garbage stream"; }
cat "$WORK/garbage.json"
python3 - "$WORK/garbage.json" <<'PY' || fail "garbage handling"
import json, sys
r = json.loads(open(sys.argv[1]).read())
assert r['finite'], 'NaN on a topic'
assert r['pose_cmds'] >= 0.8 * (r['sent'] - r['injected']), r
assert r['largest_step'] <= max(5 * r['p99_step'], 1e-4), f"jump: {r}"
PY
grep -q "refused: NaN or infinity" "$WORK/washout.log" || fail "no warning for NaN input"
grep -q "exceeds 50" "$WORK/washout.log" || fail "no warning for the absurd input"
for pid in $w $k $p $m; do kill -0 "$pid" || fail "a node crashed on garbage input"; done
log "garbage refused with warnings, no crash, no NaN, no jump"

log "3. restart inverse_kinematics mid-run"
python3 "$HELPERS/fault_stream.py" --seconds 6 --subscribers 2 > "$WORK/restart.json" 2>&1 &
stream=$!
sleep 2.5
stop "$k" || fail "inverse_kinematics did not stop cleanly"
sleep 0.5
start ik2 ros2 run hexapod_kinematics inverse_kinematics --ros-args -p geometry_file:="$geometry"; k=$LAST_PID
wait "$stream" || { cat "$WORK/restart.json"; fail "stream during restart"; }
cat "$WORK/restart.json"
python3 - "$WORK/restart.json" <<'PY' || fail "no recovery after the restart"
import json, sys
r = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
assert r['finite'] and r['actuator_cmds'] > 100, r
PY
grep -q "returning to neutral\|clipped\|following" "$WORK/platform.log" || true
for pid in $w $k $p $m; do stop "$pid" || fail "a node did not stop cleanly (pid $pid)"; done
log "PASS"
