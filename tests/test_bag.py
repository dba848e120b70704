"""ROS 2 bag export: read back with rosbags, the messages are the Run's log, tick by tick."""

from __future__ import annotations

import dataclasses
import math
import sys

import numpy as np
import pytest

import ppbook as pp
from ppbook.bag import BagUnavailableError, to_rosbag

rosbags = pytest.importorskip("rosbags", reason="the bag extra (pip install ppbook[bag]) is not installed")


def _read(path):
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_HUMBLE)
    out = {}
    with Reader(path) as reader:
        for connection, stamp, raw in reader.messages():
            msg = ts.deserialize_cdr(raw, connection.msgtype)
            out.setdefault(connection.topic, []).append((stamp, connection.msgtype, msg))
    return out


@pytest.fixture(scope="module")
def run():
    gridmap = pp.load_map("default")
    plan = pp.plan(pp.seed_costmap(gridmap), (0.0, 0.0), (1.0, 3.0))
    return pp.simulate(plan, gridmap=gridmap, odometry_noise_linear=0.02, seed=4)


class _WithScans:
    """A Run-like object with a lidar's ``scans`` (the replanner's Run will carry them)."""

    def __init__(self, run, scans):
        for f in dataclasses.fields(run):
            setattr(self, f.name, getattr(run, f.name))
        self.scans = scans


def test_bag_holds_every_tick_with_the_runs_stamps_poses_and_commands(run, tmp_path):
    out = to_rosbag(run, tmp_path / "mission", start=100.0)
    assert out == tmp_path / "mission" and (out / "metadata.yaml").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["mission"]  # no temporary folder left
    topics = _read(out)
    n = len(run.log)
    assert {k: len(v) for k, v in topics.items()} == {
        "/clock": n, "/odom": n, "/cmd_vel": n, "/tf": n, "/tf_static": 1, "/waypoints_local": 1,
        "/waypoints_planner_global": 1, "/plan": 1, "/map": 1, "/global_costmap/costmap": 1,
        "/ground_truth": n, "/replan": n, "/parada": n, "/waypoint_return_index": n}
    assert "/scan" not in topics
    log = run.log
    stamps = np.array([s for s, _, _ in topics["/odom"]])
    assert np.allclose(stamps, (log["t"].to_numpy() + 100.0) * 1e9, atol=1)
    odom = [m for _, _, m in topics["/odom"]]
    header = odom[7].header
    assert header.frame_id == "odom" and odom[7].child_frame_id == "base_footprint"
    assert header.stamp.sec + 1e-9 * header.stamp.nanosec == pytest.approx(100.0 + log["t"].iat[7])
    xy = np.array([[m.pose.pose.position.x, m.pose.pose.position.y] for m in odom])
    assert np.allclose(xy, log[["odom_x", "odom_y"]].to_numpy())
    yaw = np.array([2 * math.atan2(m.pose.pose.orientation.z, m.pose.pose.orientation.w) for m in odom])
    assert np.allclose(np.angle(np.exp(1j * (yaw - log["odom_yaw"].to_numpy()))), 0.0, atol=1e-9)
    assert np.allclose([m.twist.twist.linear.x for m in odom], log["v_actual"])
    cmd = [m for _, _, m in topics["/cmd_vel"]]
    assert np.allclose([m.linear.x for m in cmd], log["v"])
    assert np.allclose([m.angular.z for m in cmd], log["w"])
    assert max(abs(m.angular.z) for m in cmd) > 0.1  # the path turns: a real yaw-rate signal
    tf = [m.transforms[0] for _, _, m in topics["/tf"]]
    assert tf[-1].header.frame_id == "odom" and tf[-1].child_frame_id == "base_footprint"
    assert tf[-1].transform.translation.x == pytest.approx(log["odom_x"].iat[-1])
    local = topics["/waypoints_local"][0][2]
    assert np.allclose([[p.pose.position.x, p.pose.position.y] for p in local.poses], run.path)
    glob = topics["/waypoints_planner_global"][0][2]
    assert np.allclose([[p.pose.position.x, p.pose.position.y] for p in glob.poses], run.waypoints)


