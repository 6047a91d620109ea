"""The QP of the model predictive cueing (mpc.py), for one parameter set: the prediction
model condensed over the horizon, the cost rows and the constraints.

Prediction model, per interval of the horizon (inputs piecewise constant):
- translation x, y, z: position p, velocity v, input the platform's acceleration a;
- tilt about the head (pitch for x, roll for y): angle θ, input the tilt rate r (|r| at
  most the 3 °/s perception threshold: hard);
- yaw: angle ψ, rate ψ̇, input the yaw acceleration.
The specific force at the driver's head (the centre of rotation) is sf = a + g·θ for x and
y (small-angle: a cab tilted back by θ feels g·sin θ forward; the chain computes the exact
one), sf = a for z.  Cost, integrated over the horizon: the error of sf against the
vehicle's (tanh-scaled as the washout's, eq. 3), the tilt rate against the vehicle's roll
and pitch rate, the yaw rate against the vehicle's, position and velocity towards neutral,
the tilt towards level, input effort and the change of acceleration (jerk); with
``weight.specific_force_rate`` the change of the sf error between intervals, where a
forecast gives the reference (so that a cue held below a level out of reach still falls
when the vehicle's does); with ``weight.false_cue`` also a specific force felt beyond the
0.1 m/s² threshold opposite to the reference's sign, or where the reference has none (x
and y, soft rows with slack variables, an exact penalty: the quadratic error alone does
not mind the sign, a driver minds it most).  Hard constraints: input bounds, tilt angle,
velocities, the yaw rate near the vehicle's (relaxed towards a still platform where the
workspace cannot give it: ``CueingQP.relaxed``), and the workspace: every actuator's
extension within its stroke (less a margin), linearised through the IK Jacobian at the
current pose (the limiter downstream still checks the exact pose).

Condensed: the inputs are the unknowns, 6 per interval, and 2 false-cue slacks per
interval with weight.false_cue > 0; solved by qp_solvers.py.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np
from scipy.linalg import solve_triangular

from motion_common.constants import G, TRANSLATIONAL_ACCELERATION_THRESHOLD
from motion_common.vestibular import PARAMETER_SETS

from .mpc_params import MpcParams
from .mpc_perception import HorizonFilter, HorizonPerception

N_INPUTS = 6          # a_x, a_y, a_z, r_x (θ_x rate), r_y (φ rate), yaw acceleration
AX, AY, AZ, RX, RY, YAW = range(6)
FALSE_CUE_THRESHOLD = TRANSLATIONAL_ACCELERATION_THRESHOLD   # m/s², Table 1
INFINITE = 1e30       # an inactive bound (DAQP's infinity)
FELT_ALLOWANCE = 10.0  # 1: how fast the false-cue bound recedes in the reference's direction
SLACK_CURVATURE = 1e-3   # 1/(m/s²): a little curvature on the slacks keeps the QP strict


class Workspace(Protocol):
    """What the MPC needs of the platform (hexapod_kinematics.Hexapod gives it)."""

    low: np.ndarray       # (6,) m: the smallest allowed extension of each actuator
    high: np.ndarray      # (6,) m: the largest

    def extensions_and_jacobian(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(6,) m and (6, 6) ∂h/∂pose at a pose."""
        ...

    def feasible(self, pose: np.ndarray) -> np.ndarray:
        """(...) bool: the poses (..., 6) within the workspace exactly (the return to
        neutral a failing plan leaves brakes within it)."""
        ...


class Integrators:
    """Condensed responses of integrators over the horizon grid h (N,).

    A double integrator with input a_j on interval j: p_end = Sp a + p0 + v0·T_end,
    v_end = Sv a + v0, v_mid = Svm a + v0.  A single integrator: θ_end = Sv r + θ0,
    θ_mid = Svm r + θ0.
    """

    def __init__(self, h: np.ndarray) -> None:
        n = h.size
        self.h = h
        self.t_end = np.cumsum(h)
        self.t_mid = self.t_end - 0.5 * h
        lower = np.tril(np.ones((n, n)), -1)
        self.sv = lower * h[None, :] + np.diag(h)
        self.svm = lower * h[None, :] + np.diag(0.5 * h)
        # p_end,k = Σ_{j<k} a_j h_j (T_k − T_{j+1} + h_j/2) + a_k h_k²/2
        gap = self.t_end[:, None] - self.t_end[None, :] + 0.5 * h[None, :]
        self.sp = lower * h[None, :] * gap + np.diag(0.5 * h * h)


