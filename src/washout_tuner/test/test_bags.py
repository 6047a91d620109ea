"""Scenario bags: round trip, the other message types, and bad input."""
import json
import math

import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin, Writer

from washout_tuner.bags import (G, IMU, ODOM, TYPESTORE, BagError, read_scenario, uniform,
                                write_accel_bag)
from washout_tuner.cli import evaluate_main
from washout_tuner.scenarios import SCENARIOS, unit_step


@pytest.mark.parametrize('storage', list(StoragePlugin))
def test_accel_bag_round_trip(tmp_path, storage):
    """Both rosbag2 formats: sqlite3 and MCAP (what ros2 bag record writes on Jazzy)."""
    t, u = SCENARIOS['lane_change']()
    write_accel_bag(tmp_path / 'b', t, u, storage=storage)
    assert any(p.suffix == ('.mcap' if storage is StoragePlugin.MCAP else '.db3')
               for p in (tmp_path / 'b').iterdir())
    t2, u2, desc = read_scenario(tmp_path / 'b')
    np.testing.assert_allclose(t2, t, atol=1e-9)
    np.testing.assert_allclose(u2, u, atol=1e-12)
    assert '/vehicle/accel' in desc
    with pytest.raises(BagError, match='exists'):
        write_accel_bag(tmp_path / 'b', t, u)


def _write(path, topic, msgtype, msgs):
    with Writer(path, version=8) as w:
        c = w.add_connection(topic, msgtype, typestore=TYPESTORE)
        for ns, m in msgs:
            w.write(c, ns, TYPESTORE.serialize_cdr(m, msgtype))


