"""The modified classical washout filter of Thöndel (eqs. 1-6), per sample and in batch.

Input per sample: the vehicle's linear acceleration at the driver's head, gravity excluded
(m/s², cab frame, REP 103) and its angular acceleration (rad/s²), stacked as
u_in = (a_x, a_y, a_z, α_x, α_y, α_z).

1. Scaling (eq. 3): a = a_max·tanh(a_in/a_max) per axis (α likewise with alpha_max).
2. Translation (eqs. 4-5) per axis: ȧ_fh = ω_ch (a − a_fh);
   ẍ + 2ω_cw ẋ + ω_cw² x = K (a − a_fh).  The angular channel has the same structure
   (eq. text after 6) and gives the onset angles β.
3. Tilt coordination (eq. 1): ȧ_fl = ω_cl (a − a_fl) for x and y; the cue angles
   θ_c'' + 2ω_cl θ_c' + ω_cl² θ_c = ω_cl² asin(a_fl,x / g) and
   φ'' + 2ω_cl φ' + ω_cl² φ = ω_cl² asin(a_fl,y / (g cos θ_c)), followed by a rate limiter
   (|rate| ≤ tilt_rate_limit) and clipped at tilt_max_angle.

Sign convention (REP 103, R = Rz(yaw)·Ry(pitch)·Rx(roll), the one rotation convention of
the project, defined in motion_common.frames): a cab at rest pitched by
``pitch`` feels a specific force −g·sin(pitch) forward, and rolled by ``roll`` feels
g·cos(pitch)·sin(roll) to the left.  So that the tilt cue has the sign of the vehicle's
acceleration (accelerating presses the driver into the seat back, braking pitches him
forward), pitch = −θ_c and roll = +φ.  The paper's cos θ coupling of roll is exactly the
cos(pitch) factor above.

The linear parts (linear_parts.py) are advanced exactly (motion_common.lti, first-order hold), so the filter
is accurate and unconditionally stable for any dt.  ``WashoutFilter.step`` and
``run_batch`` share one kernel; the batch form is vectorised over candidate parameter sets.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from motion_common.constants import G
from motion_common.lti import FohGrid, FohMatrices, StepCache, foh_discretise

from . import batch_kernel
from .linear_parts import critically_damped, first_order_lowpass, washout_channel
from .params import WashoutParams


def tanh_scale(u: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """Eq. 3: limit·tanh(u/limit); 76 % of u at u = limit and never beyond the limit."""
    return limit * np.tanh(u / limit)


@dataclass
class WashoutState:
    """Filter state; every array may have leading candidate dimensions (...).

    wash (..., 6, 3): (a_fh, position, velocity) of the x, y, z, roll, pitch, yaw channels;
    lowpass (..., 2, 1): a_fl of x and y; tilt (..., 2, 2): (angle, rate) of the tilt
    filters (θ_c from x, φ from y); tilt_out (..., 2): rate-limited cue angles θ_c, φ;
    u_prev (..., 6): last scaled input; cmd_prev (..., 2): last asin commands;
    started: whether a first sample has been seen.
    """

    wash: np.ndarray
    lowpass: np.ndarray
    tilt: np.ndarray
    tilt_out: np.ndarray
    u_prev: np.ndarray
    cmd_prev: np.ndarray
    started: bool = False

    @staticmethod
    def neutral(batch_shape: tuple[int, ...] = ()) -> 'WashoutState':
        z = np.zeros
        return WashoutState(z(batch_shape + (6, 3)), z(batch_shape + (2, 1)),
                            z(batch_shape + (2, 2)), z(batch_shape + (2,)),
                            z(batch_shape + (6,)), z(batch_shape + (2,)))

    def copy(self) -> 'WashoutState':
        return WashoutState(self.wash.copy(), self.lowpass.copy(), self.tilt.copy(),
                            self.tilt_out.copy(), self.u_prev.copy(), self.cmd_prev.copy(),
                            self.started)


class WashoutOutput(NamedTuple):
    """One sample (or a series, with a time axis before the last) of washout output.

    desired (..., 6): the scaled input a (m/s²) and α (rad/s²) that the fitness compares
    against; position, velocity, accel (..., 3): translation of the centre of rotation
    relative to neutral in the lower frame (m, m/s, m/s²); rpy, rpy_rate (..., 3): roll,
    pitch, yaw (rad, rad/s); tilt (..., 3): the tilt-coordination part of rpy.
    A named tuple so that the compiled batch kernel writes into it as it is.
    """

    desired: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    accel: np.ndarray
    rpy: np.ndarray
    rpy_rate: np.ndarray
    tilt: np.ndarray


class _Discretised:
    """FOH matrices of all linear parts of one parameter set (or batch) for one step h."""

    def __init__(self, wash: FohMatrices, lowpass: FohMatrices, tilt: FohMatrices,
                 h: float) -> None:
        self.wash = wash
        self.lowpass = lowpass
        self.tilt_x: FohMatrices = tilt.channel(0)
        self.tilt_y: FohMatrices = tilt.channel(1)
        self.h = h

    @staticmethod
    def systems(p: WashoutParams) -> list[tuple[np.ndarray, np.ndarray]]:
        """(A, B) of the washout channels, the tilt low-pass and the tilt filter."""
        return [washout_channel(p.omega_hp, p.omega_washout, p.onset_gain),
                first_order_lowpass(p.omega_tilt), critically_damped(p.omega_tilt)]

    @classmethod
    def exact(cls, p: WashoutParams, h: float) -> '_Discretised':
        return cls(*(foh_discretise(a, b, h) for a, b in cls.systems(p)), h)


class _Kernel:
    """The per-sample update shared by the step and batch APIs."""

    def __init__(self, params: WashoutParams, cache_size: int = 256,
                 quantum: float | None = None) -> None:
        """quantum: steps that are a whole number of these (s) are discretised by
        composing powers (motion_common.lti.FohGrid, tens of µs) instead of an expm."""
        self.params = params
        self._quantum = quantum
        self._grids: list[FohGrid] | None = None
        p = params
        self._a_max = p.a_max
        self._alpha_max = p.alpha_max
        self._w = p.omega_washout
        self._k = p.onset_gain
        self._rate = p.tilt_rate_limit
        self._sin_max = np.sin(p.tilt_max_angle)
        self._angle_max = p.tilt_max_angle
        self._cache: StepCache[_Discretised] = StepCache(self._discretise, cache_size)

    def matrices(self, h: float) -> _Discretised:
        return self._cache.get(h)

    def _discretise(self, h: float) -> _Discretised:
        q = self._quantum
        if q is not None:
            k = round(h / q)
            if 1 <= k < 2 ** FohGrid.BITS and abs(k * q - h) <= 1e-9 * q:
                if self._grids is None:
                    self._grids = [FohGrid(a, b, q) for a, b in _Discretised.systems(self.params)]
                return _Discretised(*(g.steps(k) for g in self._grids), h)
        return _Discretised.exact(self.params, h)

    def scale(self, u_in: np.ndarray) -> np.ndarray:
        out = np.empty(np.broadcast_shapes(u_in.shape, self._a_max.shape[:-1] + (6,)))
        out[..., :3] = tanh_scale(u_in[..., :3], self._a_max)
        out[..., 3:] = tanh_scale(u_in[..., 3:], self._alpha_max)
        return out

    def tilt_commands(self, lowpass_x: np.ndarray, lowpass_y: np.ndarray,
                       pitch_cue: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s = self._sin_max
        cmd_x = np.arcsin(np.clip(lowpass_x / G, -s, s))
        cmd_y = np.arcsin(np.clip(lowpass_y / (G * np.cos(pitch_cue)), -s, s))
        return cmd_x, cmd_y

    def start(self, state: WashoutState, u: np.ndarray) -> None:
        """First sample: the platform is at neutral and the input held since forever."""
        state.u_prev = np.broadcast_to(u, state.u_prev.shape).copy()
        state.cmd_prev = np.zeros_like(state.cmd_prev)
        state.started = True

    def advance(self, state: WashoutState, u: np.ndarray, d: _Discretised) -> None:
        """Advance ``state`` by d.h to the scaled input ``u`` (..., 6), in place."""
        h = d.h
        state.wash = d.wash.advance(state.wash, state.u_prev, u)
        state.lowpass = d.lowpass.advance(state.lowpass, state.u_prev[..., :2], u[..., :2])
        lp = state.lowpass[..., 0]
        rate = self._rate
        step = rate * h
        # Pitch cue first: roll's command depends on the (rate-limited) pitch cue.
        cmd_x, _ = self.tilt_commands(lp[..., 0], lp[..., 1], state.tilt_out[..., 0])
        tilt_x = d.tilt_x.advance(state.tilt[..., 0, :], state.cmd_prev[..., 0], cmd_x)
        out_x = self._limit(state.tilt_out[..., 0], tilt_x[..., 0], step, rate)
        _, cmd_y = self.tilt_commands(lp[..., 0], lp[..., 1], out_x)
        tilt_y = d.tilt_y.advance(state.tilt[..., 1, :], state.cmd_prev[..., 1], cmd_y)
        out_y = self._limit(state.tilt_out[..., 1], tilt_y[..., 0], step, rate)
        state.tilt = np.stack([tilt_x, tilt_y], axis=-2)
        state.tilt_out = np.stack([out_x, out_y], axis=-1)
        state.cmd_prev = np.stack([cmd_x, cmd_y], axis=-1)
        state.u_prev = u

    def _limit(self, prev: np.ndarray, target: np.ndarray, step: np.ndarray,
               rate: np.ndarray) -> np.ndarray:
        limited = prev + np.clip(target - prev, -step, step)
        out = np.where(rate > 0.0, limited, target)
        return np.clip(out, -self._angle_max, self._angle_max)

    def output(self, state: WashoutState, tilt_out_prev: np.ndarray, h: float
               ) -> WashoutOutput:
        """Platform motion of the current state; tilt_out_prev gives the tilt rate."""
        wash = state.wash
        u = state.u_prev
        pos = wash[..., 1]
        vel = wash[..., 2]
        acc = -self._w ** 2 * pos - 2.0 * self._w * vel + self._k * (u - wash[..., 0])
        tilt = np.zeros(pos.shape[:-1] + (3,))
        tilt[..., 0] = state.tilt_out[..., 1]        # roll = +φ
        tilt[..., 1] = -state.tilt_out[..., 0]       # pitch = −θ_c
        tilt_rate = np.zeros_like(tilt)
        if h > 0.0:
            tilt_rate[..., 0] = (state.tilt_out[..., 1] - tilt_out_prev[..., 1]) / h
            tilt_rate[..., 1] = -(state.tilt_out[..., 0] - tilt_out_prev[..., 0]) / h
        return WashoutOutput(desired=u.copy(), position=pos[..., :3].copy(),
                             velocity=vel[..., :3].copy(), accel=acc[..., :3],
                             rpy=pos[..., 3:] + tilt, rpy_rate=vel[..., 3:] + tilt_rate,
                             tilt=tilt)


class WashoutFilter:
    """Per-sample washout for a real-time node: ``step(dt, u_in)`` → WashoutOutput.

    The state starts at neutral; ``reset()`` returns it there.  ``set_params`` keeps the
    state, so positions and angles stay continuous when parameters change at run time.
    """

    def __init__(self, params: WashoutParams | None = None, cache_size: int = 256,
                 quantum: float | None = None) -> None:
        # cache_size: how many step sizes keep their discretisation (~4 kB each);
        # quantum: steps on this grid (s) are discretised from powers, not by expm
        # (~50 µs instead of ~1.5 ms: see _Kernel)
        self._cache_size = int(cache_size)
        self._quantum = quantum
        self._kernel = _Kernel(params if params is not None else WashoutParams(),
                               self._cache_size, quantum)
        if self._kernel.params.batch_shape != ():
            raise ValueError('WashoutFilter takes one parameter set; use run_batch for many')
        self.state = WashoutState.neutral()

    @property
    def params(self) -> WashoutParams:
        return self._kernel.params

    @property
    def desired(self) -> np.ndarray:
        """The last scaled input a (3) and α (3): what a_out is compared against."""
        return self.state.u_prev

    def set_params(self, params: WashoutParams) -> None:
        if params.batch_shape != ():
            raise ValueError('WashoutFilter takes one parameter set')
        self._kernel = _Kernel(params, self._cache_size, self._quantum)

    def reset(self) -> None:
        self.state = WashoutState.neutral()

    def resume_from(self, pose: np.ndarray, velocity: np.ndarray, u_in: np.ndarray
                    ) -> WashoutOutput:
        """Restart the filter so that it continues from where the platform is.

        pose, velocity (6,): x, y, z (m, m/s) and roll, pitch, yaw (rad, rad/s) now (e.g.
        part-way through a return to neutral); u_in (6,): the input now.  The filter state
        is set so that its output is exactly ``pose`` and its rates ``velocity``: roll and
        pitch go to the tilt filters (up to the largest tilt angle; the rest, and yaw, to
        the angular washout), translations to the translational washout.  The input is
        taken as already sustained (every high-pass part a − a_fh starts at zero, the tilt
        low-pass at the input): it was there before, so cueing its onset again would be a
        false cue; the tilt then moves towards the input's steady tilt at its rate limit.
        """
        p = self._kernel.params
        pose = np.asarray(pose, dtype=float)
        velocity = np.asarray(velocity, dtype=float)
        u = self._kernel.scale(np.asarray(u_in, dtype=float))
        st = WashoutState.neutral()
        st.wash[:, 0] = u
        st.wash[:, 1] = pose
        st.wash[:, 2] = velocity
        angle = np.array([-pose[4], pose[3]])        # (θ_c, φ): pitch = −θ_c, roll = +φ
        rate = np.array([-velocity[4], velocity[3]])
        held = np.clip(angle, -p.tilt_max_angle, p.tilt_max_angle)
        whole = held == angle                        # the tilt filter takes angle and rate
        st.tilt[:, 0] = held
        st.tilt[:, 1] = np.where(whole, rate, 0.0)
        st.tilt_out = held.copy()
        st.wash[3, 1] = angle[1] - held[1]           # what the tilt cannot hold: onset part
        st.wash[4, 1] = -(angle[0] - held[0])
        st.wash[3:5, 2] = np.where(whole[::-1], 0.0, velocity[3:5])
        st.lowpass[:, 0] = u[:2]
        st.cmd_prev = np.stack(self._kernel.tilt_commands(u[0], u[1], held[0]))
        st.u_prev = u
        st.started = True
        self.state = st
        return self._kernel.output(st, st.tilt_out, 0.0)

    def step(self, dt: float, u_in: np.ndarray) -> WashoutOutput:
        """Advance by dt (s) to the input u_in (6,) = (a_x, a_y, a_z, α_x, α_y, α_z).

        The first call after a reset only records the input and returns neutral (no
        previous sample, so no elapsed time).
        """
        u = self._kernel.scale(np.asarray(u_in, dtype=float))
        if not self.state.started:
            self._kernel.start(self.state, u)
            return self._kernel.output(self.state, self.state.tilt_out, 0.0)
        if not np.isfinite(dt) or dt <= 0.0:
            raise ValueError(f'dt must be positive and finite, got {dt!r}')
        prev = self.state.tilt_out
        self._kernel.advance(self.state, u, self._kernel.matrices(float(dt)))
        return self._kernel.output(self.state, prev, float(dt))


def run_batch(params: WashoutParams, t: np.ndarray, u_in: np.ndarray,
              engine: str = 'auto') -> WashoutOutput:
    """Run a whole time series through many parameter sets at once.

    params: a batch with shape (N,) (or a single set, shape ()); t: (T,) sample times (s),
    strictly increasing; u_in: (T, 6) input shared by all candidates.  Returns a
    WashoutOutput whose arrays have shape (N, T, ...) (or (T, ...) for a single set).
    Gives the numbers of WashoutFilter.step on each sample with dt = t[k] − t[k−1].

    engine: 'compiled' (numba, batch_kernel.py), 'numpy' (the step API's kernel in a time
    loop), or 'auto' (compiled where numba is installed and the series has at most 256
    distinct steps after rounding to 1 ns; the compiled engine keeps one set of matrices
    per distinct step).
    """
    t = np.asarray(t, dtype=float)
    u_in = np.asarray(u_in, dtype=float)
    if t.ndim != 1 or u_in.shape != (t.size, 6):
        raise ValueError(f'need t (T,) and u_in (T, 6); got {t.shape} and {u_in.shape}')
    if t.size and not np.all(np.diff(t) > 0.0):
        raise ValueError('sample times must be strictly increasing')
    if not np.all(np.isfinite(u_in)):
        raise ValueError('input contains NaN or infinity')
    if len(params.batch_shape) > 1:
        raise ValueError('params must be a single set or a 1-D batch')
    if engine not in ('auto', 'compiled', 'numpy'):
        raise ValueError(f'unknown engine {engine!r}')
    steps_ns = np.rint(np.diff(t) * 1e9).astype(np.int64)
    keys, inverse = np.unique(steps_ns, return_inverse=True)
    use_compiled = engine == 'compiled' or (
        engine == 'auto' and batch_kernel.compiled is not None and keys.size <= 256)
    if engine == 'compiled' and batch_kernel.compiled is None:
        raise RuntimeError('the compiled engine needs numba')
    if not use_compiled or t.size < 2:
        return _run_batch_numpy(params, t, u_in)
    single = params.batch_shape == ()
    p = WashoutParams.stack([params]) if single else params
    hidx = np.zeros(t.size, dtype=np.int64)
    hidx[1:] = inverse
    out = _run_compiled(p, u_in, keys * 1e-9, hidx)
    if single:
        out = WashoutOutput(*(getattr(out, f)[0] for f in (
            'desired', 'position', 'velocity', 'accel', 'rpy', 'rpy_rate', 'tilt')))
    return out


def _step_matrices(p: WashoutParams, hs: np.ndarray) -> batch_kernel.StepMatrices:
    """The compiled kernel's matrices of every distinct step hs (J,) s, batch p (N,)."""
    mats = [_Discretised.exact(p, float(h)) for h in hs]

    def stack(get):
        return np.ascontiguousarray(np.stack([get(m) for m in mats]))
    return batch_kernel.StepMatrices(
        hs=hs, wash_phi=stack(lambda m: m.wash.phi), wash_g0=stack(lambda m: m.wash.gamma0),
        wash_g1=stack(lambda m: m.wash.gamma1),
        lowpass_phi=stack(lambda m: m.lowpass.phi[..., 0, 0]),
        lowpass_g0=stack(lambda m: m.lowpass.gamma0[..., 0]),
        lowpass_g1=stack(lambda m: m.lowpass.gamma1[..., 0]),
        tilt_phi=stack(lambda m: np.stack([m.tilt_x.phi, m.tilt_y.phi], axis=1)),
        tilt_g0=stack(lambda m: np.stack([m.tilt_x.gamma0, m.tilt_y.gamma0], axis=1)),
        tilt_g1=stack(lambda m: np.stack([m.tilt_x.gamma1, m.tilt_y.gamma1], axis=1)))


