"""Whatever comes on /vehicle/accel, in whatever order, the chain's cores stay safe: the
supervisor with the classical washout or the MPC, then the inverse kinematics'
commander (the limiter), as the nodes run them.  A stream mixes levels up to the input
bound, noise, NaN and absurd samples, stamps that repeat, go back or jump ahead, gaps,
neutral requests and resumes; every pose command and desired acceleration must be finite,
and every actuator command within its stroke less the margin.  (A random search of this
kind, 2026-12-25, found no failure here; it found vehicle_input's, test_sensor_checks.py.)
"""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hexapod_kinematics.commander import ActuatorCommander
from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.frames import quaternion_from_rpy
from motion_cueing import mpc_params
from motion_cueing.mpc import MpcCueing
from motion_cueing.params import WashoutParams
from motion_cueing.supervisor import CueingSupervisor, SupervisorSettings

HEXAPOD = Hexapod(truck_cab_hexapod())
DT_NS = 10_000_000

_EVENT = st.one_of(
    st.tuples(st.just('level'), st.lists(st.floats(-49.9, 49.9), min_size=6, max_size=6)),
    st.tuples(st.just('bad'), st.sampled_from([np.nan, np.inf, -np.inf, 1e9, 51.0])),
    st.tuples(st.just('stamp'), st.sampled_from([0, 1, -3 * DT_NS, 30 * DT_NS, 40 * 10**9])),
    st.tuples(st.just('neutral'), st.none()),
    st.tuples(st.just('resume'), st.none()),
    st.tuples(st.just('silence'), st.floats(0.05, 3.0)))


def _run(cueing, events: list, noise: float) -> None:
    sup = CueingSupervisor(WashoutParams(), SupervisorSettings(), cueing=cueing,
                           feasible=HEXAPOD.feasible)     # as the nodes run it
    commander, rng = ActuatorCommander(HEXAPOD), np.random.default_rng(len(events))
    g = HEXAPOD.geometry
    stamp, wall, level = 10**18, 0.0, np.zeros(6)
    for kind, value in events + [('silence', 3.0)]:
        bad, step = None, DT_NS
        if kind == 'level':
            level = np.array(value) * np.array([1, 1, 1, 0.2, 0.2, 0.2])
        elif kind == 'bad':
            bad = value
        elif kind == 'stamp':
            step = value
        elif kind == 'neutral':
            sup.request_neutral(wall)
        elif kind == 'resume':
            sup.resume()
        commands = []
        if kind == 'silence':          # no input: the watchdog and the return
            for _ in range(int(value / 0.01)):
                wall += 0.01
                commands.append(sup.on_tick(wall))
        for _ in range(10 if kind != 'silence' else 0):     # 0.1 s of samples
            stamp, wall = stamp + step, wall + 0.01
            u = level + rng.normal(0.0, noise, 6)
            if bad is not None:
                u[rng.integers(6)] = bad
            commands += [sup.on_input(stamp, u, wall)[0], sup.on_tick(wall)]
        for c in commands:
            if c is None:
                continue
            assert np.all(np.isfinite(c.position)) and np.all(np.isfinite(c.rpy))
            assert np.all(np.isfinite(c.desired))
            out, _ = commander.on_pose(c.stamp_ns, c.position, quaternion_from_rpy(c.rpy))
            assert out is not None
            assert np.all(out.extension >= g.stroke_margin - 1e-9)
            assert np.all(out.extension <= g.stroke - g.stroke_margin + 1e-9)


@settings(max_examples=25, deadline=None)
@given(st.lists(_EVENT, min_size=20, max_size=40), st.sampled_from([0.0, 0.3, 3.0]))
def test_the_washout_chain_is_safe_whatever_the_stream(events, noise):
    _run(None, events, noise)


@settings(max_examples=15, deadline=None)
@given(st.lists(_EVENT, min_size=15, max_size=30), st.sampled_from([0.0, 0.3, 3.0]),
       st.booleans())
def test_the_mpc_chain_is_safe_whatever_the_stream(events, noise, standstill_like):
    """With the standstill preset's numbers too (prediction_preview 2 s with no forecast
    given: the live prediction, counted as misses)."""
    p = mpc_params.MpcParams.defaults()
    if standstill_like:
        p = p.with_values({'prediction_preview': 2.0, 'tilt.y.max_angle': 0.17,
                           'tilt.lookahead': 1.0})
    _run(MpcCueing(p, HEXAPOD), events, noise)
