"""Publish a lane's centreline (nav_msgs/Path) and the Odometry of a truck driving along
it, as a simulator's scene and vehicle model would, to vehicle_input (source:=odometry,
stop_forecast_reach 2.1, road_topic, road_forecast_reach 3.1: the preset's roll look-ahead)
and mpc_cueing (mpc_standstill.yaml), and check:

- the forecast's y against the closed form of a truck in its lane: nothing (NaN) while
  the road is straight for the whole reach, else v²κ at each point ahead (0 on a
  straight, +v²/R on the left arc, −v²/R on the right one); x NaN (no braking);
- the pose commands against the offline MPC fed the forecasts received (to TOLERANCE),
  and far from the offline MPC fed nothing (or the check proves nothing);
- the roll's look-ahead bound where it must: the offline MPC without it (tilt.lookahead
  0) fed the same plans the same until the reversal is within the forecast's reach, and
  lies far from the live plans after;
- the road sent again in a frame other than the odometry's: nothing of it used; an
  empty road, one of one point, one with a NaN: refused, nothing known until the next;
- the road sent as a window ahead of the truck (60 m from 1 m ahead, anew every 0.25 s):
  the same forecasts;
- a driver who turns 0.4 s before the road's centreline does: once the curve's entry has
  shown it (road_preview.road_offset), the forecast of its exit is the truck's.

  road_source.py PARAMS.yaml TOLERANCE

The road (SEGMENTS): a straight along x up to x = 60 m, a left arc of 60 m radius over
90°, at once a right arc of 60 m over 90° (an S-bend: the lateral reverses from +2.4 to
−2.4 m/s², which the 2 s horizon sees too late for a tilt rate of 3 °/s), then a
straight; the truck at 12 m/s (v²/R = 2.4 m/s²).  It cruises on the straight far before
the arc until a pose command comes back, then is placed 40 m before the arc (the
position only places it on the road; its speed and yaw rate run on) and drives through.
"""
import math
import sys

import numpy as np
import rclpy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path
from rclpy.qos import QoSProfile, ReliabilityPolicy
from trajectory_msgs.msg import MultiDOFJointTrajectory

from common import (listen_accel_and_poses, offline_poses, phase_matched, set_stamp,
                    spin_for, spin_until)
from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.ros.messages import forecast_of
from motion_cueing.mpc_params import load_mpc_params_file

QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
DT, V, R, ARC_AT, START, REACH = 0.01, 12.0, 60.0, 60.0, -400.0, 3.1   # REACH: the road's
AHEAD_BY = 0.4         # s: the last drive's driver turns this much before the road does
WINDOW_AHEAD = 60.0    # m of road in each window sent (the reach is 37 m at 12 m/s)
LANE_WIDTH, LANE_LENGTH, LANE_AT = 3.5, 60.0, 20.0   # m: the lane change within the arc
ARC = R * math.pi / 2                   # m of arc
LATERAL = V * V / R
# The road as (length m, curvature 1/m) from (START, 0) heading along x: a straight, a
# left arc of 90°, at once a right arc of 90° (an S-bend: the lateral reverses), a straight.
SEGMENTS = ((ARC_AT - START, 0.0), (ARC, 1.0 / R), (ARC, -1.0 / R), (60.0, 0.0))
CORNERS = tuple(float(c) for c in np.cumsum([length for length, _ in SEGMENTS]))
ENTRY, REVERSAL, EXIT, END = ARC_AT - START, CORNERS[1], CORNERS[2], CORNERS[3]


def place(s: float) -> tuple[float, float, float]:
    """(x, y, heading) of the centreline at the arc length s from x = START."""
    x, y, heading = START, 0.0, 0.0
    for length, kappa in SEGMENTS:
        d = min(s, length)
        if kappa == 0.0:
            x, y = x + d * math.cos(heading), y + d * math.sin(heading)
        else:
            turned = heading + kappa * d
            x += (math.sin(turned) - math.sin(heading)) / kappa
            y += (math.cos(heading) - math.cos(turned)) / kappa
            heading = turned
        s -= d
        if s <= 0.0:
            break
    return x, y, heading


