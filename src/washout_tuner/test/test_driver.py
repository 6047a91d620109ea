"""The driver's view of a cue, and the driver fitness, against independent, hand-made
signals with closed-form RMS errors."""
import math
from pathlib import Path

import numpy as np
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from motion_cueing.mpc_params import MpcParams
from washout_tuner.chain import Weights
from washout_tuner.driver import PEAK, driver_fitness, driver_view, known_peak, meets
from washout_tuner.genes import encode, mpc_genes
from washout_tuner.problem import Problem, Scenario


def test_a_delayed_half_size_copy_is_correlated_late_and_opposite_only_at_crossings():
    """A cue 0.1 s late is felt the wrong way just after each zero crossing of the vehicle's
    acceleration: at most 2 × 0.1 s per period of 3.33 s (6 %), less where it is below the
    0.1 m/s² threshold; 0.02 s late it meets every criterion."""
    t = np.arange(2000) * 0.01
    vehicle = 2.0 * np.sin(2 * np.pi * 0.3 * t)
    late = driver_view(vehicle, np.sin(2 * np.pi * 0.3 * (t - 0.1)), 0.01)
    assert late['vehicle_correlation'] > 0.98 and abs(late['vehicle_delay'] - 0.1) < 0.01
    assert 0.0 < late['false_cues'] < 0.06 and late['vehicle_peak'] == np.abs(vehicle).max()
    prompt = driver_view(vehicle, np.sin(2 * np.pi * 0.3 * (t - 0.02)), 0.01)
    assert meets(prompt) and not meets(late)


def test_a_cue_in_anti_phase_is_a_false_cue_most_of_the_time():
    t = np.arange(2000) * 0.01
    vehicle = 2.0 * np.sin(2 * np.pi * 0.4 * t)
    v = driver_view(vehicle, -vehicle, 0.01)
    assert v['vehicle_correlation'] < -0.99 and v['false_cues'] > 0.9
    assert not meets(v)
    assert not meets({**v, 'vehicle_correlation': 0.9, 'false_cues': 0.0,
                      'vehicle_delay': math.nan})


def test_the_driver_fitness_is_zero_for_a_perfect_cue_and_rms_squared_when_all_is_met():
    """A perfect copy scores 0; a cue of half the vehicle's 2 m/s² sine, in phase, meets
    every criterion and scores its RMS error squared: (1/√2)² = 0.5 m²/s⁴."""
    t = np.arange(3000) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 1] = 2.0 * np.sin(2 * np.pi * 0.3 * t)
    a_out = np.zeros((2, t.size, 3))
    a_out[0, :, 1] = u[:, 1]
    a_out[1, :, 1] = 0.5 * u[:, 1]
    np.testing.assert_allclose(driver_fitness(u, a_out, 0.01), [0.0, 0.5], atol=1e-3)


def test_each_missed_criterion_adds_its_excess_in_tolerances():
    """0.25 s late: the delay criterion is missed by 0.1 s = 2 tolerances of 0.05 s, and
    the cue is felt the wrong way after each crossing (false cues); the RMS error of
    A sin(ωt) − A sin(ω(t − τ)) is √2·A·|sin(ωτ/2)|.  Axes whose input stays below 0.5
    m/s² do not count (x here, with a wild cue)."""
    t = np.arange(6000) * 0.01
    w, amp, tau = 2 * np.pi * 0.2, 2.0, 0.25
    u = np.zeros((t.size, 6))
    u[:, 1] = amp * np.sin(w * t)
    u[:, 0] = 0.4 * np.sin(w * t)
    a_out = np.zeros((t.size, 3))
    a_out[:, 1] = amp * np.sin(w * (t - tau))
    a_out[:, 0] = -5.0 * np.sin(w * t)
    view = driver_view(u[:, 1], a_out[:, 1], 0.01)
    false_excess = (view['false_cues'] - 0.02) / 0.01
    rms = math.sqrt(2) * amp * abs(math.sin(w * tau / 2))
    expected = rms ** 2 + (tau - 0.15) / 0.05 + max(0.0, false_excess)
    assert driver_fitness(u, a_out[None], 0.01)[0] == pytest.approx(expected, rel=0.01)


