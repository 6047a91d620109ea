"""The quarter-car ride model against its closed-form modes and static gain, and road_bumps
against the conservation a road vehicle obeys: it ends at rest where it began."""
import math

import numpy as np
import pytest

from washout_tuner.scenarios import road_bumps
from washout_tuner.suspension import QuarterCar, cosine_bump


def test_undamped_modes_are_the_two_mass_systems():
    """Without the damper the eigenvalues are ±jω of ms·mu·ω⁴ − (ms(k + kt) + mu·k)ω² +
    k·kt = 0 (body bounce and wheel hop)."""
    q = QuarterCar(damper=0.0)
    ms, mu, k, kt = q.sprung_mass, q.unsprung_mass, q.spring, q.tyre
    w2 = np.roots([ms * mu, -(ms * (k + kt) + mu * k), k * kt])
    want = np.sort(np.sqrt(w2))
    got = np.sort(np.unique(np.round(np.abs(np.linalg.eigvals(q.state_space().A)), 9)))
    np.testing.assert_allclose(got, want, rtol=1e-9)
    assert 1.0 <= want[0] / (2 * math.pi) <= 1.5          # body bounce, Hz (Gillespie)
    assert 8.0 <= want[1] / (2 * math.pi) <= 12.0         # wheel hop, Hz


def test_a_ramp_up_onto_a_plateau_lifts_the_body_by_its_height():
    """Static gain 1: on a road raised by 2 cm the body ends 2 cm higher, at rest (its
    acceleration integrates to zero velocity and to the 2 cm)."""
    t = np.arange(0.0, 20.0, 1e-3)
    road = 0.02 * np.clip(t - 1.0, 0.0, 1.0)
    a = QuarterCar().body_acceleration(t, road)
    v = np.cumsum(a) * 1e-3
    z = np.cumsum(v) * 1e-3
    assert abs(v[-1]) < 1e-4 and z[-1] == pytest.approx(0.02, abs=2e-4)


def test_the_bump_is_level_and_flat_at_both_ends():
    x = np.linspace(-0.5, 1.5, 2001)
    z = cosine_bump(x, 0.05)
    assert z.max() == pytest.approx(0.05) and z[0] == 0.0 and z[-1] == 0.0
    slope = np.gradient(z, x)
    assert abs(slope[np.searchsorted(x, 0.0)]) < 1e-2 and abs(slope[np.searchsorted(x, 1.0)]) < 1e-2


def test_road_bumps_ends_at_rest_where_it_began():
    """Heave and pitch accelerations integrate to zero velocity and displacement once the
    ringing has died out (the old generator left 2.4 m/s of heave per bump)."""
    t, u = road_bumps()
    dt = t[1] - t[0]
    for axis in (2, 4):                 # within 1 % of the peaks (sums at 100 Hz)
        v = np.cumsum(u[:, axis]) * dt
        z = np.cumsum(v) * dt
        assert abs(v[-1]) < 1e-2 * np.abs(v).max()
        assert abs(z[-1]) < 1e-2 * np.abs(z).max()
    heave = u[:, 2]
    assert np.all(heave[t < 2.0] == 0.0) and 2.0 < np.abs(heave).max() < 20.0
    front, rear = np.argmax(np.abs(u[:, 4]) > 0.1), np.argmax(t > 2.0 + 4.0 / 15.0)
    assert t[front] < t[rear]           # the front axle meets the bump first
