"""What the driver feels of a cue against the vehicle's own acceleration, as numbers, as
the project's criteria, and as a fitness the GA can minimise.

Why a second fitness: the paper's J (chain.py) compares the cue with the *scaled* input
and penalises the platform's return; minimising it makes the cue smaller and smoother, not
more timely (measured in the demo: the MPC tuned on J cues a lane change 0.41 s late with
correlation 0.79, where its hand-set defaults gave −0.01 s and 0.95).  The driver fitness scores what
the criteria of the comparison ask, per axis whose input exceeds PEAK:

    J_driver = Σ_axes  RMS² + (0.8 − corr)₊/0.1 + (|delay| − 0.15 s)₊/0.05 s
                            + (false cues − 2 %)₊/1 %

(RMS of the felt specific force against the vehicle's unscaled acceleration, m²/s⁴; each
criterion's excess in units of a tolerance, counted as 1 m²/s⁴ per tolerance, linear so
that a small excess is pushed back as hard as a large one; a delay with no clear peak in
the ±2 s search counts as 2 s).
"""
from __future__ import annotations

import math

import numpy as np

from motion_common.constants import (ANGULAR_VELOCITY_THRESHOLD,
                                     TRANSLATIONAL_ACCELERATION_THRESHOLD)
from motion_common.vestibular import REID_NAHON
from vestibular_monitor.metrics import fidelity
from vestibular_monitor.perception import perceive_series
from vestibular_monitor.thresholds import false_cues

PEAK = 0.5              # m/s²: an axis counts where the vehicle exceeds this
SIGN_KNOWN = 2.0        # a vehicle's acceleration known only to ± its std (a noisy
                        # odometry's, smoothed): its sign is known beyond this many stds
MAX_DELAY = 2.0         # s, the delay search range of the fidelity metrics
GOOD = {'vehicle_correlation': 0.8, 'vehicle_delay': 0.15, 'false_cues': 0.02}
TOLERANCE = {'vehicle_correlation': 0.1, 'vehicle_delay': 0.05, 'false_cues': 0.01}


def driver_view(vehicle: np.ndarray, cue: np.ndarray, dt: float,
                vehicle_std: np.ndarray | None = None) -> dict[str, float]:
    """What the driver feels of one axis against the vehicle's own acceleration (unscaled):
    RMS error, correlation, delay (s, positive = the cue late), the share of the time the
    cue is felt opposite to the vehicle (|cue| above the 0.1 m/s² threshold of Table 1,
    with the other sign), the share it is felt while the vehicle's is below the threshold
    (spurious: a tilt still coming back, a platform making room; reported, not a
    criterion), and the vehicle's peak (an axis counts where it exceeds PEAK).

    ``vehicle_std`` (T,) m/s²: where the vehicle's acceleration is an estimate (a noisy
    odometry's, bags.read_driven), its standard deviation; a cue is then opposite only
    where the vehicle's sign is known (|vehicle| > SIGN_KNOWN·std), since an estimate of
    nothing has a sign by chance, and the peak is the one it is known to reach
    (known_peak).  None: known exactly (an exact 0 has no sign)."""
    f = fidelity(vehicle, cue, dt, max_delay=MAX_DELAY)
    felt = np.abs(cue) > TRANSLATIONAL_ACCELERATION_THRESHOLD
    opposite = felt & (cue * vehicle < 0.0)
    if vehicle_std is not None:
        opposite &= np.abs(vehicle) > SIGN_KNOWN * np.asarray(vehicle_std, dtype=float)
    spurious = felt & (np.abs(vehicle) < TRANSLATIONAL_ACCELERATION_THRESHOLD)
    return {'vehicle_rms_error': f.rms_error, 'vehicle_correlation': f.correlation,
            'vehicle_delay': f.delay, 'false_cues': float(np.mean(opposite)),
            'spurious_cues': float(np.mean(spurious)),
            'vehicle_peak': known_peak(vehicle, vehicle_std)}


