"""How close to the strokes the return to neutral takes the platform when the input is
lost: the supervisor (as the cueing nodes run it) is fed a bag up to a cut, then ticks
with no input for 15 s; per bag the worst extension beyond the strokes' margin of the pose
commands (before the limiter, which would clip them: a hard stop), over cuts every
``--cut-every`` s.  With the workspace (the default) the return brakes within it
(neutral_return.py); ``--no-workspace`` shows the return at its limits alone.

    ros2 run washout_tuner return_margin [--algorithm classical|mpc] [--no-workspace]
        [--bag DIR ...] [--geometry FILE] [--cut-every S]
"""
from __future__ import annotations

import argparse
import copy
import math
import sys
from pathlib import Path

import numpy as np

from hexapod_kinematics.geometry import HexapodGeometry, truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.ros.cli import fail, offline_tool
from motion_cueing import mpc_params
from motion_cueing.mpc import MpcCueing
from motion_cueing.params import WashoutParams
from motion_cueing.supervisor import CueingSupervisor, SupervisorSettings

from .bags import read_scenario
from .errors import ToolError

RETURN_SECONDS = 15.0
TICK = 0.01          # s, the nodes' neutral_rate of 100 Hz
BAGS = Path('bags')   # the shipped ones, from the repository's root (as preset_search)


def _pose(cmd) -> np.ndarray:
    return np.concatenate([cmd.position, cmd.rpy])


def _return_poses(sup: CueingSupervisor, wall: float) -> tuple[np.ndarray, float, float]:
    """(poses of the return, its largest brake factor, s braked beyond the limits)."""
    poses, factors = [], []
    for k in range(int(RETURN_SECONDS / TICK)):
        cmd = sup.on_tick(wall + (k + 1) * TICK)
        if cmd is not None:
            poses.append(_pose(cmd))
        if sup.return_brake_factor is not None:
            factors.append(sup.return_brake_factor)
    factors = np.array(factors or [1.0])
    return np.array(poses), float(factors.max()), float(TICK * np.sum(factors > 1.0))


def worst_return(hexapod: Hexapod, t: np.ndarray, u: np.ndarray, algorithm: str,
                 workspace: bool, cut_every: float) -> tuple[float, float, float, float]:
    """(m beyond the margin at worst (< 0: inside), its cut (s), the largest brake factor,
    the longest time braked beyond the limits (s)) over the cuts."""
    cueing = MpcCueing(mpc_params.MpcParams.defaults(), hexapod) if algorithm == 'mpc' \
        else None
    sup = CueingSupervisor(WashoutParams(), SupervisorSettings(), cueing=cueing,
                           feasible=hexapod.feasible if workspace else None)
    cuts = iter(np.arange(cut_every, t[-1], cut_every))
    cut = next(cuts, None)
    worst, factor, longest = (-np.inf, 0.0), 1.0, 0.0
    for k in range(t.size):
        sup.on_input(int(round(t[k] * 1e9)), u[k], float(t[k]))
        if cut is None or t[k] < cut:
            continue
        # a shallow copy: the return only assigns the supervisor's attributes (it never
        # steps the cueing), so the run goes on from the original untouched
        poses, f, braked = _return_poses(copy.copy(sup), float(t[k]))
        h = hexapod.extensions(poses)
        beyond = float(np.max(np.maximum(hexapod.low - h, h - hexapod.high)))
        worst = max(worst, (beyond, cut))
        factor, longest = max(factor, f), max(longest, braked)
        cut = next(cuts, None)
    return worst[0], worst[1], factor, longest


@offline_tool('return_margin')
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='return_margin', description=__doc__.split('\n\n')[0])
    ap.add_argument('--algorithm', choices=('classical', 'mpc'), default='classical',
                    help='the cueing the supervisor runs, with its default parameters')
    ap.add_argument('--no-workspace', action='store_true',
                    help='the return at its limits alone, as before it knew the workspace')
    ap.add_argument('--cut-every', type=float, default=0.25, help='s between cuts')
    ap.add_argument('--bag', action='append', type=Path,
                    help='a bag directory (repeatable; default: every bag in ./bags)')
    ap.add_argument('--geometry', help='hexapod geometry YAML (default: the truck-cab one)')
    a = ap.parse_args(argv)
    if not (math.isfinite(a.cut_every) and a.cut_every > 0.0):
        return fail('return_margin', ValueError(f'--cut-every must be > 0 s, got '
                                                f'{a.cut_every}'))
    try:
        hexapod = Hexapod(HexapodGeometry.from_yaml(a.geometry) if a.geometry
                          else truck_cab_hexapod())
        if not a.bag and not BAGS.is_dir():
            raise ToolError('no bags/ here: give --bag DIR, or run from the repository')
        bags = a.bag or sorted(p for p in BAGS.iterdir() if (p / 'metadata.yaml').is_file())
        series = [(bag, read_scenario(bag)) for bag in bags]   # a bad bag says so here
    except (OSError, ValueError, KeyError, ToolError) as exc:
        return fail('return_margin', exc)
    for bag, (t, u, _) in series:
        beyond, cut, factor, braked = worst_return(hexapod, t, u, a.algorithm,
                                                   not a.no_workspace, a.cut_every)
        if not np.isfinite(beyond):
            print(f'{bag.name}: shorter than one cut ({a.cut_every} s)', flush=True)
            continue
        where = 'beyond' if beyond > 0.0 else 'inside'
        print(f'{bag.name}: return at worst {1000 * abs(beyond):.2f} mm {where} the '
              f'strokes\' margin (cut at {cut:.2f} s), braked up to {factor:g}× the limits '
              f'for up to {braked:.2f} s', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
