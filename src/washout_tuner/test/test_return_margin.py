"""The return to neutral after a lost input, cut where the shipped braking bag's worst
was (3.75 s, the MPC carrying the cab back at speed): without the workspace the pose
commands go beyond the strokes' margin, with it they do not.  The margin is the
geometry's own (extensions from the inverse kinematics), not the return's prediction."""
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


@pytest.mark.parametrize('argv', [['--cut-every', '0'], ['--bags', '/no/such/folder']])
def test_bad_arguments_are_refused(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2 and 'return_margin: error' in capsys.readouterr().err
