#!/usr/bin/env bash
# Time starts again, as it does on a simulator: the graph must follow every time.
# 1. a bag played twice, and with --loop;  2. a bag after live input;
# 3. the washout restarted alone;  4. a 0.4 s stall while the cab is rolled: cueing
# resumes with the first sample back, without a jump.
# CUEING=mpc_cueing runs the same with the MPC in the washout's place
# (test_graph_time_base_mpc.sh); its log is still washout.log.
source "$(dirname "$0")/lib.sh"
bag="$MC_ROOT/bags/lane_change"
cueing=${CUEING:-washout}
case "$cueing" in
  washout) restart_params="$MC_ROOT/src/motion_cueing/config/washout.yaml" ;;
  mpc_cueing) restart_params="$MC_ROOT/src/motion_cueing/config/mpc_sustained.yaml" ;;
  *) fail "CUEING=$cueing: washout or mpc_cueing" ;;
esac
log "cueing: $cueing"
start washout ros2 run motion_cueing "$cueing"; w=$LAST_PID
start ik ros2 run hexapod_kinematics inverse_kinematics; k=$LAST_PID
start platform ros2 run platform_sim platform; p=$LAST_PID
start monitor ros2 run vestibular_monitor monitor; m=$LAST_PID
for n in washout ik platform monitor; do wait_log "$n" "ready"; done

# played NAME WHAT [RATE]: listen while the bag plays once (at RATE times its own 100 Hz,
# default 2), then check that the graph followed
played() {
  start "listen_$1" python3 "$HELPERS/time_base_probe.py" listen "$WORK/$1.json" \
    --seconds 30 --until-quiet 1.5
  local l=$LAST_PID
  wait_log "listen_$1" listening
  sleep 0.5
  ros2 run washout_tuner play "$bag" --rate "${3:-2}" --start-offset 5 --ros-args -p wait_for_subscribers:=3 > "$WORK/play_$1.log" 2>&1 \
    || fail "play ($2)"
  wait "$l" || fail "listener ($2)"
  python3 "$HELPERS/check_time_base.py" passes "$WORK/$1.json" 1 "$WORK/play_$1.log" \
    || fail "$2"
}

log "1. the same bag twice (a new time base for each play), then with --loop"
start listen python3 "$HELPERS/time_base_probe.py" listen "$WORK/twice.json" --seconds 24
l1=$LAST_PID
wait_log listen listening
ros2 run washout_tuner play "$bag" --rate 2 --start-offset 5 --ros-args -p wait_for_subscribers:=3 > "$WORK/play1.log" 2>&1 \
  || fail "play 1"
sleep 1
ros2 run washout_tuner play "$bag" --rate 2 --start-offset 5 --ros-args -p wait_for_subscribers:=3 > "$WORK/play2.log" 2>&1 \
  || fail "play 2"
wait "$l1" || fail "listener"
python3 "$HELPERS/check_time_base.py" passes "$WORK/twice.json" 2 "$WORK/play1.log" \
  "$WORK/play2.log" || fail "bag played twice"
grep -q "new time base" "$WORK/washout.log" || fail "$cueing logged no new time base"
grep -q "new time base" "$WORK/platform.log" || fail "the platform logged no new time base"
start listen2 python3 "$HELPERS/time_base_probe.py" listen "$WORK/loop.json" --seconds 16
l2=$LAST_PID
wait_log listen2 listening
start loop ros2 run washout_tuner play "$bag" --rate 2 --start-offset 9 --loop --loop-pause 1 \
  --ros-args -p wait_for_subscribers:=3
lp=$LAST_PID
wait "$l2" || fail "listener (loop)"
stop "$lp" || true
python3 "$HELPERS/check_time_base.py" passes "$WORK/loop.json" 3 "$WORK/loop.log" \
  || fail "play --loop"

log "2. live input (wall-clock stamps), then a bag with older stamps"
python3 "$HELPERS/time_base_probe.py" live "$WORK/live.json" --seconds 2 > "$WORK/live.log" 2>&1 \
  || { cat "$WORK/live.log"; fail "live stream"; }
played after_live "a bag after live input"

log "3. the cueing node restarted alone (a tuned file, say), then the bag again"
stop "$w" || fail "$cueing did not stop cleanly"
start washout2 ros2 run motion_cueing "$cueing" --ros-args --params-file "$restart_params"
w=$LAST_PID
wait_log washout2 ready
# (here, in 2 of 16 runs, a publish of the player was held 0.33 s by the middleware: play
# logs it, and check_time_base does not count the samples stamped within it)
played restart "after a $cueing restart"

log "4. a 0.4 s stall in /vehicle/accel while the cab is rolled"
python3 "$HELPERS/time_base_probe.py" stall "$WORK/stall.json" --before 5 --pause 0.4 --after 3 \
  > "$WORK/stall.log" 2>&1 || { cat "$WORK/stall.log"; fail "stall stream"; }
python3 "$HELPERS/check_time_base.py" stall "$WORK/stall.json" || fail "the stall cost motion"
grep -q "returning → active" "$WORK/washout2.log" || fail "$cueing did not resume from its return"
for pid in $w $k $p $m; do stop "$pid" || fail "a node did not stop cleanly (pid $pid)"; done
log "PASS"
