"""Model predictive cueing: plan translation and tilt together over a horizon, within the
workspace, so that the driver feels the vehicle's specific force in time and in its
direction (beside the paper's classical filter, washout.py; Dagdelen et al. 2009; Khusro et
al. 2020, Vehicles 2(4) 625-647).

The QP (the prediction model condensed over the horizon, the cost and the constraints)
is mpc_qp.py's; its solvers are qp_solvers.py's.

The reference over the horizon matters most.  Live, only the present is known, and the
prediction is: the input carries on along its present rate of change for about
``prediction_trend`` s, a(τ) = a + ȧ·τ_t·(1 − e^(−τ/τ_t)), and fades with time constant
``prediction_decay`` (reference:=trend, the default).  Why: holding the latest input over
the horizon (reference:=hold) makes the plan lean on slow tilt and cue late (random_linear
x: corr 0.67, delay 1.4 s, 19 % false cues); letting it only fade (reference:=decay) cues
lane changes well but tilts too little for a sustained braking (corr 0.51); carrying the
trend on gives both (lane change corr 0.95, braking 0.91, random_linear 0.93 with 1 %
false cues, measured with the first defaults, ideal platform).  Offline, ``future=True`` gives
the plan the bag's own future: the bound a predictive vehicle model could reach, reported
apart.  With ``prediction_preview`` P a forecast of the vehicle's acceleration (the
vehicle model's, on forecast_topic live; the bag's own offline) is the reference up to P
ahead and the trend prediction carries on from its end: what a truck's vehicle model can
know ahead of its acceleration (air brakes: up to 0.45 s from the pedal to the brake
chambers' pressure, FMVSS 121 S5.3.3), not the driver's intentions.  With
``prediction_persistence`` a level the input has held for a while is expected
to last the longer the longer it has been held (off by default: it sustains a level but
cues its end late; README), on x while the vehicle speeds up only
``prediction_persistence_speeding_up`` of it (a pull-away is power-limited).
``compare:=perceived`` puts the otolith and canal models on the error
(mpc_perception.py); by default the cost compares the raw signals.

The QP is solved with DAQP, a dual active-set solver for
small dense QPs, warm-started from the last working set (cold at a reset); it was
chosen by scripts/benchmark mpc against OSQP on the same problems (README).  A solve that
fails never reaches the platform: the previous plan's next input is used instead and
counted (``fallbacks``).  The plan is made again every ``control_period``; its first input
is held in between, exactly so live and offline.

What is commanded: the plan's pose led past the actuators' lag (``actuator.lag_compensation``,
_output), and the heave above ``heave.split_frequency`` passed straight through, led alike
(heave_feedthrough.py): the plan, made every 50 ms, cannot follow a road's jolts.
"""
from __future__ import annotations

import time
from typing import Callable

import numpy as np

from motion_common.constants import G, TRANSLATIONAL_ACCELERATION_THRESHOLD

from .heave_feedthrough import HeaveFeedthrough, actuator_lead
from .input_tracker import LevelTracker, NoiseEstimator
from .mpc_params import MpcParams
from .mpc_qp import AX, AY, AZ, N_INPUTS, RX, RY, YAW, CueingQP, MpcState, Workspace
from .neutral_return import NeutralReturn
from .qp_solvers import SOLVERS
from .washout import WashoutOutput, tanh_scale

OMEGA_LEAK = 2.0      # s: the vehicle's angular velocity, from its α, forgets its drift
RATE_FILTER = 0.1     # s: low-pass of the input's rate of change (reference:=trend)
HEAVE_ONLY = (0.0, 0.0, 1.0)     # the heave feedthrough's share of x, y, z
HOLD_BAND = 0.05      # m/s²: the input stays within this (+ HOLD_SHARE of the level) of a
HOLD_SHARE = 0.05     # level for it to count as held (prediction_persistence)
HOLD_NOISE = 3.0      # with input.noise, the band widened by this × the noise left on the level
NOISE_ON = 0.02       # m/s²: input.noise_window's estimate turns the tracker on above this
NOISE_OFF = 0.01      # and off below this (between them it stays as it is: no chatter)
FORECAST_MAX_AGE = 0.5   # s: a forecast that began longer ago is stale (its sender stopped)
PLAN_BRIDGE = 0.1        # s: how long a failing solver's last plan goes on (_planned_input)
LOOKAHEAD_STEP = 0.1     # s between the points beyond the horizon tilt.lookahead reads
BOTH = (True, True)   # a forecast that gives x and y (the rate term on both)
NONE_KNOWN = (False, False, False)   # the axes x, y, z of no forecast


def forecast_axes(u: np.ndarray) -> np.ndarray:
    """(columns,) bool: the axes a forecast u (points × axes) gives — all but those NaN
    at every point, the sender's way of saying it does not forecast them."""
    return ~np.all(np.isnan(np.asarray(u, float)), axis=0)


COLUMN_AXIS = np.array([0, 1, 2, 0, 1, 1])   # the reference's columns (sf x, y, z, θ_x, φ, ψ)
#                                              → the axis whose lead and decay they take
LEAD_RAMP = 0.1       # s: the lag compensation's share moves this fast to its setting (from
#                       0 at a start or resume, and at a live change: no jump in the command)