@dataclass
class MpcState:
    """The platform the MPC plans for: p, v (3,) m and m/s; tilt (θ_x, φ) rad; yaw ψ and
    its rate; the input held now (6,); the vehicle's angular velocity estimate (3,); the
    rate of change of the scaled input, low-passed (3,); the level the scaled input is
    held at and for how long (s) (3,) each."""

    p: np.ndarray
    v: np.ndarray
    tilt: np.ndarray
    yaw: float
    yaw_rate: float
    held: np.ndarray
    omega: np.ndarray
    slope: np.ndarray
    level: np.ndarray
    held_for: np.ndarray

    @staticmethod
    def neutral() -> 'MpcState':
        return MpcState(np.zeros(3), np.zeros(3), np.zeros(2), 0.0, 0.0, np.zeros(6),
                        np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3))


class CueingQP:
    """The QP of one parameter set: cost rows M (m × n), weights, constraints."""

    def __init__(self, p: MpcParams, rate_axes: tuple[bool, bool] = (True, True),
                 known: tuple[bool, bool, bool] = (False, False, False)) -> None:
        """``rate_axes``: on which of x and y the specific-force rate term runs (where a
        forecast gives that axis's reference: one that forecasts x only leaves y's term
        out, as a plan without a forecast leaves both); ``known``: the axes x, y, z a
        forecast gives, whose jerk weighs ``weight.jerk_forecast`` where that is set."""
        self.params = p
        self.rate_axes = (bool(rate_axes[0]), bool(rate_axes[1]))
        self.known = tuple(bool(k) for k in known)
        self.w_jerk = np.where(np.array(self.known) & (p.w_jerk_forecast > 0.0),
                               p.w_jerk_forecast, p.w_jerk)
        self.grid = Integrators(p.intervals)
        n = self.grid.h.size
        self.n = n
        self.nv = N_INPUTS * n
        self.ns = 2 * n if p.w_false > 0.0 else 0     # false-cue slacks, sf x and y
        self.nx = self.nv + self.ns                   # the QP's unknowns
        self._build_cost(p)
        self._build_constraints(p)
        self._template = self._rows_template()
        # the soft rows' constant bounds and their blocks' (side, axis): x +, x −, y +, y −
        self._false_cue_sides = (np.array([1.0, -1.0, 1.0, -1.0]), [0, 0, 1, 1])
        self._slack_inf, self._slack_zero = np.full(self.ns, INFINITE), np.zeros(self.ns)
        self._rows_inf = np.full(4 * n, INFINITE)

    @cached_property
    def hessian_factor(self) -> np.ndarray | None:
        """R⁻¹ with H = RᵀR (R upper), what the least-distance form needs
        (qp_solvers.DaqpSolver); made at the first use and kept with the problem, so that
        the solvers made anew at every reset do not factor it again (12 problems of the
        standstill preset: 2.1 ms a reset); None where H is not positive definite."""
        try:
            r = np.linalg.cholesky(self.hessian).T
        except np.linalg.LinAlgError:
            return None
        return solve_triangular(r, np.eye(self.nx), lower=False)

    def block(self, i: int) -> slice:
        return slice(i * self.n, (i + 1) * self.n)

    def _rows(self, parts: dict[int, np.ndarray]) -> np.ndarray:
        m = np.zeros((self.n, self.nv))
        for i, mat in parts.items():
            m[:, self.block(i)] = mat
        return m

    def _build_cost(self, p: MpcParams) -> None:
        g, n, eye = self.grid, self.n, np.eye(self.n)
        h = g.h
        rows, weights = [], []
        # the sf error's change e_k − e_{k−1} between mid-interval times, weighted 1/Δt
        # (∫ ė² dt), where the forecast gives the reference (t_mid ≤ prediction_preview):
        # the shape of a prediction is a guess, its fading most of all (tracked over the
        # whole horizon the term made the defaults cue early: README); none at k = 0
        self.mid_diff = eye - np.eye(n, k=-1)
        self.mid_diff[0, 0] = 0.0
        gaps = np.diff(g.t_mid, prepend=0.0)
        self.mid_weight = np.where(self._rate_mask(p.preview), 1.0 / gaps, 0.0)

        def term(parts: dict[int, np.ndarray], w: np.ndarray) -> None:
            rows.append(self._rows(parts))
            weights.append(np.broadcast_to(w, (n,)))
        for c, r in ((0, RX), (1, RY)):                      # sf_x, sf_y with the tilt
            term({c: eye, r: G * g.svm}, p.w_force[c] * h)
        term({AZ: eye}, p.w_force[2] * h)
        term({RX: eye}, p.w_tilt_rate * h)                   # tilt rates vs the vehicle's
        term({RY: eye}, p.w_tilt_rate * h)
        term({YAW: g.svm}, p.w_yaw_rate * h)                 # yaw rate at mid-interval
        for c in range(3):
            term({c: g.sp}, p.w_position[c] * h)             # towards neutral
            term({c: g.sv}, p.w_velocity[c] * h)
            term({c: eye}, p.w_effort * h)
            diff = eye - np.eye(n, k=-1)                     # a_k − a_{k−1}; a_{−1} held
            term({c: diff}, self.w_jerk[c] / h)
        for r in (RX, RY):
            term({r: g.sv}, p.w_tilt * h)
        term({YAW: g.sp}, p.w_yaw * h)
        for r in (RX, RY, YAW):
            term({r: eye}, 1e-6 * h)                         # strictly convex
        self.tracks_rate = p.w_force_rate > 0.0 and bool(self.mid_weight.any()) \
            and any(self.rate_axes)
        self.rate_intervals = int(np.count_nonzero(self.mid_weight)) if self.tracks_rate \
            else 0
        if self.tracks_rate:    # x and y
            for c, r in ((0, RX), (1, RY)):
                term({c: self.mid_diff, r: G * self.mid_diff @ g.svm},
                     p.w_force_rate * self.mid_weight * float(self.rate_axes[c]))
        self.m = np.vstack(rows)
        self.w = np.concatenate(weights)
        self.perception = None
        if p.compare == 'perceived':    # the first six terms, in the filters' order
            self.perception = HorizonPerception(PARAMETER_SETS[p.vestibular_model], h)
            for i, flt in enumerate(self.perception.filters):
                self.m[i * n:(i + 1) * n] = flt.l @ self.m[i * n:(i + 1) * n]
        self.hessian = 2.0 * self.m.T @ (self.w[:, None] * self.m)
        self.gain = 2.0 * self.m.T * self.w[None, :]         # f = gain @ c
        # the raw specific force x, y at mid-interval: sf = rows @ U + g·θ0
        self.sf_rows = [self._rows({c: eye, r: G * g.svm}) for c, r in ((0, RX), (1, RY))]
        self.linear = np.zeros(self.nx)     # f = gain @ c + linear
        if self.ns:     # σ ≥ 0 per interval and axis, cost w_false·h·σ (exact penalty)
            slack = np.eye(self.ns)         # the rows ±sf + σ, x then y, each way
            self.false_cue_rows = np.vstack([
                np.hstack([side * self.sf_rows[c], slack[c * n:(c + 1) * n]])
                for c in range(2) for side in (1.0, -1.0)])
            hh = np.concatenate([h, h])
            self.hessian = np.block([[self.hessian, np.zeros((self.nv, self.ns))],
                                     [np.zeros((self.ns, self.nv)),
                                      np.diag(SLACK_CURVATURE * p.w_false * hh)]])
            self.gain = np.vstack([self.gain, np.zeros((self.ns, self.gain.shape[1]))])
            self.slack_cost = p.w_false * hh
            self.linear[self.nv:] = self.slack_cost

    def linear_for(self, ref: np.ndarray, known: tuple[bool, ...] = (False, False),
                   reach: float = 0.0) -> np.ndarray:
        """(nx,) the linear cost for the reference ref (N, 6): the slacks' exact penalty
        w_false·h per interval times s + (1 − s)·min(1, level/0.1), s the
        false_cue.spurious_share.  ``level``, per interval, the larger of the reference's
        |x| and |y|, each where a forecast gives it (the axes ``known`` within ``reach``
        s) as it is, elsewhere at least the first interval's (the live prediction fades
        what is now, so its nil ahead is not known: a vehicle turning now is not taken
        to give nothing).  Continuous, so the plan does not jump as the reference
        crosses 0.1 m/s².  Why: a cue felt where the vehicle gives nothing to feel (a
        tilt coming back after a pull-away) is an error the driver can place, one against
        the vehicle is the wrong way, and keeping the first unfelt by translation can run
        the platform to a stop where the next manoeuvre finds no room and is felt the
        wrong way (holdout9's stop-and-go).  Both axes' level, since the strokes are
        shared: with x's own level alone, x freed its strokes in a turn, y took them and
        was late at the ring's reversal (the speed-fed roundabout, +0.08 → +0.16 s)."""
        share = self.params.false_spurious
        if not self.ns or share >= 1.0:
            return self.linear
        level = np.abs(ref[:, :2]).T                                  # (2, N)
        faded = np.maximum(level, level[:, :1])
        forecast = (self.grid.t_mid <= reach + 1e-9)[None, :] & np.array(known[:2])[:, None]
        level = np.where(forecast, level, faded).max(axis=0)          # (N,), x and y
        factor = share + (1.0 - share) * np.minimum(1.0, level / FALSE_CUE_THRESHOLD)
        out = self.linear.copy()
        out[self.nv:] = self.slack_cost * np.concatenate([factor, factor])
        return out

    def _rate_mask(self, reach: float) -> np.ndarray:
        """(N,) the intervals a forecast ``reach`` s long gives the rate term for: their
        midpoints within it, the first interval never (no change before it)."""
        return (np.arange(self.n) > 0) & (self.grid.t_mid <= reach + 1e-9)

    def rate_intervals_within(self, reach: float) -> int:
        """How many of the intervals the rate term covers a forecast ``reach`` s long
        gives the reference for."""
        if not self.tracks_rate or reach <= 0.0:
            return 0
        return min(int(np.count_nonzero(self._rate_mask(reach))), self.rate_intervals)

    def offsets(self, s: MpcState, ref: np.ndarray,
                felt: list[np.ndarray] | None = None) -> np.ndarray:
        """c of every cost row (M U + c) for the state and the reference ref (N, 6):
        sf_x, sf_y, sf_z, ω_θx, ω_φ, ω_ψ over the horizon; ``felt``: the perception
        filters' states (compare:=perceived)."""
        g = self.grid
        parts = [G * s.tilt[0] - ref[:, 0], G * s.tilt[1] - ref[:, 1], -ref[:, 2],
                 -ref[:, 3], -ref[:, 4], s.yaw_rate - ref[:, 5]]
        if self.perception is not None:
            parts = [flt.l @ c + flt.f @ x
                     for flt, c, x in zip(self.perception.filters, parts, felt)]
        # the position, velocity, effort and jerk rows per axis, then the tilt's, the yaw's
        # and the rest: written into one block of zeros (what most of them are)
        n, k = self.n, len(parts) * self.n
        rows = np.zeros(k + 18 * n + (2 * n if self.tracks_rate else 0))
        rows[:k] = np.concatenate(parts)
        block = rows[k:k + 18 * n].reshape(18, n)
        for c in range(3):
            block[4 * c] = s.p[c] + s.v[c] * g.t_end
            block[4 * c + 1] = s.v[c]
            block[4 * c + 3, 0] = -s.held[c]
        block[12], block[13] = s.tilt[0], s.tilt[1]
        block[14] = s.yaw + s.yaw_rate * g.t_end
        if self.tracks_rate:      # g·θ0 cancels
            rows[k + 18 * n:] = np.concatenate([-self.mid_diff @ ref[:, 0],
                                                -self.mid_diff @ ref[:, 1]])
        return rows

    def _build_constraints(self, p: MpcParams) -> None:
        g, n = self.grid, self.n
        self.upper_bounds = np.concatenate([
            np.full(3 * n, p.accel_limit), np.full(2 * n, p.tilt_rate_limit),
            np.full(n, p.yaw_accel_limit)])
        tilt = [self._rows({r: g.sv}) for r in (RX, RY)]
        vel = [self._rows({c: g.sv}) for c in range(3)]
        yaw_rate = [self._rows({YAW: g.sv})]
        self.yaw_reach = p.yaw_accel_limit * g.t_end       # how far ψ̇ can go by each end
        # the tilt rates as the canals perceive them (θ_x: pitch, φ: roll), if bounded
        self.tilt_canals: tuple[HorizonFilter, HorizonFilter] | None = None
        felt = []
        if p.tilt_felt_rate_limit > 0.0:
            canal = PARAMETER_SETS[p.vestibular_model].canal
            self.tilt_canals = (HorizonFilter(*canal[1].tf_velocity(), g.h),
                                HorizonFilter(*canal[0].tf_velocity(), g.h))
            felt = [self._rows({r: flt.l}) for r, flt in zip((RX, RY), self.tilt_canals)]
            rate = max(p.tilt_rate_limit, p.tilt_return_rate_limit)
            # how far the tilt rates can move each felt rate from the canal's free response
            self.felt_reach = [np.abs(flt.l).sum(axis=1) * rate for flt in self.tilt_canals]
        # where the yaw-rate rows' bounds sit: after the inputs' (and the slacks') own
        # bounds, the tilt and the velocity rows
        self.yaw_row0 = self.nv + self.ns + 5 * n
        self.fixed_rows = np.vstack(tilt + vel + yaw_rate + felt)   # θ_end, v_end, ψ̇_end,
        #                                                  (θ_x, φ rates felt at mid-interval)
        # the rows of the workspace (6 legs per interval end, linearised at each plan's pose):
        # the only rows of A that change from plan to plan (qp_solvers.DaqpSolver)
        top = self.fixed_rows.shape[0]
        self.workspace_rows = slice(top, top + 6 * n)
        # pose at each interval end: (x, y, z, roll = φ, pitch = −θ_x, yaw)
        q = np.zeros((n, 6, self.nv))
        for c in range(3):
            q[:, c, self.block(c)] = g.sp
        q[:, 3, self.block(RY)] = g.sv
        q[:, 4, self.block(RX)] = -g.sv
        q[:, 5, self.block(YAW)] = g.sp
        self.pose_rows = q

    def constraints(self, s: MpcState, ws: Workspace, pose: np.ndarray,
                    ref: np.ndarray | None = None,
                    canal_states: list[np.ndarray] | None = None,
                    end_tilt: np.ndarray | None = None, workspace_only: bool = False
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, upper, lower) of the general rows, the simple bounds first in upper/lower
        (``workspace_only``: of A only the workspace's rows, (6N, nv), the only ones that
        change from plan to plan: full_rows makes A of them, a solver's solve_workspace
        takes them as they are);
        with false-cue slacks, ``ref`` (N, ≥2) gives the sign each interval's sf x, y
        should have; with tilt.felt_rate_limit, ``canal_states`` the two tilt canals'
        states now (zero if not given); ``end_tilt`` (2, 2) rad, [low, high] of θ_x and φ
        at the horizon's end (NaN: none; MpcCueing._tilt_lookahead)."""
        p, g, n = self.params, self.grid, self.n
        h0, jac = ws.extensions_and_jacobian(pose)             # (6, 6) ∂h/∂q at the pose
        free = np.empty((n, 6))
        free[:, :3] = s.p + np.outer(g.t_end, s.v)
        free[:, 3] = s.tilt[1]
        free[:, 4] = -s.tilt[0]
        free[:, 5] = s.yaw + s.yaw_rate * g.t_end
        ext = h0 + (free - pose) @ jac.T                       # (N, 6) with U = 0
        a_ws = np.matmul(jac, self.pose_rows).reshape(6 * n, self.nv)
        margin = p.stroke_margin
        lo_ws = (ws.low + margin - ext).ravel()
        hi_ws = (ws.high - margin - ext).ravel()
        th = np.repeat(s.tilt, n)
        vv = np.repeat(s.v, n)
        tilt_max = np.repeat(p.tilt_max_angle, n)          # θ_x (pitch) rows, then φ (roll)
        yaw_lo, yaw_hi = self._yaw_rate_bounds(s, ref)
        felt_lo, felt_hi = self._felt_tilt_rate_bounds(canal_states)
        upper = np.concatenate([self.upper_bounds, tilt_max - th,
                                p.velocity_limit - vv, yaw_hi, felt_hi, hi_ws])
        lower = np.concatenate([-self.upper_bounds, -tilt_max - th,
                                -p.velocity_limit - vv, yaw_lo, felt_lo, lo_ws])
        if p.tilt_return_rate_limit > p.tilt_rate_limit:
            self._faster_back(s, upper, lower)
        if end_tilt is not None:
            self._bound_end_tilt(s, upper, lower, end_tilt)
        a = a_ws if workspace_only else self.full_rows(a_ws)
        if not self.ns:
            return a, upper, lower
        return self._with_false_cue_bounds(s, a, upper, lower, ref)

    @property
    def general_rows(self) -> int:
        """How many rows A has (the simple bounds are not among them)."""
        return self._template.shape[0]

    def full_rows(self, a_ws: np.ndarray) -> np.ndarray:
        """A (rows, nx) with the workspace's rows ``a_ws`` (6N, nv) and the rest as they are
        in every plan (_rows_template)."""
        a = self._template.copy()
        a[self.workspace_rows, :self.nv] = a_ws
        return a

    def _rows_template(self) -> np.ndarray:
        """A with the workspace's rows zero: the rows that do not change from plan to plan
        (the fixed rows, then the false-cue rows with their slacks)."""
        a = np.zeros((self.workspace_rows.stop, self.nx))
        a[:self.workspace_rows.start, :self.nv] = self.fixed_rows
        return np.vstack([a, self.false_cue_rows]) if self.ns else a

    def _yaw_rate_bounds(self, s: MpcState, ref: np.ndarray | None, towards_zero: bool = False
                         ) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of the yaw-rate rows (the change from the present yaw rate at
        each interval's end): within limit.yaw_rate_error of the vehicle's predicted yaw
        rate (ref[:, 5]; 0 without a reference), each widened to what the yaw
        acceleration limit can reach from the present rate, so that the bound never
        makes the plan infeasible by itself.  ``towards_zero``: the band stretched to
        take in a still platform as well ([min(0, ω), max(0, ω)] ± the limit), the bound
        a plan falls back on when the workspace cannot give the vehicle's yaw (relaxed)."""
        p, reach = self.params, self.yaw_reach
        target = np.zeros(self.n) if ref is None else ref[:, 5]
        top = np.maximum(target, 0.0) if towards_zero else target
        bottom = np.minimum(target, 0.0) if towards_zero else target
        hi = np.maximum(top + p.yaw_rate_error_limit, s.yaw_rate - reach)
        lo = np.minimum(bottom - p.yaw_rate_error_limit, s.yaw_rate + reach)
        return lo - s.yaw_rate, hi - s.yaw_rate

    def relaxed(self, s: MpcState, ref: np.ndarray, upper: np.ndarray, lower: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """The constraints' bounds with the yaw-rate band stretched towards a still
        platform (_yaw_rate_bounds' ``towards_zero``): for a plan that cannot be made
        otherwise.  A turn held longer than the platform's yaw can follow (a roundabout's
        ring at 17 °/s for 6 s) asked a yaw rate within 3 °/s of the vehicle's over the
        whole horizon, beyond the workspace: the QP had no solution, 100 of 521 plans
        fell back (README)."""
        rows = slice(self.yaw_row0, self.yaw_row0 + self.n)
        upper, lower = upper.copy(), lower.copy()
        lower[rows], upper[rows] = self._yaw_rate_bounds(s, ref, towards_zero=True)
        return upper, lower

    def _felt_tilt_rate_bounds(self, states: list[np.ndarray] | None
                               ) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of the felt tilt-rate rows (L U within them, the canal's free
        response F x0 taken off): ±tilt.felt_rate_limit, each widened to what the tilt
        rate limit can reach, so that the bound never makes the plan infeasible by
        itself.  Empty when the bound is off."""
        if self.tilt_canals is None:
            return np.zeros(0), np.zeros(0)
        p = self.params
        his, los = [], []
        for i, (flt, reach) in enumerate(zip(self.tilt_canals, self.felt_reach)):
            free = flt.f @ (np.zeros(flt.order) if states is None else states[i])
            his.append(np.maximum(p.tilt_felt_rate_limit, free - reach) - free)
            los.append(np.minimum(-p.tilt_felt_rate_limit, free + reach) - free)
        return np.concatenate(los), np.concatenate(his)

    def _bound_end_tilt(self, s: MpcState, upper: np.ndarray, lower: np.ndarray,
                        end_tilt: np.ndarray) -> None:
        """The tilt rows of the horizon's last interval within ``end_tilt`` (in place),
        each bound widened to what tilt.rate_limit reaches from the tilt now, so that it
        never makes the plan infeasible by itself."""
        n, reach = self.n, self.params.tilt_rate_limit * self.grid.t_end[-1]
        for j in range(2):
            low, high = end_tilt[j]
            if np.isnan(low):
                continue
            row = self.nv + (j + 1) * n - 1      # after the inputs' bounds, θ_x's, φ's rows
            upper[row] = min(upper[row], max(high, s.tilt[j] - reach) - s.tilt[j])
            lower[row] = max(lower[row], min(low, s.tilt[j] + reach) - s.tilt[j])

    def _faster_back(self, s: MpcState, upper: np.ndarray, lower: np.ndarray) -> None:
        """On each tilt axis away from level, the rate bound towards it raised to
        tilt.return_rate_limit (in place).  Which way is back is the present tilt's sign,
        for the whole horizon: only the first interval is applied before the next plan, and
        the raise waits until the tilt is farther from level than that interval can go at
        the faster rate, so no plan is let through level faster than tilt.rate_limit."""
        p, n = self.params, self.n
        rate = p.tilt_return_rate_limit
        for j in range(2):
            if abs(s.tilt[j]) <= rate * p.control_period:
                continue
            rows = slice((RX + j) * n, (RX + j + 1) * n)     # the tilt rates' bounds
            if s.tilt[j] > 0.0:
                lower[rows] = -rate
            else:
                upper[rows] = rate

    def _with_false_cue_bounds(self, s: MpcState, a: np.ndarray, upper: np.ndarray,
                               lower: np.ndarray, ref: np.ndarray
                               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The bounds of the soft rows (``a`` has them, after the others: _rows_template)
        on the felt specific force (x, y), per interval, both ways:

            sf + σ ≥ −thr − k·max(0, −ref)   and   −sf + σ ≥ −thr − k·max(0, ref)

        (thr the 0.1 m/s² threshold less false_cue.margin, k = FELT_ALLOWANCE): a cue
        felt against the reference's sign, or out of nowhere where the reference is nil
        (a platform making room, a tilt lingering), costs w_false·σ on top of its error
        (the plan holds such a cue at thr, so the margin keeps it unfelt when the exact
        chain lies beyond the linear plan); in the reference's
        direction the bound recedes k times as fast as the reference grows, so it only
        acts where the reference is about nil, and continuously (a bound that switched at
        some |ref| would make the plan jump when the reference crosses it).  A cue too
        small costs only its error.  Why: the quadratic error does not mind the sign, a
        driver minds a cue the wrong way, or out of nowhere, most."""
        nb = self.nv
        thr = FALSE_CUE_THRESHOLD - self.params.false_margin
        # per row block, as false_cue_rows: x each way, then y (one array operation each,
        # on the four blocks at once)
        sides, axes = self._false_cue_sides
        base = np.array([-thr - side * G * s.tilt[c] for c, side in zip(axes, sides)])
        against = np.maximum(0.0, -sides[:, None] * ref[:, axes].T)
        lows = (base[:, None] - FELT_ALLOWANCE * against).ravel()
        upper = np.concatenate([upper[:nb], self._slack_inf, upper[nb:], self._rows_inf])
        lower = np.concatenate([lower[:nb], self._slack_zero, lower[nb:], lows])
        return a, upper, lower
