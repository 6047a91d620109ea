"""What the tuner's tools write: per-bag reports, tables, CSV, plots, and the atomic output
folder they go into.  No argument parsing here (cli.py) and no ROS."""
from __future__ import annotations

import csv
import json
import os
import shutil
import tempfile
from collections.abc import Iterable
from dataclasses import asdict
from pathlib import Path

import numpy as np

from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.mpc_params import MpcParams
from motion_cueing.params import WashoutParams, write_params_file
from vestibular_monitor.metrics import fidelity
from vestibular_monitor.perception import perceive_series

from .chain import Weights, candidates, evaluate_batch
from .driver import MAX_DELAY, axis_fitness, counted, driver_view, rotation_felt
from .errors import UsageError
from .forecast_error import ForecastError, FromSpeed
from .ga import GaSettings
from .phases import Phase, describe, phases
from .problem import Scenario

AXES = ('x', 'y', 'z')
POSE_AXES = ('x', 'y', 'z', 'roll', 'pitch', 'yaw')


def output_folder(out: str | Path) -> Path:
    """``out`` made if need be; a file of that name is a clear refusal, not errno 17."""
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise UsageError(f'{path} is a file, not a folder: give --out a folder')
    path.mkdir(parents=True, exist_ok=True)
    return path


class Output:
    """Files go to a hidden folder inside ``out`` first and move into place only when the
    ``with`` block completes; on an error they are discarded, so a failed run leaves
    nothing that looks like a result (and nothing a user made is touched)."""

    def __init__(self, out: str, replaces: Iterable[Path] = ()) -> None:
        self.out = output_folder(out)
        self.tmp = Path(tempfile.mkdtemp(prefix='.partial-', dir=self.out))
        self.written: list[Path] = []
        self.replaces = list(replaces)   # an earlier result's files: gone once this is in

    def path(self, name: str) -> Path:
        return self.tmp / name

    def write_json(self, name: str, data: dict) -> None:
        with open(self.path(name), 'w', encoding='utf-8') as f:
            json.dump(data, f, indent=2)

    def __enter__(self) -> 'Output':
        return self

    def __exit__(self, kind, exc, tb) -> None:
        if kind is not None:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return
        for p in sorted(self.tmp.iterdir()):
            os.replace(p, self.out / p.name)
            self.written.append(self.out / p.name)
        self.tmp.rmdir()
        for p in set(self.replaces) - set(self.written):
            p.unlink(missing_ok=True)


def earlier_evaluation(out: str, force: bool) -> list[Path]:
    """An evaluation already in ``out`` is a user's result, not a scratch file: refused
    unless ``force`` (as make_bags and ``variants --rows`` refuse what exists); with it,
    the earlier evaluation's own files (its metrics.json names its bags), to go once the
    new one is in place, so that the folder never mixes two evaluations' plots."""
    metrics = Path(out) / 'metrics.json'
    if not metrics.exists():
        return []
    if not force:
        raise UsageError(f'{metrics} exists (an earlier evaluation): choose another --out, '
                         'or pass --force to replace it')
    try:
        bags = list(json.loads(metrics.read_text(encoding='utf-8'))['bags'])
    except (OSError, ValueError, KeyError, TypeError):
        bags = []                   # unreadable: only the files every evaluation writes
    return [metrics, Path(out) / 'timeseries.csv',
            *(Path(out) / f'{name}.png' for name in bags
              if isinstance(name, str) and Path(name).name == name)]   # not a path


