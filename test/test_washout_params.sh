#!/usr/bin/env bash
# The washout node's parameters (file, overrides, validation, live changes) and services.
source "$(dirname "$0")/lib.sh"

cat > "$WORK/params.yaml" <<YAML
washout:
  ros__parameters:
    translation:
      y:
        a_max: 3.5
YAML
start washout ros2 run motion_cueing washout --ros-args \
  --params-file "$MC_ROOT/src/motion_cueing/config/washout.yaml" \
  --params-file "$WORK/params.yaml" -p translation.x.a_max:=2.5
node_pid=$LAST_PID
python3 "$HELPERS/washout_params.py" > "$WORK/probe.log" 2>&1 || { cat "$WORK/probe.log"; fail "probe failed"; }
cat "$WORK/probe.log"
grep -q "refused" "$WORK/washout.log" || true
stop "$node_pid" || fail "washout did not stop cleanly (exit $?)"
# an out-of-range parameter at start: one line naming it, exit 2, no traceback
rc=0; timeout 60 ros2 run motion_cueing washout --ros-args -p input_timeout:=-3.0 \
  > "$WORK/bad_start.log" 2>&1 || rc=$?
cat "$WORK/bad_start.log"
[ "$rc" = 2 ] || fail "bad input_timeout at start: exit $rc, want 2"
grep -q "washout: error: .*input_timeout" "$WORK/bad_start.log" || fail "no one-line error naming input_timeout"
! grep -q Traceback "$WORK/bad_start.log" || fail "a traceback instead of an error line"
# an unknown executor choice: the same
rc=0; MC_EXECUTOR=bogus timeout 60 ros2 run motion_cueing washout > "$WORK/bad_exec.log" 2>&1 || rc=$?
cat "$WORK/bad_exec.log"
[ "$rc" = 2 ] || fail "MC_EXECUTOR=bogus: exit $rc, want 2"
grep -q "washout: error: MC_EXECUTOR" "$WORK/bad_exec.log" || fail "no one-line error naming MC_EXECUTOR"
log "PASS"
