"""The replanner (SenseAndAvoid, modes 1-3, the stop, the collision monitor) and the loop's seams."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ppbook as pp
from ppbook.config import Params
from ppbook.errors import PPBookError
from ppbook.lidar import LidarParams, beam_angles
from ppbook.replanner import (CollisionMonitor, Replanner, ReplannerParams, ReplannerWarning,
                              open_beams, widest_opening)
from ppbook.robot import RobotParams

PATH = pp.interpolate([[0.0, 0.0], [8.0, 0.0]], 60)
BOX = pp.Box((4.0, 0.0), (0.4, 0.4))


def _run(obstacles, path=PATH, **kw):
    return pp.simulate(path, obstacles=obstacles, replan=True, **kw)


def _replanner(path=PATH, **kw):
    p = Params.build(**kw)
    return Replanner(path, p.replanner, tolerance=p.pure_pursuit.waypoint_tolerance,
                     interpolation=p.interpolation, robot=p.robot, lidar=p.lidar,
                     lookahead=p.pure_pursuit.lookahead)


# ---------------------------------------------------------------- the scan's openings


def test_widest_opening_is_the_middle_of_the_longest_run_and_ties_go_to_the_first():
    assert widest_opening([0, 1, 1, 1, 0, 1, 1, 1, 1, 1, 0]) == 7
    assert widest_opening([1, 1, 0, 1, 1]) == 0
    assert widest_opening([0, 0, 0]) is None


def test_openings_are_narrowed_by_the_clearance_bubble():
    a = np.radians(np.arange(-45, 46))
    r = np.full(len(a), np.inf)
    r[40:51] = 1.0                                   # a blocker straight ahead, 1 m away
    bare = open_beams(r, a, reach=1.5, clearance=0.0)
    bubble = open_beams(r, a, reach=1.5, clearance=0.25)
    assert bare.sum() == len(a) - 11
    shrink = math.degrees(math.asin(0.25))            # each blocking beam closes ±14.5°
    assert bubble.sum() == pytest.approx(len(a) - 11 - 2 * int(shrink), abs=2)
    r_nan = np.full(len(a), np.nan)
    assert not open_beams(r_nan, a, 1.5, 0.25).any()  # no valid return is not an opening


# ---------------------------------------------------------------- state machine on synthetic scans


def test_an_all_inf_scan_obstructs_nothing():
    rp = _replanner()
    for k in range(20):
        u = rp.step(0.05 * k, (0.011 * k, 0.0, 0.0), np.full(360, np.inf))
        assert u.mode == 0 and not u.replan and u.stop is None and u.append is None


def test_a_nan_scan_is_neither_an_obstacle_nor_an_opening_and_the_monitor_stops_on_it():
    rp = _replanner()
    u = rp.step(0.0, (0.0, 0.0, 0.0), np.full(360, np.nan))
    assert u.stop is None and u.mode == 0
    monitor = CollisionMonitor(ReplannerParams(), RobotParams(), LidarParams())
    assert monitor.triggered(np.full(360, np.nan), 0.22)
    assert not monitor.triggered(np.full(360, np.inf), 0.22)


def _box_scan(pose, box):
    return pp.lidar.scan(pose, obstacles=[box])


def test_modes_follow_the_seed_order_and_append_to_the_local_vector():
    run = _run([BOX])
    kinds = run.events["event"].tolist()
    assert kinds[0] == "sighted" and kinds[1] == "mode1" and kinds[-1] == "rejoined"
    assert "mode3" in kinds and kinds.index("mode3") > kinds.index("mode1")
    # each appended segment starts where the previous global waypoint was (piecewise linear)
    ends = run.events[run.events.event.isin(["mode1", "mode2", "mode3"])][["x", "y"]].to_numpy()
    for seg, end in zip(run.appended, ends):
        assert np.allclose(seg[-1], end, atol=1e-9)
    for a, b in zip(run.appended[:-1], run.appended[1:]):
        assert np.allclose(a[-1], b[0], atol=1e-9)
    assert len(run.local_waypoints) == len(PATH) + sum(len(s) for s in run.appended)
    # log columns come from the replanner's state
    log = run.log
    assert set(log["mode"]) == {0, 1, 2, 3} or set(log["mode"]) == {0, 1, 3}
    assert (log["replan"] == (log["mode"] > 0)).all()
    ret = int(run.events.loc[run.events.event == "mode3", "return_index"].iloc[0])
    assert (log.loc[log["mode"] == 3, "return_index"] == ret).all()
    assert np.allclose(run.path[ret], ends[-1])
    # the return point is past the obstacle and the robot drives on along the original path
    assert run.path[ret, 0] > BOX.center[0] + BOX.size[0] / 2
    after = log[log["t"] > run.events.loc[run.events.event == "rejoined", "t"].iloc[0]]
    assert (after["target_index"] >= ret).all() and (after["target_index"] < len(PATH)).all()


def test_mode1_starts_at_the_detection_distance_and_replanning_is_slower():
    run = _run([BOX])
    sight = run.events[run.events.event == "mode1"].iloc[0]
    start = run.log[run.log["t"] == sight["t"]].iloc[0]
    face = BOX.center[0] - BOX.size[0] / 2
    assert face - start["x"] == pytest.approx(1.3, abs=0.22 * 0.05 + 1e-6)
    assert run.log.loc[run.log["replan"], "v"].max() == pytest.approx(0.1)
    assert run.log.loc[~run.log["replan"] & ~run.log["stop"], "v"].max() == pytest.approx(0.22)


def test_adaptive_lookahead_uses_each_modes_L():
    run = _run([BOX])
    log = run.log[~run.log["stop"]]
    for mode, L in ((1, 0.5), (2, 0.25), (3, 0.5)):
        used = log.loc[log["mode"] == mode, "lookahead"]
        if len(used):
            assert used.max() == pytest.approx(L)
    off = _run([BOX], adaptive_lookahead=False)
    assert off.log.loc[~off.log["stop"], "lookahead"].max() == pytest.approx(0.2)


@pytest.mark.parametrize("size", [0.3, 0.6, 1.0])
@pytest.mark.parametrize("law", ["seed", "textbook"])
def test_single_boxes_are_avoided_and_the_goal_reached(size, law):
    run = _run([pp.Box((4.0, 0.0), (size, size))], law=law)
    m = run.metrics
    assert m["reached_goal"] and not m["collided"] and m["obstacles_avoided"] == 1
    assert m["min_clearance"] > 0.1


def test_two_boxes_in_a_row_are_avoided_one_after_the_other():
    run = _run([pp.Box((3.0, 0.0), (0.4, 0.4)), pp.Box((5.5, 0.0), (0.4, 0.4))])
    assert run.metrics["reached_goal"] and run.metrics["obstacles_avoided"] == 2
    assert not run.metrics["collided"]


def test_the_seed_rule_misses_a_grazing_box_and_the_footprint_rule_sees_it():
    graze = [pp.Box((4.0, 0.25), (0.4, 0.4))]          # edge 0.05 m from the path line
    seed = _run(graze, detection="seed", collision_monitor=False)
    assert seed.metrics["collided"] and seed.metrics["replans"] == 0
    guarded = _run(graze, detection="seed")
    assert guarded.metrics["stop_reason"] == "safety_stop" and not guarded.metrics["collided"]
    ours = _run(graze)
    assert ours.metrics["reached_goal"] and ours.metrics["obstacles_avoided"] == 1


def test_a_tolerance_below_half_the_spacing_warns_and_lets_a_thin_obstacle_slip_through():
    thin = [pp.Cylinder((4.0 + 0.5 / 60, 0.0), 0.003)]  # between two waypoints
    with pytest.warns(ReplannerWarning, match="spacing"):
        run = _run(thin, detection="seed", detect_tolerance=0.004, collision_monitor=False)
    assert run.metrics["replans"] == 0 and run.metrics["collided"]
    with warnings.catch_warnings():
        warnings.simplefilter("error", ReplannerWarning)
        ok = _run(thin, detection="seed", detect_tolerance=0.01)
    assert ok.metrics["replans"] == 1 and not ok.metrics["collided"]


def test_the_textbook_law_circles_a_held_target_unless_it_is_released():
    held = _run([BOX], law="textbook", release_passed_target="never", variant="seed")
    assert held.metrics["stop_reason"] == "time_limit" and held.metrics["obstacles_avoided"] == 0
    # with ppbook's rules the held target ends the mission too (the monitor stops the circling)
    ours = _run([BOX], law="textbook", release_passed_target="never")
    assert not ours.metrics["reached_goal"] and ours.metrics["obstacles_avoided"] == 0
    assert not ours.metrics["collided"]
    released = _run([BOX], law="textbook")
    assert released.metrics["reached_goal"] and released.metrics["obstacles_avoided"] == 1


# ---------------------------------------------------------------- stops with a stated reason


def test_an_obstacle_appearing_inside_the_detection_distance_stops_the_robot():
    t_app = 5.0
    x_then = 0.22 * t_app
    run = _run([pp.Box((x_then + 0.8 + 0.2, 0.0), (0.4, 0.4), appear_at=t_app)], sudden_divert=False)
    m = run.metrics
    assert m["stop_reason"] == "stopped_obstacle" and not m["collided"]
    assert run.log["t"].iloc[-1] == pytest.approx(t_app, abs=0.2)
    assert m["min_clearance"] > 0.5


@pytest.mark.parametrize("obstacles, reason", [
    ([pp.Box((0.0, 0.0), (0.4, 0.4))], "start_blocked"),
    ([pp.Box((8.0, 0.0), (0.4, 0.4))], "goal_blocked"),
    ([pp.Box((4.0, 0.0), (0.4, 6.0))], "no_opening"),       # closes the way
    ([pp.Box((4.0, 0.0), (0.4, 2.0))], "no_opening"),       # wider than the seed's window allows
])
def test_impossible_missions_end_with_a_stated_reason(obstacles, reason):
    run = _run(obstacles, variant="seed")
    assert run.metrics["stop_reason"] == reason
    assert not run.metrics["collided"]
    assert reason == "start_blocked" or run.events["event"].iloc[-1] == "stop"


def test_an_obstacle_near_the_goal_ends_without_endless_circling():
    run = _run([pp.Box((7.4, 0.0), (0.4, 0.4))])
    assert run.metrics["stop_reason"] in ("no_return_point", "goal", "goal_blocked")
    assert run.metrics["duration"] < run.time_limit
    assert not run.metrics["collided"]


def test_an_opening_narrower_than_the_robot_is_not_taken():
    # two boxes leave a 0.15 m slit on the path: narrower than the Burger (0.178 m)
    slit = [pp.Box((4.0, 0.475), (0.4, 0.8)), pp.Box((4.0, -0.475), (0.4, 0.8))]
    run = _run(slit)
    assert not run.metrics["collided"]
    crossed = (run.log["x"] > 3.8) & (run.log["x"] < 4.2) & (run.log["y"].abs() < 0.1)
    assert not crossed.any()


def test_the_collision_monitor_stops_before_contact_when_sensing_is_fooled():
    # detection off in effect (seed rule, tiny tolerance): only the monitor stands between
    with pytest.warns(ReplannerWarning):
        run = _run([BOX], detection="seed", detect_tolerance=0.001)
    assert run.metrics["stop_reason"] in ("safety_stop", "goal")
    assert not run.metrics["collided"]


# ---------------------------------------------------------------- the loop's seams


def test_scans_are_kept_one_per_tick_and_match_a_fresh_scan():
    run = _run([BOX])
    assert run.scans.shape == (len(run.log), 360) and run.scans.dtype == np.float32
    k = len(run.log) // 2
    row = run.log.iloc[k]
    fresh = pp.lidar.scan((row.x, row.y, row.yaw), obstacles=[BOX], t=row.t)
    assert np.allclose(run.scans[k], fresh, equal_nan=True, atol=1e-5)
    assert pp.simulate(PATH).scans is None


@pytest.mark.parametrize("controller", ["pid", "lateral_pid", "regulated_pure_pursuit"])
def test_every_controller_honours_the_path_edits(controller):
    run = _run([BOX], controller=controller)
    assert run.controller == controller and run.params.controller == controller
    assert run.metrics["reached_goal"] and run.metrics["obstacles_avoided"] == 1


def test_simulate_honours_params_controller_and_an_explicit_keyword_overrides_it():
    p = pp.load_params({"modo_pid": True})
    run = pp.simulate(PATH[:120], params=p)
    assert run.controller == "pid" == run.params.controller
    assert np.isnan(run.log["lookahead"]).all()             # the go-to-goal has no L
    over = pp.simulate(PATH[:120], params=p, controller="pure_pursuit")
    assert over.params.controller == "pure_pursuit" and not np.isnan(over.log["lookahead"]).any()
    assert pp.simulate(PATH[:120], params=pp.load_params({"modo_replanificar": True})).scans is not None


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(x=st.floats(3.0, 5.0), offset=st.floats(-0.15, 0.15), w=st.floats(0.2, 0.6),
       h=st.floats(0.2, 0.6), yaw=st.floats(0.0, math.pi / 2))
def test_random_boxes_inside_the_avoidance_condition_are_avoided(x, offset, w, h, yaw):
    """A box across the path whose half-extent b satisfies d·tan45° − b > 0.5 (b < 0.8 m)."""
    box = pp.Box((x, offset), (w, h), yaw=yaw)
    b = np.abs(box.corners()[:, 1]).max()
    assert float(pp.avoidance_margin(1.3, b, math.pi / 4)) > 0.5
    run = _run([box])
    m = run.metrics
    assert not m["collided"]
    assert m["reached_goal"] and m["obstacles_avoided"] == 1
    rejoin = run.events.loc[run.events.event == "rejoined", "t"].iloc[0]
    after = run.log[run.log["t"] > rejoin + 3.0]
    assert len(after) > 20 and np.abs(after["y"]).max() < 0.1   # back on the original path


def test_bad_replanner_parameters_raise_clear_errors():
    for kw, word in [({"strategy": "magic"}, "strategy"), ({"detection": "x"}, "detection"),
                     ({"max_mode2_segments": 0}, "max_mode2_segments"),
                     ({"clearance": -1.0}, "clearance"), ({"front_window_deg": 200}, "front_window")]:
        with pytest.raises(PPBookError, match=word):
            Params.build(**kw)


def test_a_lookahead_shorter_than_one_tick_is_refused():
    with pytest.raises(PPBookError, match="lookahead"):
        pp.simulate(PATH, lookahead=0.01)
    with pytest.raises(PPBookError, match="lookahead_mode2"):
        pp.simulate(PATH, replan=True, lookahead_mode2=0.005)


# ---------------------------------------------------------------- the second strategy


def test_costmap_replanning_avoids_boxes_and_keeps_the_costmap_clearance():
    run = _run([pp.Box((3.0, 0.0), (0.4, 0.4)), pp.Box((5.5, 0.0), (0.4, 0.4))], strategy="costmap")
    m = run.metrics
    assert m["reached_goal"] and not m["collided"] and m["replans"] >= 2
    assert (run.events["event"] == "replanned").sum() == m["replans"]
    # every appended path is a Lazy Theta* plan: it ends at the goal
    for seg in run.appended:
        assert np.allclose(seg[-1], PATH[-1])
    assert m["min_clearance"] > 0.3


def test_costmap_replanning_stops_when_no_path_is_left():
    run = _run([pp.Box((4.0, 0.0), (0.4, 30.0))], strategy="costmap")
    assert run.metrics["stop_reason"] == "no_path" and not run.metrics["collided"]


# ---------------------------------------------------------------- the compiled detection against the old one
# The replanner's detection before ppbook._detect, kept as the oracle: numpy points, a KD-tree of
# the path queried with distance_upper_bound, numpy's goal check and collision monitor.


def _oracle_points(watch, ranges, pose, mask=None):
    r = np.asarray(ranges, dtype=float)
    ok = np.isfinite(r) if mask is None else np.isfinite(r) & mask
    idx = np.flatnonzero(ok)
    if not len(idx):
        return np.empty((0, 2)), np.empty(0), np.empty(0, dtype=int)
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    ri = r[idx]
    lx, ly = ri * watch.cos[idx], ri * watch.sin[idx]
    pts = np.empty((len(idx), 2))
    pts[:, 0] = x + c * lx - s * ly
    pts[:, 1] = y + s * lx + c * ly
    return pts, ri, idx


def _oracle_obstructed(watch, points, first):
    from scipy.spatial import cKDTree

    if len(points) == 0:
        return np.empty(0, dtype=int)
    d, j = cKDTree(watch.path).query(points, distance_upper_bound=watch.radius)
    return np.where((d <= watch.radius) & (j >= first), j, -1)


def _oracle_sense(watch, ranges, pose, labels):
    """(points, ranges, beams, obstruction, goal covered) as the KD-tree detection gave them."""
    from scipy.spatial import cKDTree

    if labels is None or not watch.p.ignore_map_walls:
        points, r, beams = _oracle_points(watch, ranges, pose, watch.front)
    else:
        labels = np.asarray(labels)
        points, r, beams = _oracle_points(watch, ranges, pose, watch.front & (labels != 0))
        wall = labels[beams] == 1
        if wall.any():
            d, j = cKDTree(watch.path).query(points[wall], distance_upper_bound=watch.wall_reach)
            keep = ~wall
            keep[np.flatnonzero(wall)] = (d <= watch.wall_reach) & (j >= watch.progress)
            points, r, beams = points[keep], r[keep], beams[keep]
    j = _oracle_obstructed(watch, points, watch.progress)
    hit = j >= 0
    seen = None
    if hit.any():
        near = int(np.argmin(np.where(hit, r, np.inf)))
        seen = float(r[near]), points[near], int(j[near])
    covered = (seen is not None and len(points) > 0 and bool(
        np.hypot(points[:, 0] - watch.goal[0], points[:, 1] - watch.goal[1]).min() <= watch.radius))
    return points, r, beams, seen, covered


def _oracle_monitor(monitor, ranges, v):
    r = np.asarray(ranges, dtype=float)
    reach = monitor.hx + max(v, 0.0) * monitor.time + monitor.hy
    near = ~(r > reach)
    if np.count_nonzero(near) < monitor.min_points:
        return False
    rn = np.where(np.isnan(r[near]), monitor.range_min, r[near])
    x, y = rn * monitor.cos[near], rn * monitor.sin[near]
    inside = ((x >= -monitor.hx) & (x <= monitor.hx + max(v, 0.0) * monitor.time)
              & (np.abs(y) <= monitor.hy))
    return int(np.count_nonzero(inside)) >= monitor.min_points


def _assert_same_sense(watch, ranges, pose, labels):
    """``_sense`` and the points it looked at (``_sensed``) against the oracle."""
    seen, covered = watch._sense(ranges, pose, labels)
    arrays = watch._sensed()
    points, r, beams, old_seen, old_covered = _oracle_sense(watch, ranges, pose, labels)
    assert (seen is None) == (old_seen is None) and covered == old_covered
    for a, b in zip(arrays, (points, r, beams)):
        assert a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a, b)
    if seen is not None:
        assert seen[0] == old_seen[0] and seen[2] == old_seen[2]
        assert np.array_equal(seen[1], old_seen[1])


def _random_path(rng, kind):
    """A path to watch: a long wiggly line, one that comes back past its start (points near
    waypoints behind the progress), one segment, or a lone waypoint."""
    if kind == "segment":
        return rng.uniform(-2, 2, size=(2, 2))
    if kind == "point":
        return rng.uniform(-1, 1, size=(1, 2))
    if kind == "loop":
        a = np.linspace(0, 1.8 * math.pi, int(rng.integers(50, 400)))
        return np.c_[1.5 * np.cos(a), 0.8 * np.sin(a)] + rng.normal(0, 0.005, (len(a), 2))
    steps = rng.normal(0, 1, (int(rng.integers(3, 9)), 2)) * [2.0, 1.0] + [2.0, 0.0]
    return pp.interpolate(np.r_[[[0.0, 0.0]], np.cumsum(steps, axis=0)], 60)


def _random_scenes(rng, kind, paths, poses, inf, **rules):
    """(watch, pose, scan) for ``poses`` random poses about each of ``paths`` random paths: the
    readings uniform up to the lidar's range, a share ``inf`` of them without a return."""
    for _ in range(paths):
        path = _random_path(rng, kind)
        watch = _replanner(path, **rules)
        lo, hi = path.min(axis=0) - 0.5, path.max(axis=0) + 0.5
        for _ in range(poses):
            pose = (*rng.uniform(lo, hi), float(rng.uniform(-math.pi, math.pi)))
            ranges = rng.uniform(0.0, 3.5, 360)
            ranges[rng.random(360) < inf] = np.inf
            yield watch, pose, ranges


