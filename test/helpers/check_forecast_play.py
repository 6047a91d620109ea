"""The pose commands the graph gave while ``play --forecast`` fed mpc_cueing (the probe's
JSON) against the offline MPC with the same parameters on the same bag, whose forecast
is the bag itself: equal where the forecasts arrived (they reach beyond the preview, so
one overtaking its sample changes nothing), for every sample but a leading run the
listener connected too late for (common.late_listener_prefix).

  check_forecast_play.py PLAYED.json BAG PARAMS.yaml TOLERANCE_M [GAIN F [AXES]]
  check_forecast_play.py PLAYED.json BAG PARAMS.yaml TOLERANCE_M speed V0 F

With GAIN and F (``play --forecast F --forecast-gain GAIN [--forecast-axes AXES]``): the
offline MPC fed, sample by sample, the imperfect forecast forecast_error.py makes of the
bag, reaching F s (of the linear axes AXES only, the others NaN).  With ``speed V0 F``
(``play --forecast F --initial-speed V0``): fed what the speed tells of a braking's stop
(forecast_error.FromSpeed), reaching F s.
"""
import json
import sys

import numpy as np

from common import LATE_LISTENER_MAX, late_listener_prefix
from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.mpc import run_mpc
from motion_cueing.mpc_params import load_mpc_params_file
from washout_tuner.bags import read_scenario
from washout_tuner.forecast_error import ForecastError, FromSpeed


def main() -> int:
    played, bag, params_file, tol = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    g = json.load(open(played))
    t, u, _ = read_scenario(bag)
    params = load_mpc_params_file(params_file)
    forecasts = None
    if len(sys.argv) > 7 and sys.argv[5] == 'speed':
        v0, reach = float(sys.argv[6]), float(sys.argv[7])
        forecasts = FromSpeed(v0, reach=reach).forecasts(t, u, reach)
        label = f'from the speed, {v0:g} m/s at the start'
    elif len(sys.argv) > 6:
        gain, reach = float(sys.argv[5]), float(sys.argv[6])
        axes = sys.argv[7] if len(sys.argv) > 7 else 'xyz'
        forecasts = ForecastError(gain, 1.0, reach, axes).forecasts(t, u, reach)
        label = f'gain {gain:g}'
    off = run_mpc(params, t, u, Hexapod(truck_cab_hexapod()), forecasts=forecasts)
    pose_off = np.concatenate([off.position, off.rpy], axis=1)
    poses = g['poses']            # [stamp ns (int: exact), x, y, z, roll, pitch, yaw]
    sent = np.array(g['accel'], dtype=np.int64)
    assert sent.size == t.size, f'{sent.size} samples seen of {t.size}'
    late = late_listener_prefix([int(s) for s in sent], {int(p[0]) for p in poses},
                                {int(s) for s in g['head_accel']})
    index = {int(s): k for k, s in enumerate(sent)}
    rows = [(index[int(p[0])], p[1:]) for p in poses if int(p[0]) in index]
    k = np.array([r[0] for r in rows])
    live = np.array([r[1] for r in rows])
    per_sample = np.abs(live - pose_off[k]).max(axis=1)
    diff = per_sample.max()
    moved = np.abs(pose_off[:, 0]).max()
    print(f'{len(rows)} pose commands against the offline MPC with a '
          f'{params.preview:g} s preview' + (f' (forecast {label})' if forecasts else '')
          + f': largest difference {diff:.2e} (x up to {moved:.3f} m)'
          + (f'; the first {late} samples commanded before the listener was connected'
             if late else ''))
    off = np.flatnonzero(per_sample > tol)
    if off.size:
        print(f'{off.size} differ by more than {tol:g}, the first at sample {k[off[0]]} '
              f'(t = {t[k[off[0]]] - t[0]:.2f} s)')
    return 0 if (diff <= tol and len(rows) == t.size - late
                 and late <= LATE_LISTENER_MAX) else 1


if __name__ == '__main__':
    sys.exit(main())
