"""preset_search: its margins against hand-worked numbers, and a whole small search whose
best.yaml loads into mpc_cueing."""
import json
import math

import numpy as np
import pytest

from motion_cueing.mpc_params import load_mpc_params_file
from washout_tuner.bags import write_accel_bag
from washout_tuner.preset_search import RANGES, draw, draw_around, margins, score
from washout_tuner.scenarios import unit_step


def _axis(corr: float, delay: float, false: float, rms: float, peak: float = 1.0) -> dict:
    return {'vehicle_correlation': corr, 'vehicle_delay': delay, 'false_cues': false,
            'vehicle_rms_error': rms, 'vehicle_peak': peak}


def test_each_margin_is_in_units_of_its_tolerance():
    # corr 0.9: (0.9 − 0.8)/0.2; delay −0.05 s: (0.15 − 0.05)/0.15; 1 %: (2 − 1)/2;
    # RMS 0.9 against 1.0: 10 × 0.1/1.0
    assert margins(_axis(0.9, -0.05, 0.01, 0.9), 1.0) == pytest.approx(
        [0.5, 2.0 / 3.0, 0.5, 1.0])
    assert margins(_axis(0.9, math.nan, 0.0, 0.5), 1.0)[1] == -1.0    # no clear delay


def test_the_score_counts_axes_meeting_all_four_and_caps_what_is_far_inside():
    classical = {'a': {'axes': {'x': _axis(0, 0, 0, 1.0), 'y': _axis(0, 0, 0, 1.0),
                                'z': _axis(0, 0, 0, 1.0)}}}
    reports = {'a': {'axes': {'x': _axis(0.99, 0.0, 0.0, 0.1),      # far inside: 0.5
                              'y': _axis(0.9, 0.0, 0.0, 1.05),       # RMS above: −0.5
                              'z': _axis(0.1, 9.0, 1.0, 9.0, peak=0.4)}}}   # not counted
    met, soft = score(reports, classical)
    assert met == 1 and soft == pytest.approx(0.5 - 0.5)


def test_draws_lie_in_their_ranges_and_some_have_persistence_off():
    rng = np.random.default_rng(3)
    draws = [draw(rng) for _ in range(200)]
    for k, (lo, hi) in RANGES.items():
        assert all(lo <= d[k] <= hi for d in draws if not (k == 'prediction_persistence'
                                                              and d[k] == 0.0))
    off = sum(d['prediction_persistence'] == 0.0 for d in draws)
    assert 20 <= off <= 60          # a fifth of 200, give or take


def test_draws_around_a_set_scatter_log_normally_about_it():
    """log(v / centre) ~ N(0, spread²): its mean near 0 and its spread near the asked one
    over 2 000 draws (standard errors 0.002 and 0.0016 at 0.1); a persistence of 0 stays
    off; nothing leaves the parameter's valid range."""
    from motion_cueing.mpc_params import MpcParams, spec_of
    centre = MpcParams.defaults().with_values({'prediction_persistence': 0.4})
    rng = np.random.default_rng(5)
    draws = [draw_around(rng, centre, 0.1) for _ in range(2000)]
    for k in RANGES:
        r = np.log([d[k] / centre.get(k) for d in draws])
        assert abs(r.mean()) < 0.01 and abs(r.std() - 0.1) < 0.01, k
        spec = spec_of(k)
        assert all(spec.low <= d[k] <= spec.high for d in draws)
    off = MpcParams.defaults()                       # persistence 0: off
    assert draw_around(rng, off, 0.5)['prediction_persistence'] == 0.0


def test_the_check_set_is_the_variants_but_their_road_bumps_scored_beside_the_bags(tmp_path):
    from washout_tuner.preset_search import _Bags, check_set
    from washout_tuner.variants import variants
    from motion_cueing.params import WashoutParams
    extra = check_set()
    assert set(extra) == {k for k in variants() if 'road_bumps' not in k} and len(extra) == 9
    t, u = unit_step()
    write_accel_bag(tmp_path / 'step', t[:600], u[:600])
    one = {'step of 2 m/s²': extra['step of 2 m/s²']}
    bags = _Bags([str(tmp_path / 'step')], WashoutParams(), one)
    assert set(bags.scenarios) == {'step', 'step of 2 m/s²'}
    assert set(bags.classical) == {'step', 'step of 2 m/s²'}


def test_a_small_search_writes_every_candidate_and_a_loadable_best(tmp_path, capsys):
    from washout_tuner.preset_search import main
    from motion_cueing.params import WashoutParams, write_params_file
    t, u = unit_step()
    write_accel_bag(tmp_path / 'step', t[:600], u[:600])
    write_params_file(str(tmp_path / 'classical.yaml'), WashoutParams())
    out = tmp_path / 'out'
    assert main([str(tmp_path / 'classical.yaml'), '--bag', str(tmp_path / 'step'),
                 '--samples', '2', '--jobs', '1', '--output', str(out)]) == 0
    rows = [json.loads(line) for line in (out / 'candidates.jsonl').read_text().splitlines()]
    assert len(rows) == 2 and all('step x' in r['axes'] for r in rows)
    best = max(rows, key=lambda r: (r['met'], r['soft']))
    p = load_mpc_params_file(str(out / 'best.yaml'))
    assert p.persistence == pytest.approx([best['values']['prediction_persistence']] * 3)
    (tmp_path / 'base.yaml').write_text('mpc_cueing:\n  ros__parameters:\n'
                                        '    prediction_preview: 0.2\n')
    kept = (out / 'candidates.jsonl').read_text()
    assert main([str(tmp_path / 'classical.yaml'), '--bag', str(tmp_path / 'step'),
                 '--samples', '1', '--jobs', '1', '--output', str(out)]) == 2
    assert 'not overwritten' in capsys.readouterr().err          # the earlier search kept
    assert (out / 'candidates.jsonl').read_text() == kept
    assert main([str(tmp_path / 'classical.yaml'), '--bag', str(tmp_path / 'step'),
                 '--samples', '1', '--jobs', '1', '--output', str(tmp_path / 'on_base'),
                 '--base', str(tmp_path / 'base.yaml')]) == 0
    assert load_mpc_params_file(str(tmp_path / 'on_base' / 'best.yaml')).preview == 0.2
    assert main([str(tmp_path / 'classical.yaml'), '--bag', str(tmp_path / 'step'),
                 '--samples', '1', '--jobs', '1', '--output', str(tmp_path / 'around'),
                 '--spread', '0.2', '--base', str(tmp_path / 'base.yaml')]) == 0
    first = json.loads((tmp_path / 'around' / 'candidates.jsonl').read_text().splitlines()[0])
    assert first['values']['prediction_decay'] == 0.8       # the base itself comes first
    assert main([str(tmp_path / 'classical.yaml'), '--bag', str(tmp_path / 'nope')]) == 2
    assert capsys.readouterr().err.strip().splitlines()[-1].startswith('preset_search: error:')