@pytest.mark.parametrize("kind", ["line", "loop", "segment", "point"])
@pytest.mark.parametrize("rules", [{}, {"detection": "seed", "detect_tolerance": 0.2},
                                   {"ignore_map_walls": False}])
def test_the_compiled_detection_equals_the_kd_tree_one_on_random_scans(kind, rules):
    """Points, their beams, the obstruction (range, point, waypoint) and the goal check equal the
    old KD-tree detection bit for bit, on random paths, poses, progress, scans (inf, NaN, short
    readings) and labels; so does the obstruction index of every point from any first index."""
    rng = np.random.default_rng(["line", "loop", "segment", "point"].index(kind) + 10 * len(rules))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ReplannerWarning)
        for watch, pose, ranges in _random_scenes(rng, kind, 12, 15, inf=0.2, **rules):
            n = len(watch.path)
            watch.progress = int(rng.integers(0, n))
            ranges[rng.random(360) < 0.05] = np.nan
            labels = rng.integers(0, 3, 360).astype(np.uint8)
            labels[~np.isfinite(ranges)] = 0
            _assert_same_sense(watch, ranges, pose, labels)
            _assert_same_sense(watch, ranges, pose, None)
            pts = _oracle_points(watch, ranges, pose)[0]
            first = int(rng.integers(0, n + 1))
            assert np.array_equal(watch._obstructed(pts, first), _oracle_obstructed(watch, pts, first))
            for got, want in zip(watch._points(ranges, pose), _oracle_points(watch, ranges, pose)):
                assert np.array_equal(got, want)