def scenario_report(params: WashoutParams | MpcParams, sc: Scenario, hx: Hexapod, tier: str,
                    weights: Weights, reference: WashoutParams | MpcParams | None = None,
                    future: bool = False,
                    forecast_error: ForecastError | FromSpeed | None = None
                    ) -> tuple[dict, dict]:
    r = evaluate_batch(candidates(params), sc.t, sc.u, hx, tier, weights,
                       keep_series=True, reference=reference, future=future,
                       forecast_error=sc.forecast if forecast_error is None else forecast_error)
    s = {k: (v[0] if isinstance(v, np.ndarray) and v.ndim >= 2 and k != 'a_in' else v)
         for k, v in r.series.items()}
    dt = float(sc.t[1] - sc.t[0])
    pa_v, _ = perceive_series(sc.t, s['a'], np.zeros_like(s['a']))
    pa_p, _ = perceive_series(sc.t, s['a_out'], np.zeros_like(s['a_out']))
    vehicle = s['a_in'] if sc.clean is None else sc.clean     # without an input's noise
    s['vehicle'] = vehicle
    axes = {}
    for i, ax in enumerate(AXES):
        raw = fidelity(s['a'][:, i], s['a_out'][:, i], dt, max_delay=MAX_DELAY)
        per = fidelity(pa_v[:, i], pa_p[:, i], dt, max_delay=MAX_DELAY)
        axes[ax] = {'rms_error': raw.rms_error, 'correlation': raw.correlation,
                    'delay': raw.delay, 'perceived_rms_error': per.rms_error,
                    'perceived_correlation': per.correlation, 'perceived_delay': per.delay,
                    **driver_view(vehicle[:, i], s['a_out'][:, i], dt,
                                  None if sc.clean_std is None else sc.clean_std[:, i])}
    pose = s['pose']
    report = {'J': float(r.j[0]), 'J_a': float(r.j_a[0]), 'J_jerk': float(r.j_jerk[0]),
              'J_driver': sum(axis_fitness(a) for a in counted(axes).values()),
              'J_ear': float(r.j_ear[0]), 'feasible': bool(r.violation[0] == 0.0),
              'violation': float(r.violation[0]),
              'largest_extension': float(r.max_extension[0]),
              'smallest_extension': float(r.min_extension[0]),
              'stroke': float(hx.geometry.stroke.min()),
              'largest_excursion': {name: float(np.abs(pose[:, i]).max())
                                    for i, name in enumerate(POSE_AXES)},
              'rotation_felt': rotation_felt(sc.t, s['a_in'][:, 3:6], s['omega_head']),
              'axes': axes, 'duration': float(sc.t[-1]), 'dt': dt}
    if sc.velocity_noise is not None:
        report['velocity_noise'] = sc.velocity_noise
    if sc.angular_noise is not None:
        report['angular_velocity_noise'] = sc.angular_noise
    return report, s


def axis_phases(report: dict, s: dict, ax: str) -> list[Phase]:
    """One axis of a scenario_report (its series ``s``) event by event: the vehicle's
    acceleration (without an input's noise) against the felt cue, unscaled, as the criteria
    compare them."""
    i = AXES.index(ax)
    return phases(s.get('vehicle', s['a_in'])[:, i], s['a_out'][:, i], report['dt'])


def add_phases(report: dict, s: dict) -> list[str]:
    """Each counted axis of a scenario_report event by event (phases.py), into its
    ``axes`` entry as ``phases`` (a dict per phase) and as a line each to print."""
    lines = []
    for ax, a in counted(report['axes']).items():
        found = axis_phases(report, s, ax)
        a['phases'] = [asdict(p) for p in found]
        lines.append(describe(ax, found))
    return lines


def write_timeseries(path: Path, rows: list[tuple[str, dict]]) -> None:
    cols = (['bag', 't'] + [f'a_in_{a}' for a in AXES] + [f'a_{a}' for a in AXES]
            + [f'a_out_{a}' for a in AXES] + ['x', 'y', 'z', 'roll', 'pitch', 'yaw']
            + [f'h_{i}' for i in range(1, 7)])
    with open(path, 'w', newline='', encoding='utf-8') as f:
        w = csv.writer(f)
        w.writerow(cols)
        for name, s in rows:
            data = np.column_stack([s['t'], s['a_in'][:, :3], s['a'], s['a_out'], s['pose'],
                                    s['h']])
            for row in data:
                w.writerow([name] + [f'{v:.9g}' for v in row])


