"""Check an `evaluate --live` metrics.json against its own offline figures:
`check_live.py METRICS TOLERANCE` (relative difference of J, live against offline, same
tier; the pose commands equal to 1e-5 m: the same computation, up to the QP solver's
tolerance, DAQP's primal_tol 1e-6 on the constraints, which the MPC's false-cue rows
reach: measured 4e-6 m on braking, 1e-15 without them), unless mpc_cueing said that
some of its solves failed or overran its step_budget (the previous plan went on for 0.1 s,
then the return to neutral, as on a loaded machine: then only J is held to the tolerance)."""
import json
import sys

m = json.load(open(sys.argv[1], encoding='utf-8'))
tol = float(sys.argv[2])
for name, b in m['bags'].items():
    d = b['J_relative_difference_to_offline']
    print(f'{name}: live J {b["J"]:.4g}, offline J {b["offline"]["J"]:.4g}, '
          f'difference {100 * d:.3f} % (tolerance {100 * tol:g} %)')
    assert d < tol, name
    if b.get('fallbacks'):
        print(f'{name}: {b["fallbacks"]} fallbacks: pose commands '
              f'{b["pose_cmd_max_difference_to_offline"]:.1e} from offline, not checked')
        continue
    assert b['pose_cmd_max_difference_to_offline'] < 1e-5, b['pose_cmd_max_difference_to_offline']
