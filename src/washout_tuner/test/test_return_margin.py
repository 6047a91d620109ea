"""The return to neutral within the workspace.  After a lost input, cut where the
shipped braking bag's worst was (3.75 s, the MPC carrying the cab back at speed):
without the workspace the pose commands go beyond the strokes' margin, with it they do
not.  The margin is the geometry's own (extensions from the inverse kinematics), not the
return's prediction.  And the MPC's own fallback when its solver keeps failing, which
ends in the same return."""
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from washout_tuner.return_margin import main, worst_return
from washout_tuner.scenarios import SCENARIOS


def test_the_return_brakes_within_the_workspace():
    hexapod = Hexapod(truck_cab_hexapod())
    t, u = SCENARIOS['braking']()
    beyond, cut, factor, _ = worst_return(hexapod, t, u, 'mpc', False, 3.75)
    assert cut == 3.75 and beyond > 0.005 and factor == 1.0
    beyond, _, factor, braked = worst_return(hexapod, t, u, 'mpc', True, 3.75)
    assert beyond <= 0.0 and 1.0 < factor <= 8.0 and 0.0 < braked < 0.5


@pytest.mark.parametrize('argv, says', [
    (['--cut-every', '0'], '--cut-every must be > 0 s'),
    (['--cut-every', 'nan'], '--cut-every must be > 0 s'),
    (['--bag', '/no/such/bag'], '/no/such/bag'),
    (['--geometry', '/no/such.yaml'], '/no/such.yaml')])
def test_bad_arguments_are_one_line(argv, says, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith('return_margin: error') and says in err and 'Traceback' not in err


def test_it_reports_a_bag(tmp_path, capsys):
    from washout_tuner.bags import write_accel_bag
    t, u = SCENARIOS['step']()
    write_accel_bag(tmp_path / 'step', t, u)
    assert main(['--bag', str(tmp_path / 'step'), '--cut-every', '2']) == 0
    out = capsys.readouterr().out
    assert out.startswith('step: return at worst') and 'inside the strokes' in out


def test_a_solver_failing_at_speed_hands_the_platform_to_the_return_within_the_workspace():
    """random_linear's last second, the MPC's plan carrying the cab at 0.5 m/s: the solver
    fails from 59 s on.  The last plan bridges 0.1 s, then the return brakes within the
    workspace; every pose as planned (lag compensation off) within the strokes' margin
    (running the plan an interval a control period went 53 mm beyond it, the whole
    plan in its own time 109 mm)."""
    import numpy as np
    from motion_cueing import mpc_params
    from motion_cueing.mpc import MpcCueing
    hexapod = Hexapod(truck_cab_hexapod())
    t, u = SCENARIOS['random_linear']()
    mpc = MpcCueing(mpc_params.MpcParams.defaults().with_values(
        {'actuator.lag_compensation': 0.0}), hexapod)
    poses = []
    for k in range(t.size):
        if t[k] > 59.0:
            mpc._solver.solve_workspace = lambda *a: None
        out = mpc.step(0.0 if k == 0 else t[k] - t[k - 1], u[k])
        if t[k] > 59.0:
            poses.append(np.r_[out.position, out.rpy])
    assert mpc.fallbacks > 10 and np.all(hexapod.feasible(np.array(poses)))
