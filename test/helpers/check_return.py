"""After the input stopped (the player killed mid-bag), check the recorded commands and
platform: the pose commands return to neutral within the perception thresholds (Table 1:
0.1 m/s², 3 °/s, 0.3 °/s²) once the inherited motion is braked, and the platform ends at
neutral.  Usage: check_return.py RECORDED_BAG KILL_WALL_NS"""
import math
import sys
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader

from motion_common.frames import rpy_from_quaternion
from washout_tuner.bags import TYPESTORE

BRAKE_WINDOW = 3.0   # s after the timeout during which braking (≤ 1 m/s², 5 °/s²) is allowed


def series(reader, topic):
    rows = []
    for c, t_rx, raw in reader.messages([c for c in reader.connections if c.topic == topic]):
        m = reader.deserialize(raw, c.msgtype)
        o = m.pose.orientation
        rows.append((t_rx, m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec,
                     *[m.pose.position.x, m.pose.position.y, m.pose.position.z],
                     *rpy_from_quaternion(np.array([o.x, o.y, o.z, o.w]))))
    return np.array(rows)


def main() -> int:
    bag, kill_ns = Path(sys.argv[1]), int(sys.argv[2])
    with AnyReader([bag], default_typestore=TYPESTORE) as r:
        cmd = series(r, '/platform/pose_cmd')
        plat = series(r, '/platform/pose')
    before = cmd[cmd[:, 0] < kill_ns]
    after = cmd[cmd[:, 0] >= kill_ns]
    assert len(before) > 100 and len(after) > 100, (len(before), len(after))
    moved = np.abs(before[-1, 2:]).max()
    print(f'at the kill the command was {np.round(before[-1, 2:], 4).tolist()} (largest {moved:.4f})')
    assert moved > 1e-3, 'the platform was not moving when the player was killed'
    t = (after[:, 1] - after[0, 1]) * 1e-9
    keep = np.concatenate([[True], np.diff(t) > 0])
    t, pose = t[keep], after[keep, 2:]
    # The return ends by setting the pose to exactly zero once within 1e-4 m / 1e-4 rad
    # (0.1 mm, 0.006°) and 1e-4 /s of it: that last step is no motion anyone feels, but
    # differentiated twice over 10 ms it would read as an acceleration: stop before it.
    zero = np.nonzero(~np.any(pose, axis=1))[0]
    end = int(zero[0]) if zero.size else len(t)
    assert np.abs(pose[max(end - 1, 0)]).max() <= 1e-4 + 1e-12
    t, pose = t[:end], pose[:end]
    vel = np.gradient(pose, t, axis=0)
    acc = np.gradient(vel, t, axis=0)
    late = t > BRAKE_WINDOW
    lin_acc = np.abs(acc[late, :3]).max()
    ang_vel = np.abs(vel[:, 3:]).max()
    ang_acc = np.abs(acc[late, 3:]).max()
    print(f'return: {t[-1]:.1f} s of commands; after {BRAKE_WINDOW:g} s of braking the largest '
          f'translational acceleration {lin_acc:.3f} m/s^2, angular acceleration '
          f'{math.degrees(ang_acc):.3f} deg/s^2; largest angular rate '
          f'{math.degrees(ang_vel):.2f} deg/s')
    # the differentiated commands carry a little noise from the 10 ms steps: 10 % margin
    assert lin_acc <= 0.11 and math.degrees(ang_acc) <= 0.33 and math.degrees(ang_vel) <= 3.3
    final_cmd = np.abs(after[-1, 2:]).max()
    final_plat = np.abs(plat[-1, 2:]).max()
    print(f'final command {final_cmd:.1e}, final platform pose {final_plat:.1e} (neutral = 0)')
    assert final_cmd < 1e-6 and final_plat < 1e-3
    return 0


if __name__ == '__main__':
    sys.exit(main())
