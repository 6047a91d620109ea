"""The hydraulic reference tier: six servo-valve-controlled cylinders under PID position
control, driving the upper frame and cab as one rigid body.

Per actuator i (extension x, from fully retracted; stroke S):
- servo valve spool (normalised, |x_v| ≤ 1):  ẍ_v + 2ζ_v ω_v ẋ_v + ω_v² x_v = ω_v² u;
- critical-centre four-way valve, orifice flow with the rated-flow constant
  K = Q_rated / √Δp_rated (per land):  x_v ≥ 0: Q_A = K x_v √(p_s − p_A),
  Q_B,in = −K x_v √(p_B − p_t);  x_v < 0: Q_A = K x_v √(p_A − p_t), Q_B,in = −K x_v √(p_s − p_B)
  (√ signed, so a pressure above supply pushes flow back);
- double-acting cylinder (areas A_A, A_B), chamber volumes that follow the piston,
  oil compressibility and internal leakage C_i:
  ṗ_A = β/(V_0 + A_A x) · (Q_A − A_A ẋ − C_i (p_A − p_B)),
  ṗ_B = β/(V_0 + A_B (S − x)) · (Q_B,in + A_B ẋ + C_i (p_A − p_B));
- force on the platform along the leg: F = A_A p_A − A_B p_B − b ẋ − F_c tanh(ẋ/v_c) + F_stop,
  with end stops as stiff spring-dampers beyond 0 and S;
- PID on the extension error with a filtered derivative, output saturation at ±1 and
  anti-windup by conditional integration, sampled at the integrator rate, plus dynamic
  pressure feedback (the high-passed load pressure p_A − p_B subtracted from the spool
  command): a critical-centre valve gives the oil column almost no damping (ζ_h ≈ 0.005
  here from friction alone), so that without it any useful position gain makes the loop
  oscillate (seen: a 1 cm step rang at ±1 cm); the feedback gain sets ζ_h ≈ 0.5 (Merritt
  §6: ζ_h ≈ (K_ce/A)·√(β M / V_t), with K_ce = K_q·k_pf) and, being high-passed, needs no
  position error to carry a static load.
Rigid body (mass m, centre of gravity c_g and inertia I in the upper frame), gravity along
−z, Newton-Euler in the lower frame; the orientation is a unit quaternion.  Integrator:
fixed-step classical Runge-Kutta (RK4) at ``rate`` (default 2 kHz; the fastest poles are
the spool's, 628 rad/s, and the oil column's, about 250 rad/s, so h·λ ≈ 0.3).

Default values are representative of a large hydraulic motion system carrying a truck cab
(moving mass 4 t); they are not the data of a particular machine: supply 210 bar, rated
valve flow 100 l/min at 35 bar per land, 100 Hz valve bandwidth, 100/50 mm double-rod
cylinders, β = 1.2 GPa effective (oil with hoses), formulas after Merritt, *Hydraulic
Control Systems* (1967), ch. 5-6.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hexapod_kinematics.kinematics import Hexapod
from motion_common.constants import G
from motion_common.frames import (matrix_from_quaternion, quaternion_from_rpy, rotation_matrix,
                                  rpy_from_matrix)

from . import hydraulic_kernel


@dataclass(frozen=True)
class HydraulicParams:
    supply_pressure: float = 210e5        # Pa
    tank_pressure: float = 1e5            # Pa
    bulk_modulus: float = 1.2e9           # Pa, effective
    rated_flow: float = 100.0 / 60000.0   # m³/s at the rated drop
    rated_drop: float = 35e5              # Pa per land
    valve_omega: float = 2 * math.pi * 100.0  # rad/s
    valve_zeta: float = 0.7
    bore: float = 0.100                   # m
    rod: float = 0.050                    # m (double rod: equal areas)
    dead_volume: float = 0.5e-3           # m³ per chamber, at the end of travel (+ hoses)
    leakage: float = 2e-12                # m³/(s·Pa)
    viscous: float = 2000.0               # N·s/m
    coulomb: float = 300.0                # N
    coulomb_velocity: float = 0.005       # m/s, smoothing of the Coulomb term
    stop_stiffness: float = 5e7           # N/m
    stop_damping: float = 2e5             # N·s/m
    kp: float = 60.0                      # 1/m (spool command per metre of error)
    ki: float = 20.0                      # 1/(m·s)
    kd: float = 0.0                       # s/m
    derivative_filter: float = 0.002      # s
    mass: float = 4000.0                  # kg, upper frame + cab
    centre_of_gravity: tuple[float, float, float] = (0.0, 0.0, 0.9)   # m, upper frame
    inertia: tuple[float, float, float] = (3500.0, 4000.0, 4500.0)    # kg·m², about c_g
    pressure_feedback: float = 1.8e-7     # 1/Pa (0.018 per bar) of high-passed p_A − p_B
    pressure_feedback_tau: float = 0.5    # s, its high-pass time constant
    rate: float = 2000.0                  # Hz, integrator (and controller) rate

    def kernel_params(self) -> hydraulic_kernel.KernelParams:
        """What the compiled kernel takes, by name."""
        return hydraulic_kernel.KernelParams(
            supply=self.supply_pressure, tank=self.tank_pressure, beta=self.bulk_modulus,
            flow_k=self.flow_constant, valve_w=self.valve_omega, valve_z=self.valve_zeta,
            area=self.area, dead_volume=self.dead_volume, leakage=self.leakage,
            viscous=self.viscous, coulomb=self.coulomb, coulomb_v=self.coulomb_velocity,
            stop_k=self.stop_stiffness, stop_c=self.stop_damping, kp=self.kp, ki=self.ki,
            kd=self.kd, deriv_tau=self.derivative_filter, mass=self.mass, g=G,
            pf_gain=self.pressure_feedback, pf_tau=self.pressure_feedback_tau)

    @property
    def area(self) -> float:
        return math.pi / 4.0 * (self.bore ** 2 - self.rod ** 2)

    @property
    def flow_constant(self) -> float:
        return self.rated_flow / math.sqrt(self.rated_drop)


def _quat_to_matrix(q_wxyz: np.ndarray) -> np.ndarray:
    """R of the body state's quaternion, which is stored scalar first (w, x, y, z)."""
    return matrix_from_quaternion(np.roll(q_wxyz, -1))