class MpcCueing:
    """Per-sample model predictive cueing with the washout's interface:
    ``step(dt, u_in)`` → WashoutOutput; ``reset``, ``resume_from``, ``set_params``."""

    def __init__(self, params: MpcParams | None = None, workspace: Workspace | None = None,
                 solver: str = 'daqp', budget: float = 0.0) -> None:
        if workspace is None:
            raise ValueError('the MPC needs the platform\'s workspace')
        self.workspace = workspace
        self._solver_name = solver
        self.budget = budget               # s per solve (0: none); over it → fallback
        self.fallbacks = 0
        self.solves = 0
        self.forecast_misses = 0
        self.forecast_short = 0     # plans whose forecast reached less than the preview
        self.forecast_declined = 0  # plans made while the sender said it knows nothing ahead
        self.yaw_relaxed = 0        # plans made again with the yaw-rate band relaxed
        self.solve_seconds: list[float] = []
        self.set_params(params or MpcParams.defaults())
        self.reset()

    @property
    def params(self) -> MpcParams:
        return self._problem.params

    @property
    def desired(self) -> np.ndarray:
        """The scaled vehicle input now (the whole heave, not only the planned band)."""
        return self._desired.copy()

    def set_params(self, params: MpcParams) -> None:
        """New parameters; the platform state is kept, so the pose stays continuous."""
        old = getattr(self, '_problem', None)
        self._problem = CueingQP(params)
        # what the live prediction takes of these parameters (_live_reference), made once
        # here rather than at every plan: a level's persistence while slowing and while
        # speeding up (x's own share of it), whether either is on, and the trend
        speeding_up = params.persistence * np.array([params.persistence_speeding_up, 1, 1])
        self._persistence = (params.persistence, speeding_up)
        self._persists = tuple(bool(np.any(v > 0.0)) for v in self._persistence)
        self._trends = params.reference == 'trend' and bool(np.any(params.trend > 0.0))
        # where no forecast reaches, the rate term would track the live prediction's
        # guessed shape (without any forecast it cost the preview preset 3 of the shipped
        # axes' lower RMS, README): a plan whose forecast reaches k of the intervals the
        # term covers is made by the same problem with the term on those k only (k = 0:
        # none), each built here (1.5 ms apiece) with a solver of its own; keyed by k, the
        # axes (x, y) the forecast gives and those (x, y, z) whose jerk weighs
        # weight.jerk_forecast (the others at their first use: _qp_for)
        self._reach_problems = {(self._problem.rate_intervals, BOTH, NONE_KNOWN): self._problem}
        for k in range(self._problem.rate_intervals):
            self._reach_problems[(k, BOTH, NONE_KNOWN)] = CueingQP(params.with_values(
                {'prediction_preview': float(self._problem.grid.t_mid[k])} if k else
                {'weight.specific_force_rate': 0.0}))
        self._new_solvers()
        if old is None:
            self._heave = HeaveFeedthrough(params.feedthrough())
            self._tracker = LevelTracker(params.input_noise, params.input_variability)
            self._estimator: NoiseEstimator | None = None
        else:
            self._heave.set_params(params.feedthrough())
        self._set_noise_source(params)
        self._plan: np.ndarray | None = None
        # the perception filters' state carries over while the same organs are modelled
        if old is None or old.perception is None or self._problem.perception is None \
                or params.vestibular_model != old.params.vestibular_model:
            self._felt = self._neutral_felt()
        if old is None or old.tilt_canals is None or self._problem.tilt_canals is None \
                or params.vestibular_model != old.params.vestibular_model:
            self._tilt_felt = self._neutral_tilt_felt()

    def _set_noise_source(self, params: MpcParams) -> None:
        """The noise the tracker runs on (``_noise``, m/s²; 0: off): input.noise, or with
        input.noise_window the estimate, once there is one (a live change keeps it)."""
        window = params.input_noise_window
        if window <= 0.0:
            self._estimator, self._noise = None, params.input_noise
        elif self._estimator is None or self._estimator.window != window:
            self._estimator, self._noise = NoiseEstimator(window), params.input_noise
        elif self._estimator.estimate is None:
            self._noise = params.input_noise
        self._tracker.set_noise(self._noise, params.input_variability)
        if self._noise <= 0.0:       # off (or turned off live): the samples as they come
            self._hold_band, self._tracking = HOLD_BAND, False

    def _estimate_noise(self, dt: float, u: np.ndarray) -> None:
        """input.noise_window: the next samples of x and y (u's first two) into the
        estimate, and the tracker onto a new one (off below NOISE_OFF, on again above
        NOISE_ON)."""
        estimate = self._estimator.step(dt, float(u[0]), float(u[1]))
        if estimate is None:
            return
        if estimate >= (NOISE_OFF if self._noise > 0.0 else NOISE_ON):
            self._noise = estimate
            self._tracker.set_noise(estimate, self.params.input_variability)
        elif self._noise > 0.0:
            self._noise = 0.0
            self._hold_band, self._tracking = HOLD_BAND, False

    @property
    def input_noise(self) -> tuple[float, float | None]:
        """The noise (m/s²) the tracker runs on now (0: off), and input.noise_window's
        latest estimate (None: no window, or none yet)."""
        return self._noise, None if self._estimator is None else self._estimator.estimate

    def _new_solvers(self) -> None:
        """Cold solvers for the problem and those for a forecast reaching less far."""
        self._reach_solvers = {k: SOLVERS[self._solver_name](q)
                               for k, q in self._reach_problems.items()}
        self._solver = self._reach_solvers[(self._problem.rate_intervals, BOTH, NONE_KNOWN)]

    def _qp_for(self, k: int, axes: tuple[bool, bool],
                known: tuple[bool, bool, bool] = NONE_KNOWN) -> tuple[CueingQP, object]:
        """The problem and its solver for a plan whose forecast reaches k of the rate
        term's intervals and gives the axes ``axes`` (x, y): the rate term runs where the
        forecast gives the reference, on those axes only; and, with weight.jerk_forecast
        set, gives ``known`` (x, y, z), whose jerk weighs that instead.  A forecast of
        some axes only gets a problem of its own, built at its first use (1.5 ms) and
        kept."""
        k, axes = (k, axes) if k and any(axes) else (0, BOTH)
        if not np.any(self.params.w_jerk_forecast > 0.0):
            known = NONE_KNOWN                  # the jerk weighs the same either way
        key = (k, axes, known)
        if key not in self._reach_problems:
            base = self._reach_problems[(k, BOTH, NONE_KNOWN)]
            self._reach_problems[key] = CueingQP(base.params, rate_axes=axes, known=known)
            self._reach_solvers[key] = SOLVERS[self._solver_name](self._reach_problems[key])
        return self._reach_problems[key], self._reach_solvers[key]

    def _neutral_tilt_felt(self) -> list[np.ndarray] | None:
        canals = self._problem.tilt_canals
        return None if canals is None else [np.zeros(c.order) for c in canals]

    def _neutral_felt(self) -> list[np.ndarray] | None:
        perception = self._problem.perception
        return None if perception is None else perception.neutral()

    def reset(self) -> None:
        """Neutral, and the solver started cold: a new stream plans exactly as the offline
        run of the same series does (a warm start from another stream's working set can
        end on another near-optimal vertex where the false-cue slacks make the optimum
        flat: 4 µm apart, measured).  A cold first solve costs about 1 ms."""
        self._new_solvers()
        self.state = MpcState.neutral()
        self._heave.reset()
        self._lead_share = 0.0
        self._slope_dt, self._slope_keep = 0.0, 1.0     # dt and e^(−dt/RATE_FILTER)
        self._hold_band = HOLD_BAND       # m/s², x and y's (input.noise widens it)
        self._tracking = False      # the tracker follows the input (input.noise > 0)
        if self._estimator is not None:     # a new stream: its noise estimated anew
            self._estimator.reset()
            self._set_noise_source(self.params)
        self._last_rate = np.zeros(2)     # the tilt rate of the last output (rad/s)
        self._dt = 0.0                    # the last step's length (s)
        self._u = np.zeros(6)
        self._desired = np.zeros(6)
        self._since_plan = np.inf
        self._started = False
        self._plan = None
        self._plan_age = 0.0              # s since the plan in use was made
        self._plan_ends = np.zeros(0)     # s: its intervals' ends, from when it was made
        self._forecast: tuple[np.ndarray, np.ndarray] | None = None
        self._forecast_axes = np.ones(3, bool)    # the axes (x, y, z) the forecast gives
        self._rate_axes = BOTH
        self._unlimited = False     # the forecast is the series' whole future (offline)
        self._recorded = False      # the forecast is a recorded series (never stale)
        self._declined_at: float | None = None   # when a sender last said it knows nothing
        self._t = 0.0
        self._felt = self._neutral_felt()
        self._tilt_felt = self._neutral_tilt_felt()

    def resume_from(self, pose: np.ndarray, velocity: np.ndarray, u_in: np.ndarray
                    ) -> WashoutOutput:
        """Go on from where the platform is (pose, velocity (6,)), input u_in now."""
        self.reset()
        s = self.state
        s.p, s.v = np.array(pose[:3], float), np.array(velocity[:3], float)
        s.tilt = np.array([-pose[4], pose[3]], float)
        s.yaw, s.yaw_rate = float(pose[5]), float(velocity[5])
        s.held[RX], s.held[RY] = -velocity[4], velocity[3]
        return self.step(0.0, u_in)

    @property
    def heave_limited(self) -> int:
        """Steps whose heave feedthrough offset was clipped at its limit (since start)."""
        return self._heave.limited

    @property
    def now(self) -> float:
        """This filter's time (s since its start or last reset): the time base of
        forecasts."""
        return self._t

    def use_future(self, t: np.ndarray, u_in: np.ndarray) -> None:
        """Offline: the reference over the horizon is the series' own future, however
        far (t (T,) s on this filter's time base, u_in (T, ≥3) the input, unscaled)."""
        self.use_forecast(t, u_in)
        self._unlimited = True

    def use_forecast(self, t: np.ndarray, u_in: np.ndarray, recorded: bool = False) -> None:
        """A forecast of the vehicle's acceleration (t (T,) s on this filter's time base,
        increasing; u_in (T, ≥3) m/s², unscaled), trusted ``prediction_preview`` s ahead of
        the present; it replaces the last one from its own start on.  Before its start the
        last one's points are kept, from the last at or before the present: a forecast sent
        with a sample can arrive while an earlier sample is still being handled (a loaded
        node works through a queue, one subscription and then the other), and its start
        then lies ahead of this filter's present, where the last forecast still knows the
        way.  A forecast that does not reach past the present, or began more than
        FORECAST_MAX_AGE ago, or lies in the future, is not used (``forecast_misses``
        counts the plans made without one while a preview is asked for).  One NaN on every
        axis says the sender knows nothing ahead from its start on (standstill.py: not
        braking): the plans then use the live prediction, counted as ``forecast_declined``
        for FORECAST_MAX_AGE after it (then as misses: its sender may have stopped).
        ``recorded``: a recorded series standing for a forecast sent with every sample
        (offline), never stale."""
        t = np.asarray(t, float)
        u = np.asarray(u_in, float)[:, :3]
        given = forecast_axes(u)
        if t.ndim != 1 or t.size < 2 or u.shape[0] != t.size or np.any(np.diff(t) <= 0) \
                or not (np.all(np.isfinite(t)) and np.all(np.isfinite(u[:, given]))):
            raise ValueError('a forecast needs ≥ 2 finite samples at increasing times (an '
                             'axis it does not give: NaN at every point)')
        if not given.any():     # the sender knows nothing ahead from t[0] on (standstill.py)
            self._declined_at = float(t[0])     # the last forecast kept until then
            self._unlimited = self._recorded = False
            return
        old = None if recorded or self._recorded or self._declined_at is not None \
            else self._forecast
        self._declined_at = None
        if old is not None and not np.array_equal(given, self._forecast_axes):
            old = None                      # another sender's kind: it replaces the last
        if old is not None and self._t < t[0] <= old[0][-1]:     # the last one joins it
            t_old, u_old = old
            first = max(int(np.searchsorted(t_old, self._t, side='right')) - 1, 0)
            keep = slice(first, int(np.searchsorted(t_old, t[0], side='left')))
            t, u = np.concatenate([t_old[keep], t]), np.concatenate([u_old[keep], u])
        self._forecast = (t, u)
        self._forecast_axes = given
        self._rate_axes = (bool(given[0]), bool(given[1]))    # the rate term's, x and y
        self._unlimited = False
        self._recorded = recorded

    def step(self, dt: float, u_in: np.ndarray) -> WashoutOutput:
        """Advance by dt (s) with the held input to the new input u_in (6,)."""
        p = self.params
        u = np.asarray(u_in, dtype=float)
        self._desired = np.concatenate([tanh_scale(u[:3], p.a_max), u[3:]])
        low = self._heave.step(dt if self._started else 0.0, u[2])  # the heave's low band
        if self._estimator is not None:
            self._estimate_noise(dt, u)
        tracked = self._noise > 0.0
        if low == u[2] and not tracked:     # all of it (the split off): scaled as desired
            scaled = self._desired.copy()
        else:
            planned = u[:3].copy()
            planned[2] = low
            if tracked:                     # x and y: their level through the noise
                planned[:2] = self._tracked(dt, planned[:2])
            scaled = np.concatenate([tanh_scale(planned, p.a_max), u[3:]])
        if self._started and dt > 0.0:
            self._advance(dt, scaled)
            step = dt / LEAD_RAMP    # (floats: np.clip on a scalar costs 5 µs a sample)
            self._lead_share += min(max(p.lag_compensation - self._lead_share, -step), step)
        self._started = True
        self._dt = dt
        self._u = scaled
        if self._since_plan >= p.control_period - 1e-9:
            self._replan()
        return self._output()

    def _tracked(self, dt: float, xy: np.ndarray) -> list[float]:
        """x and y's levels tracked through input.noise (input_tracker.py), and the band
        within which a level counts as held widened by the noise left on them."""
        tracker = self._tracker
        if not (self._started and self._tracking) or dt <= 0.0:   # a start, or turned on
            tracker.reset(xy.tolist())
            self._tracking = True
            return tracker.level
        level = tracker.step(dt, xy.tolist())
        self._hold_band = HOLD_BAND + HOLD_NOISE * tracker.level_noise()
        return level

    def _errors(self, scaled: np.ndarray) -> np.ndarray:
        """Platform − vehicle now: sf x, y, z (m/s²), θ_x, φ and ψ rates (rad/s)."""
        s, a, w = self.state, self.state.held, self.state.omega
        return np.array([a[AX] + G * s.tilt[0] - scaled[0], a[AY] + G * s.tilt[1] - scaled[1],
                         a[AZ] - scaled[2], a[RX] + w[1], a[RY] - w[0], s.yaw_rate - w[2]])

    def _advance(self, dt: float, scaled: np.ndarray) -> None:
        """The state one sample on, the plan's input held.  Written on the components as
        floats: the same operations in the same order as on the (3,) arrays, so the same
        numbers to the bit, in about 60 % of the time (numpy's call costs more than the
        arithmetic on three numbers, and this runs at every sample)."""
        perception = self._problem.perception
        if perception is not None:
            e0 = self._errors(self._u)
        s = self.state
        ax, ay, az, rx, ry, yaw = s.held.tolist()
        px, py, pz = s.p.tolist()
        vx, vy, vz = s.v.tolist()
        tx, ty = s.tilt.tolist()
        # each component written out (a comprehension over range(3) is a call of its own)
        s.p = np.array((px + vx * dt + 0.5 * ax * dt * dt, py + vy * dt + 0.5 * ay * dt * dt,
                        pz + vz * dt + 0.5 * az * dt * dt))
        s.v = np.array((vx + ax * dt, vy + ay * dt, vz + az * dt))
        if self._tilt_felt is not None:     # the canals fed the tilt rates held
            self._tilt_felt = [c.advance(x, dt, r, r) for c, x, r in
                               zip(self._problem.tilt_canals, self._tilt_felt, s.held[3:5])]
        s.tilt = np.array((tx + rx * dt, ty + ry * dt))
        s.yaw += s.yaw_rate * dt + 0.5 * yaw * dt * dt
        s.yaw_rate += yaw * dt
        nx, ny, nz, alpha_x, alpha_y, alpha_z = scaled.tolist()    # the input now
        bx, by, bz = self._u[:3].tolist()                              # and before
        wx, wy, wz = s.omega.tolist()
        s.omega = np.array((wx + (alpha_x - wx / OMEGA_LEAK) * dt,
                            wy + (alpha_y - wy / OMEGA_LEAK) * dt,
                            wz + (alpha_z - wz / OMEGA_LEAK) * dt))
        # the input's rate of change, low-passed over RATE_FILTER (a noisy input's slope)
        if dt != self._slope_dt:     # the same factor while the samples come regularly
            self._slope_dt, self._slope_keep = dt, float(np.exp(-dt / RATE_FILTER))
        keep = self._slope_keep
        sx, sy, sz = s.slope.tolist()
        dx, dy, dz = (nx - bx) / dt, (ny - by) / dt, (nz - bz) / dt    # its rate now
        s.slope = np.array((dx + (sx - dx) * keep, dy + (sy - dy) * keep,
                            dz + (sz - dz) * keep))
        lx, ly, lz = s.level.tolist()
        fx, fy, fz = s.held_for.tolist()
        band = self._hold_band
        on_x = abs(nx - lx) <= band + HOLD_SHARE * abs(lx)     # still on its level
        on_y = abs(ny - ly) <= band + HOLD_SHARE * abs(ly)
        on_z = abs(nz - lz) <= HOLD_BAND + HOLD_SHARE * abs(lz)
        s.held_for = np.array((fx + dt if on_x else 0.0, fy + dt if on_y else 0.0,
                               fz + dt if on_z else 0.0))
        s.level = np.array((lx if on_x else nx, ly if on_y else ny, lz if on_z else nz))
        self._since_plan += dt
        self._t += dt
        if perception is not None:
            self._felt = perception.advance(self._felt, dt, e0, self._errors(scaled))

    def _reference(self, reach: float | None = None) -> np.ndarray:
        """(N, 6): sf x, y, z and ω for θ_x, φ, ψ at the intervals' midpoints, each axis
        looked at its own ``prediction_lead`` later (θ_x with x, φ and ψ with y: the
        longitudinal and the lateral manoeuvre); ``reach``: how far the forecast is used
        (default: as _forecast_reach says now).  With the heave feedthrough on, the
        forecast's heave is not used: the MPC plans only the heave's low band, which the
        live prediction gives (a forecast of it would need the split filter run ahead).
        An axis the forecast does not give (NaN at every point) is the live prediction's
        too."""
        g = self._problem.grid
        lead = self.params.lead
        t_mid = g.t_mid[:, None] + lead[COLUMN_AXIS][None, :]
        w = self.state.omega      # θ_x = −pitch, φ = roll
        now = np.array([self._u[0], self._u[1], self._u[2], -w[1], w[0], w[2]])
        reach = self._forecast_reach() if reach is None else reach
        if reach <= 0.0:
            return self._live_reference(t_mid, now)
        ref = np.concatenate([self._forecast_reference(t_mid[:, :3], reach),
                              np.broadcast_to(now[3:], (g.h.size, 3))], axis=1)
        live = ~self._forecast_axes                # axes the forecast does not give
        if self.params.heave_split > 0.0:
            live[2] = True
        if live.any():
            ref[:, :3][:, live] = self._live_reference(t_mid, now)[:, :3][:, live]
        return ref

    def _live_reference(self, t_mid: np.ndarray, now: np.ndarray) -> np.ndarray:
        """The prediction from what is known now (reference:=trend, decay or hold), at the
        times ``t_mid`` (N, 6) ahead, per column."""
        if self.params.reference == 'hold':
            return np.array(np.broadcast_to(now, t_mid.shape))
        decay = self.params.decay
        fade = np.exp(-t_mid / decay[COLUMN_AXIS][None, :])
        ref = fade * now[None, :]
        sf = t_mid[:, :3]
        # speeding up (x only) has a persistence of its own
        speeding_up = bool(now[0] > 0.0) and self.params.persistence_speeding_up != 1.0
        persistence = self._persistence[speeding_up]
        if self._persists[speeding_up]:    # a level held long lasts longer
            over = np.maximum(self.state.held_for - self.params.hold_after, 0.0)
            tau = decay + persistence * over
            ref[:, :3] = np.exp(-sf / tau[None, :]) * now[None, :3]
        if self._trends:
            ref[:, :3] += fade[:, :3] * self._carried(sf) * self.state.slope[None, :]
            a_max = self.params.a_max     # np.clip's own: max, then min (2 µs less)
            ref[:, :3] = np.minimum(np.maximum(ref[:, :3], -a_max), a_max)
        return ref

    def _carried(self, tau: np.ndarray) -> np.ndarray:
        """How far (s) the present rate of change is carried on at τ ahead:
        τ_t(1 − e^(−τ/τ_t)) (reference:=trend; 0 otherwise)."""
        tt = self.params.trend                  # (3,): per column of tau (N, 3)
        if self.params.reference != 'trend':
            return np.zeros_like(tau)
        on = tt > 0.0
        return np.where(on, tt * (1.0 - np.exp(-tau / np.where(on, tt, 1.0))), 0.0)

    def _forecast_reach(self) -> float:
        """How far ahead (s) the forecast is used now: inf for the offline bound, else up
        to prediction_preview as far as the forecast goes; 0: none."""
        if self._forecast is not None and self._unlimited:
            return np.inf
        if self.params.preview <= 0.0:
            return 0.0
        if self._declined():
            return 0.0
        reach = 0.0
        if self._forecast is not None:
            t = self._forecast[0]
            fresh = self._recorded or self._t - FORECAST_MAX_AGE <= t[0] + 1e-9
            if fresh and t[0] <= self._t + 1e-9:
                reach = min(self.params.preview, t[-1] - self._t)
        return max(reach, 0.0)

    def _declined(self) -> bool:
        """Whether the last sender said, from a time now past, that it knows nothing
        ahead (a forecast NaN on every axis)."""
        return self._declined_at is not None and self._declined_at <= self._t + 1e-9

    def _forecast_reference(self, t_mid: np.ndarray, reach: float) -> np.ndarray:
        """(N, 3) sf reference at the times ``t_mid`` (N, 3) ahead, per axis: the forecast
        up to ``reach`` ahead; beyond it the forecast's end carried on along its rate of
        change and fading, as the trend prediction does from the present (so a short
        preview joins the live prediction smoothly); with prediction_forecast_deviation
        the present's deviation from the forecast added, fading with prediction_decay (the
        offline bound, the series' whole future, is the present itself: none)."""
        t, u = self._forecast
        a_max = self.params.a_max

        def forecast_at(times: np.ndarray) -> np.ndarray:     # (M, 3) times, per axis
            return tanh_scale(np.stack([np.interp(times[:, i], t, u[:, i])
                                        for i in range(3)], axis=-1), a_max)

        ref = forecast_at(self._t + np.minimum(t_mid, reach))
        if np.isinf(reach):
            return ref
        if self.params.forecast_deviation > 0.0:
            # the present's deviation from the forecast, faded as the live prediction fades
            # the present: a road's forecast knows the curve, not the driver's lane change
            # in it (measured: README, "A lane change within a curve")
            deviation = self._u[:3] - forecast_at(np.full((1, 3), self._t))[0]
            ref = ref + (self.params.forecast_deviation * deviation[None, :]
                         * np.exp(-t_mid / self.params.decay[None, :]))
        beyond = np.maximum(t_mid - reach, 0.0)
        end = self._t + reach
        back = min(RATE_FILTER, reach)      # the forecast's slope over its last 0.1 s
        ends = forecast_at(np.repeat([[end - back], [end]], 3, axis=1))
        slope = (ends[1] - ends[0]) / back if back > 0.0 else np.zeros(3)
        fade = np.exp(-beyond / self.params.decay[None, :])
        ref = fade * (ref + self._carried(beyond) * slope[None, :])
        return np.clip(ref, -a_max, a_max)

    def _tilt_lookahead(self) -> np.ndarray | None:
        """(2, 2) rad: [low, high] of the tilt (θ_x, φ) at the horizon's end that the
        forecast beyond it asks (tilt.lookahead), NaN where it asks nothing; None without.

        Why: a tilt held for a sustained level leaves at tilt.rate_limit only, and a plan
        that sees the level's end only within its horizon is caught by it (a roundabout's
        exit: the ring's 10° of roll asked 15° back at 3 °/s, and came +0.24 to +0.35 s
        late).  So the tilt there must be able to reach, by each later time τ of the
        forecast, the tilt τ's specific force asks (sf = a + g·θ, clipped to
        tilt.max_angle) where it asks the other way than the tilt now leans: leaning
        right (θ > 0), high = min over those τ of θ_τ + r·(τ − T); leaning left, low =
        max of θ_τ − r·(τ − T); "the other way" is felt so, beyond the 0.1 m/s² threshold
        (Table 1).  A level on the side it leans, or level, bounds nothing (cueing less,
        and holding a curve's level to its end, stay the plan's to weigh), and a tilt
        within one control period's rate of level leans nowhere: a curve beyond the
        horizon never asks a level platform to tilt before the plan sees it."""
        p = self.params
        if p.tilt_lookahead <= 0.0 or self._forecast is None:
            return None
        t, u = self._forecast
        end = self._t + self._problem.grid.t_end[-1]
        times = np.arange(end + LOOKAHEAD_STEP, min(t[-1], end + p.tilt_lookahead) + 1e-9,
                          LOOKAHEAD_STEP)
        if times.size == 0:
            return None
        reach = p.tilt_rate_limit * (times - end)
        out = np.full((2, 2), np.nan)
        for c in range(2):
            tilt = self.state.tilt[c]
            if not self._forecast_axes[c] or abs(tilt) <= p.tilt_rate_limit * p.control_period:
                continue            # level: nothing to be caught by (and no pre-tilt asked)
            sf = tanh_scale(np.interp(times, t, u[:, c]), p.a_max[c])
            lean = 1.0 if tilt > 0.0 else -1.0
            other = lean * sf < -TRANSLATIONAL_ACCELERATION_THRESHOLD   # felt the other way
            if other.any():
                need = np.clip(sf[other] / G, -p.tilt_max_angle[c], p.tilt_max_angle[c])
                bound = float(np.min(lean * need + reach[other]))
                out[c] = (-np.inf, bound) if lean > 0.0 else (-bound, np.inf)
        return out

    def _replan(self) -> None:
        s = self.state
        pose = self._pose()
        reach = self._forecast_reach()
        if reach <= 0.0 and self.params.preview > 0.0:
            if self._declined() and self._t - FORECAST_MAX_AGE <= self._declined_at + 1e-9:
                self.forecast_declined += 1    # the sender knows nothing ahead now
            else:
                self.forecast_misses += 1      # a plan without the forecast asked for
        elif reach < self.params.preview - 1e-9:
            self.forecast_short += 1           # with one that reached less far
        k = self._problem.rate_intervals_within(reach)
        known = tuple(bool(a) for a in self._forecast_axes) if reach > 0.0 else NONE_KNOWN
        prob, solver = self._qp_for(k, self._rate_axes if reach > 0.0 else BOTH, known)
        ref = self._reference(reach)
        f = prob.gain @ prob.offsets(s, ref, self._felt) + prob.linear_for(ref, known, reach)
        a_ws, upper, lower = prob.constraints(s, self.workspace, pose, ref, self._tilt_felt,
                                              self._tilt_lookahead(), workspace_only=True)
        t0 = time.perf_counter()
        x = _solved(solver, f, a_ws, upper, lower)
        if x is None:       # the yaw the vehicle asks may be beyond the workspace
            self.yaw_relaxed += 1
            x = _solved(solver, f, a_ws, *prob.relaxed(s, ref, upper, lower))
        took = time.perf_counter() - t0
        self.solves += 1
        self.solve_seconds.append(took)
        if x is None or not np.all(np.isfinite(x)) or (self.budget and took > self.budget):
            self.fallbacks += 1
            self._plan_age += self._since_plan
            held = self._planned_input()
        else:
            self._plan, self._plan_age = x, 0.0
            self._plan_ends = np.cumsum(self.params.intervals)
            held = x[::prob.n][:N_INPUTS].copy()
        s.held = held if held is not None else self._return_input()
        self._since_plan = 0.0

    def _planned_input(self) -> np.ndarray | None:
        """The last plan's input for now, each interval's held for as long as it was
        planned, for PLAN_BRIDGE s; None after that (or with no plan): then the neutral
        return's input, which brakes within the workspace.  A missed solve or two (an
        overrun on a busy machine) go on as planned; a solver that keeps failing hands
        the platform to the return.  Measured (a solver failing from each 0.5 s of
        braking, random_linear and accelerate_and_corner on, 2026-12-25; planned poses):
        one interval taken a control period (the 2 s plan run in 0.6 s, its braking too
        short) went 53 mm beyond the strokes' margin; each interval for its own time, the
        whole plan, 109 mm (the far intervals are the receding horizon's sketch, their
        workspace linearised at the pose of 2 s before); for 0.2 s, 1.5 mm; for 0.1 s
        none, 4.6 mm inside at worst.  (Repeating the last interval's input ran away:
        209 m and 936° of yaw after 50 s.)"""
        if self._plan is None or self._plan_age > PLAN_BRIDGE + 1e-9:
            return None
        n = self._plan_ends.size
        i = int(np.searchsorted(self._plan_ends, self._plan_age + 1e-9, side='right'))
        return self._plan[:N_INPUTS * n].reshape(N_INPUTS, n)[:, min(i, n - 1)].copy()

    def _return_input(self) -> np.ndarray:
        """(6,) the input that takes the platform back to neutral below the perception
        thresholds from where it is, as the supervisor's return does (neutral_return.py:
        its acceleration for translation and yaw, its rate for the tilt), for one control
        period: what a plan that cannot be made leaves."""
        s = self.state
        velocity = np.array([*s.v, s.held[RY], -s.held[RX], s.yaw_rate])
        ret = NeutralReturn(self._pose(), velocity, feasible=self.workspace.feasible)
        ret.step(self.params.control_period)
        held = np.zeros(N_INPUTS)
        held[[AX, AY, AZ]] = ret.accel[:3]
        held[YAW] = ret.accel[5]
        held[RX], held[RY] = -ret.velocity[4], ret.velocity[3]
        return held

    def _rpy(self) -> np.ndarray:
        """The plan's roll, pitch, yaw now (rad): φ, −θ_x, ψ."""
        s = self.state
        return np.array([s.tilt[1], -s.tilt[0], s.yaw])

    def _pose(self) -> np.ndarray:
        return np.concatenate([self.state.p, self._rpy()])

    def _output(self) -> WashoutOutput:
        """The plan's pose now, commanded ahead of the actuators' lag (a share k of it,
        actuator.lag_compensation reached within LEAD_RAMP: h_cmd = q + k(2ζ/ω q̇ + q̈/ω²)),
        with the heave feedthrough added to z.  The tilt's input is its rate, which steps
        at every replan: its q̈ is that step as one step's impulse (the platform's tilt
        rate then peaks at 3.37 °/s on the step against 3.14 °/s commanded plainly,
        README)."""
        p, s, hv = self.params, self.state, self._heave
        ax, ay, az, rx, ry, yaw = s.held.tolist()
        tx, ty = s.tilt.tolist()
        roll_rate, pitch_rate, yaw_rate = ry, -rx, s.yaw_rate
        # the tilt's rate steps at a replan: its acceleration as one step's impulse
        roll_acc = pitch_acc = 0.0
        if self._dt > 0.0:
            last, dt = self._last_rate, self._dt
            roll_acc, pitch_acc = (roll_rate - last[0]) / dt, (pitch_rate - last[1]) / dt
        self._last_rate = [roll_rate, pitch_rate]
        k, w, z = self._lead_share, p.actuator_omega, p.actuator_zeta
        # on floats, the same operations in the same order as on arrays (_advance), each
        # component written out; the heave feedthrough is z's alone (HEAVE_ONLY)
        (px, py, pz), (vx, vy, vz), (fx, fy, fz) = s.p.tolist(), s.v.tolist(), HEAVE_ONLY
        position = (px + k * actuator_lead(vx, ax, w, z) + hv.offset * fx,
                    py + k * actuator_lead(vy, ay, w, z) + hv.offset * fy,
                    pz + k * actuator_lead(vz, az, w, z) + hv.offset * fz)
        rpy = (ty + k * actuator_lead(roll_rate, roll_acc, w, z),
               -tx + k * actuator_lead(pitch_rate, pitch_acc, w, z),
               s.yaw + k * actuator_lead(yaw_rate, yaw, w, z))
        return WashoutOutput(desired=self._desired.copy(), position=np.array(position),
                             velocity=np.array((vx + hv.velocity * fx, vy + hv.velocity * fy,
                                                vz + hv.velocity * fz)),
                             accel=np.array((ax + hv.accel * fx, ay + hv.accel * fy,
                                             az + hv.accel * fz)),
                             rpy=np.array(rpy), rpy_rate=np.array((roll_rate, pitch_rate,
                                                                   yaw_rate)),
                             tilt=np.array((ty, -tx, 0.0)))