def test_the_compiled_detection_is_exact_at_its_thresholds_and_on_empty_scans():
    """A point exactly at the detection radius (or the wall reach) of a waypoint is not within it,
    one a hair closer is (the KD-tree's strict bound); empty scans, all-NaN scans and a path of
    one segment behave as before."""
    path = np.array([[0.0, 0.0], [1.0, 0.0]])
    watch = _replanner(path)
    assert watch.radius > watch.wall_reach > 0
    pose = (0.0, -1.0, math.pi / 2)                   # beam 0 points along +y, through (0, 0)
    for reach in (watch.radius, watch.wall_reach):
        for reading in (1.0 - reach, np.nextafter(1.0 - reach, 0), np.nextafter(1.0 - reach, 2)):
            for label in (1, 2):
                ranges = np.full(360, np.inf)
                labels = np.zeros(360, dtype=np.uint8)
                ranges[0], labels[0] = reading, label
                _assert_same_sense(watch, ranges, pose, labels)
    # the exact threshold, stated: a point whose squared distance equals radius² is out
    x = np.nextafter(watch.radius, 0)
    for point, inside in (((watch.radius, 0.0), False), ((x, 0.0), True)):
        pts = np.array([[-point[0], point[1]]])
        assert (watch._obstructed(pts, 0)[0] == 0) == inside
        assert np.array_equal(watch._obstructed(pts, 0), _oracle_obstructed(watch, pts, 0))
    for ranges in (np.full(360, np.inf), np.full(360, np.nan)):
        _assert_same_sense(watch, ranges, pose, None)
        assert watch._sense(ranges, pose, None)[0] is None
    assert watch._obstructed(np.empty((0, 2)), 0).shape == (0,)