@dataclass
class HydraulicState:
    """Rigid body: origin o of the upper frame (lower frame, m), quaternion q (w, x, y, z),
    velocity of the centre of gravity v (m/s), angular velocity ω (rad/s, lower frame);
    per actuator: spool x_v and its rate, chamber pressures (Pa)."""

    o: np.ndarray
    q: np.ndarray
    v: np.ndarray
    w: np.ndarray
    xv: np.ndarray
    xv_rate: np.ndarray
    pa: np.ndarray
    pb: np.ndarray


class HydraulicPlatform:
    """The reference tier; ``step(dt, h_cmd)`` advances by dt with the command held."""

    def __init__(self, hexapod: Hexapod, params: HydraulicParams = HydraulicParams()) -> None:
        self.hexapod = hexapod
        self.p = params
        g = hexapod.geometry
        self._base = g.base_joints
        self._top = g.platform_joints
        self._h0 = g.h0
        self._stroke = g.stroke
        self._cor = g.centre_of_rotation
        self._neutral = np.array([0.0, 0.0, g.neutral_height])
        self._cg = np.array(params.centre_of_gravity)
        self._inertia = np.diag(params.inertia)
        self._h_step = 1.0 / params.rate
        self._prm = params.kernel_params()
        self._rig = hydraulic_kernel.Rig(
            base=np.ascontiguousarray(self._base, dtype=float),
            top=np.ascontiguousarray(self._top, dtype=float),
            h0=np.ascontiguousarray(self._h0, dtype=float),
            stroke=np.ascontiguousarray(self._stroke, dtype=float),
            cg_b=np.ascontiguousarray(self._cg, dtype=float),
            inertia=np.array(params.inertia, dtype=float))
        self.reset()

    # -- kinematics of the rigid body ---------------------------------------------------
    def _joints(self, o: np.ndarray, r: np.ndarray) -> np.ndarray:
        return o + self._top @ r.T

    def legs(self, o, r, v, w):
        """Extensions, their rates and unit leg vectors for the body state."""
        top = self._joints(o, r)
        cg = o + r @ self._cg
        leg = top - self._base
        length = np.linalg.norm(leg, axis=1)
        u = leg / length[:, None]
        vel = v + np.cross(w, top - cg)
        return length - self._h0, np.sum(u * vel, axis=1), u, top, cg

    def pose(self, state: HydraulicState | None = None) -> np.ndarray:
        """The pose relative to neutral (centre of rotation, rpy) of a state."""
        s = self.state if state is None else state
        r = _quat_to_matrix(s.q)
        c_world = s.o + r @ self._cor
        return np.concatenate([c_world - self._neutral - self._cor, rpy_from_matrix(r)])

    def static_forces(self, pose: np.ndarray) -> np.ndarray:
        """Leg forces (N, positive pushing) that hold the body still at ``pose``."""
        o, r = self._body_of_pose(pose)
        _, _, u, top, cg = self.legs(o, r, np.zeros(3), np.zeros(3))
        a = np.vstack([u.T, np.cross(top - cg, u).T])          # wrench per unit force
        wrench = np.array([0, 0, self.p.mass * G, 0, 0, 0])     # must cancel gravity
        return np.linalg.solve(a, wrench)

    def _body_of_pose(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r = rotation_matrix(pose[3:])
        o = self._neutral + pose[:3] + self._cor - r @ self._cor
        return o, r

    # -- state ----------------------------------------------------------------------------
    def reset(self, pose: np.ndarray | None = None) -> None:
        """At rest and in static equilibrium at ``pose`` (neutral by default)."""
        pose = np.zeros(6) if pose is None else np.asarray(pose, dtype=float)
        o, r = self._body_of_pose(pose)
        f = self.static_forces(pose)
        a, ps = self.p.area, self.p.supply_pressure
        mid = 0.5 * (ps + self.p.tank_pressure)
        q_wxyz = np.roll(quaternion_from_rpy(pose[3:]), 1)   # (x, y, z, w) → (w, x, y, z)
        self.state = HydraulicState(o=o, q=q_wxyz, v=np.zeros(3),
                                    w=np.zeros(3), xv=np.zeros(6), xv_rate=np.zeros(6),
                                    pa=mid + f / (2 * a), pb=mid - f / (2 * a))
        h, _, _, _, _ = self.legs(o, r, np.zeros(3), np.zeros(3))
        self._ctrl = np.zeros((5, 6))
        self._ctrl[4] = self.state.pa - self.state.pb      # no pressure step at the start
        # A true equilibrium: the internal leakage from A to B is made up by a small spool
        # opening (with p_A + p_B = p_s + p_t, one opening balances both chambers), which
        # the integrator holds without a position error.
        leak = self.p.leakage * (self.state.pa - self.state.pb)
        xv = leak / (self.p.flow_constant * np.sqrt(ps - self.state.pa))
        self.state.xv = xv
        if self.p.ki > 0:
            self._ctrl[0] = xv / self.p.ki
        self.forces = f.copy()
        self.accel = np.zeros(3)          # of the centre of gravity, lower frame
        self.angular_accel = np.zeros(3)

    def extensions(self) -> tuple[np.ndarray, np.ndarray]:
        """Extensions (m) and their rates (m/s) of the current state."""
        s = self.state
        h, hd, _, _, _ = self.legs(s.o, _quat_to_matrix(s.q), s.v, s.w)
        return h, hd

    def step(self, dt: float, h_cmd: np.ndarray) -> None:
        """Advance by dt (s), in whole integrator steps, with the command held."""
        h_cmd = np.clip(np.asarray(h_cmd, dtype=float), 0.0, self._stroke)
        n = max(1, int(round(dt / self._h_step)))
        s = self.state
        y = np.concatenate([s.o, s.q, s.v, s.w, s.xv, s.xv_rate, s.pa, s.pb])
        force = np.empty(6)
        acc = np.empty(6)
        hydraulic_kernel.run(y, self._ctrl, h_cmd, n, self._h_step, self._prm, self._rig,
                             force, acc)
        s.o, s.q, s.v, s.w = y[0:3], y[3:7], y[7:10], y[10:13]
        s.xv, s.xv_rate, s.pa, s.pb = y[13:19], y[19:25], y[25:31], y[31:37]
        self.forces, self.accel, self.angular_accel = force, acc[:3], acc[3:]