def curvature(s: np.ndarray) -> np.ndarray:
    """κ (1/m, positive to the left) of the centreline at arc lengths s (0 beyond it)."""
    kappas = np.array([kappa for _, kappa in SEGMENTS] + [0.0])
    return kappas[np.searchsorted(CORNERS, s, side='right')]


def road_message(frame: str, start: float = 0.0, length: float | None = None) -> Path:
    """The road every metre of arc length, and at its corners; from ``start`` m for
    ``length`` m (default: to its end)."""
    m = Path()
    m.header.frame_id = frame
    end = END if length is None else start + length
    ends = [e for e in CORNERS[:-1] if start <= e <= end]
    for s in np.union1d(np.arange(start, end, 1.0), ends):
        p = PoseStamped()
        p.pose.position.x, p.pose.position.y, _ = place(float(s))
        m.poses.append(p)
    return m


def _bad_roads() -> list[Path]:
    """An empty road, one of a single point repeated, one with a NaN."""
    empty, same, nan = Path(), road_message('odom'), road_message('odom')
    empty.header.frame_id = 'odom'
    for p in same.poses:
        p.pose.position.x, p.pose.position.y = 1.0, 2.0
    nan.poses[5].pose.position.x = float('nan')
    return [empty, same, nan]


def expected_y(s: float, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray] | str | None:
    """(mask of τ checked, v²κ there) for the truck at s; None: nothing is to be known
    (the road straight over the reach); 'edge': a corner within 1.5 m of the reach's end
    or of the truck (the polyline's corners, of chords up to 1 m: either answer is right
    there)."""
    corners = np.array(CORNERS[:-1])
    if np.any(np.abs(corners - s - V * REACH) <= 1.5) or np.any(np.abs(corners - s) <= 1.5):
        return 'edge'
    ahead = s + V * tau
    if not np.any(curvature(np.linspace(s, s + V * REACH, 200))):
        return None
    mask = np.all(np.abs(ahead[:, None] - corners[None, :]) > 1.5, axis=1)
    return mask, V * V * curvature(ahead)