def test_the_compiled_collision_monitor_equals_the_numpy_one():
    """Random scans (NaN, inf, readings on the zone's edges) at random speeds, reversing too."""
    monitor = CollisionMonitor(ReplannerParams(), RobotParams(), LidarParams())
    rng = np.random.default_rng(3)
    a = beam_angles(360)
    edges = np.r_[monitor.hx / np.maximum(np.abs(np.cos(a)), 1e-9),
                  monitor.hy / np.maximum(np.abs(np.sin(a)), 1e-9)]
    for k in range(400):
        ranges = rng.uniform(0.05, 0.6, 360)
        ranges[rng.random(360) < 0.5] = np.inf
        ranges[rng.random(360) < 0.02] = np.nan
        if k % 2:
            pick = rng.integers(0, 360, 20)
            ranges[pick] = edges[pick + 360 * int(rng.integers(0, 2))]
        v = float(rng.uniform(-0.1, 0.3))
        assert monitor.triggered(ranges, v) == _oracle_monitor(monitor, ranges, v)


def test_a_scan_of_the_wrong_length_is_refused_clearly():
    rp = _replanner()
    with pytest.raises(PPBookError, match="a scan must have one value per beam"):
        rp.step(0.0, (0.0, 0.0, 0.0), np.full(90, np.inf))
    with pytest.raises(PPBookError, match="labels must have one value per beam"):
        rp.step(0.0, (0.0, 0.0, 0.0), np.full(360, np.inf), np.zeros(90, dtype=np.uint8))
    monitor = CollisionMonitor(ReplannerParams(), RobotParams(), LidarParams())
    with pytest.raises(PPBookError, match="a scan must have one value per beam"):
        monitor.triggered(np.full(90, np.inf), 0.1)