def _run_compiled(p: WashoutParams, u_in: np.ndarray, hs: np.ndarray, hidx: np.ndarray
                  ) -> WashoutOutput:
    """run_batch of a batch p (N,) on the compiled engine; hidx (T,) indexes hs."""
    scaled = _Kernel(p).scale(u_in[:, None, :])                       # (T, N, 6)
    shape = (p.batch_shape[0], u_in.shape[0], 3)
    out = WashoutOutput(desired=np.ascontiguousarray(scaled.transpose(1, 0, 2)),
                        position=np.zeros(shape), velocity=np.zeros(shape),
                        accel=np.zeros(shape), rpy=np.zeros(shape),
                        rpy_rate=np.zeros(shape), tilt=np.zeros(shape))
    limits = batch_kernel.CandidateLimits(
        omega_w=np.ascontiguousarray(p.omega_washout), gain=np.ascontiguousarray(p.onset_gain),
        rate=np.ascontiguousarray(p.tilt_rate_limit),
        angle_max=np.ascontiguousarray(p.tilt_max_angle),
        sin_max=np.ascontiguousarray(np.sin(p.tilt_max_angle)))
    batch_kernel.compiled(np.ascontiguousarray(scaled), hidx, _step_matrices(p, hs), limits,
                          out)
    return out


