"""What a driver feels in the first seconds of a noisy odometry, the truck standing still.

  python3 test/helpers/noisy_start.py [SIGMA]     (in the workspace: source scripts/env.sh)

White noise of SIGMA m/s (default 0.01) on v_x and v_y of a truck standing still for 6 s,
at 100 Hz, through vehicle_input's core (odometry_rate.VelocityRate), then the MPC (its
defaults and config/mpc_standstill.yaml) on the linear tier.  Per seed, the largest
acceleration sent (m/s², x or y) in 0-0.5 s, 0.5-1 s and 2-6 s, and the largest specific
force felt at the head in x or y (m/s²) in 0-1 s, 1-2 s and 2-6 s: the vehicle's is 0,
the threshold 0.1.  README, "A noisy speed".
"""
import sys
from pathlib import Path

import numpy as np

from hexapod_kinematics.geometry import HexapodGeometry
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.mpc_params import MpcParams, load_mpc_params_file
from motion_cueing.odometry_rate import VelocityRate
from washout_tuner.chain import evaluate_batch

ROOT = Path(__file__).resolve().parents[2]
DT = 0.01


def largest(x: np.ndarray, t: np.ndarray, spans) -> str:
    """The largest |x| of x or y within each span (s), as 'a, b, c'."""
    m = np.abs(x[:, :2]).max(axis=1)
    return ', '.join(f'{m[(t >= lo) & (t < hi)].max():.2f}' for lo, hi in spans)


def main() -> None:
    sigma = float(sys.argv[1]) if len(sys.argv) > 1 else 0.01
    hexapod = Hexapod(HexapodGeometry.from_yaml(
        str(ROOT / 'src/hexapod_kinematics/config/hexapod.yaml')))
    presets = {'defaults': MpcParams.defaults(), 'standstill': load_mpc_params_file(
        str(ROOT / 'src/motion_cueing/config/mpc_standstill.yaml'))}
    t = np.arange(0.0, 6.0 + DT / 2, DT)
    for seed in range(3):
        v = np.zeros((t.size, 3))
        v[:, :2] = sigma * np.random.default_rng(seed).standard_normal((t.size, 2))
        rate = VelocityRate()
        u = np.zeros((t.size, 6))
        u[:, :3] = [rate(float(tk), vk) for tk, vk in zip(t, v)]
        line = [f'seed {seed}: sent {largest(u, t, [(0, 0.5), (0.5, 1), (2, 6)])} m/s²']
        for name, params in presets.items():
            felt = evaluate_batch([params], t, u, hexapod, keep_series=True).series['a_out'][0]
            line.append(f'{name} felt {largest(felt, t, [(0, 1), (1, 2), (2, 6)])}')
        print('; '.join(line))


if __name__ == '__main__':
    main()