def plot_series(path: Path, name: str, s: dict, title_extra: str = '') -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    apart = s.get('vehicle') is not None and s['vehicle'] is not s['a_in']
    for i, ax in enumerate(AXES):
        axs[i].plot(s['t'], s['a_in'][:, i], 'k:', lw=1, label='a_in')
        if apart:       # the input carries noise: what the criteria judge the cue against
            axs[i].plot(s['t'], s['vehicle'][:, i], 'C3', lw=1, label='vehicle')
        axs[i].plot(s['t'], s['a'][:, i], 'k--', lw=1, label='a (scaled)')
        axs[i].plot(s['t'], s['a_out'][:, i], 'C0', lw=1.5, label='a_out')
        axs[i].set_ylabel(f'{ax} (m/s²)')
        axs[i].grid(True, alpha=0.3)
    axs[0].legend(loc='upper right')
    axs[0].set_title(f'{name} {title_extra}')
    axs[3].plot(s['t'], s['h'])
    axs[3].set_ylabel('extension h (m)')
    axs[3].set_xlabel('time (s)')
    axs[3].grid(True, alpha=0.3)
    # fixed margins rather than tight_layout, which measured every label again: a fifth of
    # each plot's time, and an evaluation of the eight bags draws eight
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.05, top=0.97, hspace=0.08)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def tune_report(default: WashoutParams, tuned: WashoutParams, geometry, tuned_geometry,
                 scenarios, validation, tier, weights) -> dict:
    hx, hx_t = Hexapod(geometry), Hexapod(tuned_geometry)
    bags = {}
    for sc, is_val in [(s, False) for s in scenarios] + [(s, True) for s in validation]:
        # both scored against the same target: the starting parameters' scaling
        d, _ = scenario_report(default, sc, hx, tier, weights, reference=default)
        t, _ = scenario_report(tuned, sc, hx_t, tier, weights, reference=default)
        bags[sc.name] = {'validation': is_val, 'default': d, 'tuned': t}
    tuned_on = [b for b in bags.values() if not b['validation']]
    return {'default_J': sum(b['default']['J'] for b in tuned_on),
            'tuned_J': sum(b['tuned']['J'] for b in tuned_on),
            'default_J_driver': sum(b['default']['J_driver'] for b in tuned_on),
            'tuned_J_driver': sum(b['tuned']['J_driver'] for b in tuned_on),
            'fitness': weights.fitness,
            'algorithm': 'mpc' if isinstance(default, MpcParams) else 'classical',
            'default_params': default.as_dict(), 'tuned_params': tuned.as_dict(),
            'platform': tier, 'bags': bags}


def write_report_md(path: Path, report: dict) -> None:
    what = 'MPC' if report.get('algorithm') == 'mpc' else 'washout'
    lines = [f'# Tuned against the starting {what} parameters', '',
             f'Platform tier: {report["platform"]}; {report["evaluations"]} evaluations '
             f'({report.get("repeats", 0)} repeated genes kept their score) in '
             f'{report["seconds"]:.1f} s.', '',
             f'Fitness minimised: {report.get("fitness", "paper")} (J: eqs. 8-10; J_driver: '
             'driver.py).', '',
             '| bag | role | J default | J tuned | J_driver default | J_driver tuned '
             '| feasible (tuned) | largest extension tuned (m) | corr x default | corr x tuned |',
             '|---|---|---|---|---|---|---|---|---|---|']
    for name, b in report['bags'].items():
        d, t = b['default'], b['tuned']
        lines.append(f'| {name} | {"validation" if b["validation"] else "tuned on"} | '
                     f'{d["J"]:.4g} | {t["J"]:.4g} | {d["J_driver"]:.4g} | '
                     f'{t["J_driver"]:.4g} | {t["feasible"]} | '
                     f'{t["largest_extension"]:.3f} | {d["axes"]["x"]["correlation"]:.3f} | '
                     f'{t["axes"]["x"]["correlation"]:.3f} |')
    lines += ['', '| parameter | default | tuned |', '|---|---|---|']
    for k, v in report['tuned_params'].items():
        dv = report['default_params'][k]
        if abs(v - dv) > 1e-12:
            lines.append(f'| {k} | {dv:.4g} | {v:.4g} |')
    path.write_text('\n'.join(lines) + '\n', encoding='utf-8')


