"""mpc_cueing (in this process, its callbacks called directly: no middleware, so the
order is exactly the one asked) fed the braking bag and, with each sample, the forecast
its speed tells (forecast_error.FromSpeed), in three orders; its pose commands against
the offline MPC fed each sample's forecast before that sample:

  forecast_order.py PARAMS.yaml BAG V0

- in order (forecast k, sample k): equal to 1e-9;
- each forecast one sample early (forecast k+1 before sample k: what a loaded node meets
  when one subscription's queue is taken before the other's): equal to 1e-9, since the
  node holds a forecast stamped ahead of the last sample until its own sample comes;
- each forecast one sample late (forecast k after sample k): the plans of the offline
  MPC fed each forecast a sample late (the node cannot take back a plan made), and apart
  from the in-order plans by more than 1e-6, or this check proves nothing.
"""
import sys

import numpy as np
import rclpy
from geometry_msgs.msg import AccelStamped

from motion_common.frames import rpy_from_quaternion
from motion_common.ros.messages import forecast_message, set_accel, set_stamp
from motion_cueing.mpc import run_mpc
from motion_cueing.mpc_node import MpcNode
from motion_cueing.mpc_params import load_mpc_params_file
from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from washout_tuner.bags import read_scenario, uniform
from washout_tuner.forecast_error import FromSpeed

REACH = 2.1
T0 = 1_800_000_000_000_000_000


def live(params_file: str, t: np.ndarray, u: np.ndarray, sent, order: str) -> np.ndarray:
    """(T, 6) the node's pose commands, the forecasts handed in ``order``."""
    rclpy.init(args=['--ros-args', '--params-file', params_file])
    poses = []

    def on_pose(m) -> None:
        q = m.pose.orientation
        poses.append([m.pose.position.x, m.pose.position.y, m.pose.position.z,
                      *rpy_from_quaternion(np.array([q.x, q.y, q.z, q.w]))])
    node = MpcNode(on_pose)
    stamps = T0 + np.rint(t * 1e9).astype(np.int64)

    def forecast(k: int) -> None:
        if 0 <= k < t.size:
            times, f = sent(k)
            node._on_forecast(forecast_message(int(stamps[k]), times - t[k], f))

    def sample(k: int) -> None:
        m = AccelStamped()
        set_stamp(m.header, int(stamps[k]))
        m.header.frame_id = 'cab'
        set_accel(m, u[k])
        node._on_accel(m)
    try:
        if order == 'early':
            forecast(0)
        for k in range(t.size):
            if order == 'in order':
                forecast(k)
            elif order == 'early':
                forecast(k + 1)
            sample(k)
            if order == 'late':
                forecast(k)
    finally:
        node.destroy_node()
        rclpy.shutdown()
    return np.array(poses)


def offline(params, t, u, sent, late: bool) -> np.ndarray:
    fed = (lambda k: sent(max(k - 1, 0))) if late else sent
    out = run_mpc(params, t, u, Hexapod(truck_cab_hexapod()), forecasts=fed)
    return np.concatenate([out.position, out.rpy], axis=1)


def main() -> int:
    params_file, bag, v0 = sys.argv[1], sys.argv[2], float(sys.argv[3])
    t, u, _ = read_scenario(bag)
    t, u = uniform(t, u)
    sent = FromSpeed(v0, reach=REACH).forecasts(t, u, REACH)
    params = load_mpc_params_file(params_file)
    in_time, late = offline(params, t, u, sent, False), offline(params, t, u, sent, True)
    ok = True
    for order, want, tol in (('in order', in_time, 1e-9), ('early', in_time, 1e-9),
                             ('late', late, 1e-9)):
        got = live(params_file, t, u, sent, order)
        if got.shape != want.shape:
            print(f'{order}: {len(got)} pose commands for {len(want)} samples')
            ok = False
            continue
        diff = float(np.abs(got - want).max())
        print(f'forecasts {order}: pose commands within {diff:.1e} of the offline MPC fed '
              f'them {"a sample late" if order == "late" else "before their samples"} '
              f'(tolerance {tol:g})')
        ok &= diff <= tol
    apart = float(np.abs(late - in_time).max())
    print(f'the plans fed each forecast a sample late lie {apart:.1e} from those in time')
    return 0 if ok and apart > 1e-6 else 1


if __name__ == '__main__':
    sys.exit(main())
