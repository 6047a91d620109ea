"""A recorded bag of a noisy Odometry (/odom) and what vehicle_input sent from it
(/vehicle/accel): the offline reader (washout_tuner.bags.read_driven, which evaluate and
tune use) must send the cueing what the graph sent, sample by sample:

  check_odometry_bag.py BAG TOLERANCE

x and y of read_driven's input against the recorded /vehicle/accel at the same stamps,
within TOLERANCE m/s²: the same core, fed the same stamps counted from the first (the node
from its time base's, the reader from the bag's), so that they agree to rounding.  And
the reader must have found the noise (a velocity noise near 1 cm/s).
"""
import sys
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader

from motion_common.ros.messages import accel_of, stamp_ns
from washout_tuner.bags import TYPESTORE, read_driven


def recorded(bag: str) -> tuple[list[int], dict[int, np.ndarray]]:
    """(the /odom stamps in order, /vehicle/accel by stamp) of the bag."""
    odom, accel = [], {}
    with AnyReader([Path(bag)], default_typestore=TYPESTORE) as reader:
        for c, _, raw in reader.messages():
            msg = reader.deserialize(raw, c.msgtype)
            if c.topic == '/odom':
                odom.append(stamp_ns(msg))
            elif c.topic == '/vehicle/accel':
                accel[stamp_ns(msg)] = accel_of(msg)
    return sorted(odom), accel


def main() -> int:
    bag, tol = sys.argv[1], float(sys.argv[2])
    stamps, accel = recorded(bag)
    driven = read_driven(bag, '/odom')
    both = [k for k, s in enumerate(stamps) if s in accel]
    if len(stamps) != driven.t.size or len(both) < 0.9 * len(stamps):
        print(f'{len(stamps)} /odom samples, {driven.t.size} read, {len(both)} with their '
              '/vehicle/accel recorded')
        return 1
    sent = np.array([accel[stamps[k]][:2] for k in both])
    diff = float(np.abs(driven.u[both, :2] - sent).max())
    noise = driven.velocity_noise
    print(f'{bag}: {len(stamps)} /odom samples read as evaluate reads them, velocity noise '
          f'{noise} m/s; x and y within {diff:.1e} m/s² of the /vehicle/accel the graph sent '
          f'at {len(both)} of their stamps (tolerance {tol:g})')
    return 0 if diff <= tol and noise is not None and abs(noise - 0.01) < 0.002 else 1


if __name__ == '__main__':
    sys.exit(main())