class Sender:
    def __init__(self, node) -> None:
        self.node = node
        self.odom = node.create_publisher(Odometry, '/odom', QOS)
        self.road = node.create_publisher(Path, '/vehicle/road_ahead', QOS)
        self.k, self.t0 = 0, None

    def send_road(self, frame: str, message: Path | None = None) -> None:
        for _ in range(3):
            self.road.publish(road_message(frame) if message is None else message)
            spin_for(self.node, 0.1)

    def send(self, s: float, ahead_by: float = 0.0,
             lateral: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> int:
        """Odometry of the truck at arc length s, turning ``ahead_by`` s before the road
        does, ``lateral`` = (d m to the left of the centreline, its rate m/s, the sway
        m/s² that moves it: a lane change, the yaw rate v·κ + sway / v)."""
        import time
        if self.t0 is None:
            self.t0 = time.time_ns()
        x, y, heading = place(s)
        d, rate, sway = lateral
        x, y = x - d * math.sin(heading), y + d * math.cos(heading)
        heading += math.atan2(rate, V)
        m = Odometry()
        ns = self.t0 + self.k * 10_000_000
        set_stamp(m.header, ns)
        m.header.frame_id, m.child_frame_id = 'odom', 'base_link'
        m.pose.pose.position.x, m.pose.pose.position.y = x, y
        m.pose.pose.orientation.z = math.sin(0.5 * heading)
        m.pose.pose.orientation.w = math.cos(0.5 * heading)
        m.twist.twist.linear.x = V
        m.twist.twist.angular.z = V * float(curvature(s + V * ahead_by)) + sway / V
        self.odom.publish(m)
        self.k += 1
        spin_for(self.node, DT)
        return ns


def main() -> int:
    params_file, tol = sys.argv[1], float(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node('road_source')
    accel, poses = listen_accel_and_poses(node, QOS)
    forecasts = {}

    def on_forecast(m: MultiDOFJointTrajectory) -> None:
        stamp, times, u = forecast_of(m)
        forecasts[stamp] = (np.asarray(times), np.asarray(u))
    node.create_subscription(MultiDOFJointTrajectory, '/vehicle/accel_forecast',
                             on_forecast, QOS)
    tx = Sender(node)
    spin_until(node, lambda: tx.odom.get_subscription_count() > 0
               and tx.road.get_subscription_count() > 0, 30.0, 'vehicle_input')
    spin_until(node, lambda: node.count_publishers('/platform/pose_cmd') > 0, 30.0,
               'mpc_cueing')
    tx.send_road('odom')
    warm, warm_at, s = [], [], 10.0
    while not any(w in poses for w in warm):
        if len(warm) > 3000:
            raise TimeoutError('no pose command came back within 30 s of Odometry samples')
        warm.append(tx.send(s))
        warm_at.append(s)
        s += V * DT
    s = ENTRY - 40.0
    drive, where = [], []
    while s < EXIT + 20.0:
        drive.append(tx.send(s))
        where.append(s)
        s += V * DT
    lane, lane_at = drive_lane_change(tx)
    tx.send_road('map')                      # the road in another frame: not used
    elsewhere = [tx.send(ENTRY + 0.5 * ARC + V * DT * i) for i in range(50)]
    for bad in _bad_roads():                 # refused: nothing of a road known until the next
        tx.send_road('odom', bad)
        elsewhere += [tx.send(ENTRY + 0.5 * ARC + V * DT * i) for i in range(20)]
    s, window, window_at = ENTRY - 70.0, [], []      # the road as a window ahead
    while s < EXIT + 20.0:
        if len(window) % 25 == 0:
            tx.road.publish(road_message('odom', s + 1.0, WINDOW_AHEAD))
        window.append(tx.send(s))
        window_at.append(s)
        s += V * DT
    tx.send_road('odom')                     # a driver turning AHEAD_BY s before the road
    s, early, early_at = ENTRY - 70.0, [], []
    while s < EXIT + 20.0:
        early.append(tx.send(s, AHEAD_BY))
        early_at.append(s)
        s += V * DT
    spin_for(node, 1.0)
    node.destroy_node()
    rclpy.shutdown()
    sender = check_sender(drive, where, elsewhere, forecasts)
    windowed = check_window(window, window_at, forecasts)
    registered = check_registered(early, early_at, forecasts)
    return max(sender, windowed, registered,
               check_plans((warm + drive, lane), warm_at + where + lane_at, accel, poses,
                           forecasts, params_file, tol))


def drive_lane_change(tx: Sender) -> tuple[list[int], list[float]]:
    """The road driven again from 40 m before the arc, with a lane change of LANE_WIDTH m
    to the left (the inside of the left arc) over LANE_LENGTH m from LANE_AT m into it:
    a one-period sine of sway on top of the road's v²/R, which the road does not show;
    the truck then keeps the other lane (its lateral the road's again).  Returns the
    samples' stamps and arc lengths."""
    period = LANE_LENGTH / V
    w = 2 * math.pi / period
    s, stamps, where = ENTRY - 40.0, [], []
    while s < EXIT + 20.0:
        tau = min(max((s - ENTRY - LANE_AT) / V, 0.0), period)
        inside = 0.0 < tau < period
        lateral = (LANE_WIDTH * (tau / period - math.sin(w * tau) / (2 * math.pi)),
                   LANE_WIDTH / period * (1 - math.cos(w * tau)),
                   LANE_WIDTH * w * w / (2 * math.pi) * math.sin(w * tau) if inside else 0.0)
        stamps.append(tx.send(s, lateral=lateral))
        where.append(s)
        s += V * DT
    return stamps, where


def check_registered(early, early_at, forecasts) -> int:
    """A driver turning AHEAD_BY s before the road's centreline does: once the curve's
    entry has shown it, the forecast of the curve's exit is the truck's (the road's at
    s + v·AHEAD_BY), not the road's as drawn."""
    worst, checked, apart = 0.0, 0, 0.0
    for k, s in zip(early, early_at):
        if s + V * AHEAD_BY < ENTRY + 2.0 or k not in forecasts:
            continue                          # before the entry has been seen
        times, u = forecasts[k]
        tau = times - times[0]
        truth, drawn = expected_y(s + V * AHEAD_BY, tau), expected_y(s, tau)
        if isinstance(truth, str) or truth is None or isinstance(drawn, str) \
                or drawn is None or not truth[0].any():
            continue
        mask = truth[0] & drawn[0]
        if not mask.any() or not np.all(np.isfinite(u[:, 1])):
            continue
        checked += 1
        worst = max(worst, float(np.abs(u[mask, 1] - truth[1][mask]).max()))
        apart = max(apart, float(np.abs(drawn[1][mask] - truth[1][mask]).max()))
    print(f'a driver {AHEAD_BY:g} s ahead of the road: {checked} forecasts after the entry '
          f'within {worst:.2e} m/s² of the truck\'s lateral ahead (the road as drawn '
          f'{apart:.2f} from it)')
    return 0 if checked > 100 and worst < 1e-3 * LATERAL and apart > 1.0 else 1


def _judged(samples, where, forecasts) -> tuple[float, int, int, int, list[str]]:
    """(largest error of y against v²κ, samples with the road straight over the reach, with
    the arc coming within it, on the arc, what was wrong) of the forecasts sent before
    ``samples`` with the truck at arc lengths ``where`` (expected_y)."""
    worst, straight, arc, ramps, bad = 0.0, 0, 0, 0, []
    for k, s in zip(samples, where):
        if k not in forecasts:
            bad.append(f'no forecast at s = {s:.1f} m')
            continue
        times, u = forecasts[k]
        exp = expected_y(s, times - times[0])
        if np.any(np.isfinite(u[:, [0, 2, 3, 4, 5]])):
            bad.append(f'axes other than y forecast at s = {s:.1f} m')
        if isinstance(exp, str):
            continue
        if exp is None:
            straight += 1
            if np.any(np.isfinite(u[:, 1])):
                bad.append(f'y forecast with the road straight over the reach (s = {s:.1f})')
            continue
        mask, value = exp
        if not np.all(np.isfinite(u[:, 1])):
            bad.append(f'no y forecast with the arc within reach (s = {s:.1f} m)')
            continue
        arc += int(mask.all())
        ramps += int(not mask.all() and mask.any())
        if mask.any():
            worst = max(worst, float(np.abs(u[mask, 1] - value[mask]).max()))
    return worst, straight, ramps, arc, bad


def check_sender(drive, where, elsewhere, forecasts) -> int:
    worst, straight, ramps, arc, bad = _judged(drive, where, forecasts)
    used_elsewhere = sum(np.any(np.isfinite(forecasts[k][1][:, 1])) for k in elsewhere
                         if k in forecasts)
    print(f'road forecasts: {straight} samples with the road straight over the reach (y '
          f'not sent), {ramps} with a corner within it, {arc} on an arc; the y '
          f'forecast within {worst:.2e} m/s² of v²κ ({LATERAL:.2f} on the arc); in another '
          f'frame or refused {used_elsewhere} of {len(elsewhere)} used')
    for line in bad[:5]:
        print(' ', line)
    ok = not bad and worst < 1e-3 * LATERAL and straight > 50 and ramps > 100 and arc > 100
    return 0 if ok and used_elsewhere == 0 else 1


def check_window(window, window_at, forecasts) -> int:
    """The road sent as a window (WINDOW_AHEAD m from 1 m ahead of the truck, anew every
    0.25 s: its arc lengths begin at 0 each time): the same forecasts as the whole road."""
    worst, straight, ramps, arc, bad = _judged(window, window_at, forecasts)
    print(f'the road as a window ahead: {straight} straight, {ramps} with a corner within reach, '
          f'{arc} on an arc; the y forecast within {worst:.2e} m/s² of v²κ')
    for line in bad[:5]:
        print(' ', line)
    ok = not bad and worst < 1e-3 * LATERAL and straight > 50 and ramps > 100 and arc > 100
    return 0 if ok else 1


def check_plans(phases, where, accel, poses, forecasts, params_file, tol) -> int:
    """The live pose commands against the offline MPC fed the recorded /vehicle/accel and
    the forecasts received, in the phase that matches (common.phase_matched), and far
    from it fed nothing, over ``phases`` = (the warm-up and the drive, the lane change's
    drive after it); the roll's look-ahead (tilt.lookahead) bound where it must: the
    offline MPC without it, fed the same, equals the live one over the drive until the
    S-bend's reversal comes within the forecast's reach (a lean with the curve ahead is
    not bound) and lies far from it after; and the present's deviation from the forecast
    (prediction_forecast_deviation) carried where it must: without it the plans are
    nearly the same over the drive (the truck follows the road: the forecast is the
    present) and lie far from the live ones in the lane change.  Over the drive they
    differ where the truck's lateral steps at the road's corners a little before or after
    the forecast's polyline of 1 m chords does (measured 4e-3 to 1.5e-2 in five runs,
    against 0.2 in the lane change; the check asks less than a fifth of it)."""
    params = load_mpc_params_file(params_file)
    hx = Hexapod(truck_cab_hexapod())
    stamps = phases[0] + phases[1]

    def plan(start: int, t: np.ndarray, u: np.ndarray, fed: bool, mpc=params) -> np.ndarray:
        own = stamps[start:]

        def sent(k: int) -> tuple[np.ndarray, np.ndarray]:
            times, fu = forecasts.get(own[k], (np.array([0.0, REACH]),
                                               np.full((2, 6), np.nan)))
            return (own[k] - own[0]) * 1e-9 + times, fu
        return offline_poses(mpc, t, u, hx, sent if fed else None)
    best = phase_matched(stamps, accel, poses, plan)
    if best is None:
        return 1
    live = [s for s in stamps if s in poses]
    diff, shift, apart, u = best
    print(f'{len(live)} pose commands against the offline MPC fed the forecasts received '
          f'(its plans started {shift} samples earlier): largest difference {diff:.2e} m or '
          f'rad (tolerance {tol:g}); the offline plans fed nothing lie {apart:.3f} away')
    first = next(i for i, s in enumerate(stamps) if s in poses)
    start = first - shift
    t = (np.array(stamps[start:], dtype=np.int64) - stamps[start]) * 1e-9
    fed = plan(start, t, u, True)[shift:]

    def gap(values: dict) -> np.ndarray:       # per sample from ``first``: how far apart
        return np.abs(fed - plan(start, t, u, True, params.with_values(values))[shift:]
                      ).max(axis=1)
    drive = np.arange(first, len(stamps)) < len(phases[0])
    free = gap({'tilt.lookahead': 0.0})[drive]
    coming = np.array(where[first:len(phases[0])]) + V * REACH >= REVERSAL - 1.5
    before, after = float(free[~coming].max()), float(free[coming].max())
    print(f'the roll\'s look-ahead ({params.tilt_lookahead:g} s): the plans without it differ '
          f'by {before:.2e} until the reversal is within reach ({int((~coming).sum())} '
          f'samples), by {after:.3f} after it')
    alone = gap({'prediction_forecast_deviation': 0.0})
    on_road, in_lane = float(alone[drive].max()), float(alone[~drive].max())
    print(f'the present\'s deviation from the forecast: the plans without it differ by '
          f'{on_road:.2e} over the drive along the road (its corners), by {in_lane:.3f} in '
          'the lane change')
    return 0 if (diff <= tol and apart > 10 * tol and before <= tol and after > 10 * tol
                 and on_road < 0.2 * in_lane and in_lane > 10 * tol) else 1


if __name__ == '__main__':
    sys.exit(main())
