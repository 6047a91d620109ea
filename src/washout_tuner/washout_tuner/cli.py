"""``ros2 run washout_tuner evaluate | tune``: arguments and dispatch only (the
chain is chain.py, the reports reporting.py, the graph live.py).  Any bad bag, file,
argument or unanswering graph is one line ``<tool>: error: …`` and exit 2; outputs appear
only when complete (reporting.Output).
"""
from __future__ import annotations

import argparse
import math
import os
import time
from pathlib import Path

import numpy as np

from hexapod_kinematics.geometry import HexapodGeometry, truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.ros.cli import fail, offline_tool, own_args
from motion_cueing.mpc_params import MpcParams, load_mpc_params_file
from motion_cueing.params import WashoutParams, load_params_file

from . import reporting
from .chain import FITNESSES, RETURN_CUES, TIERS, Weights, candidate
from .driven_bags import (add_head_offset_argument, add_speed_arguments, check_speed_use,
                          load_scenarios)
from .errors import ToolError, UsageError
from .ga import GaSettings, run
from .genes import decode, encode, mpc_genes, washout_genes
from .problem import DaskEvaluator, Evaluator, PopulationScorer, Problem, Scenario


def _main(fn, prog: str, argv) -> int:
    try:
        return fn(own_args(argv))
    except (ToolError, ValueError, KeyError, OSError) as exc:
        return fail(prog, exc)


def _wrote(paths: list[Path], folder: str) -> int:
    return print(f'wrote {", ".join(p.name for p in paths)} to {folder}') or 0


def _common(ap: argparse.ArgumentParser) -> None:
    ap.add_argument('--bag', action='append', required=True, help='scenario bag (repeatable)')
    ap.add_argument('--topic', help='input topic (default: found by type)')
    add_head_offset_argument(ap)
    ap.add_argument('--platform', choices=TIERS, default='linear', help='platform tier')
    ap.add_argument('--geometry', help='hexapod geometry YAML (default: the truck-cab one)')
    ap.add_argument('--out', required=True, help='output folder')
    for q in ('q1', 'q2', 'q3'):
        ap.add_argument(f'--{q}', type=float, default=getattr(Weights, q))
    ap.add_argument('--fitness', choices=FITNESSES, default='paper', help="what tune "
                    "minimises: the paper's J, or J_driver (RMS against the vehicle and the "
                    'excess over the correlation, delay and false-cue criteria; driver.py)')
    ap.add_argument('--return-cue', choices=RETURN_CUES, default='platform',
                    help="J_ear's return term on the platform's acceleration (the paper's) "
                         'or on the felt specific force')
    ap.add_argument('--params-file', help='parameter file of the algorithm (default: its '
                    'defaults)')
    ap.add_argument('--algorithm', choices=('classical', 'mpc'), default='classical',
                    help='the paper\'s washout, or model predictive cueing')
    add_speed_arguments(ap)


def _load(args) -> tuple[list[Scenario], list[Scenario], HexapodGeometry, Weights]:
    """(the bags, the validation bags, the geometry, the weights) the arguments name."""
    geometry = HexapodGeometry.from_yaml(args.geometry) if args.geometry else truck_cab_hexapod()
    w = Weights(args.q1, args.q2, args.q3, args.return_cue, args.fitness)
    if min(w.q1, w.q2, w.q3) < 0 or not all(map(math.isfinite, (w.q1, w.q2, w.q3))):
        raise UsageError('weights q1, q2, q3 must be finite and non-negative')
    bags, validation = load_scenarios(args, args.bag, getattr(args, 'validate_bag', []))
    return bags, validation, geometry, w


def _load_reference(path: str) -> WashoutParams | MpcParams:
    """Only its a_max matters: a washout or an mpc_cueing file, whichever it holds."""
    try:
        return load_params_file(path)
    except ValueError:
        return load_mpc_params_file(path)


def _load_params(path: str | None, algorithm: str) -> WashoutParams | MpcParams:
    if algorithm == 'mpc':
        return load_mpc_params_file(path) if path else MpcParams.defaults()
    return load_params_file(path) if path else WashoutParams()


