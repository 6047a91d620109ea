"""The genes of the genetic algorithm: bounded real washout parameters.

Each gene is a number in [0, 1] mapped onto a parameter's search range, logarithmically
for frequencies and limits (where a factor matters more than a difference), linearly for
gains.  ζ stays 1 (eqs. 2 and 6) and is not a gene.  Optionally the height of the centre of
rotation above the upper frame's origin is a gene (the paper's compromise between fidelity
and range).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from motion_cueing.mpc_params import SPECS as MPC_SPECS
from motion_cueing.mpc_params import MpcParams
from motion_cueing.params import SPEC_BY_NAME, WashoutParams


@dataclass(frozen=True)
class Gene:
    name: str      # ROS parameter name, or 'centre_of_rotation.z'
    low: float
    high: float
    log: bool

    def decode(self, g: np.ndarray) -> np.ndarray:
        g = np.clip(g, 0.0, 1.0)
        if self.log:
            return self.low * (self.high / self.low) ** g
        return self.low + (self.high - self.low) * g

    def encode(self, v: float) -> float:
        v = min(max(v, self.low), self.high)
        if self.log:
            return math.log(v / self.low) / math.log(self.high / self.low)
        return (v - self.low) / (self.high - self.low)


def washout_genes(tune_cor: bool = False) -> tuple[Gene, ...]:
    genes = []
    for ax in ('x', 'y', 'z'):
        genes += [Gene(f'translation.{ax}.a_max', 0.5 if ax == 'z' else 1.0, 6.0, True),
                  Gene(f'translation.{ax}.omega_hp', 0.2, 6.0, True),
                  Gene(f'translation.{ax}.omega_washout', 0.5, 8.0, True),
                  Gene(f'translation.{ax}.onset_gain', 0.2, 1.5, False)]
    genes += [Gene('tilt.x.omega', 0.3, 10.0, True), Gene('tilt.y.omega', 0.3, 10.0, True)]
    if tune_cor:
        genes.append(Gene('centre_of_rotation.z', 0.0, 1.6, False))
    for g in genes:   # every range must lie inside the parameter's valid range
        spec = SPEC_BY_NAME.get(g.name)
        if spec is not None:
            assert spec.low <= g.low < g.high <= spec.high, g.name
    return tuple(genes)


def mpc_genes() -> tuple[Gene, ...]:
    """The MPC's weights (log-mapped: a factor matters), its horizon, its prediction and the
    largest tilt it may use (the tilt that sustains a level must come back at 3 °/s)."""
    genes = [Gene(p.name, max(p.low, p.default / 30.0),
                  min(p.high, p.default * 30.0), True)
             for p in MPC_SPECS if p.name.startswith('weight.') and p.tunable]
    genes += [Gene('horizon', 1.0, 4.0, False), Gene('prediction_decay', 0.2, 3.0, True),
              Gene('prediction_trend', 0.0, 1.5, False),
              Gene('prediction_lead.x', 0.0, 0.2, False),
              Gene('prediction_lead.y', 0.0, 0.2, False),
              Gene('prediction_persistence', 0.0, 2.0, False),
              Gene('prediction_hold_after', 0.0, 3.0, False),
              Gene('tilt.x.max_angle', math.radians(5.0), math.radians(20.0), False),
              Gene('tilt.y.max_angle', math.radians(5.0), math.radians(20.0), False)]
    return tuple(genes)


def decode(genes: tuple[Gene, ...], population: np.ndarray, base: WashoutParams | MpcParams
           ) -> tuple[WashoutParams | list[MpcParams], np.ndarray | None]:
    """(the candidates: a washout batch (N,) or N MPC sets; centre-of-rotation heights
    (N,) or None)."""
    population = np.atleast_2d(population)
    values = {g.name: g.decode(population[:, i]) for i, g in enumerate(genes)}
    cor = values.pop('centre_of_rotation.z', None)
    if isinstance(base, MpcParams):
        return [base.with_values({k: float(v[n]) for k, v in values.items()})
                for n in range(population.shape[0])], cor
    return base.repeat(population.shape[0]).with_values(values), cor


def encode(genes: tuple[Gene, ...], params: WashoutParams | MpcParams,
           cor_z: float | None = None
           ) -> np.ndarray:
    return np.array([g.encode(cor_z if g.name == 'centre_of_rotation.z' else params.get(g.name))
                     for g in genes])
