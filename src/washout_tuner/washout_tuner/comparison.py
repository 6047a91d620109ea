"""``python -m washout_tuner.comparison OUT LABEL=EVALUATION_DIR ...``: what the driver
feels with each cueing, side by side, from ``evaluate`` outputs.

Writes OUT/comparison.md (a table per bag: J, and per axis whose vehicle acceleration
exceeds 0.5 m/s² the RMS error, correlation and delay against the vehicle's acceleration,
the share of false cues (felt opposite to the vehicle above 0.1 m/s²) and of spurious
ones (felt while the vehicle's is below it), the largest
excursions, the share of the time a rotation is felt that the vehicle's is not (roll,
pitch, yaw through the canals: driver.rotation_felt; reported, not a criterion),
feasibility) and OUT/compare_<bag>.png (the vehicle's acceleration and every
run's reproduced one, x and y).  The criteria of a cue a driver takes for the vehicle's
(correlation ≥ 0.8, |delay| ≤ 0.15 s, false cues ≤ 2 %) are marked ✓ or ✗, an RMS error
below the tuned classical filter's (the run labelled classical_tuned) with ↓, and a last
table counts, per run, the axes that meet the criteria and those that also have the lower
RMS error.
"""
from __future__ import annotations

import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from motion_common.constants import TRANSLATIONAL_ACCELERATION_THRESHOLD
from motion_common.ros.cli import fail

from .driver import PEAK, counted, meets


BASELINE = 'classical_tuned'   # the run whose RMS error every other run is measured against


def spurious(axis: dict) -> str:
    """' / 3.3 %': the share of the time felt while the vehicle's acceleration is below the
    threshold (evaluations older than the measure have none: '')."""
    v = axis.get('spurious_cues')
    return '' if v is None else f' / {100 * v:.1f} %'


def rotation(report: dict) -> str:
    """'1.2/0.0/3.4': the shares (%) of roll, pitch and yaw felt that the vehicle's is not
    (evaluations older than the measure have none: '-')."""
    r = report.get('rotation_felt')
    return '-' if r is None else '/'.join(f'{100 * r[k]:.1f}' for k in ('roll', 'pitch', 'yaw'))


def table(runs: dict[str, dict]) -> str:
    """Markdown: a row per bag and run (↓: RMS error below the baseline run's on that axis),
    then per run how many axes meet the criteria, and meet them with a lower RMS error
    than the baseline (the issue's must-show)."""
    head = ('| bag | cueing | J | axis: RMS error (m/s²), corr, delay (s), false cues '
            '(/ felt while the vehicle\'s is not) | '
            'largest x, y (m), roll, pitch (°) | rotation felt, roll/pitch/yaw (%) | '
            'feasible |')
    rows = [head, '|---|---|---|---|---|---|---|']
    bags = next(iter(runs.values()))['bags']
    base = runs.get(BASELINE)
    tally = {label: [0, 0, 0] for label in runs}     # axes, meeting, meeting and lower RMS
    for bag in bags:
        for label, m in runs.items():
            r = m['bags'][bag]
            cells = []
            for ax, a in counted(r['axes']).items():
                lower = base is not None and label != BASELINE and \
                    a['vehicle_rms_error'] < base['bags'][bag]['axes'][ax]['vehicle_rms_error']
                ok = meets(a)
                t = tally[label]
                t[0], t[1], t[2] = t[0] + 1, t[1] + ok, t[2] + (ok and lower)
                cells.append(f"{ax}: {a['vehicle_rms_error']:.3f}{' ↓' if lower else ''}, "
                             f"{a['vehicle_correlation']:.2f}, {a['vehicle_delay']:+.2f}, "
                             f"{100 * a['false_cues']:.1f} %{spurious(a)} {'✓' if ok else '✗'}")
            e = r['largest_excursion']
            rows.append(f"| {bag} | {label} | {r['J']:.3g} | {'; '.join(cells) or '-'} | "
                        f"{e['x']:.2f}, {e['y']:.2f}, {math.degrees(e['roll']):.1f}, "
                        f"{math.degrees(e['pitch']):.1f} | {rotation(r)} | {r['feasible']} |")
    rows += ['', f'| cueing | axes | meet the criteria (✓) | ✓ and RMS below {BASELINE} |',
             '|---|---|---|---|']
    rows += [f'| {label} | {n} | {ok} | {"-" if label == BASELINE or base is None else both} |'
             for label, (n, ok, both) in tally.items()]
    return '\n'.join(rows) + '\n'


def read_series(folder: Path) -> dict[str, dict[str, np.ndarray]]:
    """timeseries.csv of an evaluation: per bag t, a_in (T, 3), a_out (T, 3)."""
    by_bag: dict[str, list[list[float]]] = {}
    with open(folder / 'timeseries.csv', newline='', encoding='utf-8') as f:
        reader = csv.reader(f)
        cols = next(reader)
        idx = [cols.index(c) for c in ('t', 'a_in_x', 'a_in_y', 'a_in_z', 'a_out_x',
                                       'a_out_y', 'a_out_z')]
        for row in reader:
            by_bag.setdefault(row[0], []).append([float(row[i]) for i in idx])
    out = {}
    for bag, rows in by_bag.items():
        a = np.array(rows)
        out[bag] = {'t': a[:, 0], 'a_in': a[:, 1:4], 'a_out': a[:, 4:7]}
    return out