def _solved(solver, f: np.ndarray, a_ws: np.ndarray, upper: np.ndarray,
            lower: np.ndarray) -> np.ndarray | None:
    """The solver's plan, or None (a failure: the caller falls back and counts it) where
    a row's bounds contradict each other or the solver raises.  Why: given bounds with
    lower > upper, DAQP refuses the update, keeps the last problem and solves that again
    (its old plan, flagged optimal), or fails to set up and then raises; OSQP raises.  The
    constraints are built so that this does not happen; a plan must not reach the
    platform, nor the node stop, if it ever does."""
    if np.any(lower > upper):
        return None
    try:
        return solver.solve_workspace(f, a_ws, upper, lower)
    except Exception:       # a solver's own error (OSQP's, DAQP's) is a failed solve
        return None


Forecasts = Callable[[int], tuple[np.ndarray, np.ndarray]]


def run_mpc(params: MpcParams, t: np.ndarray, u_in: np.ndarray, workspace: Workspace,
            future: bool = False, forecasts: Forecasts | None = None) -> WashoutOutput:
    """One parameter set over a series (T,), sample by sample as the node runs it; with
    ``future`` the plan sees the series' future (the offline bound).  With a preview, the
    series itself stands for the vehicle model's forecast, or ``forecasts``: k → (times s
    after the series' start, u (M, ≥3)), the forecast sent before sample k, as the node
    gets them (an imperfect vehicle model's, say).  Arrays (T, ...)."""
    mpc = MpcCueing(params, workspace)
    if future:
        mpc.use_future(t - t[0], u_in)
    elif params.preview > 0.0 and forecasts is None:  # the bag: the vehicle model's record
        mpc.use_forecast(t - t[0], u_in, recorded=True)
    sent = forecasts is not None and params.preview > 0.0 and not future
    outs = []
    for k in range(t.size):
        if sent:
            mpc.use_forecast(*forecasts(k))
        outs.append(mpc.step(0.0 if k == 0 else float(t[k] - t[k - 1]), u_in[k]))
    return WashoutOutput(*(np.array([getattr(o, f) for o in outs])
                           for f in WashoutOutput._fields))


def run_mpc_batch(sets: list[MpcParams], t: np.ndarray, u_in: np.ndarray,
                  workspace: Workspace, future: bool = False,
                  forecasts: Forecasts | None = None) -> WashoutOutput:
    """Several parameter sets over one series: arrays (N, T, ...), as washout.run_batch."""
    runs = [run_mpc(p, t, u_in, workspace, future, forecasts) for p in sets]
    return WashoutOutput(*(np.stack([getattr(r, f) for r in runs])
                           for f in WashoutOutput._fields))
