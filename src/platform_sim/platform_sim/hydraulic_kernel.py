"""Compiled inner loop of the hydraulic tier: controller + RK4 over whole substeps.

Written as scalar loops so that numba compiles it (a numpy version of the same derivative
ran at a third of real time; this one runs many times faster than real time).  The
physics is documented in hydraulic.py.  Parameters, geometry and scratch arrays travel as
named tuples (numba compiles them as records), so no call depends on an order of indices.
Without numba the same functions run as plain Python (slowly).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

try:
    import numba
except ImportError:  # pragma: no cover
    numba = None



class KernelParams(NamedTuple):
    """The physics and the controller, SI units (see hydraulic.HydraulicParams)."""

    supply: float        # Pa
    tank: float          # Pa
    beta: float          # Pa, bulk modulus
    flow_k: float        # m³/(s·√Pa) per land
    valve_w: float       # rad/s
    valve_z: float       # 1
    area: float          # m²
    dead_volume: float   # m³
    leakage: float       # m³/(s·Pa)
    viscous: float       # N·s/m
    coulomb: float       # N
    coulomb_v: float     # m/s
    stop_k: float        # N/m
    stop_c: float        # N·s/m
    kp: float            # 1/m
    ki: float            # 1/(m·s)
    kd: float            # s/m
    deriv_tau: float     # s
    mass: float          # kg
    g: float             # m/s²
    pf_gain: float       # 1/Pa
    pf_tau: float        # s


class Rig(NamedTuple):
    """Geometry and body: base and top joints (6, 3) (lower / upper frame, m), h0 (6,),
    stroke (6,) m, centre of gravity c_g (3,) in the upper frame, inertia (3,) kg·m²."""

    base: np.ndarray
    top: np.ndarray
    h0: np.ndarray
    stroke: np.ndarray
    cg_b: np.ndarray
    inertia: np.ndarray


class Scratch(NamedTuple):
    """Work arrays of one derivative: R (3, 3), extensions and rates (6,), unit legs and
    arms (6, 3)."""

    r: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    u: np.ndarray
    arm: np.ndarray


N_STATE = 37   # o 3, q 4, v 3, w 3, xv 6, xv_rate 6, pa 6, pb 6


def _quat_matrix(q0, q1, q2, q3, r):
    r[0, 0] = 1 - 2 * (q2 * q2 + q3 * q3)
    r[0, 1] = 2 * (q1 * q2 - q0 * q3)
    r[0, 2] = 2 * (q1 * q3 + q0 * q2)
    r[1, 0] = 2 * (q1 * q2 + q0 * q3)
    r[1, 1] = 1 - 2 * (q1 * q1 + q3 * q3)
    r[1, 2] = 2 * (q2 * q3 - q0 * q1)
    r[2, 0] = 2 * (q1 * q3 - q0 * q2)
    r[2, 1] = 2 * (q2 * q3 + q0 * q1)
    r[2, 2] = 1 - 2 * (q1 * q1 + q2 * q2)


def _ssqrt(x):
    return math.sqrt(x) if x >= 0 else -math.sqrt(-x)


def _legs(y, rig, w):
    """Extensions x, rates xd, unit legs u (6, 3), arms (joint − c_g) (6, 3) into w."""
    base, top, h0, cg_b = rig.base, rig.top, rig.h0, rig.cg_b
    r, x, xd, u, arm = w.r, w.x, w.xd, w.u, w.arm
    qn = math.sqrt(y[3] ** 2 + y[4] ** 2 + y[5] ** 2 + y[6] ** 2)
    _quat_matrix(y[3] / qn, y[4] / qn, y[5] / qn, y[6] / qn, r)
    cgx = y[0] + r[0, 0] * cg_b[0] + r[0, 1] * cg_b[1] + r[0, 2] * cg_b[2]
    cgy = y[1] + r[1, 0] * cg_b[0] + r[1, 1] * cg_b[1] + r[1, 2] * cg_b[2]
    cgz = y[2] + r[2, 0] * cg_b[0] + r[2, 1] * cg_b[1] + r[2, 2] * cg_b[2]
    for i in range(6):
        jx = y[0] + r[0, 0] * top[i, 0] + r[0, 1] * top[i, 1] + r[0, 2] * top[i, 2]
        jy = y[1] + r[1, 0] * top[i, 0] + r[1, 1] * top[i, 1] + r[1, 2] * top[i, 2]
        jz = y[2] + r[2, 0] * top[i, 0] + r[2, 1] * top[i, 1] + r[2, 2] * top[i, 2]
        lx, ly, lz = jx - base[i, 0], jy - base[i, 1], jz - base[i, 2]
        length = math.sqrt(lx * lx + ly * ly + lz * lz)
        u[i, 0], u[i, 1], u[i, 2] = lx / length, ly / length, lz / length
        ax, ay, az = jx - cgx, jy - cgy, jz - cgz
        arm[i, 0], arm[i, 1], arm[i, 2] = ax, ay, az
        # joint velocity = v + ω × arm
        vx = y[7] + y[11] * az - y[12] * ay
        vy = y[8] + y[12] * ax - y[10] * az
        vz = y[9] + y[10] * ay - y[11] * ax
        x[i] = length - h0[i]
        xd[i] = u[i, 0] * vx + u[i, 1] * vy + u[i, 2] * vz


def _deriv(y, ucmd, prm, rig, dy, force, w):
    """dy = f(y) of the whole state under the spool commands ucmd (6,); leg forces into
    force (6,)."""
    supply, tank, beta, k, vw, vz, a = (prm.supply, prm.tank, prm.beta, prm.flow_k,
                                        prm.valve_w, prm.valve_z, prm.area)
    v0, leak_c, visc, coul, coul_v = (prm.dead_volume, prm.leakage, prm.viscous, prm.coulomb,
                                      prm.coulomb_v)
    stop_k, stop_c, mass, g = prm.stop_k, prm.stop_c, prm.mass, prm.g
    stroke, cg_b, inertia = rig.stroke, rig.cg_b, rig.inertia
    r, x, xd, u, arm = w.r, w.x, w.xd, w.u, w.arm
    _legs(y, rig, w)
    fx, fy, fz = 0.0, 0.0, -mass * g
    tx, ty, tz = 0.0, 0.0, 0.0
    for i in range(6):
        xv = min(max(y[13 + i], -1.0), 1.0)
        pa, pb = y[25 + i], y[31 + i]
        if xv >= 0:
            qa = k * xv * _ssqrt(supply - pa)
            qb = -k * xv * _ssqrt(pb - tank)
        else:
            qa = k * xv * _ssqrt(pa - tank)
            qb = -k * xv * _ssqrt(supply - pb)
        leak = leak_c * (pa - pb)
        xi = min(max(x[i], 0.0), stroke[i])
        dy[25 + i] = beta / (v0 + a * xi) * (qa - a * xd[i] - leak)
        dy[31 + i] = beta / (v0 + a * (stroke[i] - xi)) * (qb + a * xd[i] + leak)
        stop = 0.0
        if x[i] < 0.0:
            stop = -stop_k * x[i] - stop_c * min(xd[i], 0.0)
        elif x[i] > stroke[i]:
            stop = -stop_k * (x[i] - stroke[i]) - stop_c * max(xd[i], 0.0)
        f = a * (pa - pb) - visc * xd[i] - coul * math.tanh(xd[i] / coul_v) + stop
        force[i] = f
        fx += f * u[i, 0]
        fy += f * u[i, 1]
        fz += f * u[i, 2]
        tx += arm[i, 1] * f * u[i, 2] - arm[i, 2] * f * u[i, 1]
        ty += arm[i, 2] * f * u[i, 0] - arm[i, 0] * f * u[i, 2]
        tz += arm[i, 0] * f * u[i, 1] - arm[i, 1] * f * u[i, 0]
        dy[13 + i] = y[19 + i]
        dy[19 + i] = vw * vw * (ucmd[i] - y[13 + i]) - 2 * vz * vw * y[19 + i]
    # I_world = R diag(I) Rᵀ; solve I_world ω̇ = τ − ω × (I_world ω) via body frame
    wx, wy, wz = y[10], y[11], y[12]
    # body-frame ω and τ
    bwx = r[0, 0] * wx + r[1, 0] * wy + r[2, 0] * wz
    bwy = r[0, 1] * wx + r[1, 1] * wy + r[2, 1] * wz
    bwz = r[0, 2] * wx + r[1, 2] * wy + r[2, 2] * wz
    btx = r[0, 0] * tx + r[1, 0] * ty + r[2, 0] * tz
    bty = r[0, 1] * tx + r[1, 1] * ty + r[2, 1] * tz
    btz = r[0, 2] * tx + r[1, 2] * ty + r[2, 2] * tz
    ix, iy, iz = inertia[0], inertia[1], inertia[2]
    dbx = (btx - (bwy * iz * bwz - bwz * iy * bwy)) / ix
    dby = (bty - (bwz * ix * bwx - bwx * iz * bwz)) / iy
    dbz = (btz - (bwx * iy * bwy - bwy * ix * bwx)) / iz
    dy[10] = r[0, 0] * dbx + r[0, 1] * dby + r[0, 2] * dbz
    dy[11] = r[1, 0] * dbx + r[1, 1] * dby + r[1, 2] * dbz
    dy[12] = r[2, 0] * dbx + r[2, 1] * dby + r[2, 2] * dbz
    dy[7], dy[8], dy[9] = fx / mass, fy / mass, fz / mass
    # origin velocity = v_cg − ω × (R c_g)
    cx = r[0, 0] * cg_b[0] + r[0, 1] * cg_b[1] + r[0, 2] * cg_b[2]
    cy = r[1, 0] * cg_b[0] + r[1, 1] * cg_b[1] + r[1, 2] * cg_b[2]
    cz = r[2, 0] * cg_b[0] + r[2, 1] * cg_b[1] + r[2, 2] * cg_b[2]
    dy[0] = y[7] - (wy * cz - wz * cy)
    dy[1] = y[8] - (wz * cx - wx * cz)
    dy[2] = y[9] - (wx * cy - wy * cx)
    q0, q1, q2, q3 = y[3], y[4], y[5], y[6]
    dy[3] = 0.5 * (-wx * q1 - wy * q2 - wz * q3)
    dy[4] = 0.5 * (wx * q0 + wy * q3 - wz * q2)
    dy[5] = 0.5 * (-wx * q3 + wy * q0 + wz * q1)
    dy[6] = 0.5 * (wx * q2 - wy * q1 + wz * q0)


def _run(y, ctrl, h_cmd, n, hs, prm, rig, force, accel):
    """n substeps of hs: PID (+ dynamic pressure feedback) then RK4.  ctrl (5, 6):
    integral, filtered derivative, previous error, high-passed load pressure, previous
    load pressure.  accel (6,): the centre of gravity's and the angular acceleration."""
    ns = y.shape[0]
    k1, k2, k3, k4 = np.empty(ns), np.empty(ns), np.empty(ns), np.empty(ns)
    tmp = np.empty(ns)
    w = Scratch(np.empty((3, 3)), np.empty(6), np.empty(6), np.empty((6, 3)), np.empty((6, 3)))
    x = w.x
    ucmd = np.empty(6)
    kp, ki, kd, dtau = prm.kp, prm.ki, prm.kd, prm.deriv_tau
    pf_gain, pf_tau = prm.pf_gain, prm.pf_tau
    alpha = hs / (dtau + hs)
    beta_hp = pf_tau / (pf_tau + hs)
    for _ in range(n):
        _legs(y, rig, w)
        for i in range(6):
            e = h_cmd[i] - x[i]
            ctrl[1, i] = (1 - alpha) * ctrl[1, i] + alpha * (e - ctrl[2, i]) / hs
            ctrl[2, i] = e
            pl = y[25 + i] - y[31 + i]
            # high-pass of the load pressure: y_hp = β (y_hp + Δp_L)
            ctrl[3, i] = beta_hp * (ctrl[3, i] + pl - ctrl[4, i])
            ctrl[4, i] = pl
            raw = kp * e + ki * ctrl[0, i] + kd * ctrl[1, i] - pf_gain * ctrl[3, i]
            ucmd[i] = min(max(raw, -1.0), 1.0)
            if abs(raw) < 1.0 or (raw > 0) != (e > 0):
                ctrl[0, i] += e * hs
        _deriv(y, ucmd, prm, rig, k1, force, w)
        for j in range(ns):
            tmp[j] = y[j] + 0.5 * hs * k1[j]
        _deriv(tmp, ucmd, prm, rig, k2, force, w)
        for j in range(ns):
            tmp[j] = y[j] + 0.5 * hs * k2[j]
        _deriv(tmp, ucmd, prm, rig, k3, force, w)
        for j in range(ns):
            tmp[j] = y[j] + hs * k3[j]
        _deriv(tmp, ucmd, prm, rig, k4, force, w)
        for j in range(ns):
            y[j] += hs / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j])
        qn = math.sqrt(y[3] ** 2 + y[4] ** 2 + y[5] ** 2 + y[6] ** 2)
        for j in range(3, 7):
            y[j] /= qn
        floor = 0.1 * prm.tank
        for i in range(6):
            y[25 + i] = max(y[25 + i], floor)
            y[31 + i] = max(y[31 + i], floor)
    # forces and accelerations at the final state
    _deriv(y, ucmd, prm, rig, k1, force, w)
    for j in range(3):
        accel[j] = k1[7 + j]
        accel[3 + j] = k1[10 + j]


if numba is not None:
    _quat_matrix = numba.njit(cache=True)(_quat_matrix)
    _ssqrt = numba.njit(cache=True)(_ssqrt)
    _legs = numba.njit(cache=True)(_legs)
    _deriv = numba.njit(cache=True)(_deriv)
    run = numba.njit(cache=True)(_run)
else:  # pragma: no cover
    run = _run
