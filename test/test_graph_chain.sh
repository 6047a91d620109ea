#!/usr/bin/env bash
# The whole graph, launch-free: washout → inverse_kinematics → platform (linear tier) →
# monitor, fed by `play` from a shipped bag and recorded by `record`, all with `ros2 run`.
# Checks: no sample lost, actuator commands within stroke, no NaN, head_accel agrees with
# the offline evaluation, no UDP socket, every process stops cleanly.
source "$(dirname "$0")/lib.sh"
geometry="$MC_ROOT/src/hexapod_kinematics/config/hexapod.yaml"
bag="$MC_ROOT/bags/lane_change"
pids=()
# a 1 s input watchdog: on a loaded machine a 0.2 s stall of the player would make the
# washout (rightly) return to neutral and drop samples; the watchdog has its own tests
if [ "${MC_COMPOSED:-0}" = 1 ]; then
  # washout and inverse_kinematics composed in one process (test_graph_pipeline.sh)
  start washout ros2 run motion_cueing cueing_pipeline --ros-args -p washout:input_timeout:=1.0 \
    -p inverse_kinematics:geometry_file:="$geometry"; pids+=("$LAST_PID")
  cueing=(washout)
else
  start washout ros2 run motion_cueing washout --ros-args -p input_timeout:=1.0; pids+=("$LAST_PID")
  start ik ros2 run hexapod_kinematics inverse_kinematics --ros-args -p geometry_file:="$geometry"; pids+=("$LAST_PID")
  cueing=(washout ik)
fi
start platform ros2 run platform_sim platform --ros-args -p tier:=linear -p command_timeout:=1.0 -p geometry_file:="$geometry"; pids+=("$LAST_PID")
start monitor ros2 run vestibular_monitor monitor; pids+=("$LAST_PID")
start record ros2 run washout_tuner record --ros-args -p bag:="$WORK/recorded" \
  -p "topics:=[/vehicle/accel,/platform/pose_cmd,/platform/actuator_cmd,/platform/head_accel]" \
  -p "types:=[geometry_msgs/msg/AccelStamped,geometry_msgs/msg/PoseStamped,sensor_msgs/msg/JointState,geometry_msgs/msg/AccelStamped]"
rec_pid=$LAST_PID
for n in "${cueing[@]}" platform monitor record; do wait_log "$n" "ready\|record: /"; done
sleep 2   # the nodes' own publishers and subscriptions still have to match
# /vehicle/accel has three subscribers: washout, monitor, record
start play ros2 run washout_tuner play --ros-args -p bag:="$bag" -p wait_for_subscribers:=3
play_pid=$LAST_PID
sleep 2
python3 "$HELPERS/udp_sockets.py" "${pids[@]}" "$rec_pid" "$play_pid" > "$WORK/udp.txt" \
  || { cat "$WORK/udp.txt"; fail "UDP sockets found"; }
log "no UDP socket in the $(( ${#pids[@]} + 2 )) processes"
wait "$play_pid" || fail "play failed"
sleep 1.5
stop "$rec_pid" || fail "record did not stop cleanly"
for p in "${pids[@]}"; do kill -0 "$p" || fail "a node died during the run (pid $p)"; done
ls "$WORK"/recorded/*.mcap > /dev/null 2>&1 || fail "record did not write MCAP (the default, as ros2 bag record on Jazzy)"
python3 "$HELPERS/check_chain.py" "$WORK/recorded" "$bag" "$geometry" > "$WORK/check.log" 2>&1 \
  || { cat "$WORK/check.log"; fail "chain check failed"; }
cat "$WORK/check.log"
for p in "${pids[@]}"; do stop "$p" || fail "a node did not stop cleanly (pid $p, exit $?)"; done
grep -h "monitor summary" "$WORK/monitor.log" | cut -c1-300
log "PASS"
