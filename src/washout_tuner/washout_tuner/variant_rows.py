"""The rows of ``variants --rows`` (one per MPC, manoeuvre and counted axis) and
``variants_diff``, which compares the MPCs of one or more such files axis by axis.

Why: a choice among presets or parameter values (README, "Where it stands") is made by
running ``variants`` on the choice sets once per candidate and comparing the counts, the
sums of the RMS errors, the false and spurious cues and the axes whose verdict changes.
The printed lines are for reading; the rows are for that comparison, so that it is
made the same way each time rather than by hand.

    ros2 run washout_tuner variants tuned.yaml base=a.yaml cand=b.yaml --set choice \\
        --rows choice.csv
    ros2 run washout_tuner variants_diff choice.csv            # cand against base
    ros2 run washout_tuner variants_diff before.csv after.csv  # the same labels, two runs
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import dataclass, fields
from pathlib import Path

from motion_common.ros.cli import fail, offline_tool, output_file_problem


@dataclass(frozen=True)
class Row:
    """One counted axis of one MPC on one manoeuvre (driver.driver_view's figures)."""
    label: str
    set: str
    manoeuvre: str
    axis: str
    rms: float              # m/s², the cue's RMS error against the vehicle's acceleration
    classical_rms: float    # m/s², the tuned classical filter's on the same axis
    correlation: float
    delay: float            # s, positive: the cue late
    false_cues: float       # share of the time felt opposite to the vehicle
    spurious_cues: float    # share of the time felt while the vehicle's is below 0.1 m/s²
    meets: bool             # the criteria (driver.meets)

    @property
    def lower(self) -> bool:
        """Whether the RMS error is below the classical filter's."""
        return self.rms < self.classical_rms

    @property
    def key(self) -> tuple[str, str, str]:
        return self.set, self.manoeuvre, self.axis


FIELDS = [f.name for f in fields(Row)]
_NUMBERS = ('rms', 'classical_rms', 'correlation', 'delay', 'false_cues', 'spurious_cues')


def check_rows_path(path: str) -> None:
    """A ValueError if ``path`` cannot take a new rows file (write_rows), before the run."""
    problem = output_file_problem(path, new_only=True)
    if problem:
        raise ValueError(f'--rows {problem}')


def write_rows(path: str | Path, rows: list[Row]) -> None:
    """The rows to a new file (FileExistsError if ``path`` exists: nothing is lost)."""
    with open(path, 'x', newline='', encoding='utf-8') as f:
        w = csv.writer(f)
        w.writerow(FIELDS)
        for r in rows:
            w.writerow([repr(v) if isinstance(v, float) else int(v) if isinstance(v, bool)
                        else v for v in (getattr(r, n) for n in FIELDS)])


def read_rows(path: str | Path) -> list[Row]:
    """The rows of one file; a ValueError that names the file (and the line) otherwise."""
    try:
        with open(path, newline='', encoding='utf-8') as f:
            return _rows_of(path, csv.DictReader(f))
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ValueError(f'{path}: not a text file of rows ({exc})') from None


def _rows_of(path: str | Path, reader: csv.DictReader) -> list[Row]:
    missing = [n for n in FIELDS if n not in (reader.fieldnames or [])]
    if missing:
        raise ValueError(f'{path}: not the rows of variants --rows (no column '
                         f'{", ".join(missing)})')
    out = []
    for line, raw in enumerate(reader, start=2):
        try:
            values = {n: raw[n] for n in FIELDS}
            if None in raw.values() or None in raw:     # csv's marks of a short, long row
                given = sum(v is not None for k, v in raw.items() if k is not None)
                raise ValueError(f'{given + len(raw.get(None) or [])} fields where the '
                                 f'header has {len(reader.fieldnames)} (a file cut short, '
                                 'or edited?)')
            for n in _NUMBERS:
                values[n] = float(values[n])
            if values['meets'] not in ('0', '1'):
                raise ValueError(f'meets is {values["meets"]!r}, not 0 or 1')
            values['meets'] = values['meets'] == '1'
        except (TypeError, ValueError) as exc:
            raise ValueError(f'{path}, line {line}: {exc}') from None
        out.append(Row(**values))
    return out


@dataclass(frozen=True)
class Summary:
    axes: int
    meeting: int
    meeting_lower: int      # meeting the criteria with the lower RMS error
    rms_sum: float
    false_mean: float       # share of the time, mean over the axes
    spurious_mean: float


def summarize(rows: list[Row]) -> Summary:
    n = len(rows)
    return Summary(n, sum(r.meets for r in rows), sum(r.meets and r.lower for r in rows),
                   math.fsum(r.rms for r in rows),
                   math.fsum(r.false_cues for r in rows) / n if n else 0.0,
                   math.fsum(r.spurious_cues for r in rows) / n if n else 0.0)


def file_names(paths: list[str]) -> list[str]:
    """A short name per file that tells them apart: its stem, or with as many of its
    folders as it takes (``h15/road`` and ``h2/road``, ``speed``); a ValueError for one
    file given twice."""
    parts = [Path(p).resolve().with_suffix('').parts for p in paths]
    if len(set(parts)) < len(parts):
        raise ValueError('one file is given twice')
    names = []
    for i, mine in enumerate(parts):
        depth = 1
        while any(other[-depth:] == mine[-depth:] for j, other in enumerate(parts) if j != i):
            depth += 1
        names.append('/'.join(mine[-depth:]))
    return names


def labelled(files: dict[str, list[Row]]) -> dict[str, dict[tuple, Row]]:
    """Label → key → row over several files (by their names: file_names); a label that
    is in more than one file is named by its file too (``name/label``), so that two runs
    of one preset compare."""
    seen: dict[str, int] = {}
    for rows in files.values():
        for label in {r.label for r in rows}:
            seen[label] = seen.get(label, 0) + 1
    out: dict[str, dict[tuple, Row]] = {}
    for stem, rows in files.items():
        for r in rows:
            name = f'{stem}/{r.label}' if seen[r.label] > 1 else r.label
            if r.key in out.setdefault(name, {}):
                raise ValueError(f'{name}: {r.manoeuvre} {r.axis} is given twice')
            out[name][r.key] = r
    return out


def differences(by_label: dict[str, dict[tuple, Row]], base: str, rms_tol: float,
                false_tol: float) -> list[tuple[tuple, dict[str, Row]]]:
    """The axes every label has where some label's verdict differs from ``base``'s, or
    its RMS error by more than ``rms_tol`` (m/s²), or its false cues by more than
    ``false_tol`` (share of the time)."""
    common = set.intersection(*(set(rows) for rows in by_label.values()))
    out = []
    for key in sorted(common):
        cells = {label: rows[key] for label, rows in by_label.items()}
        b = cells[base]
        if any(c.meets != b.meets or abs(c.rms - b.rms) > rms_tol
               or abs(c.false_cues - b.false_cues) > false_tol for c in cells.values()):
            out.append((key, cells))
    return out


def _cell(label: str, r: Row) -> str:
    return (f"{label} {r.rms:.3f}{' ↓' if r.lower else ''}, {r.correlation:.2f}, "
            f"{r.delay:+.2f} s, {100 * r.false_cues:.1f} % / {100 * r.spurious_cues:.1f} % "
            f"{'✓' if r.meets else '✗'}")


def report(by_label: dict[str, dict[tuple, Row]], base: str, rms_tol: float,
           false_tol: float) -> list[str]:
    lines = []
    for label, rows in by_label.items():
        s = summarize(list(rows.values()))
        lines.append(f'{label}: {s.meeting} of {s.axes} axes meet the criteria, '
                     f'{s.meeting_lower} of them with an RMS error below the classical '
                     f"filter's; RMS errors' sum {s.rms_sum:.3f}, false cues "
                     f'{100 * s.false_mean:.2f} %, spurious {100 * s.spurious_mean:.2f} % '
                     'on average')
    diff = differences(by_label, base, rms_tol, false_tol)
    lines.append(f"{len(diff)} {'axis differs' if len(diff) == 1 else 'axes differ'} from "
                 f'{base} (a verdict, the RMS error by more '
                 f'than {rms_tol:g} m/s² or the false cues by more than '
                 f'{100 * false_tol:g} % of the time):')
    for (which, name, axis), cells in diff:
        lines.append(f'{which}/{name} {axis}: ' + ' | '.join(_cell(k, r)
                                                            for k, r in cells.items()))
    return lines


@offline_tool('variants_diff')
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='variants_diff', description=__doc__.split('\n\n')[0])
    ap.add_argument('rows', nargs='+', help='files of variants --rows')
    ap.add_argument('--base', help='the label the others are compared with (default: the '
                    'first file\'s first)')
    ap.add_argument('--rms-tol', type=float, default=0.005, metavar='E',
                    help='an RMS error counts as changed beyond E m/s² (default 0.005)')
    ap.add_argument('--false-tol', type=float, default=0.3, metavar='P',
                    help='false cues count as changed beyond P %% of the time (default 0.3)')
    args = ap.parse_args(argv)
    try:
        for name, v in (('--rms-tol', args.rms_tol), ('--false-tol', args.false_tol)):
            if not math.isfinite(v) or v < 0.0:
                raise ValueError(f'{name} {v:g}: must be finite and at least 0')
        names = file_names(args.rows)
        files = {name: read_rows(p) for name, p in zip(names, args.rows)}
        empty = [p for p, rows in zip(args.rows, files.values()) if not rows]
        if empty:
            raise ValueError(f'{", ".join(empty)}: no rows')
        by_label = labelled(files)
        base = args.base or next(iter(by_label))
        if base not in by_label:
            raise ValueError(f'--base {base}: no such label (labels: {", ".join(by_label)})')
    except (OSError, ValueError) as exc:
        return fail('variants_diff', exc)
    print('\n'.join(report(by_label, base, args.rms_tol, args.false_tol / 100.0)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
