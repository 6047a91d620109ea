"""The FOH discretisation against closed forms, its composition and its cache."""
import math

import numpy as np
import pytest

from motion_common.lti import FohGrid, StepCache, foh_discretise


@pytest.mark.parametrize('h', [1e-3, 0.01, 0.37])
def test_first_order_system_with_a_ramp_input_matches_the_closed_form(h):
    """dx/dt = −a x + b u with u(t) = u0 + s t on [0, h] has the exact solution
    x(h) = e^{−ah} x0 + (b/a)(1 − e^{−ah}) u0 + b s (h/a − (1 − e^{−ah})/a²)."""
    a_, b_, x0, u0, u1 = 2.5, 1.7, 0.3, -0.8, 1.1
    s = (u1 - u0) / h
    m = foh_discretise(np.array([[-a_]]), np.array([b_]), h)
    got = m.advance(np.array([x0]), np.array(u0), np.array(u1))[0]
    e = math.exp(-a_ * h)
    want = e * x0 + b_ / a_ * (1 - e) * u0 + b_ * s * (h / a_ - (1 - e) / a_ ** 2)
    assert got == pytest.approx(want, rel=1e-12, abs=1e-15)


def test_double_integrator_reproduces_constant_acceleration_exactly():
    """ẍ = u: a constant u over h moves x by u h²/2 and ẋ by u h (any h)."""
    m = foh_discretise(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([0.0, 1.0]), 0.2)
    x = m.advance(np.zeros(2), np.array(3.0), np.array(3.0))
    np.testing.assert_allclose(x, [3.0 * 0.2 ** 2 / 2, 3.0 * 0.2], rtol=1e-14)


def test_grid_composition_equals_expm_for_any_number_of_quanta():
    """A step of k quanta from the squared powers equals the direct discretisation."""
    a = np.array([[0.0, 1.0], [-4.0, -4.0]])
    b = np.array([0.0, 4.0])
    grid = FohGrid(a, b, 1e-5)
    for k in (1, 2, 3, 200, 199, 1999, 5000, 65535, 100000):
        got, want = grid.steps(k), foh_discretise(a, b, k * 1e-5)
        for x, y in ((got.phi, want.phi), (got.gamma0, want.gamma0),
                     (got.gamma1, want.gamma1)):
            np.testing.assert_allclose(x, y, rtol=1e-10, atol=1e-13)
        assert got.h == pytest.approx(k * 1e-5)
    with pytest.raises(ValueError):
        grid.steps(0)


def test_step_cache_keeps_the_recently_used_and_makes_each_step_once():
    made = []
    cache = StepCache(lambda h: made.append(h) or h * 2, size=2)
    assert cache.get(0.01) == 0.02 and cache.get(0.02) == 0.04
    cache.get(0.01)              # used again: 0.02 is now the least recent
    cache.get(0.03)              # evicts 0.02
    cache.get(0.01)
    assert made == [0.01, 0.02, 0.03] and len(cache) == 2
    cache.get(0.02)
    assert made[-1] == 0.02
    with pytest.raises(ValueError):
        StepCache(lambda h: h, size=0)


def test_bad_steps_are_refused():
    with pytest.raises(ValueError):
        foh_discretise(np.array([[-1.0]]), np.array([1.0]), 0.0)
    with pytest.raises(ValueError):
        FohGrid(np.array([[-1.0]]), np.array([1.0]), float('nan'))
