"""Command-line tools: ``ik``, ``fk`` and ``workspace`` (``ros2 run hexapod_kinematics …``).

Angles are in rad (SI) unless ``--deg`` is given; lengths in m.
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from motion_common.ros.cli import fail, offline_tool, own_args, plot_path_problem

from .geometry import HexapodGeometry, truck_cab_hexapod
from .kinematics import Hexapod

AXES = ('x', 'y', 'z', 'roll', 'pitch', 'yaw')


class _Refused(Exception):
    """Bad input to a tool: one line on stderr, exit 2."""


def _parse(prog: str, doc: str, argv: list[str] | None, add=None
           ) -> tuple[argparse.Namespace, Hexapod]:
    """The tool's arguments (with --geometry) and the hexapod they name."""
    ap = argparse.ArgumentParser(prog=prog, description=doc)
    ap.add_argument('--geometry', help='hexapod geometry YAML (default: the truck-cab hexapod)')
    if add is not None:
        add(ap)
    args = ap.parse_args(own_args(argv))
    try:
        geometry = HexapodGeometry.from_yaml(args.geometry) if args.geometry \
            else truck_cab_hexapod()
    except (OSError, ValueError) as exc:
        raise _Refused(exc) from exc
    return args, Hexapod(geometry)


def _tool(prog: str, body, argv: list[str] | None) -> int:
    try:
        return body(argv)
    except _Refused as exc:
        return fail(prog, exc)


@offline_tool('ik')
def ik_main(argv: list[str] | None = None) -> int:
    return _tool('ik', _ik, argv)


def _ik(argv: list[str] | None) -> int:
    def add(ap: argparse.ArgumentParser) -> None:
        ap.add_argument('pose', nargs=6, type=float, metavar='Q',
                        help='the pose relative to neutral: x y z (m) roll pitch yaw (rad; '
                             'deg with --deg)')
        ap.add_argument('--deg', action='store_true', help='angles in degrees')
        ap.add_argument('--lengths', action='store_true',
                        help='also print joint-to-joint leg lengths L = h + h0')
    args, hx = _parse('ik', 'Actuator extensions h1..h6 (m) of a pose relative to neutral.',
                      argv, add)
    pose = np.array(args.pose)
    if args.deg:
        pose[3:] = np.radians(pose[3:])
    if not np.all(np.isfinite(pose)):
        raise _Refused('the pose must be finite')
    h = hx.extensions(pose)
    print(' '.join(f'{v:.6f}' for v in h))
    if args.lengths:
        print(' '.join(f'{v:.6f}' for v in hx.lengths(pose)))
    if not hx.feasible(pose):
        g = hx.geometry
        print(f'warning: outside the workspace (stroke {g.stroke_margin:g}..'
              f'{g.stroke.min() - g.stroke_margin:g} m or joint angle limits)', file=sys.stderr)
        return 1
    return 0


@offline_tool('fk')
def fk_main(argv: list[str] | None = None) -> int:
    return _tool('fk', _fk, argv)


def _fk(argv: list[str] | None) -> int:
    def add(ap: argparse.ArgumentParser) -> None:
        ap.add_argument('h', nargs=6, type=float, metavar='H',
                        help='extension of actuator 1..6 from fully retracted (m)')
        ap.add_argument('--deg', action='store_true', help='print angles in degrees')
    args, hx = _parse('fk', 'Pose relative to neutral (x y z m, roll pitch yaw) of six '
                      'actuator extensions (m), by Newton iteration from neutral.', argv, add)
    h = np.array(args.h)
    if not np.all(np.isfinite(h)):
        raise _Refused('extensions must be finite')
    stroke = hx.geometry.stroke
    if np.any(h < 0.0) or np.any(h > stroke):
        raise _Refused(f'extensions must lie within the stroke, 0 .. {stroke.min():g} m')
    pose, ok, iters = hx.forward(h)
    if not ok:
        raise _Refused('no pose found for these extensions (Newton did not converge: '
                       'they may not be reachable)')
    out = pose.copy()
    if args.deg:
        out[3:] = np.degrees(out[3:])
    print(' '.join(f'{v:.9f}' for v in out))
    print(f'# {int(iters)} Newton iterations', file=sys.stderr)
    return 0