def _evaluate(argv) -> int:
    ap = argparse.ArgumentParser(prog='evaluate', description='Run the chain offline on '
                                 'bags and score it (J of eqs. 8-10 and fidelity metrics).')
    _common(ap)
    ap.add_argument('--reference-params', help='score against the acceleration scaled with '
                    "this file's a_max (as tune does, so that J of different parameter "
                    'sets compare); default: each file against its own scaling (eq. 9)')
    ap.add_argument('--live', action='store_true', help='through the running ROS graph '
                    '(washout or mpc_cueing, inverse_kinematics and platform, ros2 run)')
    ap.add_argument('--future', action='store_true', help='mpc: plan with the bag\'s own '
                    'future (the bound a predictive vehicle model could reach; offline)')
    ap.add_argument('--phases', action='store_true', help='also each counted axis event by '
                    'event (each pull-away, braking or swing beyond 0.3 m/s²: its peak, the '
                    'cue\'s and the lag there; printed and in metrics.json; offline)')
    ap.add_argument('--force', action='store_true', help='replace an earlier evaluation '
                    'in --out (refused without it)')
    args = ap.parse_args(argv)
    replaces = reporting.earlier_evaluation(args.out, args.force)
    if args.future and (args.live or args.algorithm != 'mpc'):
        raise UsageError('--future is for --algorithm mpc offline')
    if args.phases and args.live:
        raise UsageError('--phases is for the offline evaluation (without --live)')
    params = _load_params(args.params_file, args.algorithm)
    check_speed_use(args, params)
    reference = _load_reference(args.reference_params) if args.reference_params else None
    scenarios, _, geometry, weights = _load(args)
    hx = Hexapod(geometry)
    if args.live:
        return _evaluate_live(args, params, reference, scenarios, hx, weights, replaces)
    out = reporting.Output(args.out, replaces)
    with out:
        reports, rows, by_phase = {}, [], {}
        for sc in scenarios:
            rep, s = reporting.scenario_report(params, sc, hx, args.platform, weights,
                                               reference, args.future)
            if args.phases:
                by_phase[sc.name] = reporting.add_phases(rep, s)
            reports[sc.name] = rep
            rows.append((sc.name, s))
            reporting.plot_series(out.path(f'{sc.name}.png'), sc.name, s,
                                  f'(J = {rep["J"]:.4g})')
        total = {'J': sum(r['J'] for r in reports.values()),
                 'feasible': all(r['feasible'] for r in reports.values()),
                 'platform': args.platform, 'params_file': args.params_file,
                 'algorithm': args.algorithm, 'future': args.future,
                 'forecast_from_speed': args.forecast_from_speed,
                 'reference_params': args.reference_params,
                 'weights': vars(weights), 'bags': reports}
        out.write_json('metrics.json', total)
        reporting.write_timeseries(out.path('timeseries.csv'), rows)
    for name, r in reports.items():
        print(f'{name}: J = {r["J"]:.4g} (J_a {r["J_a"]:.4g}, J_jerk {r["J_jerk"]:.4g}, '
              f'J_ear {r["J_ear"]:.4g}), J_driver {r["J_driver"]:.4g}, feasible '
              f'{r["feasible"]}, largest extension {r["largest_extension"]:.3f} m of '
              f'{r["stroke"]:.3f} m')
        for line in by_phase.get(name, []):
            print(line)
    print(f'total J = {total["J"]:.4g}')
    return _wrote(out.written, args.out)


def _evaluate_live(args, params: WashoutParams, reference: WashoutParams | None,
                   scenarios: list[Scenario], hx: Hexapod, weights: Weights,
                   replaces: list[Path]) -> int:
    import rclpy
    from .live import LiveGraph, cueing_node, evaluate_live
    rclpy.init()
    graph = LiveGraph(cueing_node(params))
    out = reporting.Output(args.out, replaces)
    try:
        with out:
            graph.wait_for_graph()
            reports = {}
            for sc in scenarios:
                run_ = evaluate_live(graph, params, sc.t, sc.u, hx, weights, reference,
                                     forecast=sc.forecast, vehicle=sc.clean,
                                     vehicle_std=sc.clean_std)
                offline, _ = reporting.scenario_report(params, sc, hx, args.platform,
                                                       weights, reference)
                reports[sc.name] = reporting.live_bag_report(run_, offline)
            out.write_json('metrics.json', {
                'live': True, 'offline_platform_tier': args.platform,
                'J': sum(r['J'] for r in reports.values()), 'params_file': args.params_file,
                'forecast_from_speed': args.forecast_from_speed,
                'weights': vars(weights), 'bags': reports})
    finally:
        graph.destroy_node()
        rclpy.try_shutdown()
    for name, r in reports.items():
        print(reporting.live_line(name, r, args.platform))
    return _wrote(out.written, args.out)


def _tune_arguments(argv) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog='tune', description='Tune the washout with a '
                                 'genetic algorithm (DEAP) against bags.')
    _common(ap)
    d = GaSettings()
    for name, kind in (('population', int), ('generations', int), ('elite', int),
                       ('seed', int), ('crossover', float), ('mutation', float)):
        ap.add_argument(f'--{name}', type=kind, default=getattr(d, name))
    ap.add_argument('--paper', action='store_true',
                    help='the paper-sized job: population 50, 56 generations')
    ap.add_argument('--workers', type=int, default=os.cpu_count() or 1,
                    help='processes that evaluate candidates (default: one per core)')
    ap.add_argument('--tune-cor', action='store_true',
                    help='also tune the height of the centre of rotation')
    ap.add_argument('--validate-bag', action='append', default=[],
                    help='bag to report on but not tune on (repeatable)')
    ap.add_argument('--resume', action='store_true', help='continue from OUT/checkpoint.pkl')
    ap.add_argument('--scheduler', help='Dask scheduler address (tcp://HOST:PORT): evaluate '
                    "on that cluster's workers, which must run in this workspace's "
                    'environment (source scripts/env.sh; dask worker ADDRESS)')
    ap.add_argument('--live', action='store_true',
                    help='score every candidate through the running ROS graph (washout, '
                         'inverse_kinematics, platform): slow, for small populations or '
                         'to refine an offline result given with --params-file')
    args = ap.parse_args(argv)
    if args.scheduler and args.live:
        raise UsageError('--scheduler and --live exclude each other')
    if args.tune_cor and (args.algorithm == 'mpc' or args.live):
        raise UsageError('--tune-cor is for the classical washout offline (not yet with the '
                         'MPC; the running nodes have their geometry fixed)')
    if args.paper:
        args.population, args.generations = 50, 56
    return args


