"""Transfer-function models of the vestibular organs, with published parameter sets.

On the ground floor because two packages perceive with them: vestibular_monitor (the
monitor and the tuner's perceived metrics) and motion_cueing (the MPC's perceived cost).

Otoliths (specific force f → perceived f̂), per axis x, y, z:

    f̂/f (s) = K (τ_a s + 1) / ((τ_L s + 1)(τ_S s + 1))

Semicircular canals (angular velocity ω → perceived ω̂), per axis roll, pitch, yaw:

    ω̂/ω (s) = τ_a τ_L s² / ((τ_a s + 1)(τ_L s + 1)(τ_S s + 1))

(τ_L the long and τ_S the short time constant of the cupula/otoconia, τ_a the neural
adaptation.)  The canal model is fed the angular *acceleration* α as ω̂/α = H(s)/s, which is
proper and needs no integration of α.  Gains: the published otolith gain K (0.4) is in
afferent units; here every model is normalised to unit gain in its pass band (K = 1 for
the otoliths, whose DC gain is then 1; the canal form above already has a mid-band gain of
1), so that perceived signals are in physical units and Table 1's thresholds apply to them.

Parameter sets (values as reproduced in the motion-cueing literature):
- ``reid_nahon``: Reid & Nahon (1985), "Flight simulation motion-base drive algorithms:
  Part 1", UTIAS Report 296, Table of vestibular parameters: canals roll τ_L = 6.1 s,
  pitch 5.3 s, yaw 10.2 s, τ_S = 0.1 s, τ_a = 30 s; otoliths τ_a = 13.2 s, τ_L = 5.33 s,
  τ_S = 0.66 s (Young & Meiry 1968).
- ``telban_cardullo``: Telban & Cardullo (2005), NASA CR-2005-213747, "Motion cueing
  algorithm development: human-centered linear and nonlinear approaches": canals
  τ_L = 5.73 s, τ_S = 0.005 s, τ_a = 80 s (the 5.7 s and 80 s also in Merfeld's observer,
  J. Neurophysiol. 102:2232, 2009, Table 4); otoliths τ_a = 10 s, τ_L = 5 s, τ_S = 0.016 s
  (Ormsby 1974).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class OtolithParams:
    tau_a: float   # s, lead (adaptation)
    tau_l: float   # s, long time constant
    tau_s: float   # s, short time constant
    gain: float = 1.0

    def tf(self) -> tuple[np.ndarray, np.ndarray]:
        """(num, den) in descending powers of s."""
        num = self.gain * np.array([self.tau_a, 1.0])
        den = np.polymul([self.tau_l, 1.0], [self.tau_s, 1.0])
        return num, den


@dataclass(frozen=True)
class CanalParams:
    tau_a: float   # s, adaptation
    tau_l: float   # s, long (cupula) time constant
    tau_s: float   # s, short time constant

    def tf_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """ω̂/ω (num, den)."""
        num = np.array([self.tau_a * self.tau_l, 0.0, 0.0])
        den = np.polymul(np.polymul([self.tau_a, 1.0], [self.tau_l, 1.0]), [self.tau_s, 1.0])
        return num, den

    def tf_acceleration(self) -> tuple[np.ndarray, np.ndarray]:
        """ω̂/α = (ω̂/ω)/s (num, den)."""
        num = np.array([self.tau_a * self.tau_l, 0.0])
        _, den = self.tf_velocity()
        return num, den


@dataclass(frozen=True)
class VestibularParams:
    name: str
    citation: str
    otolith: tuple[OtolithParams, OtolithParams, OtolithParams]   # x, y, z
    canal: tuple[CanalParams, CanalParams, CanalParams]           # roll, pitch, yaw


_YM = OtolithParams(tau_a=13.2, tau_l=5.33, tau_s=0.66)
REID_NAHON = VestibularParams(
    'reid_nahon', 'Reid & Nahon 1985, UTIAS Report 296 (otoliths after Young & Meiry 1968)',
    (_YM, _YM, _YM),
    (CanalParams(30.0, 6.1, 0.1), CanalParams(30.0, 5.3, 0.1), CanalParams(30.0, 10.2, 0.1)))

_ORMSBY = OtolithParams(tau_a=10.0, tau_l=5.0, tau_s=0.016)
_TC_CANAL = CanalParams(tau_a=80.0, tau_l=5.73, tau_s=0.005)
TELBAN_CARDULLO = VestibularParams(
    'telban_cardullo', 'Telban & Cardullo 2005, NASA CR-2005-213747',
    (_ORMSBY, _ORMSBY, _ORMSBY), (_TC_CANAL, _TC_CANAL, _TC_CANAL))

PARAMETER_SETS = {p.name: p for p in (REID_NAHON, TELBAN_CARDULLO)}