def _run_batch_numpy(params: WashoutParams, t: np.ndarray, u_in: np.ndarray
                     ) -> WashoutOutput:
    """run_batch with the step API's numpy kernel in a time loop (vectorised over N)."""
    kernel = _Kernel(params)
    batch = params.batch_shape
    state = WashoutState.neutral(batch)
    scaled = kernel.scale(u_in if batch == () else u_in[:, None, :])  # (T, ..., 6)
    n_t = t.size
    shape = batch + (n_t,)
    out = WashoutOutput(*(np.zeros(shape + (c,)) for c in (6, 3, 3, 3, 3, 3, 3)))
    for k in range(n_t):
        if k == 0:
            kernel.start(state, scaled[0])
            o = kernel.output(state, state.tilt_out, 0.0)
        else:
            h = float(t[k] - t[k - 1])
            prev = state.tilt_out
            kernel.advance(state, scaled[k], kernel.matrices(h))
            o = kernel.output(state, prev, h)
        idx = (Ellipsis, k, slice(None))
        out.desired[idx] = o.desired
        out.position[idx] = o.position
        out.velocity[idx] = o.velocity
        out.accel[idx] = o.accel
        out.rpy[idx] = o.rpy
        out.rpy_rate[idx] = o.rpy_rate
        out.tilt[idx] = o.tilt
    return out