def _scorer(args, problem: Problem, genes) -> PopulationScorer:
    if args.live:
        from .live import LiveScorer
        return LiveScorer(problem, genes)
    if args.scheduler:
        return DaskEvaluator(problem, genes, args.scheduler)
    return Evaluator(problem, genes, args.workers)


def _tune(argv) -> int:
    args = _tune_arguments(argv)
    settings = GaSettings(args.population, args.generations, args.crossover, args.mutation,
                          elite=args.elite, seed=args.seed)
    settings.validate()
    base_params = _load_params(args.params_file, args.algorithm)
    check_speed_use(args, base_params)
    scenarios, validation, geometry, weights = _load(args)
    genes = mpc_genes() if args.algorithm == 'mpc' else washout_genes(args.tune_cor)
    problem = Problem(scenarios, geometry, args.platform, weights, base_params)
    checkpoint = reporting.output_folder(args.out) / 'checkpoint.pkl'
    if checkpoint.exists() and not args.resume:
        raise UsageError(f'{checkpoint} exists: pass --resume to continue that run, or '
                         'choose another --out')
    config = {'bags': [s.name for s in scenarios], 'tier': args.platform,
              'genes': [g.name for g in genes], 'weights': vars(weights),
              'live': bool(args.live), 'algorithm': args.algorithm}
    if args.forecast_from_speed:        # only then: a checkpoint of before still resumes
        config['forecast_from_speed'] = True
    seed = [encode(genes, base_params, geometry.centre_of_rotation[2]
                   if args.tune_cor else None)]
    evaluator = _scorer(args, problem, genes)
    t0 = time.monotonic()
    try:
        hof, logs = run(evaluator, len(genes), settings, checkpoint, args.resume, seed,
                        config)
    except KeyboardInterrupt as stop:   # Ctrl-C or SIGTERM; each generation was saved
        raise type(stop)(f'{checkpoint} holds the generations done; --resume goes on '
                         'from them') from None
    finally:
        evaluator.close()
    wall = time.monotonic() - t0
    try:
        return _report_tuning(args, genes, hof, logs, settings, config, base_params,
                              (scenarios, validation, geometry, weights), wall,
                              evaluator.workers)
    except KeyboardInterrupt as stop:   # after the last generation: the report unwritten
        raise type(stop)(f'{checkpoint} holds every generation; --resume writes the '
                         'tuned parameters from it') from None


def _report_tuning(args, genes, hof, logs, settings, config, base_params, loaded,
                   wall: float, workers: int) -> int:
    """The tuned parameters, the report and the lines saying them, once the GA is done."""
    scenarios, validation, geometry, weights = loaded
    tuned, cor = decode(genes, np.array(hof[0], dtype=float)[None], base_params)
    tuned = candidate(tuned, 0)
    tuned_geometry = geometry if cor is None else geometry.with_centre_of_rotation(
        np.r_[geometry.centre_of_rotation[:2], cor[0]])
    report = reporting.tune_report(base_params, tuned, geometry, tuned_geometry, scenarios,
                                   validation, args.platform, weights)
    report.update({'generations': settings.generations, 'population': settings.population,
                   'evaluations': int(sum(log.evaluations for log in logs)),
                   'repeats': int(sum(log.repeats for log in logs)),
                   'seconds': wall, 'workers': workers,
                   'forecast_from_speed': args.forecast_from_speed,
                   'best_violation': float(hof[0].fitness.values[0]),
                   'centre_of_rotation': tuned_geometry.centre_of_rotation.tolist()})
    written = reporting.write_tuned(args.out, tuned, report, logs, settings, config, cor)
    key = 'J_driver' if weights.fitness == 'driver' else 'J'
    print(f'best {key} {report["tuned_" + key]:.5g} (starting parameters '
          f'{report["default_" + key]:.5g}) after {report["evaluations"]} evaluations '
          f'({report["repeats"]} repeated genes kept their score) in {wall:.1f} s with '
          f'{workers} worker(s)')
    for name, r in report['bags'].items():
        print(f'  {name:28s} default {key} {r["default"][key]:10.4g}  tuned {key} '
              f'{r["tuned"][key]:10.4g}  feasible {r["tuned"]["feasible"]}'
              f'{"  (validation)" if r["validation"] else ""}')
    return _wrote(written, args.out)


def _entry(fn, prog: str):
    """The console entry point ``prog`` (setup.py) of the tool ``fn``."""
    @offline_tool(prog)
    def main(argv=None) -> int:
        return _main(fn, prog, argv)
    return main


evaluate_main = _entry(_evaluate, 'evaluate')
tune_main = _entry(_tune, 'tune')
