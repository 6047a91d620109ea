"""Fitness, the genetic algorithm's bookkeeping, and the tune/evaluate tools end to end."""
import json
import pickle

import numpy as np
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.params import WashoutParams, load_params_file
from washout_tuner import ga
from washout_tuner.bags import write_accel_bag
from washout_tuner.chain import Weights, evaluate_batch, integrate
from washout_tuner.cli import evaluate_main, tune_main
from washout_tuner.genes import decode, encode, washout_genes
from washout_tuner.scenarios import SCENARIOS

HX = Hexapod(truck_cab_hexapod())


def test_integrate_is_the_trapezoid_rule():
    t = np.linspace(0, 2, 201)
    assert integrate(t ** 2, 0.01) == pytest.approx(8 / 3, abs=1e-4)


def test_fitness_parts_against_a_hand_case():
    """With zero onset gain and no tilt nothing moves: a_out = 0, so J_a = ∫ a² dt and
    J_jerk = ∫ max(0, ȧ)² dt, which for a smooth ramp are known in closed form."""
    p = WashoutParams().with_values({f'translation.{a}.onset_gain': 0.0 for a in 'xyz'})
    p = p.with_values({'tilt.max_angle': np.radians(1.0), 'tilt.rate_limit': 1e-9})
    t = np.arange(0, 10.001, 0.01)
    u = np.zeros((t.size, 6))
    u[:, 0] = np.clip(t - 1.0, 0, 1) * 0.01                 # 0 → 0.01 m/s² ramp over 1 s
    r = evaluate_batch(WashoutParams.stack([p]), t, u, HX, 'ideal', Weights(1, 1, 0),
                       keep_series=True)
    a = r.series['a'][0][:, 0]
    assert np.abs(r.series['a_out'][0]).max() < 1e-6          # a 1e-9 rad/s tilt creeps
    assert r.j_a[0] == pytest.approx(integrate(a * a, 0.01), rel=1e-3)
    assert r.j_jerk[0] == pytest.approx(1e-4, rel=0.02)        # ȧ = 0.01 for 1 s
    assert r.violation[0] == 0.0


def test_genes_round_trip_within_bounds():
    genes = washout_genes(True)
    p = WashoutParams()
    g = encode(genes, p, 1.2)
    assert np.all((g >= 0) & (g <= 1))
    back, cor = decode(genes, g[None], p)
    for gene in genes[:-1]:
        assert back.candidate(0).get(gene.name) == pytest.approx(p.get(gene.name))
    assert cor[0] == pytest.approx(1.2)


def sphere(pop):
    """A test problem: J = |g − 0.3|², infeasible where g0 > 0.9."""
    j = np.sum((pop - 0.3) ** 2, axis=1)
    v = np.maximum(pop[:, 0] - 0.9, 0.0)
    return v, j, j[:, None]


def test_ga_is_reproducible_and_resumes_where_it_was_killed(tmp_path):
    s = ga.GaSettings(population=12, generations=6, seed=4)
    hof_a, logs_a = ga.run(sphere, 4, s, tmp_path / 'a.pkl', progress=False)
    hof_b, _ = ga.run(sphere, 4, s, tmp_path / 'b.pkl', progress=False)
    assert list(hof_a[0]) == list(hof_b[0])
    assert logs_a[-1].best_j < logs_a[0].best_j
    calls = {'n': 0}

    def dies(pop):
        calls['n'] += 1
        if calls['n'] == 4:               # killed during generation 3
            raise KeyboardInterrupt
        return sphere(pop)
    with pytest.raises(KeyboardInterrupt):
        ga.run(dies, 4, s, tmp_path / 'c.pkl', progress=False)
    hof_c, logs_c = ga.run(sphere, 4, s, tmp_path / 'c.pkl', resume=True, progress=False)
    assert list(hof_c[0]) == list(hof_a[0])
    assert [l.best_j for l in logs_c] == [l.best_j for l in logs_a]
    with pytest.raises(ValueError, match='other settings'):
        ga.run(sphere, 4, ga.GaSettings(population=14, generations=6), tmp_path / 'c.pkl',
               resume=True, progress=False)


def test_genes_scored_once_keep_their_own_score_across_a_resume(tmp_path):
    """Equal parents crossed, or a mutation that moved nothing, leave genes the run has
    scored: they are not sent to the score again, and each candidate carries the score of
    its own genes (checked by recomputing J, not by the cache)."""
    s = ga.GaSettings(population=12, generations=8, seed=2)
    seen: list[tuple] = []
    calls = {'n': 0, 'kill_at': 4}

    def counting(pop):
        calls['n'] += 1
        if calls['n'] == calls['kill_at']:             # killed mid-run, before scoring
            raise KeyboardInterrupt
        seen.extend(tuple(g) for g in pop)
        return sphere(pop)
    with pytest.raises(KeyboardInterrupt):
        ga.run(counting, 4, s, tmp_path / 'k.pkl', progress=False)
    calls['kill_at'] = 0
    hof, logs = ga.run(counting, 4, s, tmp_path / 'k.pkl', resume=True, progress=False)
    assert len(seen) == len(set(seen))                 # no genes scored twice
    assert sum(log.evaluations for log in logs) == len(seen)
    assert logs[0].evaluations + logs[0].repeats == s.population
    assert sum(log.repeats for log in logs) > 0        # the path under test was taken
    for ind in hof:
        v, j, _ = sphere(np.array([ind]))
        assert ind.fitness.values == (float(v[0]), float(j[0]))
    hof_ref, logs_ref = ga.run(sphere, 4, s, tmp_path / 'r.pkl', progress=False)
    assert [list(i) for i in hof] == [list(i) for i in hof_ref]
    assert [l.best_j for l in logs] == [l.best_j for l in logs_ref]
    # the memo rides in the checkpoint: the resumed run scores what the whole one does
    assert [l.evaluations for l in logs] == [l.evaluations for l in logs_ref]


