"""``ros2 run washout_tuner preset_search CLASSICAL.yaml [--bag DIR ...]``: a random search
of the MPC's prediction and limits on the driver's criteria, for a preset.

Why not the GA (``tune --algorithm mpc --fitness driver``): a preset is judged by how many
axes meet the project's criteria (correlation ≥ 0.8, |delay| ≤ 0.15 s, false cues ≤ 2 %:
driver.meets; and an RMS error against the vehicle below the tuned classical filter's),
a count, and its levers are ones the GA does not tune (how long a held level is expected to
last, the tilt limit, the false-cue weight).  Each candidate is drawn uniformly from
RANGES (persistence off for a fifth of them), run on every bag (linear platform tier, as
the demo's tables), and scored by the number of axes that meet all four, ties broken by
the sum of each axis's smallest margin (each criterion's distance from its bound as a
share of the room there is, capped at 0.5 so that one axis far inside cannot buy
another outside).  With ``--spread S`` the candidates are drawn around ``--base``
instead (each number times e^(S·N(0, 1)), the base itself first): a uniform draw over
many numbers rarely lands in a narrow good region, a refinement starts in one.  With
``--with-variants`` the check set of variants.py (but its road bumps) is scored as well:
a choice then made on it.  The bags (and those variants) are where it chooses;
``variants --set holdout`` afterwards says how it does where it did not.

Writes ``candidates.jsonl`` (every candidate, its score and per-axis figures) and
``best.yaml`` (a parameter file for mpc_cueing, the best candidate on top of the
defaults, or of ``--base``) into ``--output``.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.ros.cli import fail, offline_tool
from motion_cueing.mpc_params import spec_of
from motion_cueing.mpc_params import MpcParams, load_mpc_params_file
from motion_cueing.params import WashoutParams, load_params_file, write_params_file

from .bags import read_scenario, uniform
from .chain import Weights
from .driver import GOOD, counted, meets
from .errors import ToolError
from .pools import WorkerPool
from .problem import Scenario
from .reporting import scenario_report
from .variants import variants

TIER = 'linear'
# the bags the presets are chosen on: the shipped ones but road_bumps (its heave goes
# through the feedthrough, which these parameters do not touch)
BAGS = ('random_linear', 'braking', 'lane_change', 'slalom', 'step', 'double_lane_change',
        'accelerate_and_corner')
RANGES = {'prediction_persistence': (0.0, 2.0), 'prediction_hold_after': (0.2, 1.5),
          'tilt.x.max_angle': (0.09, 0.13), 'tilt.y.max_angle': (0.09, 0.13),
          'prediction_decay': (0.6, 1.0), 'prediction_lead.x': (0.08, 0.22),
          'prediction_lead.y': (0.08, 0.2), 'prediction_trend': (0.3, 0.8),
          'weight.specific_force.x': (0.7, 1.5), 'weight.specific_force.y': (0.5, 1.1),
          'weight.false_cue': (1.0, 6.0),
          # since 2026-12-14 (a search with the same seed before drew from the first 11)
          'weight.velocity.x': (0.4, 2.5), 'weight.velocity.y': (0.2, 1.2)}
PERSISTENCE_OFF = 0.2      # share of the candidates drawn with persistence off
MARGIN_CAP = 0.5


def margins(axis: dict, classical_rms: float) -> list[float]:
    """Each criterion's margin (> 0: met): correlation as a share of the way from its
    bound to 1, delay and false cues as a share of their bound, the RMS error below the
    classical filter's in tenths of it; a nan (no clear delay, a constant signal) is −1."""
    c, d = axis['vehicle_correlation'], axis['vehicle_delay']
    good_c, good_d, good_f = (GOOD[k] for k in ('vehicle_correlation', 'vehicle_delay',
                                                  'false_cues'))
    return [(c - good_c) / (1.0 - good_c) if math.isfinite(c) else -1.0,
            (good_d - abs(d)) / good_d if math.isfinite(d) else -1.0,
            (good_f - axis['false_cues']) / good_f,
            10.0 * (classical_rms - axis['vehicle_rms_error']) / classical_rms]


