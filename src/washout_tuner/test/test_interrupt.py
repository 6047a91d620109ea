"""Ctrl-C on the tuner's tools: SIGINT to the whole process group, as a terminal sends it
to the tool and its worker processes alike.  Before the workers left SIGINT to the main
process, ``tune --workers 2`` printed the workers' tracebacks and then waited for their
lost results for ever."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from washout_tuner.bags import write_accel_bag
from washout_tuner.scenarios import SCENARIOS

TUNE = 'import sys; from washout_tuner.cli import tune_main; sys.exit(tune_main())'


def _tune(out: Path, bag: Path, *extra: str) -> subprocess.Popen:
    # the MPC, so that a generation takes long enough (about a second) to be stopped in
    return subprocess.Popen(
        [sys.executable, '-c', TUNE, '--algorithm', 'mpc', '--bag', str(bag),
         '--population', '8', '--generations', '3', '--workers', '2', '--out', str(out),
         *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True, env={**os.environ, 'PYTHONPATH': os.pathsep.join(sys.path)})


def _tuning_under_way(tmp_path: Path) -> tuple[subprocess.Popen, Path, Path]:
    """(the process, its --out, its bag) once the first generation is saved."""
    t, u = SCENARIOS['braking']()
    bag = tmp_path / 'braking'
    # 16 s: a generation takes about a second even where repeated genes keep their score
    # (at 8 s, three generations could end within the 0.3 s the tests wait)
    write_accel_bag(bag, t[:1601], u[:1601])
    out = tmp_path / 'tuned'
    proc = _tune(out, bag)
    deadline = time.monotonic() + 120.0
    while not (out / 'checkpoint.pkl').exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert (out / 'checkpoint.pkl').exists(), proc.communicate(timeout=60)
    return proc, out, bag


def _ends_within(proc: subprocess.Popen, seconds: float, what: str) -> str:
    """Its stderr once it has ended, or the test fails (and the group is killed)."""
    try:
        return proc.communicate(timeout=seconds)[1]
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        raise AssertionError(f'tune did not end within {seconds:g} s of {what}') from None


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
        return True
    except ProcessLookupError:
        return False


def test_ctrl_c_stops_a_tuning_and_its_workers_at_once_and_resume_finishes_it(tmp_path):
    proc, out, bag = _tuning_under_way(tmp_path)
    time.sleep(0.3)                                  # into the next generation's scoring
    os.killpg(proc.pid, signal.SIGINT)
    err = _ends_within(proc, 20.0, 'Ctrl-C')
    assert proc.returncode == 130, err
    assert 'Traceback' not in err, err
    assert err.strip().splitlines()[-1] == (f'tune: interrupted: {out / "checkpoint.pkl"} '
                                            'holds the generations done; --resume goes on '
                                            'from them')
    time.sleep(0.5)
    assert not _group_alive(proc.pid), 'a worker outlived the tuning'
    assert not (out / 'tuned.yaml').exists()
    resumed = _tune(out, bag, '--resume')
    _, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err
    whole = _tune(tmp_path / 'whole', bag)
    _, err = whole.communicate(timeout=300)
    assert whole.returncode == 0, err
    assert (out / 'tuned.yaml').read_text() == (tmp_path / 'whole' / 'tuned.yaml').read_text()


def test_ctrl_c_after_the_last_generation_says_resume_writes_the_result(tmp_path,
                                                                       monkeypatch, capsys):
    """Stopped while the report is made (every generation saved): the line says so, and
    --resume writes what a run left alone writes."""
    from washout_tuner import cli, reporting
    t, u = SCENARIOS['braking']()
    bag = tmp_path / 'braking'
    write_accel_bag(bag, t[:401], u[:401])
    args = ['--bag', str(bag), '--population', '4', '--generations', '2', '--workers', '1']
    real = reporting.tune_report

    def stopped(*a, **k):
        raise KeyboardInterrupt
    monkeypatch.setattr(reporting, 'tune_report', stopped)
    assert cli.tune_main([*args, '--out', str(tmp_path / 'stopped')]) == 130
    checkpoint = tmp_path / 'stopped' / 'checkpoint.pkl'
    assert capsys.readouterr().err.strip().splitlines()[-1] == (
        f'tune: interrupted: {checkpoint} holds every generation; --resume writes the '
        'tuned parameters from it')
    assert not (tmp_path / 'stopped' / 'tuned.yaml').exists()
    monkeypatch.setattr(reporting, 'tune_report', real)
    assert cli.tune_main([*args, '--out', str(tmp_path / 'stopped'), '--resume']) == 0
    assert cli.tune_main([*args, '--out', str(tmp_path / 'whole')]) == 0
    assert (tmp_path / 'stopped' / 'tuned.yaml').read_text() == \
        (tmp_path / 'whole' / 'tuned.yaml').read_text()


def test_make_bags_stopped_while_writing_leaves_no_short_bag(tmp_path, monkeypatch):
    from washout_tuner import make_bags
    real = make_bags.write_accel_bag

    def stopped(path, t, u):                # Ctrl-C with a tenth of the bag written
        real(path, t[:t.size // 10], u[:t.size // 10])
        raise KeyboardInterrupt
    monkeypatch.setattr(make_bags, 'write_accel_bag', stopped)
    assert make_bags.main(['--out', str(tmp_path), '--only', 'braking']) == 130
    assert not (tmp_path / 'braking').exists()
    monkeypatch.setattr(make_bags, 'write_accel_bag', real)
    assert make_bags.main(['--out', str(tmp_path), '--only', 'braking']) == 0
    from washout_tuner.bags import read_scenario
    t = read_scenario(tmp_path / 'braking')[0]
    assert t.size == SCENARIOS['braking']()[0].size
    assert sorted(p.name for p in tmp_path.iterdir()) == ['braking']


def test_a_worker_killed_mid_tuning_is_one_error_line_not_a_hang(tmp_path):
    proc, _, _ = _tuning_under_way(tmp_path)
    children = Path(f'/proc/{proc.pid}/task/{proc.pid}/children').read_text().split()
    assert children, proc.communicate(timeout=60)
    os.kill(int(children[0]), signal.SIGKILL)        # as the out-of-memory killer would
    err = _ends_within(proc, 20.0, 'its worker killed')
    assert proc.returncode == 2, err
    assert err.strip().splitlines()[-1] == ('tune: error: a worker process died (killed, '
                                            'or out of memory?)')
    time.sleep(0.5)
    assert not _group_alive(proc.pid), 'a worker outlived the tuning'


def test_sigterm_to_the_tool_alone_ends_it_and_its_workers_the_same_clean_way(tmp_path):
    proc, out, _ = _tuning_under_way(tmp_path)      # `timeout` and `kill` signal it alone
    os.kill(proc.pid, signal.SIGTERM)
    err = _ends_within(proc, 20.0, 'SIGTERM')
    assert proc.returncode == 143, err
    assert 'Traceback' not in err, err
    assert err.strip().splitlines()[-1].startswith(f'tune: interrupted: {out}')
    time.sleep(0.5)
    assert not _group_alive(proc.pid), 'a worker outlived the tuning'