def axis_ranges(hx: Hexapod) -> np.ndarray:
    """(6, 2): the reachable range of each axis alone (m, rad)."""
    out = np.zeros((6, 2))
    for i in range(6):
        for j, sign in enumerate((-1.0, 1.0)):
            p = np.zeros(6)
            p[i] = sign * (3.0 if i < 3 else math.pi / 2)
            lim, _ = hx.limit(p)
            out[i, j] = lim[i]
    return out


def combined_fraction(hx: Hexapod, ranges: np.ndarray, n: int = 2000, seed: int = 0
                      ) -> np.ndarray:
    """For n random directions in 6-D (each axis scaled by its range alone), the fraction
    of that scaled direction that is reachable: 1 = every axis at its own limit at once."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 6))
    d /= np.abs(d).max(axis=1, keepdims=True)          # ∞-norm 1: one axis at its limit
    span = np.where(d > 0, ranges[:, 1], -ranges[:, 0])
    _, scale = hx.limit(d * span)
    return scale


def slice_boundary(hx: Hexapod, i: int, j: int, n: int = 180) -> np.ndarray:
    """Boundary of the workspace in the plane of axes i, j (others at neutral), (n, 2)."""
    ang = np.linspace(0, 2 * math.pi, n, endpoint=False)
    p = np.zeros((n, 6))
    p[:, i] = np.cos(ang) * (3.0 if i < 3 else math.pi / 2)
    p[:, j] = np.sin(ang) * (3.0 if j < 3 else math.pi / 2)
    lim, _ = hx.limit(p)
    return lim[:, [i, j]]


@offline_tool('workspace')
def workspace_main(argv: list[str] | None = None) -> int:
    return _tool('workspace', _workspace, argv)


def _workspace(argv: list[str] | None) -> int:
    def add(ap: argparse.ArgumentParser) -> None:
        ap.add_argument('--out', default='workspace.png', help='PNG to write')
        ap.add_argument('--samples', type=int, default=2000,
                        help='random combined directions (at least 1)')
    args, hx = _parse('workspace', 'Reachable workspace: range of each axis alone and '
                      'combined, and a plot.', argv, add)
    if args.samples < 1:
        raise _Refused(f'--samples must be at least 1, got {args.samples}')
    if plot_path_problem(args.out):
        raise _Refused(plot_path_problem(args.out))
    ranges = axis_ranges(hx)
    print('range of each axis alone (others at neutral):')
    for i, name in enumerate(AXES):
        lo, hi = ranges[i]
        if i < 3:
            print(f'  {name:5s} {lo:+.3f} .. {hi:+.3f} m')
        else:
            print(f'  {name:5s} {math.degrees(lo):+.2f} .. {math.degrees(hi):+.2f} deg')
    frac = combined_fraction(hx, ranges, args.samples)
    print(f'combined ({args.samples} random directions, each axis scaled to its own range): '
          f'reachable fraction min {frac.min():.3f}, 5 % {np.percentile(frac, 5):.3f}, '
          f'median {np.median(frac):.3f}')
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.5))
    for ax, (i, j) in zip(axes, ((0, 4), (1, 3), (2, 5))):
        b = slice_boundary(hx, i, j)
        sx = 1.0 if i < 3 else 180 / math.pi
        sy = 1.0 if j < 3 else 180 / math.pi
        ax.fill(b[:, 0] * sx, b[:, 1] * sy, alpha=0.3)
        ax.plot(b[:, 0] * sx, b[:, 1] * sy)
        ax.set_xlabel(f'{AXES[i]} ({"m" if i < 3 else "deg"})')
        ax.set_ylabel(f'{AXES[j]} ({"m" if j < 3 else "deg"})')
        ax.grid(True, alpha=0.3)
        ax.set_title(f'{AXES[i]}-{AXES[j]} slice')
    c = hx.geometry.centre_of_rotation
    fig.suptitle(f'Reachable workspace (centre of rotation at {c.round(3).tolist()} m in '
                 'the upper frame)')
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    plt.close(fig)
    print(f'wrote {args.out}')
    return 0
