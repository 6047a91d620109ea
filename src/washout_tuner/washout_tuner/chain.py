"""The whole chain offline, for many candidate parameter sets at once, and the fitness J.

washout (motion_cueing core, batch) → pose command → workspace limiter and eq. 7
(hexapod_kinematics) → platform tier (platform_sim: ideal or linear, vectorised) → head
accelerometer → J of eqs. 8-10 and the fidelity metrics.

Fitness (eqs. 8-10), integrated over the scenario and summed over the translational axes:

    J = ∫ q1·J_a + q2·J_jerk + q3·J_ear dt
    J_a    = |a − a_out|²                       (m²/s⁴)
    J_jerk = Σ_axes max(0, d(a − a_out)/dt)²    (m²/s⁶; only positive jerk of the error)
    J_ear  = Σ_tilt axes ((|tilt rate| − 3 °/s)₊ / 3 °/s)²
             + Σ_axes ((|ẍ_return| − 0.1)₊ / 0.1)²   (dimensionless)

where a is the desired (scaled, eq. 3) acceleration, a_out the reproduced one, and ẍ_return the
platform's translational acceleration where it opposes the desired one (the washout's
return towards neutral, which is a false cue once above the 0.1 m/s² threshold).
The desired a is scaled with a *reference* a_max that does not change during tuning (the
starting parameters'): were it scaled with each candidate's own a_max, as a literal
reading of eq. 9 suggests, the GA would shrink a_max and with it the target, which
minimises J by cueing nothing (seen in a first run: a_max went to its lower bound).  The
candidate's a_max still shapes a_out through its own scaling.  Without a reference, each
candidate is scored against its own scaling (the paper's form, used by ``evaluate``).
Defaults q1 = 1, q2 = 0.01 s², q3 = 1 m²/s⁴ put the three terms on comparable scales for
the shipped scenarios.  A candidate whose commanded pose ever leaves the workspace is
infeasible: its violation is the largest share of a commanded pose the limiter had to
remove (1 − scale), and the GA ranks feasibility first (Deb's rules).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hexapod_kinematics.kinematics import Hexapod
from motion_common.constants import (ANGULAR_VELOCITY_THRESHOLD as TILT_RATE_THRESHOLD,
                                     TRANSLATIONAL_ACCELERATION_THRESHOLD as ACCEL_THRESHOLD)
from motion_cueing.mpc import run_mpc_batch
from motion_cueing.mpc_params import MpcParams
from motion_cueing.params import WashoutParams
from motion_cueing.washout import WashoutOutput, run_batch, tanh_scale
from platform_sim.head import head_signals_series
from platform_sim.tiers import LinearActuator, Platform, linear_batch

from .driver import driver_fitness
from .forecast_error import ForecastError, FromSpeed

TIERS = ('ideal', 'linear', 'hydraulic')


RETURN_CUES = ('platform', 'felt')
FITNESSES = ('paper', 'driver')   # what the GA minimises: J (eqs. 8-10), or driver.py's


@dataclass(frozen=True)
class Weights:
    """The fitness's weights, and what J_ear's return term looks at: ``platform`` (the
    paper's: the platform's translational acceleration where it opposes the desired one)
    or ``felt`` (the reproduced specific force a_out where it opposes the desired one: what
    the driver feels; for tilt-coordinated cueing such as the MPC's, where translation
    may oppose the desired acceleration while tilt and translation together give the right
    cue, this is the false cue the paper's term stands for)."""

    q1: float = 1.0
    q2: float = 0.01
    q3: float = 1.0
    return_cue: str = 'platform'
    fitness: str = 'paper'


@dataclass
class BatchResult:
    """Per candidate (N,): J and its parts, feasibility; plus series when kept."""

    j: np.ndarray
    j_a: np.ndarray
    j_jerk: np.ndarray
    j_ear: np.ndarray
    violation: np.ndarray      # 0 = feasible
    max_extension: np.ndarray  # m (nan unless keep_series)
    min_extension: np.ndarray  # m (nan unless keep_series)
    series: dict[str, np.ndarray] | None = None
    j_driver: np.ndarray | None = None   # driver.py's fitness (with fitness='driver')

    def fitness(self, weights: Weights) -> np.ndarray:
        """What the GA minimises: J, or J_driver."""
        return self.j_driver if weights.fitness == 'driver' else self.j


def integrate(y: np.ndarray, dt: float) -> np.ndarray:
    """∫ y dt over the last axis (trapezoid)."""
    return dt * (np.sum(y, axis=-1) - 0.5 * (y[..., 0] + y[..., -1]))


@dataclass(frozen=True)
class Scores:
    """J and its three parts (eqs. 8-10), each (...) over the leading dimensions."""

    j: np.ndarray
    j_a: np.ndarray
    j_jerk: np.ndarray
    j_ear: np.ndarray


def score_series(a: np.ndarray, a_out: np.ndarray, tilt: np.ndarray,
                 platform_accel: np.ndarray, dt: float, weights: Weights = Weights()
                 ) -> Scores:
    """J of one series (..., T, ·) sampled every dt s: the one formula of the fitness.

    a, a_out (..., T, 3): desired and reproduced acceleration (m/s²); tilt (..., T, ≥2):
    the tilt-coordination roll and pitch (rad); platform_accel (..., T, 3): the washout's
    translational acceleration (m/s²).  Offline and live scoring both call this.
    """
    err = a - a_out
    j_a = integrate(np.sum(err * err, axis=-1), dt)
    derr = np.gradient(err, dt, axis=-2)
    j_jerk = integrate(np.sum(np.maximum(derr, 0.0) ** 2, axis=-1), dt)
    tilt_rate = np.gradient(tilt[..., :2], dt, axis=-2)
    over_rate = np.maximum(np.abs(tilt_rate) - TILT_RATE_THRESHOLD, 0.0) / TILT_RATE_THRESHOLD
    felt = a_out if weights.return_cue == 'felt' else platform_accel
    ret = np.where(felt * a < 0.0, np.abs(felt), 0.0)
    over_acc = np.maximum(ret - ACCEL_THRESHOLD, 0.0) / ACCEL_THRESHOLD
    j_ear = integrate(np.sum(over_rate ** 2, axis=-1) + np.sum(over_acc ** 2, axis=-1), dt)
    j = weights.q1 * j_a + weights.q2 * j_jerk + weights.q3 * j_ear
    return Scores(j, j_a, j_jerk, j_ear)


Candidates = WashoutParams | list[MpcParams]   # a washout batch (N,), or N MPC sets


def candidates(params: WashoutParams | MpcParams) -> Candidates:
    """One parameter set of either algorithm as a batch of one."""
    return [params] if isinstance(params, MpcParams) else WashoutParams.stack([params])


def candidate(batch: Candidates, i: int) -> WashoutParams | MpcParams:
    """Parameter set i of a batch of either algorithm."""
    return batch[i] if isinstance(batch, list) else batch.candidate(i)


def run_cueing(params: Candidates, t: np.ndarray, u: np.ndarray, hexapod: Hexapod,
               future: bool = False,
               forecast_error: ForecastError | FromSpeed | None = None
               ) -> WashoutOutput:
    """The cueing algorithm's output (N, T, ...) for N candidates: the classical washout
    (batched) or the MPC (one after the other; ``future``: with the series' future; with
    a preview, the series stands for the forecast, or with ``forecast_error`` an
    imperfect vehicle model's forecast made from it, or what the speed tells)."""
    if isinstance(params, WashoutParams):
        return run_batch(params, t, u)
    sets = list(params)
    forecasts = None
    if forecast_error is not None and not forecast_error.exact:
        forecasts = forecast_error.forecasts(t, u, max(p.preview for p in sets),
                                             max(p.forecast_span for p in sets))
    return run_mpc_batch(sets, t, u, hexapod, future, forecasts)


def evaluate_batch(params: Candidates, t: np.ndarray, u: np.ndarray, hexapod: Hexapod,
                   tier: str = 'linear', weights: Weights = Weights(),
                   keep_series: bool = False,
                   actuator: LinearActuator = LinearActuator(),
                   reference: WashoutParams | MpcParams | None = None,
                   future: bool = False,
                   forecast_error: ForecastError | FromSpeed | None = None,
                   vehicle: np.ndarray | None = None,
                   vehicle_std: np.ndarray | None = None) -> BatchResult:
    """Run N candidates (a washout batch (N,) or N MPC sets) over one uniformly sampled
    scenario; the desired acceleration is scaled with ``reference``'s a_max (else each
    candidate's); ``vehicle`` (T, 6): the vehicle's acceleration where ``u`` carries noise
    (Scenario.clean), what J_driver compares the cue with (None: ``u``), ``vehicle_std``
    its standard deviation where it is an estimate (Scenario.clean_std)."""
    if tier not in TIERS:
        raise ValueError(f'unknown platform tier {tier!r}: one of {", ".join(TIERS)}')
    dt = float(t[1] - t[0])
    out = run_cueing(params, t, u, hexapod, future, forecast_error)     # (N, T, ...)
    pose_cmd = np.concatenate([out.position, out.rpy], axis=-1)
    pose_lim, scale = hexapod.limit(pose_cmd)
    violation = 1.0 - scale.min(axis=-1)
    if tier == 'ideal':
        pose = pose_lim
    elif tier == 'linear':
        pose, _ = linear_batch(hexapod, pose_lim, dt, actuator, extensions=False)
    else:   # the reference: one full simulation per candidate, sample by sample
        pose = np.empty_like(pose_lim)
        for idx in np.ndindex(pose_lim.shape[:-2]):
            plat = Platform(hexapod, 'hydraulic')
            cmds = hexapod.extensions(pose_lim[idx])
            pose[idx + (0,)] = plat.state.pose
            for k in range(1, cmds.shape[0]):
                pose[idx + (k,)] = plat.step(dt, cmds[k]).pose
    # the extensions are reported, not scored: computed only when the series are kept
    h = hexapod.extensions(pose) if keep_series else None
    a_out, w_b, _ = head_signals_series(t, pose, np.zeros(3))
    a = out.desired[..., :3] if reference is None else \
        np.broadcast_to(tanh_scale(u[:, :3], reference.a_max), a_out.shape)
    sc = score_series(a, a_out, out.tilt, out.accel, dt, weights)
    series = None
    if keep_series:
        series = {'t': t, 'a_in': u, 'a': a, 'a_out': a_out, 'pose_cmd': pose_cmd,
                  'pose': pose, 'h': h, 'scale': scale, 'omega_head': w_b,
                  'tilt': out.tilt, 'platform_accel': out.accel}
    nan = np.full(sc.j.shape, np.nan)
    j_driver = None if weights.fitness != 'driver' else \
        driver_fitness(u if vehicle is None else vehicle, a_out, dt, vehicle_std)
    return BatchResult(sc.j, sc.j_a, sc.j_jerk, sc.j_ear, violation,
                       nan if h is None else h.max(axis=(-2, -1)),
                       nan if h is None else h.min(axis=(-2, -1)), series, j_driver)
