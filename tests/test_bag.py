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
        "/odom": n, "/cmd_vel": n, "/tf": n, "/waypoints_local": 1, "/waypoints_planner_global": 1,
        "/replan": n, "/parada": n, "/waypoint_return_index": n}
    assert "/scan" not in topics
    log = run.log
    stamps = np.array([s for s, _, _ in topics["/odom"]])
    assert np.allclose(stamps, (log["t"].to_numpy() + 100.0) * 1e9, atol=1)
    odom = [m for _, _, m in topics["/odom"]]
    header = odom[7].header
    assert header.frame_id == "odom" and odom[7].child_frame_id == "base_link"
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
    assert tf[-1].header.frame_id == "odom" and tf[-1].child_frame_id == "base_link"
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
