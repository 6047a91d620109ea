"""Check a recording of the whole graph against the offline chain.

Usage: check_chain.py RECORDED_BAG INPUT_BAG GEOMETRY_YAML
- every /vehicle/accel sample produced a /platform/pose_cmd, /platform/actuator_cmd and
  /platform/head_accel with its stamp (no message lost);
- every actuator command lies within the stroke (minus the margin); nothing is NaN;
- /platform/head_accel agrees with ``evaluate`` (offline, linear tier) of the same bag: the
  live head sensor differentiates causally (backward differences), so its value at sample
  k is the offline central-difference value at k − 1; the tolerance is stated below.
"""
import sys

import numpy as np
from rosbags.highlevel import AnyReader

from hexapod_kinematics.geometry import HexapodGeometry
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.params import WashoutParams
from washout_tuner.bags import TYPESTORE, read_scenario
from washout_tuner.chain import evaluate_batch

TOL_MAX = 0.01    # m/s², largest |live − offline| of a_out (measured 2.0e-3 on lane_change)
TOL_RMS = 5e-4    # m/s² (measured 9e-5; 1.6e-3 while the live sensor turned the reading by
#                   the newest sample's attitude)


def stamp(m):
    return m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec


def main() -> int:
    recorded, source, geometry_file = sys.argv[1:4]
    geometry = HexapodGeometry.from_yaml(geometry_file)
    by_topic: dict[str, dict[int, object]] = {}
    with AnyReader([__import__('pathlib').Path(recorded)],
                   default_typestore=TYPESTORE) as r:
        for c, _, raw in r.messages():
            m = r.deserialize(raw, c.msgtype)
            by_topic.setdefault(c.topic, {})[stamp(m)] = m
    counts = {k: len(v) for k, v in by_topic.items()}
    print(f'recorded: {counts}')
    vehicle = sorted(by_topic['/vehicle/accel'])
    for topic in ('/platform/pose_cmd', '/platform/actuator_cmd', '/platform/head_accel'):
        missing = [s for s in vehicle if s not in by_topic.get(topic, {})]
        assert not missing, f'{topic}: {len(missing)} of {len(vehicle)} samples lost'
    h = np.array([m.position for m in by_topic['/platform/actuator_cmd'].values()])
    lo, hi = geometry.stroke_margin, geometry.stroke.min() - geometry.stroke_margin
    print(f'actuator commands: {h.shape[0]}, extension {h.min():.4f} .. {h.max():.4f} m '
          f'(allowed {lo:.3f} .. {hi:.3f})')
    assert np.all(np.isfinite(h)) and h.min() >= lo - 1e-12 and h.max() <= hi + 1e-12
    live = np.array([[m.accel.linear.x, m.accel.linear.y, m.accel.linear.z]
                     for s, m in sorted(by_topic['/platform/head_accel'].items())
                     if s in set(vehicle)])
    assert np.all(np.isfinite(live))
    t, u, _ = read_scenario(source)
    res = evaluate_batch(WashoutParams.stack([WashoutParams()]), t, u, Hexapod(geometry),
                         'linear', keep_series=True)
    offline = res.series['a_out'][0]
    err = live[1:] - offline[:-1]
    e_max, e_rms = np.abs(err).max(), np.sqrt(np.mean(err ** 2))
    peak = np.abs(offline).max()
    print(f'head_accel live vs offline (one-sample sensor lag removed): largest '
          f'{e_max:.2e} m/s^2, RMS {e_rms:.2e} m/s^2 (signal peak {peak:.2f} m/s^2; '
          f'tolerance {TOL_MAX} / {TOL_RMS})')
    assert e_max < TOL_MAX and e_rms < TOL_RMS
    return 0


if __name__ == '__main__':
    sys.exit(main())