def test_scans_become_laserscan_messages(run, tmp_path):
    n = len(run.log)
    scans = np.full((n, 360), np.inf)
    scans[:, 10:20] = np.linspace(0.5, 3.0, n)[:, None]  # an obstacle 10-19 deg left, drawing away
    topics = _read(to_rosbag(_WithScans(run, scans), tmp_path / "with_scan"))
    scan = [m for _, _, m in topics["/scan"]]
    assert len(scan) == n and scan[0].header.frame_id == "base_scan"
    assert scan[0].angle_min == 0.0 and scan[0].angle_increment == pytest.approx(math.radians(1))
    assert len(scan[0].ranges) == 360
    ranges = np.array([m.ranges for m in scan])
    assert np.allclose(ranges[:, 10:20], scans[:, 10:20].astype(np.float32))
    assert np.isinf(ranges[:, :10]).all() and np.isinf(ranges[:, 20:]).all()


def test_bad_scans_and_existing_folder_are_refused(run, tmp_path):
    with pytest.raises(pp.PPBookError, match="one row of ranges per log row"):
        to_rosbag(_WithScans(run, np.ones((3, 360))), tmp_path / "bad")
    assert not list(tmp_path.iterdir())  # nothing half-written
    (tmp_path / "taken").mkdir()
    with pytest.raises(pp.PPBookError, match="already exists"):
        to_rosbag(run, tmp_path / "taken")


def test_missing_rosbags_names_the_extra(run, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "rosbags.typesys", None)
    with pytest.raises(BagUnavailableError, match=r"pip install ppbook\[bag\]"):
        to_rosbag(run, tmp_path / "x")


def test_a_replanning_run_writes_its_own_scans(tmp_path):
    path = pp.interpolate([[0.0, 0.0], [6.0, 0.0]], 60)
    run = pp.simulate(path, obstacles=[pp.Box((3.0, 0.0), (0.4, 0.4))], replan=True)
    bag = run.to_rosbag(tmp_path / "replan")
    msgs = _read(bag)
    scans = msgs["/scan"]
    assert len(scans) == len(run.log) == len(run.scans)
    k = len(scans) // 2
    ranges = np.asarray(scans[k][2].ranges, dtype=np.float32)
    assert np.array_equal(ranges, run.scans[k], equal_nan=True)
    assert np.isinf(ranges).any() and np.isfinite(ranges).any()
    assert scans[k][0] == round(run.log["t"].iloc[k] * 1e9)
    # /waypoints_local grows as the replanner appends (figure 4.17); the seed's replanner topics
    local = msgs["/waypoints_local"]
    assert len(local) == 1 + len(run.segments)
    last = np.array([[p.pose.position.x, p.pose.position.y] for p in local[-1][2].poses])
    assert np.allclose(last, run.local_waypoints)
    replan = np.array([m.data for _, _, m in msgs["/replan"]])
    assert np.array_equal(replan, run.log["replan"].to_numpy(float))
    ret = np.array([m.data for _, _, m in msgs["/waypoint_return_index"]])
    assert set(ret) == {-1.0, float(run.events.loc[run.events.event == "mode3", "return_index"].iloc[0])}



# ------------------------------------------------------ what a ROS user sees, and loading back


