"""``ros2 run washout_tuner make_bags --out DIR``: the scenario generators (scenarios.py)
written as bags (/vehicle/accel, AccelStamped, 100 Hz), each with the --initial-speed a
tool needs to tell its brakings' stops from it; with --input-noise SIGMA, white noise of
that RMS (m/s²) on x and y (input_noise.py, seeded by the scenario's name as in
``variants --input-noise``): a noisy vehicle model or sensor, for the live graph
(mpc_cueing's input.noise, input.noise_window).  A bag that exists is kept unless
--force; a folder that cannot be written is one line ``make_bags: error: …``, exit 2.
"""
from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from motion_common.ros.cli import fail, offline_tool, own_args

from .bags import write_accel_bag
from .errors import ToolError
from .input_noise import check_sigma, with_noise
from .reporting import output_folder
from .scenarios import SCENARIOS, initial_speed


def write_bags(out: Path, names: list[str], force: bool, noise: float = 0.0) -> None:
    """Write each named scenario's bag into ``out``, printing a line per bag.  A bag is
    written in ``out/.writing/`` and moved into place when complete, so that a run stopped
    half-way (Ctrl-C, a full disk) leaves no short bag that a next run would keep.  An
    ``out`` that is a file is refused in one line (output_folder), and left alone.
    ``noise``: the RMS (m/s²) of white noise on x and y (the speed told is the clean
    series', the vehicle's own)."""
    check_sigma(noise)
    out = output_folder(out)
    staging = out / '.writing'
    for name in names:
        t, u = series = SCENARIOS[name]()
        v0 = initial_speed(series)
        path = out / name
        if path.exists() and not force:
            print(f'{path}: exists, kept (use --force to replace)')
            continue
        shutil.rmtree(staging, ignore_errors=True)
        staging.mkdir()
        write_accel_bag(staging / name, t, with_noise(u, noise, name))
        if path.exists():
            shutil.rmtree(path)
        (staging / name).rename(path)
        staging.rmdir()
        print(f'{path}: {t.size} samples, {t[-1]:.1f} s; --initial-speed '
              f'{name}={"none" if v0 is None else f"{v0:.4g}"}')


@offline_tool('make_bags')
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='make_bags', description='Write the scenario bags '
                                 '(/vehicle/accel, AccelStamped, 100 Hz) into a folder.')
    ap.add_argument('--out', required=True)
    ap.add_argument('--only', action='append', choices=sorted(SCENARIOS))
    ap.add_argument('--force', action='store_true', help='replace existing bags')
    ap.add_argument('--input-noise', type=float, default=0.0, metavar='SIGMA',
                    help='white noise of this RMS (m/s^2) on x and y, as variants '
                    '--input-noise puts on (default 0: none)')
    args = ap.parse_args(own_args(argv))
    try:
        write_bags(Path(args.out), args.only or sorted(SCENARIOS), args.force,
                   args.input_noise)
    except (ToolError, ValueError, OSError) as exc:
        return fail('make_bags', exc)
    return 0


if __name__ == '__main__':
    sys.exit(main())
