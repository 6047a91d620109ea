"""variants --rows and variants_diff: the rows written as variants counts them, and the
comparison's figures against sums made by hand."""
import numpy as np
import pytest

from washout_tuner import variant_rows as vr


def _row(label: str, name: str, axis: str, rms: float, meets: bool = True,
         false: float = 0.0, spurious: float = 0.0, classical: float = 1.0) -> vr.Row:
    return vr.Row(label, 'choice', name, axis, rms, classical, 0.9, 0.05, false, spurious,
                  meets)


BASE = [_row('base', 'braking', 'x', 1.25, classical=1.24),
        _row('base', 'lane change', 'y', 0.50, false=0.004, spurious=0.02),
        _row('base', 'stop and go', 'x', 0.73, meets=False, false=0.027)]
CAND = [_row('cand', 'braking', 'x', 1.252, classical=1.24),
        _row('cand', 'lane change', 'y', 0.49, false=0.004, spurious=0.03),
        _row('cand', 'stop and go', 'x', 0.70, false=0.0)]


def test_the_summary_is_the_counts_and_sums_made_by_hand():
    s = vr.summarize(BASE)
    assert (s.axes, s.meeting, s.meeting_lower) == (3, 2, 1)    # only the lane change
    assert s.rms_sum == pytest.approx(2.48)
    assert s.false_mean == pytest.approx(0.031 / 3)
    assert s.spurious_mean == pytest.approx(0.02 / 3)


def test_the_axes_that_differ_are_a_verdict_an_rms_or_a_false_cue_beyond_the_tolerance():
    by_label = vr.labelled({'run': BASE + CAND})
    keys = [key for key, _ in vr.differences(by_label, 'base', 0.005, 0.003)]
    # braking: 0.002 apart (within); lane change 0.01 apart; stop and go's verdict
    assert keys == [('choice', 'lane change', 'y'), ('choice', 'stop and go', 'x')]
    keys = [key for key, _ in vr.differences(by_label, 'base', 0.05, 0.003)]
    assert keys == [('choice', 'stop and go', 'x')]


def test_rows_written_are_read_back_equal_and_a_bad_file_is_named(tmp_path):
    path = tmp_path / 'rows.csv'
    vr.write_rows(path, BASE)
    assert vr.read_rows(path) == BASE
    text = path.read_text().splitlines()
    (tmp_path / 'bad.csv').write_text('\n'.join(text[:2] + [text[2].replace('0.5', 'x')]))
    with pytest.raises(ValueError, match='bad.csv, line 3'):
        vr.read_rows(tmp_path / 'bad.csv')
    (tmp_path / 'other.csv').write_text('a,b\n1,2\n')
    with pytest.raises(ValueError, match='no column label'):
        vr.read_rows(tmp_path / 'other.csv')
    fields = text[2].split(',')                     # a row cut short, one run on
    (tmp_path / 'cut.csv').write_text('\n'.join(text[:2] + [','.join(fields[:7])]))
    with pytest.raises(ValueError, match=f'cut.csv, line 3: 7 fields where the header has '
                                         f'{len(fields)}'):
        vr.read_rows(tmp_path / 'cut.csv')
    (tmp_path / 'long.csv').write_text('\n'.join(text[:2] + [text[2] + ',1,2']))
    with pytest.raises(ValueError, match=f'{len(fields) + 2} fields where'):
        vr.read_rows(tmp_path / 'long.csv')


def test_the_same_label_in_two_runs_is_named_by_its_file(tmp_path, capsys):
    before = [_row('standstill', r.manoeuvre, r.axis, r.rms, r.meets, r.false_cues)
              for r in BASE]
    after = [_row('standstill', r.manoeuvre, r.axis, r.rms, r.meets, r.false_cues)
             for r in CAND]
    vr.write_rows(tmp_path / 'before.csv', before)
    vr.write_rows(tmp_path / 'after.csv', after)
    assert vr.main([str(tmp_path / 'before.csv'), str(tmp_path / 'after.csv')]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith('before/standstill: 2 of 3 axes meet the criteria, 1 of them')
    # the braking's 1.252 is above its classical 1.24; the other two below their 1.0
    assert out[1].startswith('after/standstill: 3 of 3 axes meet the criteria, 2 of them')
    assert "sum 2.442" in out[1]
    assert out[2].startswith('2 axes differ from before/standstill')
    assert vr.main([str(tmp_path / 'before.csv'), '--base', 'nope']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('variants_diff: error: --base nope')


def test_files_of_one_name_are_told_apart_by_their_folders():
    assert vr.file_names(['a/h15/road.csv', 'a/h2/road.csv', 'speed.csv']) == \
        ['h15/road', 'h2/road', 'speed']
    assert vr.file_names(['x/road.csv', 'y.csv']) == ['road', 'y']
    with pytest.raises(ValueError, match='given twice'):
        vr.file_names(['road.csv', './road.csv'])


def test_variants_writes_a_row_per_counted_axis_as_it_prints(tmp_path, monkeypatch, capsys):
    """A 6 s braking step through the MPC defaults: the row's figures are the printed
    line's; a folder, or a file that exists, given as the rows' file is refused before
    the run (an earlier run's rows are kept)."""
    from washout_tuner import scenarios as sc
    from washout_tuner import variants as v
    t, u = sc.unit_step()
    short = (t[:601], -2.0 * u[:601])
    monkeypatch.setitem(v.SETS, 'tiny', lambda: {'a braking step': short})
    classical = tmp_path / 'washout.yaml'
    classical.write_text('washout:\n  ros__parameters: {}\n')
    rows = tmp_path / 'rows.csv'
    assert v.main([str(classical), '--set', 'tiny', '--rows', str(rows)]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    (row,) = vr.read_rows(rows)
    assert (row.label, row.set, row.manoeuvre, row.axis) == ('default', 'tiny',
                                                             'a braking step', 'x')
    assert f'default x: {row.rms:.3f}' in line and f'{row.delay:+.2f} s' in line
    assert (' ✓' in line) == row.meets and np.isfinite(row.correlation)
    for given, why in ((tmp_path, 'a folder, not a file'), (rows, 'exists')):
        assert v.main([str(classical), '--set', 'tiny', '--rows', str(given)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and why in err[0]
    assert vr.read_rows(rows) == [row]                      # the earlier rows kept