def test_storage_frames_map_and_obstacles_as_a_ros_user_sees_them(tmp_path):
    from rosbags.interfaces import QosDurability
    from rosbags.rosbag2 import Reader

    gridmap = pp.load_map("default")
    plan = pp.plan(pp.seed_costmap(gridmap), (0.0, 0.0), (1.0, 3.0))
    box = pp.Box((0.4, 1.5), (0.3, 0.3), appear_at=2.0)
    run = pp.simulate(plan, gridmap=gridmap, obstacles=[box], time_limit=4.0)
    for storage, suffix in (("mcap", ".mcap"), ("sqlite3", ".db3")):
        bag = to_rosbag(run, tmp_path / storage, storage=storage)
        assert any(f.suffix == suffix for f in bag.iterdir())
        with Reader(bag) as reader:
            qos = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
        assert qos["/map"][0].durability == QosDurability.TRANSIENT_LOCAL
        assert qos["/tf_static"][0].durability == QosDurability.TRANSIENT_LOCAL
    topics = _read(tmp_path / "mcap")
    static = {(t.header.frame_id, t.child_frame_id) for t in topics["/tf_static"][0][2].transforms}
    assert static == {("map", "odom"), ("base_footprint", "base_link"), ("base_link", "base_scan")}
    assert "/ground_truth" not in topics                 # no odometry noise: odom is the truth
    grid = topics["/map"][0][2]
    assert (grid.info.height, grid.info.width) == gridmap.occupancy.shape
    assert np.array_equal(np.asarray(grid.data).reshape(gridmap.occupancy.shape), gridmap.occupancy)
    cost = topics["/global_costmap/costmap"][0][2]
    assert set(np.unique(cost.data)) <= set(range(-1, 101)) and (np.asarray(cost.data) == 100).any()
    markers = [m for _, _, m in topics["/obstacles"]]
    assert [len(m.markers) for m in markers] == [0, 1]    # the box appears at 2 s
    assert markers[1].markers[0].pose.position.x == pytest.approx(0.4)
    assert topics["/obstacles"][1][0] == 2_000_000_000
    clock = [m.clock for _, _, m in topics["/clock"]]
    assert clock[-1].sec + 1e-9 * clock[-1].nanosec == pytest.approx(run.log["t"].iat[-1])
    plan_msg = topics["/plan"][0][2]
    assert plan_msg.header.frame_id == "map" and len(plan_msg.poses) == len(plan.waypoints)


def test_a_noisy_run_publishes_the_true_pose_and_loads_back(run, tmp_path):
    bag = to_rosbag(run, tmp_path / "noisy")
    back = pp.bag.load_rosbag(bag)
    for c in ("x", "y", "odom_x", "odom_y", "v", "w", "v_actual"):
        assert np.allclose(back.log[c], run.log[c]), c
    assert np.allclose(back.log["t"], run.log["t"] - run.log["t"].iat[0])
    for key in ("reached_goal", "rms_cross_track", "max_cross_track", "path_length_driven",
                "min_clearance", "final_goal_distance"):
        assert back.metrics[key] == pytest.approx(run.metrics[key]), key
    assert np.allclose(back.path, run.path) and np.allclose(back.waypoints, run.waypoints)
    assert np.array_equal(back.gridmap.occupancy, run.gridmap.occupancy)
    ax = back.plot()
    assert len(ax.lines) >= 2
    import matplotlib.pyplot as plt

    plt.close("all")