def _header(ns):
    T = TYPESTORE.types
    return T['std_msgs/msg/Header'](stamp=T['builtin_interfaces/msg/Time'](
        sec=ns // 10**9, nanosec=ns % 10**9), frame_id='base_link')


def test_imu_gravity_removed_with_orientation(tmp_path):
    """A cab pitched nose-up by θ at rest: the IMU reads Rᵀ(0,0,g); with its orientation
    given, a = 0.  Without orientation only g is taken off z."""
    T = TYPESTORE.types
    V, Q = T['geometry_msgs/msg/Vector3'], T['geometry_msgs/msg/Quaternion']
    th = -0.1
    f = (-G * math.sin(th), 0.0, G * math.cos(th))
    q = Q(x=0.0, y=math.sin(th / 2), z=0.0, w=math.cos(th / 2))
    cov = np.zeros(9)
    msgs = []
    for k in range(50):
        ns = 10**18 + k * 10**7
        msgs.append((ns, T[IMU](header=_header(ns), orientation=q, orientation_covariance=cov,
                                angular_velocity=V(0.0, 0.0, 0.01 * k),
                                angular_velocity_covariance=cov,
                                linear_acceleration=V(*f), linear_acceleration_covariance=cov)))
    _write(tmp_path / 'imu', '/imu', IMU, msgs)
    t, u, _ = read_scenario(tmp_path / 'imu')
    np.testing.assert_allclose(u[:, :3], 0.0, atol=1e-9)
    np.testing.assert_allclose(u[:, 5], 1.0, atol=1e-9)      # d(0.01 k)/d(0.01 k)


def test_odometry_differentiated_with_transport_term(tmp_path):
    """Driving at 10 m/s while yawing at 0.2 rad/s: a_y = ω v = 2 m/s² (centripetal)."""
    T = TYPESTORE.types
    V = T['geometry_msgs/msg/Vector3']
    msgs = []
    for k in range(100):
        ns = 10**18 + k * 10**7
        twist = T['geometry_msgs/msg/TwistWithCovariance'](
            twist=T['geometry_msgs/msg/Twist'](linear=V(10.0 + 0.5 * k * 0.01, 0.0, 0.0),
                                               angular=V(0.0, 0.0, 0.2)),
            covariance=np.zeros(36))
        pose = T['geometry_msgs/msg/PoseWithCovariance'](
            pose=T['geometry_msgs/msg/Pose'](position=T['geometry_msgs/msg/Point'](0, 0, 0),
                                             orientation=T['geometry_msgs/msg/Quaternion'](
                                                 0, 0, 0, 1)), covariance=np.zeros(36))
        msgs.append((ns, T[ODOM](header=_header(ns), child_frame_id='base_link', pose=pose,
                                 twist=twist)))
    _write(tmp_path / 'odom', '/odom', ODOM, msgs)
    _, u, _ = read_scenario(tmp_path / 'odom')
    np.testing.assert_allclose(u[:, 0], 0.5, atol=1e-9)
    np.testing.assert_allclose(u[:, 1], 0.2 * (10.0 + 0.5 * np.arange(100) * 0.01), atol=1e-9)


def test_bad_bags_give_clear_errors(tmp_path):
    with pytest.raises(BagError, match='no such bag'):
        read_scenario(tmp_path / 'missing')
    (tmp_path / 'corrupt').mkdir()
    (tmp_path / 'corrupt' / 'metadata.yaml').write_text('not: [a bag')
    with pytest.raises(BagError, match='cannot read'):
        read_scenario(tmp_path / 'corrupt')
    t, u = unit_step(2.0)
    write_accel_bag(tmp_path / 'ok', t, u, topic='/other/accel')
    with pytest.raises(BagError, match='no topic /vehicle/accel'):
        read_scenario(tmp_path / 'ok', '/vehicle/accel')
    T = TYPESTORE.types
    _write(tmp_path / 'str', '/chatter', 'std_msgs/msg/String',
           [(10**18 + k, T['std_msgs/msg/String'](data='x')) for k in range(5)])
    with pytest.raises(BagError, match='no topic of type'):
        read_scenario(tmp_path / 'str')
    u[5, 1] = np.nan
    write_accel_bag(tmp_path / 'nan', t, u)
    with pytest.raises(BagError, match='NaN'):
        read_scenario(tmp_path / 'nan')
    u[5, 1], u[7, 0], u[9, 4] = 0.0, 1e300, -60.0     # finite, and what the cueing refuses
    write_accel_bag(tmp_path / 'huge', t, u)
    with pytest.raises(BagError, match=r'has 2 samples beyond what the cueing takes \(50 '
                       r'm/s\^2, 50 rad/s\^2.*the first at 0\.070 s: 1e\+300 m/s\^2, 0 rad'):
        read_scenario(tmp_path / 'huge')
    u[7, 0], u[9, 4] = 50.0, -50.0                   # at the bound: taken
    write_accel_bag(tmp_path / 'bound', t, u)
    assert read_scenario(tmp_path / 'bound')[1][7, 0] == 50.0


def test_a_bag_of_samples_no_sensor_sends_is_refused_naming_the_first(tmp_path):
    """An Imu whose orientation is all zeros with its covariance left at 0, an Odometry
    with one velocity of 1e300 m/s: one line each, naming the kind and the first sample's
    time, as vehicle_input refuses them live (converted, they were NaN and infinity, and
    the refusal said only that)."""
    T = TYPESTORE.types
    V, Q = T['geometry_msgs/msg/Vector3'], T['geometry_msgs/msg/Quaternion']
    cov = np.zeros(9)
    imu = [(ns, T[IMU](header=_header(ns), orientation=Q(x=0.0, y=0.0, z=0.0, w=0.0),
                       orientation_covariance=cov, angular_velocity=V(0.0, 0.0, 0.0),
                       angular_velocity_covariance=cov, linear_acceleration=V(0.0, 0.0, G),
                       linear_acceleration_covariance=cov))
           for ns in range(10**18, 10**18 + 50 * 10**7, 10**7)]
    _write(tmp_path / 'imu', '/imu', IMU, imu)
    with pytest.raises(BagError, match=r'/imu has 50 samples no vehicle sensor sends, the '
                       r'first at 0\.000 s: not a unit quaternion: orientation of norm 0'):
        read_scenario(tmp_path / 'imu')
    odometry = []
    for k in range(50):
        ns = 10**18 + k * 10**7
        twist = T['geometry_msgs/msg/TwistWithCovariance'](
            twist=T['geometry_msgs/msg/Twist'](linear=V(1e300 if k == 30 else 10.0, 0.0, 0.0),
                                               angular=V(0.0, 0.0, 0.0)),
            covariance=np.zeros(36))
        pose = T['geometry_msgs/msg/PoseWithCovariance'](
            pose=T['geometry_msgs/msg/Pose'](position=T['geometry_msgs/msg/Point'](0, 0, 0),
                                             orientation=Q(0, 0, 0, 1)),
            covariance=np.zeros(36))
        odometry.append((ns, T[ODOM](header=_header(ns), child_frame_id='base_link',
                                     pose=pose, twist=twist)))
    _write(tmp_path / 'odom', '/odom', ODOM, odometry)
    with pytest.raises(BagError, match=r'/odom has 1 samples no vehicle sensor sends, the '
                       r'first at 0\.300 s: absurdly large: velocity 1e\+300 m/s'):
        read_scenario(tmp_path / 'odom')


def test_evaluate_cli_errors_are_one_line_and_leave_no_output(tmp_path, capsys):
    t, u = unit_step(5.0)
    write_accel_bag(tmp_path / 'step', t, u)
    bad = tmp_path / 'bad.yaml'
    bad.write_text('washout:\n  ros__parameters:\n    tilt.x.omga: 1.0\n')
    out = tmp_path / 'out'
    assert evaluate_main(['--bag', str(tmp_path / 'step'), '--params-file', str(bad),
                          '--out', str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'tilt.x.omga' in err[0]
    assert evaluate_main(['--bag', str(tmp_path / 'nope'), '--out', str(out)]) == 2
    assert not out.exists() or not any(out.iterdir())
    rng = tmp_path / 'range.yaml'
    rng.write_text('washout:\n  ros__parameters:\n    tilt.x.omega: -3.0\n')
    assert evaluate_main(['--bag', str(tmp_path / 'step'), '--params-file', str(rng),
                          '--out', str(out)]) == 2
    capsys.readouterr()
    a_file = tmp_path / 'a_file'
    a_file.write_text('mine')
    assert evaluate_main(['--bag', str(tmp_path / 'step'), '--out', str(a_file)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'is a file, not a folder' in err[0]
    assert a_file.read_text() == 'mine'


def test_make_bags_refuses_an_out_that_is_a_file(tmp_path, capsys):
    from washout_tuner import make_bags
    a_file = tmp_path / 'a_file'
    a_file.write_text('mine')
    assert make_bags.main(['--out', str(a_file), '--only', 'step']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f'make_bags: error: {a_file} is a file, not a folder: give --out a folder']
    assert a_file.read_text() == 'mine'


def test_make_bags_with_input_noise(tmp_path, capsys):
    """--input-noise 0.2: x and y carry white noise of that RMS (within 5 % over the 3 002
    samples of lane_change's two axes, and uncorrelated between them), the other axes
    none; a negative RMS is refused in one line and writes nothing."""
    from washout_tuner import make_bags
    assert make_bags.main(['--out', str(tmp_path), '--only', 'lane_change',
                           '--input-noise', '0.2']) == 0
    _, u, _ = read_scenario(tmp_path / 'lane_change')
    _, clean = SCENARIOS['lane_change']()
    noise = u - clean
    assert np.sqrt(np.mean(noise[:, :2] ** 2)) == pytest.approx(0.2, rel=0.05)
    assert abs(np.corrcoef(noise[:, 0], noise[:, 1])[0, 1]) < 0.1
    np.testing.assert_allclose(noise[:, 2:], 0.0, atol=1e-12)
    capsys.readouterr()
    assert make_bags.main(['--out', str(tmp_path / 'neg'), '--only', 'step',
                           '--input-noise', '-1']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and '--input-noise -1.0' in err[0]
    assert not (tmp_path / 'neg').exists()


def test_evaluate_keeps_an_earlier_evaluation_unless_forced(tmp_path, capsys):
    """A second evaluation into the same folder is refused and the first kept to the byte;
    with --force it replaces the first whole: the plot of a bag it does not evaluate goes,
    a file of the user's stays."""
    t, u = unit_step(5.0)
    for name in ('step', 'other'):
        write_accel_bag(tmp_path / name, t, u)
    out = tmp_path / 'out'
    assert evaluate_main(['--bag', str(tmp_path / 'step'), '--bag', str(tmp_path / 'other'),
                          '--platform', 'ideal', '--out', str(out)]) == 0
    (out / 'notes.txt').write_text('mine')
    first = {p.name: p.read_bytes() for p in out.iterdir()}
    assert {'metrics.json', 'timeseries.csv', 'step.png', 'other.png'} <= set(first)
    capsys.readouterr()
    argv = ['--bag', str(tmp_path / 'step'), '--platform', 'ideal', '--q1', '2',
            '--out', str(out)]
    assert evaluate_main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'metrics.json exists' in err[0] and '--force' in err[0]
    assert {p.name: p.read_bytes() for p in out.iterdir()} == first
    assert evaluate_main(argv + ['--force']) == 0
    assert sorted(p.name for p in out.iterdir()) == ['metrics.json', 'notes.txt',
                                                     'step.png', 'timeseries.csv']
    metrics = json.loads((out / 'metrics.json').read_text())
    assert list(metrics['bags']) == ['step'] and metrics['weights']['q1'] == 2.0
    assert (out / 'notes.txt').read_text() == 'mine'


def test_uniform_resampling():
    t = np.array([0.0, 0.01, 0.0205, 0.03, 0.04])
    u = np.tile(t[:, None], (1, 6))
    tg, ug = uniform(t, u)
    np.testing.assert_allclose(tg, [0, 0.01, 0.02, 0.03, 0.04])
    np.testing.assert_allclose(ug[:, 0], tg, atol=1e-12)


def test_a_forecast_message_gives_back_its_times_and_accelerations():
    """The live evaluator's forecast (trajectory_msgs/MultiDOFJointTrajectory) read as
    mpc_cueing reads it; a point without an acceleration is refused."""
    from motion_common.ros.messages import forecast_of
    from washout_tuner.forecast import forecast_message
    times = np.array([0.0, 0.01, 0.25, 1.5])
    u = np.random.default_rng(3).normal(size=(4, 6))
    msg = forecast_message(1_700_000_000_123_456_789, times, u)
    stamp, t, a = forecast_of(msg)
    assert stamp == 1_700_000_000_123_456_789
    np.testing.assert_allclose(t, times, atol=1e-9)
    np.testing.assert_allclose(a, u, rtol=1e-15)
    msg.points[2].accelerations = []
    with pytest.raises(ValueError, match='point 2'):
        forecast_of(msg)


def _yawing_imu(path, yaw_rate=0.2, samples=300, gyro_noise=0.0):
    """An Imu at rest on a level cab yawing steadily: it reads g on z and nothing else
    (with ``gyro_noise`` rad/s, white noise of that RMS on its three rates)."""
    T = TYPESTORE.types
    V = T['geometry_msgs/msg/Vector3']
    cov = np.zeros(9)
    cov_unknown = np.r_[-1.0, np.zeros(8)]       # no orientation: a level cab
    level = T['geometry_msgs/msg/Quaternion'](0, 0, 0, 1)
    w = np.zeros((samples, 3))
    w[:, 2] = yaw_rate
    w += gyro_noise * np.random.default_rng(4).standard_normal(w.shape)
    msgs = []
    for k in range(samples):
        ns = 10**18 + k * 10**7
        msgs.append((ns, T[IMU](
            header=_header(ns), orientation=level, orientation_covariance=cov_unknown,
            angular_velocity=V(*map(float, w[k])), angular_velocity_covariance=cov,
            linear_acceleration=V(0.0, 0.0, G), linear_acceleration_covariance=cov)))
    _write(path, '/imu', IMU, msgs)


def test_evaluate_moves_an_imu_to_the_head_as_vehicle_input_does(tmp_path, capsys):
    """Yawing at 0.2 rad/s with the head 0.5 m left of the Imu and 1 m above it: the head
    goes round on a 0.5 m radius, so it accelerates towards the sensor's side by ω²·r =
    0.02 m/s² (y −0.02), and nothing else (the hand-worked lever arm, as
    test_vehicle_input.sh checks live); a bad offset and one asked of an AccelStamped
    are refused in one line."""
    import argparse
    from washout_tuner.driven_bags import head_offset, load_scenarios
    from washout_tuner.errors import UsageError
    _yawing_imu(tmp_path / 'imu')
    args = argparse.Namespace(topic=None, forecast_from_speed=False, initial_speed=[],
                              head_offset='0,0.5,1')
    [[sc]] = load_scenarios(args, [str(tmp_path / 'imu')])
    np.testing.assert_allclose(sc.u[:, :3], [[0.0, -0.02, 0.0]] * sc.t.size, atol=1e-12)
    out = tmp_path / 'out'
    assert evaluate_main(['--bag', str(tmp_path / 'imu'), '--head-offset', '0,0.5,1',
                          '--out', str(out)]) == 0
    capsys.readouterr()
    for bad, match in (('0,0.5', 'three numbers'), ('a,b,c', 'three numbers'),
                       ('nan,0,0', 'three numbers'), ('900,0,0', 'in m, not mm')):
        with pytest.raises(UsageError, match=match):
            head_offset(bad)
        assert evaluate_main(['--bag', str(tmp_path / 'imu'), f'--head-offset={bad}',
                              '--out', str(tmp_path / 'bad')]) == 2
        assert len(capsys.readouterr().err.strip().splitlines()) == 1
    t, u = unit_step(3.0)
    write_accel_bag(tmp_path / 'step', t, u)
    assert evaluate_main(['--bag', str(tmp_path / 'step'), '--head-offset', '0,0.5,1',
                          '--out', str(tmp_path / 'step_out')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'at the driver\'s head already' in err[0]


def test_a_noisy_gyro_imu_is_read_as_vehicle_input_sends_it(tmp_path):
    """The yawing Imu with 0.1 °/s of noise on its rates, the head 0.5 m left of it and
    1 m above: α is vehicle_input's (AngularRate over the same samples, to the bit), and
    the vehicle's head acceleration, its α the smoothed rate of ω, lies within 0.6 of
    the sent one's error of the hand-worked (0, −0.02, 0) m/s² once tracked."""
    from motion_cueing.angular_rate import AngularRate
    from washout_tuner.bags import read_driven
    sigma = np.radians(0.1)
    _yawing_imu(tmp_path / 'imu', samples=1000, gyro_noise=sigma)
    d = read_driven(tmp_path / 'imu', head_offset=np.array([0.0, 0.5, 1.0]))
    assert d.angular_noise == pytest.approx(sigma, rel=0.15) and d.velocity_noise is None
    w = 0.2 * np.eye(3)[2] + sigma * np.random.default_rng(4).standard_normal((1000, 3))
    rate = AngularRate()
    np.testing.assert_array_equal(d.u[:, 3:], [rate(tk, wk) for tk, wk in zip(d.t, w)])
    late = d.t > 1.0
    truth = np.array([0.0, -0.02, 0.0])
    sent = np.sqrt(np.mean((d.u[late, :3] - truth) ** 2))
    judged = np.sqrt(np.mean((d.vehicle[late, :3] - truth) ** 2))
    assert judged < 0.6 * sent and np.all(d.vehicle_std == 0.0)
