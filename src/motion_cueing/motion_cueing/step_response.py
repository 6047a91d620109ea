"""``ros2 run motion_cueing step_response``: the washout's response to an acceleration step.

Like the paper's Figure 9: the input step, the desired (scaled) acceleration a, the
reproduced a_out of an ideal platform (one that follows its command exactly, centre of
rotation at the head), and the parts of a_out due to translation and to tilt.  Writes a PNG
and prints the key figures.
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass

import numpy as np

from motion_common.constants import G
from motion_common.frames import specific_force
from motion_common.ros.cli import fail, offline_tool, own_args, plot_path_problem

from .params import TRANSLATION_AXES, WashoutParams, load_params_file
from .washout import run_batch


@dataclass
class StepFigures:
    """Key figures of a step response on one translational axis."""

    desired: float          # steady desired acceleration a (m/s²)
    onset: float            # a_out right after the step (m/s²)
    dip: float              # lowest a_out after the onset (m/s²): the false cue if < 0
    overshoot_pct: float    # largest a_out above a, in % of a
    settling_time: float    # last time |a_out − a| > 5 % of a (s)
    max_excursion: float    # largest |translation| (m)
    max_tilt_deg: float     # largest |tilt| (°)
    max_tilt_rate_deg_s: float  # largest |tilt rate| (°/s)


def simulate(params: WashoutParams, axis: int = 0, amplitude: float = 1.0,
             duration: float = 20.0, dt: float = 0.01) -> dict[str, np.ndarray]:
    """Time series of a step of ``amplitude`` (m/s²) on translational ``axis`` at t = 0."""
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    u = np.zeros((t.size, 6))
    u[:, axis] = amplitude
    out = run_batch(params, t, u)
    a_out = specific_force(out.rpy, out.accel)
    from_tilt = specific_force(out.tilt, np.zeros_like(out.accel))
    from_translation = specific_force(np.zeros_like(out.rpy), out.accel)
    rot = {0: 1, 1: 0}.get(axis)
    tilt = out.tilt[:, rot] if rot is not None else np.zeros_like(t)
    return {'t': t, 'a_in': u[:, axis], 'a': out.desired[:, axis], 'a_out': a_out[:, axis],
            'translation': from_translation[:, axis], 'tilt_part': from_tilt[:, axis],
            'x': out.position[:, axis], 'tilt': tilt}


def figures(series: dict[str, np.ndarray]) -> StepFigures:
    t, a, a_out = series['t'], series['a'], series['a_out']
    target = a[-1]
    err = np.abs(a_out - target) > 0.05 * abs(target)
    settle = float(t[np.nonzero(err)[0][-1]]) if err.any() else 0.0
    tilt_rate = np.gradient(series['tilt'], t)
    return StepFigures(
        desired=float(target), onset=float(a_out[0]), dip=float(a_out.min()),
        overshoot_pct=float(max(0.0, (a_out.max() - target) / target * 100.0)),
        settling_time=settle, max_excursion=float(np.abs(series['x']).max()),
        max_tilt_deg=float(np.degrees(np.abs(series['tilt']).max())),
        max_tilt_rate_deg_s=float(np.degrees(np.abs(tilt_rate).max())))


def plot(series: dict[str, np.ndarray], path: str, title: str) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    t = series['t']
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    ax1.plot(t, series['a_in'], 'k:', label='input a_in')
    ax1.plot(t, series['a'], 'k--', label='desired a (scaled)')
    ax1.plot(t, series['a_out'], 'C0', lw=2, label='reproduced a_out')
    ax1.plot(t, series['translation'], 'C1', label='translation part')
    ax1.plot(t, series['tilt_part'], 'C2', label='tilt part (g sin θ)')
    ax1.set_ylabel('acceleration (m/s²)')
    ax1.set_title(title)
    ax1.legend(loc='lower right')
    ax1.grid(True, alpha=0.3)
    ax2.plot(t, series['x'], 'C1', label='translation (m)')
    ax2.plot(t, np.degrees(series['tilt']) / 10.0, 'C2', label='tilt (°/10)')
    ax2.set_xlabel('time (s)')
    ax2.set_ylabel('platform')
    ax2.legend(loc='upper right')
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


@offline_tool('step_response')
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='step_response', description=__doc__)
    ap.add_argument('--params-file', help='ROS parameter file of the washout node')
    ap.add_argument('--axis', choices=TRANSLATION_AXES, default='x')
    ap.add_argument('--amplitude', type=float, default=1.0, help='step size (m/s²)')
    ap.add_argument('--duration', type=float, default=20.0, help='s')
    ap.add_argument('--dt', type=float, default=0.01, help='sample time (s)')
    ap.add_argument('--out', default='step_response.png', help='PNG to write')
    args = ap.parse_args(own_args(argv))
    try:
        params = load_params_file(args.params_file) if args.params_file else WashoutParams()
    except (OSError, ValueError) as exc:
        return fail('step_response', exc)
    if plot_path_problem(args.out):
        return fail('step_response', plot_path_problem(args.out))
    if not (0.0 < args.dt <= 0.1 and args.duration > args.dt and abs(args.amplitude) < G):
        return fail('step_response', 'need 0 < dt <= 0.1 s, duration > dt and |amplitude| < g')
    series = simulate(params, TRANSLATION_AXES.index(args.axis), args.amplitude,
                      args.duration, args.dt)
    f = figures(series)
    plot(series, args.out, f'Step of {args.amplitude:g} m/s² on {args.axis} '
         '(ideal platform)')
    print(f'step of {args.amplitude:g} m/s^2 on {args.axis}, dt {args.dt:g} s')
    print(f'  desired a (scaled)    {f.desired:8.4f} m/s^2')
    print(f'  onset a_out           {f.onset:8.4f} m/s^2')
    print(f'  lowest a_out (dip)    {f.dip:8.4f} m/s^2')
    print(f'  overshoot             {f.overshoot_pct:8.2f} %')
    print(f'  settling (5 %)        {f.settling_time:8.2f} s')
    print(f'  largest translation   {f.max_excursion:8.4f} m')
    print(f'  largest tilt          {f.max_tilt_deg:8.3f} deg')
    print(f'  largest tilt rate     {f.max_tilt_rate_deg_s:8.3f} deg/s')
    print(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