def _oracle_clear_after(watch, points):
    from scipy.spatial import cKDTree

    cand = watch.path[watch._past(points):]
    if len(points) == 0 or len(cand) == 0:
        return np.ones(len(cand), dtype=bool)
    return cKDTree(points).query(cand)[0] >= watch.p.clearance


def test_the_compiled_clearance_mask_equals_the_kd_tree_one():
    """Which waypoints past the obstruction lie ``clearance`` from every scan point: random scans
    about random paths, and points exactly ``clearance`` (and a hair less) from a waypoint."""
    rng = np.random.default_rng(11)
    for kind in ("line", "loop", "segment", "point"):
        for watch, pose, ranges in _random_scenes(rng, kind, 10, 8, inf=0.3):
            watch.cut = int(rng.integers(0, len(watch.path)))
            points = watch._points(ranges, pose)[0]
            assert np.array_equal(watch._clear_after(points), _oracle_clear_after(watch, points))
    watch = _replanner(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))
    c = watch.p.clearance
    for d in (c, np.nextafter(c, 0), np.nextafter(c, 1)):
        points = np.array([[1.0, d], [5.0, 5.0]])
        got = watch._clear_after(points)
        assert np.array_equal(got, _oracle_clear_after(watch, points))
        assert got[-2] == (d >= c)
    assert watch._clear_after(np.empty((0, 2))).all()


