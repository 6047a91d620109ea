"""Inverse and forward kinematics of a 6-6 hexapod, vectorised over many poses (eq. 7).

A pose is relative to neutral: q = (x, y, z, roll, pitch, yaw) with R = Rz(yaw)·Ry(pitch)·
Rx(roll), a rotation about the centre of rotation c (upper frame) followed by the
translation (x, y, z) of c.  An upper-frame point p goes to the lower frame as

    X(p) = n + t + c + R (p − c),        n = (0, 0, neutral_height),

which is eq. 7's T·C·p_u with C the shift to the centre of rotation.  The actuator
extension is h_i = |X(p_u,i) − p_d,i| − h0_i.

The Jacobian J = ∂L/∂q is analytic: with the unit leg vector u_i and r_i = R (p_u,i − c),
a velocity (ṫ, ω) of the upper frame changes L_i at u_i·ṫ + (r_i × u_i)·ω, and for these
Euler angles ω = E(rpy)·(roll̇, pitcḣ, yaẇ) with E = [Rz·Ry·e_x, Rz·e_y, e_z].
"""
from __future__ import annotations

import math

import numpy as np

from motion_common.frames import euler_rate_matrix, rotation_matrix

from . import fast
from .geometry import HexapodGeometry


class Hexapod:
    """Kinematics of one geometry; every method takes poses (..., 6)."""

    def __init__(self, geometry: HexapodGeometry) -> None:
        self.geometry = geometry
        g = geometry
        self._base = g.base_joints
        self._arm = g.platform_joints - g.centre_of_rotation          # p_u − c, (6, 3)
        self._offset = np.array([0.0, 0.0, g.neutral_height]) + g.centre_of_rotation
        self._h0 = g.h0
        self._low = np.full(6, g.stroke_margin)
        self._high = g.stroke - g.stroke_margin
        neutral = self.legs(np.zeros(6))
        self._u0_base = neutral / np.linalg.norm(neutral, axis=-1, keepdims=True)
        self._u0_top = self._u0_base.copy()      # at neutral R = I: same in both frames

    def warm_up(self) -> None:
        """Compile (or load from numba's cache) the kernels a node uses per sample.

        The first call of a compiled kernel in a fresh install takes seconds; a node calls
        this before it says it is ready, so that its first commands are not stuck behind
        the compiler (at 100 Hz a 1.6 s stall overflowed a 100-deep queue: seen)."""
        neutral = np.zeros(6)
        self.feasible(neutral)
        self.forward(self.extensions(neutral), guess=neutral)

    # -- inverse kinematics --------------------------------------------------------------
    def legs(self, pose: np.ndarray) -> np.ndarray:
        """Leg vectors X_i − p_d,i (..., 6, 3) in the lower frame (m)."""
        pose = np.asarray(pose, dtype=float)
        return self._legs_and_arms(pose)[0]

    def _legs_and_arms(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(legs, the platform's joint arms R·a_i turned into the lower frame), (..., 6, 3)
        each, from one rotation matrix."""
        r = rotation_matrix(pose[..., 3:])
        # (R @ armᵀ)ᵀ: matmul is several times faster than einsum on long batches
        arms = np.swapaxes(r @ self._arm.T, -1, -2)
        return arms + (pose[..., None, :3] + self._offset) - self._base, arms

    def lengths(self, pose: np.ndarray) -> np.ndarray:
        return np.linalg.norm(self.legs(pose), axis=-1)

    def extensions(self, pose: np.ndarray) -> np.ndarray:
        """Eq. 7: actuator extensions h (..., 6) from fully retracted (m)."""
        return self.lengths(pose) - self._h0

    def jacobian(self, pose: np.ndarray) -> np.ndarray:
        """∂L/∂(x, y, z, roll, pitch, yaw) (..., 6, 6); rows are legs."""
        return self.extensions_and_jacobian(pose)[1]

    def extensions_and_jacobian(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(extensions (..., 6), ∂L/∂pose (..., 6, 6)) from one computation of the legs:
        the linearisation of the strokes about a pose, which the MPC makes at every plan."""
        pose = np.asarray(pose, dtype=float)
        legs, arms = self._legs_and_arms(pose)
        length = np.sqrt(np.sum(legs * legs, axis=-1))
        u = legs / length[..., None]
        # R·a_i × u_i, written out (np.cross costs more than the rest on one pose)
        ang = np.empty_like(u)
        ang[..., 0] = arms[..., 1] * u[..., 2] - arms[..., 2] * u[..., 1]
        ang[..., 1] = arms[..., 2] * u[..., 0] - arms[..., 0] * u[..., 2]
        ang[..., 2] = arms[..., 0] * u[..., 1] - arms[..., 1] * u[..., 0]
        e = euler_rate_matrix(pose[..., 3:])
        return length - self._h0, np.concatenate([u, ang @ e], axis=-1)

    # -- limits ---------------------------------------------------------------------------
    @property
    def low(self) -> np.ndarray:
        """(6,) m: the smallest extension allowed (the stroke margin)."""
        return self._low

    @property
    def high(self) -> np.ndarray:
        """(6,) m: the largest extension allowed (stroke less the margin)."""
        return self._high

    def joint_angles(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Angles (rad) of each leg from its neutral direction at the base and platform
        joints, (..., 6) each."""
        pose = np.asarray(pose, dtype=float)
        legs = self.legs(pose)
        u = legs / np.linalg.norm(legs, axis=-1, keepdims=True)
        base = np.arccos(np.clip(np.sum(u * self._u0_base, axis=-1), -1.0, 1.0))
        r = rotation_matrix(pose[..., 3:])
        u_top = np.einsum('...ji,...kj->...ki', r, u)                      # Rᵀu
        top = np.arccos(np.clip(np.sum(u_top * self._u0_top, axis=-1), -1.0, 1.0))
        return base, top

    def feasible(self, pose: np.ndarray, compiled: bool | None = None) -> np.ndarray:
        """True (...) where every extension is within stroke minus the margin and every
        joint angle within its limit; False for non-finite poses.

        Where numba is installed every call goes to the compiled kernel (fast.py): for a
        batch it is many times faster, and for one pose (the node's case) it saves ~50 µs
        of numpy overhead; ``compiled`` forces the choice."""
        pose = np.asarray(pose, dtype=float)
        use = fast.feasible_kernel is not None if compiled is None else compiled
        if use:
            flat = np.ascontiguousarray(pose.reshape(-1, 6))
            out = np.empty(flat.shape[0], dtype=np.bool_)
            g = self.geometry
            fast.feasible_kernel(flat, self._arm, self._offset, self._base, self._h0,
                                 self._low, self._high, self._u0_base, self._u0_top,
                                 math.cos(g.base_joint_max_angle),
                                 math.cos(g.platform_joint_max_angle), out)
            return out.reshape(pose.shape[:-1])
        finite = np.all(np.isfinite(pose), axis=-1)
        safe = np.where(finite[..., None], pose, 0.0)
        g = self.geometry
        with np.errstate(over='ignore', invalid='ignore'):  # huge poses: inf → infeasible
            r = rotation_matrix(safe[..., 3:])
            top = np.swapaxes(r @ self._arm.T, -1, -2) + (safe[..., None, :3] + self._offset)
            legs = top - self._base
            length = np.sqrt(np.sum(legs * legs, axis=-1))
            h = length - self._h0
            # cos of the joint angles: u·u0 at the base, (Rᵀu)·u0 = u·(R u0) at the top
            cos_base = np.sum(legs * self._u0_base, axis=-1) / length
            u0_top_world = np.swapaxes(r @ self._u0_top.T, -1, -2)
            cos_top = np.sum(legs * u0_top_world, axis=-1) / length
            ok = (np.all((h >= self._low) & (h <= self._high), axis=-1)
                  & np.all(cos_base >= math.cos(g.base_joint_max_angle), axis=-1)
                  & np.all(cos_top >= math.cos(g.platform_joint_max_angle), axis=-1))
        return ok & finite

    def limit(self, pose: np.ndarray, rounds: int = 4, points: int = 12
              ) -> tuple[np.ndarray, np.ndarray]:
        """Move poses (..., 6) back towards neutral until feasible.

        Returns (limited poses, scale s ∈ [0, 1]) with limited = s·pose: s = 1 for a
        feasible pose, else the last feasible scale before the first infeasible one on the
        segment from neutral, bracketed by ``rounds`` vectorised grid searches of
        ``points`` scales each (a resolution of (points+1)^-rounds ≈ 3.5·10⁻⁵ of the segment
        by default; each round is one numpy call, not one per bisection step).  The returned
        point is always one that was checked feasible.  A pose with NaN or infinity gives
        neutral and s = 0.
        """
        pose = np.asarray(pose, dtype=float)
        finite = np.all(np.isfinite(pose), axis=-1)
        target = np.where(finite[..., None], pose, 0.0)
        ok = self.feasible(target)
        scale = np.where(ok, 1.0, 0.0)
        todo = np.nonzero(~ok.reshape(-1))[0]
        if todo.size:
            flat = target.reshape(-1, 6)[todo]
            lo = np.zeros(todo.size)              # feasible (neutral is)
            hi = np.ones(todo.size)               # infeasible
            frac = np.arange(1, points + 1) / (points + 1)
            for _ in range(rounds):
                s_try = lo[:, None] + (hi - lo)[:, None] * frac            # (n, points)
                good = self.feasible(flat[:, None, :] * s_try[..., None])
                # first infeasible grid point; the last point before it is the new lo
                first_bad = np.where(good.all(axis=1), points, np.argmin(good, axis=1))
                rows = np.arange(todo.size)
                new_hi = np.where(first_bad < points, s_try[rows, np.minimum(first_bad, points - 1)], hi)
                new_lo = np.where(first_bad > 0, s_try[rows, np.maximum(first_bad - 1, 0)], lo)
                lo, hi = new_lo, new_hi
            scale.reshape(-1)[todo] = lo
        scale = np.where(finite, scale, 0.0)
        return target * scale[..., None], scale

    # -- forward kinematics ---------------------------------------------------------------
    def forward(self, extensions: np.ndarray, guess: np.ndarray | None = None,
                tol: float = 1e-10, max_iter: int = 20
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Poses (..., 6) whose extensions are ``extensions`` (..., 6), by Newton's method
        on the analytic Jacobian from ``guess`` (neutral by default).

        Returns (pose, converged (...), iterations used).  Converged means the largest
        leg-length residual is below ``tol`` (m).
        """
        target = np.asarray(extensions, dtype=float) + self._h0
        pose = np.zeros(target.shape) if guess is None else np.array(guess, dtype=float)
        if target.shape == (6,) and pose.shape == (6,) and fast.forward_kernel is not None:
            # one pose: the compiled solver (same iteration, ~20x less overhead)
            pose = np.ascontiguousarray(pose)
            it = fast.forward_kernel(np.ascontiguousarray(target), pose, self._arm,
                                     self._offset, self._base, tol, max_iter,
                                     np.empty((6, 6)), np.empty(6))
            return pose, np.bool_(it >= 0), np.int64(max(it, 0) if it >= 0 else max_iter)
        iters = np.zeros(target.shape[:-1], dtype=int)
        done = np.zeros(target.shape[:-1], dtype=bool)
        for _ in range(max_iter):
            resid = self.lengths(pose) - target
            done = np.max(np.abs(resid), axis=-1) < tol
            if np.all(done):
                break
            step = np.linalg.solve(self.jacobian(pose), resid[..., None])[..., 0]
            pose = np.where(done[..., None], pose, pose - step)
            iters = iters + ~done
        resid = self.lengths(pose) - target
        converged = np.all(np.isfinite(pose), axis=-1) & (np.max(np.abs(resid), axis=-1) < tol)
        return pose, converged, iters