def test_tune_can_minimise_the_driver_fitness():
    """Problem.score gives J_driver with fitness='driver' and the paper's J without."""
    t = np.arange(801) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 1] = 2.0 * np.sin(2 * np.pi * 0.3 * t)
    genes = mpc_genes()
    pop = encode(genes, MpcParams.defaults())[None]
    scores = {}
    for fitness in ('paper', 'driver'):
        problem = Problem([Scenario('sway', t, u)], truck_cab_hexapod(), 'linear',
                          Weights(fitness=fitness), MpcParams.defaults())
        scores[fitness] = problem.score(genes, pop)[1][0]
    assert scores['driver'] != pytest.approx(scores['paper'])
    assert 0.0 < scores['driver'] < 2.0 ** 2 / 2      # below the RMS² of cueing nothing


def test_the_driver_fitness_of_a_noisy_input_compares_with_the_vehicle():
    """A scenario whose input carries noise (Scenario.clean the vehicle's): J_driver is
    the cue's against the clean sway, as the criteria judge it, not against the noise;
    the cue itself, made from the noisy input, is the same either way."""
    t = np.arange(801) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 1] = 2.0 * np.sin(2 * np.pi * 0.3 * t)
    noisy = u.copy()
    noisy[:, 0] = 0.8 * np.random.default_rng(5).standard_normal(t.size)  # x: only noise
    genes = mpc_genes()
    pop = encode(genes, MpcParams.defaults())[None]

    def score(clean):
        problem = Problem([Scenario('sway', t, noisy, clean=clean)], truck_cab_hexapod(),
                          'linear', Weights(fitness='driver'), MpcParams.defaults())
        return problem.score(genes, pop)[1][0]
    # against the noise, x is an axis to meet (its peak above 0.5 m/s²) and fails; against
    # the vehicle, which does nothing on x, it is not judged
    assert score(u) < score(None)

def test_a_rotation_is_felt_as_long_as_the_canal_model_says():
    """A yaw rate stepping to 6 °/s from rest is felt above 3 °/s for as long as the
    canal's closed-form step response W(e^(−t/τL)/τL − e^(−t/τa)/τa)/(1/τL − 1/τa)
    stays above it (Reid & Nahon's yaw τL = 10.2 s, τa = 30 s; its 0.1 s τS shifts it
    by about that); a roll rate of 2.9 °/s is never felt, but reversed after 4 s it is
    (the canal's aftereffect adds what it had adapted); a rotation the vehicle makes as
    well is no false one."""
    from scipy.optimize import brentq
    from washout_tuner.driver import rotation_felt
    t = np.arange(3001) * 0.01                       # 30 s
    w_step, thr = math.radians(6.0), math.radians(3.0)
    tau_l, tau_a = 10.2, 30.0

    def closed(x):
        return w_step * (math.exp(-x / tau_l) / tau_l - math.exp(-x / tau_a) / tau_a) \
            / (1.0 / tau_l - 1.0 / tau_a)
    above_for = brentq(lambda x: closed(x) - thr, 0.0, 30.0)
    omega = np.zeros((t.size, 3))
    omega[t >= 1.0, 2] = w_step
    felt = rotation_felt(t, np.zeros((t.size, 3)), omega)
    assert felt['yaw'] * t[-1] == pytest.approx(above_for, abs=0.15)
    assert felt['roll'] == felt['pitch'] == 0.0
    slow = np.zeros((t.size, 3))
    slow[(t >= 1.0) & (t < 5.0), 0] = math.radians(2.9)
    assert rotation_felt(t, np.zeros((t.size, 3)), slow)['roll'] == 0.0
    slow[(t >= 5.0) & (t < 9.0), 0] = -math.radians(2.9)
    assert rotation_felt(t, np.zeros((t.size, 3)), slow)['roll'] > 0.01
    alpha = np.gradient(slow, t, axis=0)             # the vehicle rolls the same way
    assert rotation_felt(t, alpha, slow)['roll'] == 0.0