def test_tune_and_evaluate_end_to_end(tmp_path):
    for name in ('braking', 'lane_change'):
        t, u = SCENARIOS[name]()
        write_accel_bag(tmp_path / name, t, u)
    out = tmp_path / 'tuned'
    rc = tune_main(['--bag', str(tmp_path / 'braking'), '--validate-bag',
                    str(tmp_path / 'lane_change'), '--population', '8', '--generations', '3',
                    '--workers', '2', '--out', str(out)])
    assert rc == 0
    report = json.loads((out / 'report.json').read_text())
    for name in ('convergence.png', 'step_response.png', 'report.md', 'tuned.yaml',
                 'checkpoint.pkl'):
        assert (out / name).exists(), name
    assert report['tuned_J'] <= report['default_J']
    assert all(b['tuned']['feasible'] for b in report['bags'].values())
    load_params_file(str(out / 'tuned.yaml'))            # the file the node takes
    assert tune_main(['--bag', str(tmp_path / 'braking'), '--out', str(out)]) == 2  # exists
    ev = tmp_path / 'ev'
    assert evaluate_main(['--bag', str(tmp_path / 'braking'), '--params-file',
                          str(out / 'tuned.yaml'), '--platform', 'ideal', '--out', str(ev)]) == 0
    metrics = json.loads((ev / 'metrics.json').read_text())
    b = metrics['bags']['braking']
    assert set(b['axes']['x']) >= {'rms_error', 'correlation', 'delay'}
    header = (ev / 'timeseries.csv').read_text().splitlines()[0].split(',')
    for col in ('t', 'a_in_x', 'a_x', 'a_out_z', 'x', 'roll', 'yaw', 'h_1', 'h_6'):
        assert col in header
    assert b['largest_extension'] <= b['stroke']


def test_tune_on_a_dask_cluster_gives_the_local_result(tmp_path):
    """A local Dask cluster bound to 127.0.0.1 (two worker processes): same seed, same
    result as the in-process run (evaluation is deterministic)."""
    from dask.distributed import LocalCluster
    t, u = SCENARIOS['braking']()
    write_accel_bag(tmp_path / 'braking', t, u)
    common = ['--bag', str(tmp_path / 'braking'), '--population', '6', '--generations', '2',
              '--seed', '3']
    assert tune_main(common + ['--workers', '1', '--out', str(tmp_path / 'local')]) == 0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host='127.0.0.1',
                      dashboard_address=None) as cluster:
        assert tune_main(common + ['--scheduler', cluster.scheduler_address,
                                   '--out', str(tmp_path / 'dask')]) == 0
    local = json.loads((tmp_path / 'local' / 'report.json').read_text())
    dask = json.loads((tmp_path / 'dask' / 'report.json').read_text())
    assert dask['tuned_params'] == local['tuned_params']
    assert dask['workers'] == 2
    assert tune_main(common + ['--scheduler', 'tcp://127.0.0.1:9', '--out',
                               str(tmp_path / 'nope')]) == 2


def test_a_checkpoint_that_is_not_one_is_refused_with_its_reason_and_kept(tmp_path):
    s = ga.GaSettings(population=8, generations=2, seed=1)
    whole = tmp_path / 'whole.pkl'
    ga.run(sphere, 4, s, whole, progress=False)
    data = whole.read_bytes()
    for name, content, reason in (('empty', b'', 'Ran out of input'),
                                  ('cut', data[:len(data) // 3], 'truncated'),
                                  ('other', pickle.dumps({'a': 1}), 'not the state')):
        path = tmp_path / f'{name}.pkl'
        path.write_bytes(content)
        with pytest.raises(ValueError, match=f'not a checkpoint of tune.*{reason}'):
            ga.run(sphere, 4, s, path, resume=True, progress=False)
        assert path.read_bytes() == content              # the user's file left as it was


def test_a_population_is_scored_in_bounded_blocks_with_the_whole_result(monkeypatch):
    """Memory stays bounded however large the population: scored in blocks of a few
    candidates, the same candidates get the scores they get all at once (each candidate's
    chain is its own), and a population beyond what a generation may hold is refused."""
    from washout_tuner import problem as pr
    t, u = SCENARIOS['braking']()
    prob = pr.Problem([pr.Scenario('braking', t[:400], u[:400])], truck_cab_hexapod())
    genes = washout_genes()
    rng = np.random.default_rng(3)
    pop = rng.uniform(0.0, 1.0, (7, len(genes)))           # genes are coded in [0, 1]
    whole = prob.score(genes, pop)
    monkeypatch.setattr(pr, 'CANDIDATE_SAMPLES', 2 * 400)       # blocks of 2 candidates
    assert prob.block_size() == 2
    blocks = prob.score(genes, pop)
    assert np.ptp(whole[1]) > 0.0                           # candidates that differ
    for a, b in zip(whole, blocks):
        np.testing.assert_array_equal(b, a)
    with pytest.raises(ValueError, match='at most 100000'):
        ga.GaSettings(population=ga.MAX_POPULATION + 1).validate()
    ga.GaSettings(population=ga.MAX_POPULATION).validate()