def known_peak(vehicle: np.ndarray, vehicle_std: np.ndarray | None = None) -> float:
    """The largest |vehicle| (m/s²), less SIGN_KNOWN of its std where it is an estimate:
    the noise left on an estimate of nothing must not make an axis to judge."""
    size = np.abs(np.asarray(vehicle, dtype=float))
    if vehicle_std is not None:
        size = size - SIGN_KNOWN * np.asarray(vehicle_std, dtype=float)
    return float(max(size.max(), 0.0))


def rotation_felt(t: np.ndarray, vehicle_alpha: np.ndarray, platform_omega: np.ndarray
                  ) -> dict[str, float]:
    """Per roll, pitch, yaw: the share of the time a rotation is felt that the vehicle's
    is not — the platform's angular velocity at the head (T, 3, rad/s) through the canal
    model (Reid & Nahon) above the 3 °/s threshold of Table 1 while the vehicle's
    perceived one (from its angular acceleration (T, 3), rad/s²) is not, or with the
    other sign.  Reported, not a criterion.  Why through the canals: tilt coordination
    hides the tilt only while it is not felt; a tilt rate held at 3 °/s is not (the
    perceived rate decays with the cupula's time constant), but a quick reversal can be:
    the canal, adapted to one direction, adds what it adapted to the reversed rate."""
    t = np.asarray(t, float)
    omega = np.asarray(platform_omega, float)
    zero = np.zeros((t.size, 3))
    _, felt_platform = perceive_series(t, zero, np.gradient(omega, t, axis=0), REID_NAHON)
    _, felt_vehicle = perceive_series(t, zero, np.asarray(vehicle_alpha, float), REID_NAHON)
    out = {}
    for i, name in enumerate(('roll', 'pitch', 'yaw')):
        kinds = false_cues(felt_vehicle[:, i], felt_platform[:, i],
                           ANGULAR_VELOCITY_THRESHOLD)
        out[name] = float(np.mean(kinds['spurious'] | kinds['reversed']))
    return out


def counted(axes: dict[str, dict]) -> dict[str, dict]:
    """The axes of a report the criteria count: those whose vehicle acceleration exceeds
    PEAK (the one definition for the demo's, variants' and preset_search's tallies)."""
    return {ax: a for ax, a in axes.items() if a['vehicle_peak'] > PEAK}


def meets(axis: dict) -> bool:
    """Correlation ≥ 0.8, |delay| ≤ 0.15 s (a nan delay: no clear one, fails), false cues
    ≤ 2 %."""
    return all(v == 0.0 for v in excess(axis).values())


def excess(axis: dict) -> dict[str, float]:
    """How far each criterion is missed (0 where met), in its own unit."""
    d = axis['vehicle_delay']
    d = MAX_DELAY if math.isnan(d) else abs(d)
    c = axis['vehicle_correlation']
    c = -1.0 if math.isnan(c) else c
    return {'vehicle_correlation': max(0.0, GOOD['vehicle_correlation'] - c),
            'vehicle_delay': max(0.0, d - GOOD['vehicle_delay']),
            'false_cues': max(0.0, axis['false_cues'] - GOOD['false_cues'])}


def axis_fitness(axis: dict) -> float:
    """One axis's share of J_driver (m²/s⁴)."""
    return axis['vehicle_rms_error'] ** 2 + sum(v / TOLERANCE[k]
                                                for k, v in excess(axis).items())


def driver_fitness(vehicle: np.ndarray, a_out: np.ndarray, dt: float,
                   vehicle_std: np.ndarray | None = None) -> np.ndarray:
    """J_driver of each candidate: vehicle (T, ≥3) the unscaled input, a_out (..., T, 3)
    the felt specific force (``vehicle_std`` (T, ≥3): as driver_view's, per axis);
    returns (...)."""
    a_out = np.asarray(a_out, float)
    lead = a_out.shape[:-2]
    out = np.zeros(lead)
    stds = [None if vehicle_std is None else vehicle_std[:, i] for i in range(3)]
    judged = [i for i in range(3) if known_peak(vehicle[:, i], stds[i]) > PEAK]  # once
    for idx in np.ndindex(lead):
        for i in judged:
            out[idx] += axis_fitness(driver_view(
                vehicle[:, i], a_out[idx + (slice(None), i)], dt, stds[i]))
    return out