def test_the_appended_segments_cross_track_skips_only_points_they_cannot_bring_nearer():
    """run_metrics' distance to the nearest commanded polyline, measured per appended segment
    only where its bounding box is within the current distance, equals the distance measured
    at every point, bit for bit (replanner runs, and random segments about random points)."""
    from ppbook.metrics import _nearer, cross_track

    runs = [_run([BOX]), _run([pp.Box((3.0, 0.0), (0.4, 0.4)), pp.Box((5.5, 0.1), (0.3, 0.5))]),
            _run([BOX], strategy="follow_the_gap")]
    rng = np.random.default_rng(2)
    for run in runs:
        assert run.appended
        xy = run.log[["x", "y"]].to_numpy()
        ct = cross_track(xy, run.path)
        for seg in run.appended:
            want = np.minimum(ct, cross_track(xy, seg))
            got = _nearer(ct, xy, seg)
            assert np.array_equal(got, want)
            ct = want
        assert run.metrics["max_cross_track"] == float(ct.max())
    for _ in range(50):
        xy = rng.uniform(-2, 2, (300, 2))
        ct = rng.uniform(0, 1.5, 300)
        seg = rng.uniform(-2, 2, (int(rng.integers(1, 6)), 2))
        assert np.array_equal(_nearer(ct, xy, seg), np.minimum(ct, cross_track(xy, seg)))


def test_a_replanner_and_its_monitor_pickle_and_go_on_deciding_alike():
    """The compiled detection keeps no unpicklable state (a copy decides as the original)."""
    import pickle

    rp, monitor = _replanner(), CollisionMonitor(ReplannerParams(), RobotParams(), LidarParams())
    pose = (3.65, 0.0, 0.0)
    scan = _box_scan(pose, BOX)                       # the box 0.15 m ahead
    twin = pickle.loads(pickle.dumps(rp))
    seen = rp._sense(scan, pose, None)[0]
    assert seen is not None and twin._sense(scan, pose, None)[0][0] == seen[0]
    assert pickle.loads(pickle.dumps(monitor)).triggered(scan, 0.2) and monitor.triggered(scan, 0.2)