def score(reports: dict[str, dict], classical: dict[str, dict]) -> tuple[int, float]:
    """(axes meeting every criterion: driver.meets and the lower RMS error, as the demo's
    and variants' tallies count them; the sum of each axis's smallest margin, capped)."""
    met, soft = 0, 0.0
    for bag, report in reports.items():
        for ax, axis in counted(report['axes']).items():
            rms = classical[bag]['axes'][ax]['vehicle_rms_error']
            met += meets(axis) and axis['vehicle_rms_error'] < rms
            soft += min(min(margins(axis, rms)), MARGIN_CAP)
    return met, soft


def draw(rng: np.random.Generator) -> dict[str, float]:
    """One candidate: every parameter uniform within its range, persistence off for a
    share PERSISTENCE_OFF (the defaults' live prediction is one of the choices)."""
    values = {k: float(rng.uniform(lo, hi)) for k, (lo, hi) in RANGES.items()}
    if rng.random() < PERSISTENCE_OFF:
        values['prediction_persistence'] = 0.0
    return values


def draw_around(rng: np.random.Generator, centre: MpcParams, spread: float
                ) -> dict[str, float]:
    """One candidate near ``centre``: every parameter of RANGES its value there times
    e^(spread·N(0, 1)) (a factor, as for the weights), kept within the parameter's valid
    range; a persistence of 0 stays off."""
    values = {}
    for k in RANGES:
        spec = spec_of(k)
        v = centre.get(k) * math.exp(spread * rng.standard_normal())
        values[k] = float(min(max(v, spec.low), spec.high))
    return values