def _turtlebot3_bag(path, storage):
    """A bag as a real TurtleBot3 records it (rosbags' own writer, no ppbook code): /odom in
    odom -> base_footprint at 30 Hz, /cmd_vel at 10 Hz from t = 0.05 s, /scan at 5 Hz (360 beams,
    LDS-01 limits), /tf; the robot drives an arc of radius 1 m at 0.2 m/s for 4 s."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_HUMBLE)
    T = ts.types
    t0 = 1_700_000_000_000_000_000

    def stamp(ns):
        return T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)

    def header(ns, frame):
        return T["std_msgs/msg/Header"](stamp=stamp(ns), frame_id=frame)

    def vec(x=0.0, z=0.0):
        return T["geometry_msgs/msg/Vector3"](x=x, y=0.0, z=z)

    def twist(v, w):
        return T["geometry_msgs/msg/Twist"](linear=vec(v), angular=vec(z=w))

    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    truth = []
    with Writer(path, version=8, storage_plugin=plugin) as w:
        odom = w.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=ts)
        cmd = w.add_connection("/cmd_vel", "geometry_msgs/msg/Twist", typestore=ts)
        scan = w.add_connection("/scan", "sensor_msgs/msg/LaserScan", typestore=ts)
        tf = w.add_connection("/tf", "tf2_msgs/msg/TFMessage", typestore=ts)
        for k in range(121):                                 # 30 Hz for 4 s
            ns = t0 + k * 33_333_333
            s = (ns - t0) * 1e-9
            a = 0.2 * s                                       # heading on the unit circle
            x, y = math.sin(a), 1.0 - math.cos(a)
            truth.append((s, x, y, a))
            q = T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(a / 2), w=math.cos(a / 2))
            pose = T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
                                               orientation=q)
            msg = T["nav_msgs/msg/Odometry"](
                header=header(ns, "odom"), child_frame_id="base_footprint",
                pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
                twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist(0.2, 0.2),
                                                                 covariance=np.zeros(36)))
            w.write(odom, ns, ts.serialize_cdr(msg, "nav_msgs/msg/Odometry"))
            tr = T["geometry_msgs/msg/TransformStamped"](
                header=header(ns, "odom"), child_frame_id="base_footprint",
                transform=T["geometry_msgs/msg/Transform"](
                    translation=T["geometry_msgs/msg/Vector3"](x=x, y=y, z=0.0), rotation=q))
            w.write(tf, ns, ts.serialize_cdr(T["tf2_msgs/msg/TFMessage"](transforms=[tr]),
                                             "tf2_msgs/msg/TFMessage"))
        for k in range(40):                                  # 10 Hz, the first at 0.05 s
            ns = t0 + 50_000_000 + k * 100_000_000
            w.write(cmd, ns, ts.serialize_cdr(twist(0.2, 0.2 if k < 39 else 0.0),
                                              "geometry_msgs/msg/Twist"))
        for k in range(20):                                  # 5 Hz
            ns = t0 + k * 200_000_000
            ranges = np.full(360, np.inf, np.float32)
            ranges[80:100] = 1.0 + 0.01 * k
            w.write(scan, ns, ts.serialize_cdr(T["sensor_msgs/msg/LaserScan"](
                header=header(ns, "base_scan"), angle_min=0.0, angle_max=float(np.radians(359)),
                angle_increment=float(np.radians(1)), time_increment=0.0, scan_time=0.2,
                range_min=0.12, range_max=3.5, ranges=ranges, intensities=np.zeros(0, np.float32)),
                "sensor_msgs/msg/LaserScan"))
    return np.array(truth)


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_load_rosbag_reads_a_turtlebot3_bag_written_by_rosbags_itself(tmp_path, storage):
    truth = _turtlebot3_bag(tmp_path / "tb3", storage)
    with pytest.raises(pp.PPBookError, match="waypoints="):
        pp.bag.load_rosbag(tmp_path / "tb3")              # no /plan: the path must be given
    arc = np.column_stack([np.sin(np.linspace(0, 0.8, 50)), 1 - np.cos(np.linspace(0, 0.8, 50))])
    run = pp.bag.load_rosbag(tmp_path / "tb3", waypoints=arc)
    log = run.log
    assert len(log) == 121 and log["t"].iat[0] == 0.0
    assert np.allclose(log["t"], truth[:, 0], atol=1e-9)
    assert np.allclose(log[["x", "y", "yaw"]], truth[:, 1:], atol=1e-9)
    assert (log["v"].iloc[:2] == 0.0).all() and log["v"].iat[10] == pytest.approx(0.2)  # held
    assert log["w"].iat[-1] == 0.0 and log["w"].iat[60] == pytest.approx(0.2)
    assert run.scans.shape == (121, 360) and run.scans[0, 90] == pytest.approx(1.0)
    assert run.scans[-1, 90] == pytest.approx(1.19)        # the scan at 3.8 s held to 4 s
    m = run.metrics
    assert m["rms_cross_track"] < 0.01 and m["path_length_driven"] == pytest.approx(0.8, abs=1e-3)
    assert m["reached_goal"] and m["final_goal_distance"] < 0.05
    assert m["duration"] == pytest.approx(4.0, abs=1e-6)
    stray = pp.bag.load_rosbag(tmp_path / "tb3", waypoints=arc + [0.0, 0.1])
    assert stray.metrics["rms_cross_track"] > 0.05 and not stray.metrics["reached_goal"]