def test_the_comparison_counts_axes_that_meet_the_criteria_with_a_lower_rms():
    from washout_tuner.comparison import table
    good = {'vehicle_rms_error': 0.3, 'vehicle_correlation': 0.95, 'vehicle_delay': 0.02,
            'false_cues': 0.0, 'vehicle_peak': 2.0}
    late = {**good, 'vehicle_rms_error': 0.2, 'vehicle_delay': 0.5}
    quiet = {**good, 'vehicle_peak': 0.1}             # below 0.5 m/s²: not counted

    def run(x, y):
        bag = {'J': 1.0, 'feasible': True, 'axes': {'x': x, 'y': y, 'z': quiet},
               'largest_excursion': dict.fromkeys(('x', 'y', 'roll', 'pitch'), 0.0)}
        return {'bags': {'b': bag}}
    text = table({'classical_tuned': run(late, late),
                  'mpc': run(good, {**good, 'vehicle_rms_error': 0.25})})
    assert '| mpc | 2 | 2 | 0 |' in text            # both meet, neither below 0.2
    text = table({'classical_tuned': run({**late, 'vehicle_rms_error': 0.4}, late),
                  'mpc': run(good, good)})
    assert '| mpc | 2 | 2 | 1 |' in text and '0.300 ↓' in text
    assert '| classical_tuned | 2 | 0 | - |' in text


def test_the_comparison_refuses_bad_folders_with_one_line(tmp_path, capsys):
    from washout_tuner.comparison import main
    (tmp_path / 'broken').mkdir()
    (tmp_path / 'broken' / 'metrics.json').write_text('{', encoding='utf-8')
    for args in ([str(tmp_path / 'out'), f'a={tmp_path / "missing"}'],
                 [str(tmp_path / 'out'), f'a={tmp_path / "broken"}'], [str(tmp_path)],
                 [str(tmp_path / 'out'), f'={tmp_path / "broken"}'],
                 [str(tmp_path / 'out'), f'a={tmp_path}', f'a={tmp_path / "broken"}']):
        assert main(args) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith('comparison: error: ')
    assert not (tmp_path / 'out').exists()                 # nothing written on a refusal


def test_a_cue_felt_while_the_vehicle_has_none_counts_as_spurious_not_false():
    """1 s of braking at −2 m/s² in 10 s; the cue follows it and lingers at −0.3 m/s² for
    0.5 s after (a tilt coming back), and pushes +0.2 m/s² for 0.25 s before (a platform
    making room): 0.75 s of 10 felt with no vehicle acceleration, none of it opposite to
    a vehicle acceleration."""
    dt = 0.01
    t = np.arange(1000) * dt
    vehicle = np.where((t >= 4.0) & (t < 5.0), -2.0, 0.0)
    cue = vehicle.copy()
    cue[(t >= 5.0) & (t < 5.5)] = -0.3
    cue[(t >= 3.75) & (t < 4.0)] = 0.2
    v = driver_view(vehicle, cue, dt)
    assert v['spurious_cues'] == pytest.approx(0.075, abs=1e-9)
    assert v['false_cues'] == 0.0


def test_a_cue_against_an_estimate_of_nothing_is_false_only_where_its_sign_is_known():
    """The same braking, its vehicle acceleration an estimate with ±0.05 m/s² of
    alternating noise and a std of 0.1 m/s² (a noisy odometry's, smoothed): the 0.75 s
    felt before and after it meet a vehicle of either sign by chance, half of them
    opposite (0.375 s of 10 false without the std); with the std the sign is known only
    within the braking, where the cue agrees, so none are false.  A cue of the wrong sign
    during the braking (0.2 s of +0.5 m/s²) is false either way."""
    dt = 0.01
    t = np.arange(1000) * dt
    exact = np.where((t >= 4.0) & (t < 5.0), -2.0, 0.0)
    estimate = exact + 0.05 * np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0)
    cue = exact.copy()
    cue[(t >= 5.0) & (t < 5.5)] = -0.3
    cue[(t >= 3.75) & (t < 4.0)] = 0.2
    std = np.full(t.size, 0.1)
    without = driver_view(estimate, cue, dt)
    assert without['false_cues'] == pytest.approx(0.0375, abs=0.0015)
    assert driver_view(estimate, cue, dt, std)['false_cues'] == 0.0
    cue[(t >= 4.4) & (t < 4.6)] = 0.5
    assert driver_view(estimate, cue, dt, std)['false_cues'] == pytest.approx(0.02, abs=1e-9)
    # the peak it is known to reach: the braking's 2.05 less 2 stds; an estimate of nothing
    # whose noise swings to 0.6 m/s² is no axis to judge (PEAK 0.5), known exactly it is
    assert driver_view(estimate, cue, dt, std)['vehicle_peak'] == pytest.approx(1.85)
    nothing = np.where(np.arange(t.size) % 50 == 0, 0.6, 0.0)
    assert known_peak(nothing, std) < PEAK < known_peak(nothing)