def check_set() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The variants scored with --with-variants: all but the road bumps (their heave goes
    through the feedthrough, as road_bumps' is left out of BAGS)."""
    return {k: v for k, v in variants().items() if not k.startswith('road_bumps')}


class _Bags:
    """The scenarios and the classical filter's reports on them: made once, in the
    parent, and handed to each worker."""

    def __init__(self, paths: list[str], classical: WashoutParams,
                 extra: dict[str, tuple[np.ndarray, np.ndarray]] | None = None) -> None:
        self.hexapod = Hexapod(truck_cab_hexapod())
        self.scenarios = {}
        for path in paths:
            t, u, _ = read_scenario(path)
            t, u = uniform(t, u)
            name = Path(path).name if Path(path).name not in self.scenarios else str(path)
            self.scenarios[name] = Scenario(name, t, u)
        for name, (t, u) in (extra or {}).items():     # generated series, not bags
            t, u = uniform(t, u)
            self.scenarios[name] = Scenario(name, t, u)
        self.classical = self.reports(classical)

    def reports(self, params: WashoutParams | MpcParams) -> dict[str, dict]:
        return {name: scenario_report(params, sc, self.hexapod, TIER, Weights(),
                                      reference=WashoutParams())[0]
                for name, sc in self.scenarios.items()}


_WORKER: _Bags | None = None
_BASE: MpcParams | None = None


def _start(bags: _Bags, base: MpcParams) -> None:
    global _WORKER, _BASE
    _WORKER, _BASE = bags, base


def _evaluate(values: dict[str, float]) -> dict:
    assert _WORKER is not None and _BASE is not None
    reports = _WORKER.reports(_BASE.with_values(values))
    met, soft = score(reports, _WORKER.classical)
    axes = {f'{bag} {ax}': {**{k: round(float(a[k]), 4) for k in
                               ('vehicle_correlation', 'vehicle_delay', 'false_cues',
                                'vehicle_rms_error')},
                            'classical_rms': round(float(
                                _WORKER.classical[bag]['axes'][ax]['vehicle_rms_error']), 4)}
            for bag, r in reports.items() for ax, a in counted(r['axes']).items()}
    return {'met': met, 'soft': round(soft, 4), 'values': values, 'axes': axes}


# The candidates are drawn and queued at once (ProcessPoolExecutor.map submits them all):
# 1e9 grew the process by 32 MB/s (2026-12-24).  300 took 8 min 53 s (README).
MAX_SAMPLES = 100_000


@offline_tool('preset_search')
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='preset_search', description=__doc__.split('\n\n')[0])
    ap.add_argument('classical', help='the tuned classical washout (tuned.yaml of tune)')
    ap.add_argument('--bag', action='append', help='a bag directory (repeatable; default '
                    'bags/ of the shipped ones but road_bumps)')
    ap.add_argument('--base', help='an mpc_cueing parameter file the candidates are drawn '
                    'on top of (default: the defaults), e.g. config/mpc_preview.yaml')
    ap.add_argument('--samples', type=int, default=300, help='candidates to draw')
    ap.add_argument('--spread', type=float, default=0.0, help='> 0: draw around --base '
                    '(or the defaults) instead, each number times e^(spread·N(0,1)), the '
                    'base itself the first candidate: a refinement of a good set')
    ap.add_argument('--with-variants', action='store_true', help='score the check set '
                    'of `variants` as well (but its road bumps)')
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--jobs', type=int, default=2, help='worker processes')
    ap.add_argument('--output', default='preset_search', help='directory for the results')
    args = ap.parse_args(argv)
    if args.samples < 1 or args.jobs < 1:
        return fail('preset_search', ValueError('--samples and --jobs must be at least 1'))
    if args.samples > MAX_SAMPLES:
        return fail('preset_search', ValueError(
            f'--samples at most {MAX_SAMPLES} (the candidates are drawn and queued at the '
            'start; at about 1.8 s a candidate that is two days of search)'))
    if not (math.isfinite(args.spread) and 0.0 <= args.spread <= 2.0):
        return fail('preset_search', ValueError('--spread must be within [0, 2]'))
    paths = args.bag or [f'bags/{b}' for b in BAGS]
    try:
        classical = load_params_file(args.classical)
        base = load_mpc_params_file(args.base) if args.base else MpcParams.defaults()
        extra = check_set() if args.with_variants else {}
        bags = _Bags(paths, classical, extra)        # a bad bag says so here, once
        out = Path(args.output)
        kept = [f for f in ('candidates.jsonl', 'best.yaml') if (out / f).exists()]
        if kept:
            raise ToolError(f'{out / kept[0]} exists: an earlier search\'s results are not '
                            'overwritten; give another --output')
        out.mkdir(parents=True, exist_ok=True)
    except (OSError, ValueError, KeyError, ToolError) as exc:
        return fail('preset_search', exc)
    rng = np.random.default_rng(args.seed)
    if args.spread > 0.0:
        candidates = [{k: base.get(k) for k in RANGES}] + [
            draw_around(rng, base, args.spread) for _ in range(args.samples - 1)]
    else:
        candidates = [draw(rng) for _ in range(args.samples)]
    best: dict | None = None
    i = 0
    with WorkerPool(args.jobs, _start, (bags, base)) as pool, \
            open(out / 'candidates.jsonl', 'w', encoding='utf-8') as log:
        try:
            for i, result in enumerate(pool.map(_evaluate, candidates), 1):
                log.write(json.dumps(result) + '\n')
                if best is None or (result['met'], result['soft']) > (best['met'],
                                                                     best['soft']):
                    best = result
                    print(f'{i}/{args.samples}: {best["met"]} axes meet every criterion '
                          f'(margins {best["soft"]:.2f})', flush=True)
        except KeyboardInterrupt as stop:               # Ctrl-C or SIGTERM
            raise type(stop)(f'{log.name} holds the {i} candidates scored') from None
    assert best is not None
    n_axes = len(best['axes'])
    write_params_file(str(out / 'best.yaml'), base.with_values(best['values']),
                      node_name='mpc_cueing',
                      header=f'preset_search on {", ".join(Path(p).name for p in paths)}'
                             f'{" and the variants" if extra else ""}'
                             f'{" from " + args.base if args.base else ""}: '
                             f'{best["met"]} of {n_axes} axes meet every criterion '
                             f'(seed {args.seed}, {args.samples} candidates'
                             f'{f", spread {args.spread:g}" if args.spread else ""})')
    print(f'best: {best["met"]} of {n_axes} axes, {json.dumps(best["values"])}')
    for name, a in best['axes'].items():
        print(f'  {name}: corr {a["vehicle_correlation"]:.2f}, delay '
              f'{a["vehicle_delay"]:+.2f} s, false cues {100 * a["false_cues"]:.1f} %, '
              f'RMS {a["vehicle_rms_error"]:.3f} (classical {a["classical_rms"]:.3f})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