def plotted_axes(a_in: np.ndarray) -> list[int]:
    """The axes a comparison plot shows: x and y (a cue felt on the axis the vehicle does
    not use shows there too), or, where the heave is one the criteria count (its vehicle
    acceleration above PEAK), the counted axes (road_bumps: its heave, not its empty x and
    y)."""
    over = [i for i in range(3) if np.abs(a_in[:, i]).max() > PEAK]
    return over if 2 in over else [0, 1]


def quiet_limits(values: list[np.ndarray]) -> tuple[float, float] | None:
    """(−0.5, 0.5) m/s² for a panel where every series stays below half the 0.1 m/s²
    threshold (a braking's y: nothing is felt there, and autoscaled its numerical noise of
    1e-15 filled the panel as if it were a cue); None (autoscale) otherwise."""
    top = max(float(np.max(np.abs(v))) for v in values)
    return (-0.5, 0.5) if top < 0.5 * TRANSLATIONAL_ACCELERATION_THRESHOLD else None


def plot(out: Path, series: dict[str, dict[str, dict[str, np.ndarray]]]) -> list[Path]:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    written = []
    first = next(iter(series.values()))
    for bag, s0 in first.items():
        shown = plotted_axes(s0['a_in'])
        panels = shown if len(shown) > 1 else shown * 2     # one axis: whole, and zoomed
        fig, axs = plt.subplots(len(panels), 1, figsize=(11, 6.5), squeeze=False)
        axs = axs[:, 0]
        for j, i in enumerate(panels):
            ax = 'xyz'[i]
            axs[j].plot(s0['t'], s0['a_in'][:, i], 'k', lw=2, label='vehicle')
            for k, (label, runs) in enumerate(series.items()):
                axs[j].plot(runs[bag]['t'], runs[bag]['a_out'][:, i], f'C{k}', lw=1.2,
                            label=label)
            quiet = quiet_limits([s0['a_in'][:, i]] + [runs[bag]['a_out'][:, i]
                                                       for runs in series.values()])
            if quiet is not None:
                axs[j].set_ylim(*quiet)
            axs[j].set_ylabel(f'{ax} (m/s²)')
            axs[j].set_xlabel('time (s)')
            axs[j].grid(True, alpha=0.3)
        if len(shown) == 1:         # around the vehicle's largest peak: a jolt's shape
            peak = s0['t'][np.argmax(np.abs(s0['a_in'][:, shown[0]]))]
            axs[1].set_xlim(peak - 0.5, peak + 1.0)
        axs[0].legend(loc='upper right', fontsize=8)
        axs[0].set_title(f'{bag}: what the driver feels (specific force at the head)')
        fig.tight_layout()
        path = out / f'compare_{bag}.png'
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    return written


def _load(folder: str) -> dict:
    path = Path(folder) / 'metrics.json'
    try:
        return json.loads(path.read_text(encoding='utf-8'))
    except OSError as exc:
        raise ValueError(f'{folder}: no evaluation there ({exc.strerror}: {path.name})') from exc
    except json.JSONDecodeError as exc:
        raise ValueError(f'{path}: not valid JSON ({exc.msg}, line {exc.lineno})') from exc


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    pairs = [a.split('=', 1) for a in argv[1:]]
    if len(argv) < 2 or any(len(p) < 2 or not p[0] or not p[1] for p in pairs):
        return fail('comparison', 'usage: comparison OUT LABEL=EVALUATION_DIR ...')
    out = Path(argv[0])
    dirs = dict(pairs)
    if len(dirs) < len(pairs):     # a second would silently replace the first's rows
        labels = [k for k, _ in pairs]
        twice = sorted({k for k in labels if labels.count(k) > 1})
        return fail('comparison', 'each LABEL once: ' + ', '.join(twice) + ' given twice')
    try:
        runs = {k: _load(v) for k, v in dirs.items()}
        bags = [set(m.get('bags', {})) for m in runs.values()]
        if not bags[0] or any(b != bags[0] for b in bags):
            raise ValueError('the evaluations must cover the same bags: '
                             + '; '.join(f'{k}: {", ".join(sorted(b)) or "none"}'
                                         for k, b in zip(runs, bags)))
        text = table(runs)
        series = {k: read_series(Path(v)) for k, v in dirs.items()}
        out.mkdir(parents=True, exist_ok=True)
        (out / 'comparison.md').write_text(text, encoding='utf-8')
        plot(out, series)
    except KeyError as exc:
        return fail('comparison', f'not an offline evaluate output: it lacks {exc}')
    except (ValueError, OSError) as exc:
        return fail('comparison', exc)
    print(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