def test_the_variants_are_the_shipped_manoeuvres_with_other_numbers(capsys):
    """Peaks as named (2 and 4 m/s² braking, a 2 m/s² step, 0.7 of the slalom's 2.5 m/s²),
    other random seeds than the shipped random_linear's; a missing file is one line."""
    from washout_tuner.scenarios import random_linear
    from washout_tuner.variants import main, variants
    v = variants()
    peak = {name: float(np.abs(u[:, :2]).max()) for name, (_, u) in v.items()}
    assert peak['braking at 2 m/s²'] == pytest.approx(2.0)
    assert peak['braking at 4 m/s²'] == pytest.approx(4.0)
    assert peak['step of 2 m/s²'] == pytest.approx(2.0)
    assert peak['slalom at 0.7 of the sway'] == pytest.approx(0.7 * 2.5, rel=1e-3)
    shipped = random_linear()[1]
    assert all(not np.allclose(v[f'random_linear seed {s}'][1], shipped) for s in (1, 2, 3))
    assert main(['/nonexistent/tuned.yaml']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('variants: error:')


def _check_held_out(h: dict, earlier: list[dict], brakings: tuple[float, float],
                    steps: tuple[float, float], random_limit: tuple[str, float],
                    columns: slice = slice(None)) -> None:
    """A held-out set's peaks as named (two brakings, a step up and one down, a
    random_linear within a limit) and no series (its ``columns``) equal to one of the
    ``earlier`` sets' or the shipped generators' defaults."""
    from washout_tuner.scenarios import SCENARIOS
    peak = {name: float(np.abs(u[:, :2]).max()) for name, (_, u) in h.items()}
    for level in brakings:
        assert peak[f'braking at {level:g} m/s²'] == pytest.approx(level)
    up, down = steps
    assert peak[f'step of {up:g} m/s²'] == pytest.approx(up)
    assert h[f'step of {down:g} m/s²'][1][:, 0].min() == pytest.approx(down)
    name, limit = random_limit
    assert peak[name] <= limit + 1e-9
    others = [u[:, columns] for series in earlier for _, u in series.values()] + \
        [f()[1][:, columns] for f in SCENARIOS.values()]
    for name, (_, u) in h.items():
        assert not any(o.shape == u[:, columns].shape and np.allclose(o, u[:, columns])
                       for o in others), name


def test_the_holdout_set_shares_no_manoeuvre_with_the_variants_or_the_shipped():
    """Peaks as named (2.5 and 3.5 m/s² braking, 1.5 and −1 m/s² steps, random_linear
    seed 6 within 3 m/s²); no series equal to one of variants() or of the shipped
    generators' defaults; an unknown set is refused by argparse (exit 2)."""
    from washout_tuner.variants import holdout, main, variants
    _check_held_out(holdout(), [variants()], (2.5, 3.5), (1.5, -1.0),
                    ('random_linear seed 6 within 3 m/s²', 3.0))
    with pytest.raises(SystemExit) as exc:
        main(['tuned.yaml', '--set', 'unseen'])
    assert exc.value.code == 2


def test_the_second_holdout_set_shares_no_manoeuvre_with_any_before_it():
    """Peaks as named (1.5 and 3.2 m/s² braking, 0.8 and −2 m/s² steps, random_linear
    seed 9 within 2.5 m/s²); no series equal to one of variants(), holdout() or the
    shipped generators' defaults."""
    from washout_tuner.variants import holdout, holdout2, variants
    _check_held_out(holdout2(), [variants(), holdout()], (1.5, 3.2), (0.8, -2.0),
                    ('random_linear seed 9 within 2.5 m/s²', 2.5))


def test_the_third_holdout_set_is_new_in_every_translational_series():
    """Peaks as named (2.2 and 3.8 m/s² braking, 1.2 and −1.5 m/s² steps, random_linear
    seed 12 within 2 m/s²); no x, y, z series equal to one of any earlier set's or the
    shipped generators' defaults (what the criteria measure: a lateral manoeuvre varied
    by speed alone changes only its yaw); its lane changes over the road against the
    closed form: 88 m in 88/v s, peak 3.5 m·2π/T²."""
    import math
    from washout_tuner.variants import holdout, holdout2, holdout3, variants
    h = holdout3()
    _check_held_out(h, [variants(), holdout(), holdout2()], (2.2, 3.8), (1.2, -1.5),
                    ('random_linear seed 12 within 2 m/s²', 2.0), columns=slice(0, 3))
    for v in (16.0, 26.0):
        t, u = h[f'lane_change over its road at {v:g} m/s']
        period = 88.0 / v
        moving = t[np.abs(u[:, 1]) > 1e-9]
        assert moving[-1] - moving[0] == pytest.approx(period, abs=0.02)
        assert np.abs(u[:, 1]).max() == pytest.approx(3.5 * 2 * math.pi / period ** 2,
                                                      rel=1e-3)


def test_the_mpc_gives_the_road_bumps_heave_through_the_actuators():
    """The quarter-car's jolts (wheel hop near 9 Hz) through the linear tier: with the
    heave feedthrough the felt heave follows the vehicle's (correlation ≥ 0.9, no delay);
    planned alone, every 50 ms, it cannot (correlation below 0.5)."""
    from hexapod_kinematics.geometry import truck_cab_hexapod
    from hexapod_kinematics.kinematics import Hexapod
    from motion_cueing.mpc_params import MpcParams
    from motion_cueing.params import WashoutParams
    from washout_tuner.chain import Weights
    from washout_tuner.problem import Scenario
    from washout_tuner.reporting import scenario_report
    from washout_tuner.scenarios import road_bumps
    hx = Hexapod(truck_cab_hexapod())
    scen = Scenario('road_bumps', *road_bumps())
    felt = {}
    for split in (1.0, 0.0):
        p = MpcParams.defaults().with_values({'heave.split_frequency': split})
        r, _ = scenario_report(p, scen, hx, 'linear', Weights(), reference=WashoutParams())
        felt[split] = r['axes']['z']
        assert r['feasible']
    assert felt[1.0]['vehicle_correlation'] >= 0.9
    assert abs(felt[1.0]['vehicle_delay']) <= 0.02
    assert felt[0.0]['vehicle_correlation'] < 0.5
    assert felt[1.0]['vehicle_rms_error'] < 0.5 * felt[0.0]['vehicle_rms_error']


def test_the_comparison_plots_the_axes_the_criteria_count():
    """road_bumps: its heave (x and y are empty); a lane change, random_linear, nothing
    above the 0.5 m/s² peak: x and y (a false x cue on a lane change shows)."""
    from washout_tuner.comparison import plotted_axes
    from washout_tuner.scenarios import lane_change, random_linear, road_bumps
    assert plotted_axes(road_bumps()[1][:, :3]) == [2]
    assert plotted_axes(lane_change()[1][:, :3]) == [0, 1]
    assert plotted_axes(random_linear()[1][:, :3]) == [0, 1]
    assert plotted_axes(np.zeros((10, 3))) == [0, 1]


def test_a_panel_where_nothing_is_felt_is_drawn_at_the_threshold_s_scale():
    """Numerical noise (1e-15) on an axis the vehicle does not use is drawn within
    ±0.5 m/s², not autoscaled to fill the panel; a cue of 0.3 m/s² is autoscaled."""
    from washout_tuner.comparison import quiet_limits
    t = np.linspace(0.0, 10.0, 1001)
    noise = 1e-15 * np.sin(37.0 * t)
    assert quiet_limits([np.zeros_like(t), noise]) == (-0.5, 0.5)
    assert quiet_limits([np.zeros_like(t), 0.3 * np.sin(t)]) is None


def test_variants_over_several_sets_sums_their_tallies(capsys, monkeypatch):
    """--set A,B prints each set's lines and tallies under its name, then their sum, which
    equals the two tallies added; "choice" names the six sets the presets were chosen on;
    an unknown name among them is refused by argparse (exit 2)."""
    from washout_tuner import variants as v
    from washout_tuner.scenarios import braking, unit_step
    short = {'a': lambda: {'step': unit_step(duration=4.0)},
             'b': lambda: {'step': unit_step(duration=4.0),
                           'braking': braking(duration=6.0)}}
    monkeypatch.setattr(v, 'SETS', {**v.SETS, **short})
    washout = str(Path(__file__).resolve().parents[2] / 'motion_cueing' / 'config'
                  / 'washout.yaml')
    assert v.main([washout, 'default', '--set', 'a,b', '--jobs', '1']) == 0
    out = capsys.readouterr().out.splitlines()
    tallies = [line for line in out if line.startswith('default: ')]
    assert out[0] == '[a]' and '[b]' in out and out[-2] == '[a,b]'
    counts = [tuple(int(w) for w in line.split() if w.isdigit()) for line in tallies]
    assert len(counts) == 3 and counts[0][0] == 1 and counts[1][0] == 2   # axes counted
    assert counts[2] == tuple(a + b for a, b in zip(counts[0], counts[1]))
    assert v.set_names('choice') == list(v.CHOICE) and v.set_names('holdout9,shipped') == [
        'holdout9', 'shipped']
    with pytest.raises(SystemExit) as exc:
        v.main([washout, '--set', 'a,unseen'])
    assert exc.value.code == 2


def test_variants_shared_among_processes_gives_the_lines_and_rows_of_one(monkeypatch):
    """--jobs 2: the manoeuvres of all the sets run in two processes, and the lines and
    rows come out equal, in the same order, to those of one process."""
    from hexapod_kinematics.geometry import truck_cab_hexapod
    from hexapod_kinematics.kinematics import Hexapod
    from motion_cueing.mpc_params import MpcParams
    from motion_cueing.params import WashoutParams
    from washout_tuner import variants as v
    from washout_tuner.scenarios import braking, unit_step
    short = {'a': lambda: {'step': unit_step(duration=3.0)},
             'b': lambda: {'braking': braking(duration=4.0),
                           'step down': (unit_step(duration=3.0)[0],
                                         -unit_step(duration=3.0)[1])}}
    monkeypatch.setattr(v, 'SETS', {**v.SETS, **short})
    mpcs, hx = {'default': MpcParams.defaults()}, Hexapod(truck_cab_hexapod())
    one = v.compare_sets(WashoutParams(), mpcs, hx, ['a', 'b'], jobs=1)
    two = v.compare_sets(WashoutParams(), mpcs, hx, ['a', 'b'], jobs=2)
    assert [r.manoeuvre for r in one['b'][1]] == ['braking', 'step down']
    assert one == two and len(one['a'][0]) == 1 and len(one['b'][0]) == 2


def test_variants_refuses_an_mpc_without_a_label_or_a_label_given_twice(capsys):
    """A second MPC under the same label would replace the first's lines unseen."""
    from washout_tuner import variants as v
    config = Path(__file__).resolve().parents[2] / 'motion_cueing' / 'config'
    washout, preview = str(config / 'washout.yaml'), str(config / 'mpc_preview.yaml')
    for mpcs in ([f'={preview}'], ['a='], [f'a={preview}', f'a={preview}'],
                 ['default', 'default']):
        assert v.main([washout, *mpcs, '--set', 'shipped']) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith('variants: error: ')