def plot_convergence(path: Path, logs) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    g = [l.generation for l in logs]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(g, [l.best_j for l in logs], 'C0o-', ms=3, label='best J')
    ax.plot(g, [l.mean_j for l in logs], 'C1.-', ms=3, label='mean J (feasible)')
    ax.set_xlabel('generation')
    ax.set_ylabel('fitness J')
    ax.set_yscale('log')
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title('Genetic algorithm convergence (cf. the paper\'s Figure 7)')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def live_bag_report(run, offline: dict) -> dict:
    """The report of one bag evaluated through the graph (a live.LiveRun), beside the
    offline chain's report of the same bag and parameters."""
    axes = {}
    for i, ax in enumerate(AXES):
        f = fidelity(run.a[:, i], run.a_out[:, i], offline['dt'])
        axes[ax] = {'rms_error': f.rms_error, 'correlation': f.correlation,
                    'delay': f.delay}
    s = run.scores
    return {'J': float(s.j), 'J_a': float(s.j_a), 'J_jerk': float(s.j_jerk),
            'J_ear': float(s.j_ear), 'axes': axes, 'samples': run.samples,
            'samples_per_second': run.samples_per_second,
            'pose_cmd_max_difference_to_offline': run.pose_cmd_max_difference_to_offline,
            'fallbacks': run.fallbacks,
            'offline': {k: offline[k] for k in ('J', 'J_a', 'J_jerk', 'J_ear', 'axes')},
            'J_relative_difference_to_offline':
                abs(float(s.j) - offline['J']) / max(offline['J'], 1e-12)}


def live_line(name: str, r: dict, tier: str) -> str:
    """One bag of ``evaluate --live`` (a live_bag_report) as the line it prints."""
    line = (f'{name} (live): J = {r["J"]:.4g} (offline {tier} tier: {r["offline"]["J"]:.4g}, '
            f'difference {100 * r["J_relative_difference_to_offline"]:.2f} %), '
            f'{r["samples"]} samples at {r["samples_per_second"]:.0f}/s, pose command '
            f'differs from offline by {r["pose_cmd_max_difference_to_offline"]:.1e}')
    if r.get('fallbacks'):
        line += (f'; {r["fallbacks"]} solves failed or over step_budget (the previous '
                 'plan went on for 0.1 s, then the return to neutral, so the pose commands '
                 'differ from offline)')
    return line


def write_tuned(folder: str, tuned: WashoutParams, report: dict, logs,
                 settings: GaSettings, config: dict, cor) -> list[Path]:
    """tuned.yaml (loads into the washout or mpc_cueing node as it is), report.json and
    .md, the convergence plot and (classical) the step response."""
    mpc = isinstance(tuned, MpcParams)
    header = (f'{"MPC" if mpc else "Washout"} parameters tuned by washout_tuner on '
              f'{", ".join(config["bags"])}\n'
              f'({config["tier"]} platform, population {settings.population}, '
              f'{settings.generations} generations, seed {settings.seed}):\n'
              f'J = {report["tuned_J"]:.5g} against {report["default_J"]:.5g} for the '
              'starting parameters.')
    if cor is not None:
        header += f'\nTuned with the centre of rotation at z = {cor[0]:.3f} m.'
    from motion_cueing.step_response import plot as plot_step
    from motion_cueing.step_response import simulate
    out = Output(folder)
    with out:
        write_params_file(str(out.path('tuned.yaml')), tuned, header=header,
                          node_name='mpc_cueing' if mpc else 'washout')
        out.write_json('report.json', report)
        write_report_md(out.path('report.md'), report)
        plot_convergence(out.path('convergence.png'), logs)
        if not mpc:
            plot_step(simulate(tuned), str(out.path('step_response.png')),
                      'Step of 1 m/s² on x, tuned washout (ideal platform)')
    return out.written
