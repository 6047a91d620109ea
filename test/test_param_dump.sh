#!/usr/bin/env bash
# A `ros2 param dump` of the washout goes back into the node and into the tools: ROS's own
# keys are ignored, integers are taken for doubles, and a misspelt key is named; an
# mpc_cueing file with the names of before the per-axis lead and tilt limit loads.
source "$(dirname "$0")/lib.sh"
start washout ros2 run motion_cueing washout --ros-args -p translation.x.a_max:=2.5 \
  -p input_timeout:=1 -p tilt.y.omega:=3
w=$LAST_PID
wait_log washout ready
python3 "$HELPERS/param_dump.py" dump washout "$WORK/dump.yaml" || fail "dump"
grep -q "use_sim_time" "$WORK/dump.yaml" && grep -q "input_timeout: 1$" "$WORK/dump.yaml" \
  || { cat "$WORK/dump.yaml"; fail "the dump does not look like ros2 param dump's"; }
stop "$w" || fail "washout did not stop cleanly"
start washout2 ros2 run motion_cueing washout --ros-args --params-file "$WORK/dump.yaml"
w=$LAST_PID
wait_log washout2 ready
python3 "$HELPERS/param_dump.py" dump washout "$WORK/dump2.yaml" || fail "dump 2"
python3 "$HELPERS/param_dump.py" same "$WORK/dump.yaml" "$WORK/dump2.yaml" || fail "round trip"
! grep -q "not declared" "$WORK/washout2.log" || fail "the node warned about its own dump"
stop "$w" || fail "washout did not stop cleanly"
ros2 run washout_tuner evaluate --bag "$MC_ROOT/bags/braking" --platform ideal \
  --params-file "$WORK/dump.yaml" --out "$WORK/ev" > "$WORK/evaluate.log" 2>&1 \
  || { cat "$WORK/evaluate.log"; fail "evaluate refused the dump"; }
python3 - "$WORK/ev/metrics.json" <<'PY' || fail "evaluate did not take the dumped values"
import json, sys
m = json.load(open(sys.argv[1]))
assert m['bags']['braking']['J'] > 0, m
PY
sed 's/    input_timeout: 1$/    input_timout: 1/' "$WORK/dump.yaml" > "$WORK/typo.yaml"
start washout3 ros2 run motion_cueing washout --ros-args --params-file "$WORK/typo.yaml"
w=$LAST_PID
wait_log washout3 "not declared, ignored: input_timout (did you mean input_timeout?)" 20
stop "$w" || fail "washout did not stop cleanly"
rc=0; ros2 run washout_tuner evaluate --bag "$MC_ROOT/bags/braking" --params-file "$WORK/typo.yaml" \
  --out "$WORK/ev2" > "$WORK/evaluate2.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "evaluate: error: .*input_timout (did you mean input_timeout?)" \
  "$WORK/evaluate2.log" || { cat "$WORK/evaluate2.log"; fail "the tool did not refuse the typo"; }
# mpc_cueing takes a file of before the lead and the tilt limit were split per axis (one
# value for every axis), does not warn about it, and its dump (per-axis names only, which
# nest by the dots) starts it again as it was.
cat > "$WORK/mpc_old.yaml" <<'YAML'
mpc_cueing:
  ros__parameters:
    prediction_lead: 0.125
    prediction_lead.y: 0.2
    tilt.max_angle: 0.106
YAML
start mpc ros2 run motion_cueing mpc_cueing --ros-args --params-file "$WORK/mpc_old.yaml"
w=$LAST_PID
wait_log mpc ready 60
python3 "$HELPERS/param_dump.py" dump mpc_cueing "$WORK/mpc_dump.yaml" || fail "mpc dump"
! grep -q "not declared" "$WORK/mpc.log" || fail "mpc_cueing warned about the earlier names"
stop "$w" || fail "mpc_cueing did not stop cleanly"
python3 - "$WORK/mpc_dump.yaml" <<'PY' || fail "the earlier names did not set every axis"
import sys, yaml
p = yaml.safe_load(open(sys.argv[1]))['/mpc_cueing']['ros__parameters']
assert p['prediction_lead'] == {'x': 0.125, 'y': 0.2, 'z': 0.125}, p['prediction_lead']
assert p['tilt']['x']['max_angle'] == p['tilt']['y']['max_angle'] == 0.106, p['tilt']
assert 'max_angle' not in p['tilt'], p['tilt']
PY
start mpc2 ros2 run motion_cueing mpc_cueing --ros-args --params-file "$WORK/mpc_dump.yaml"
w=$LAST_PID
wait_log mpc2 ready 60
python3 "$HELPERS/param_dump.py" dump mpc_cueing "$WORK/mpc_dump2.yaml" || fail "mpc dump 2"
python3 "$HELPERS/param_dump.py" same "$WORK/mpc_dump.yaml" "$WORK/mpc_dump2.yaml" \
  || fail "mpc round trip"
stop "$w" || fail "mpc_cueing did not stop cleanly"
log "PASS"
