"""The simulation loop and Run: reference numbers, properties, errors, plots."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ppbook as pp
from ppbook.errors import ParameterError, PPBookError
from ppbook.geometry import point_to_polyline_distance, world_to_robot
from ppbook.maps import GridMap
from ppbook.metrics import cross_track
from ppbook.world import World
from ppbook.robot import RobotParams

L_PATH = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]
DENSE_L = np.column_stack([np.r_[np.linspace(0, 2, 41), np.full(40, 2.0)],
                           np.r_[np.zeros(41), np.linspace(0.05, 2, 40)]])

# FACTS.md: measured RMS cross-track error [mm] on the L path (v 0.22, dt 0.05, continuous lookahead)
FACTS_RMS_MM = {
    "textbook": dict(zip((0.14, 0.2, 0.35, 0.7, 1.0), (4.9, 8.5, 20.1, 57.7, 91.0))),
    "seed": dict(zip((0.14, 0.2, 0.35, 0.7, 1.0), (7.9, 15.2, 35.5, 103.2, 177.2))),
}


@pytest.mark.parametrize("law", ["textbook", "seed"])
@pytest.mark.parametrize("L", [0.14, 0.2, 0.35, 0.7, 1.0])
def test_rms_cross_track_on_the_L_path_matches_the_reference(law, L):
    run = pp.simulate(L_PATH, target="continuous", law=law, lookahead=L, speed_normal=0.22,
                      dt=0.05)
    assert run.metrics["reached_goal"]
    rms_mm = 1000 * run.metrics["rms_cross_track"]
    assert rms_mm == pytest.approx(FACTS_RMS_MM[law][L], rel=0.2)


def test_textbook_corner_cut_is_about_a_quarter_of_L():
    # FACTS.md's "corner cut": the largest distance from the path, near the corner
    for L in (0.35, 0.7):
        run = pp.simulate(L_PATH, target="continuous", law="textbook", lookahead=L)
        worst = int(np.argmax(cross_track(run.log[["x", "y"]].to_numpy(), L_PATH)))
        assert run.metrics["max_cross_track"] == pytest.approx(0.26 * L, rel=0.15)
        assert math.hypot(run.log.x[worst] - 2.0, run.log.y[worst]) < L


@settings(max_examples=6, deadline=None)
@given(L=st.floats(0.16, 2.0), offset=st.floats(-0.4, 0.4))
def test_textbook_law_converges_on_a_straight_line_from_an_offset(L, offset):
    line = [[0.0, 0.0], [12 * L + 3.0, 0.0]]
    run = pp.simulate(line, start_pose=(0.0, offset, 0.0), target="continuous",
                      law="textbook", lookahead=L)
    y = run.log.y.to_numpy()
    assert run.metrics["reached_goal"]
    assert abs(y[-1]) < 0.01
    assert np.abs(y[len(y) // 2:]).max() < 0.1 * abs(offset) + 1e-3
    assert np.abs(y).max() <= abs(offset) + 1e-9       # it never moves away from the line


CONTROLLERS = st.sampled_from(["pure_pursuit", "lateral_pid", "regulated_pure_pursuit", "pid"])


@settings(max_examples=12, deadline=None)
@given(controller=CONTROLLERS, L=st.floats(0.05, 1.5), law=st.sampled_from(["seed", "textbook"]),
       target=st.sampled_from(["seed", "sequential", "continuous"]),
       tol=st.floats(0.0, 0.2), delay=st.sampled_from([0.0, 0.1]))
def test_commands_stay_within_limits_and_every_run_ends_in_time(controller, L, law, target, tol,
                                                                delay):
    run = pp.simulate(DENSE_L, controller=controller, lookahead=L, law=law, target=target,
                      waypoint_tolerance=tol, command_delay=delay, time_limit=60.0)
    log = run.log
    assert (log.v.abs() <= 0.22 + 1e-12).all() and (log.w.abs() <= 2.84 + 1e-12).all()
    assert (log.v_actual.abs() <= 0.22 + 1e-12).all()
    assert log.t.iloc[-1] <= run.time_limit + 1e-9
    assert run.metrics["stop_reason"] in ("goal", "time_limit")
    assert np.allclose(np.diff(log.t), 0.05)


def test_default_time_limit_stops_a_run_that_cannot_finish():
    # zero tolerance on a held target that the weak seed-law turn cannot hit: it may circle
    run = pp.simulate(L_PATH, target="seed", law="textbook", lookahead=1.0,
                      waypoint_tolerance=0.0, goal_tolerance=0.0)
    limit = 3 * 4.0 / 0.22 + 20
    assert run.time_limit == pytest.approx(limit)
    assert run.metrics["stop_reason"] == "time_limit" and not run.metrics["reached_goal"]
    assert run.log.t.iloc[-1] <= limit + 1e-9
    assert run.log.t.iloc[-1] >= limit - 0.05 - 1e-9     # it ran until the limit, not less


@pytest.mark.parametrize("controller", ["pure_pursuit", "lateral_pid", "regulated_pure_pursuit",
                                        "pid"])
def test_reaching_the_goal_stops_the_robot(controller):
    run = pp.simulate(DENSE_L, controller=controller, target="continuous")
    log = run.log
    assert run.metrics["reached_goal"] and run.metrics["stop_reason"] == "goal"
    stopped = log[log.stop]
    assert len(stopped) >= 1 and (stopped.v == 0).all() and (stopped.w == 0).all()
    assert log.stop.iloc[-1]
    assert run.metrics["time_to_goal"] == pytest.approx(stopped.t.iloc[0])
    assert run.metrics["final_goal_distance"] < 0.06


def test_with_actuator_lag_the_robot_coasts_to_rest_after_the_stop():
    run = pp.simulate(DENSE_L, target="continuous", law="textbook", actuator_tau=0.2)
    log = run.log
    after = log[log.stop]
    assert len(after) > 3                       # it needs a few ticks to come to rest
    assert (after.v == 0).all()
    assert abs(after.v_actual.iloc[-1]) < 1e-3
    assert np.all(np.diff(after.v_actual) <= 1e-12)


@pytest.mark.parametrize("target", ["seed", "sequential", "continuous"])
def test_lateral_pid_with_kp_two_over_L_squared_is_seed_law_pure_pursuit(target):
    common = dict(target=target, lookahead=0.25, adaptive_end_lookahead=False)
    pure = pp.simulate(DENSE_L, controller="pure_pursuit", law="seed", **common)
    pid = pp.simulate(DENSE_L, controller="lateral_pid", lateral_kp=2 / 0.25**2,
                      lateral_ki=0.0, lateral_kd=0.0, **common)
    pd.testing.assert_frame_equal(pure.log, pid.log)
    changed = pp.simulate(DENSE_L, controller="lateral_pid", lateral_kd=0.5, **common)
    assert not changed.log.w.equals(pure.log.w)


def test_logged_dy_is_the_target_in_the_robot_frame():
    run = pp.simulate(DENSE_L, target="continuous", odometry_noise_linear=0.05,
                      odometry_noise_angular=0.1, seed=4)
    log = run.log[~run.log.stop]
    pose = (log.odom_x.to_numpy(), log.odom_y.to_numpy(), log.odom_yaw.to_numpy())
    local = world_to_robot(log[["target_x", "target_y"]].to_numpy(), pose)
    assert np.allclose(local[:, 1], log.dy, atol=1e-12)


def test_runs_are_deterministic_and_the_noise_seed_matters():
    kw = dict(target="continuous", odometry_noise_linear=0.05, odometry_noise_angular=0.2)
    a = pp.simulate(DENSE_L, seed=1, **kw)
    b = pp.simulate(DENSE_L, seed=1, **kw)
    c = pp.simulate(DENSE_L, seed=2, **kw)
    pd.testing.assert_frame_equal(a.log, b.log)
    assert a.metrics == b.metrics or all(
        (a.metrics[k] == b.metrics[k]) or (math.isnan(a.metrics[k]) and math.isnan(b.metrics[k]))
        for k in a.metrics)
    assert not np.allclose(a.log.x.iloc[-1], c.log.x.iloc[-1], atol=1e-6) or \
        not a.log.odom_x.equals(c.log.odom_x)
    assert not np.allclose(a.log.x, a.log.odom_x)      # odometry drifts from the true pose


def test_pid_is_slower_and_less_precise_than_textbook_pure_pursuit():
    # FACTS.md: diff_drive 21.8 s / 85 mm against 17.8 s / 8.5 mm (textbook PP, L = 0.2)
    pid = pp.simulate(L_PATH, controller="pid").metrics
    pure = pp.simulate(L_PATH, target="continuous", law="textbook", lookahead=0.2).metrics
    assert pid["reached_goal"] and pure["reached_goal"]
    assert pid["time_to_goal"] > pure["time_to_goal"] + 2.0
    assert pid["rms_cross_track"] > 5 * pure["rms_cross_track"]
    assert pid["time_to_goal"] == pytest.approx(21.8, rel=0.2)
    assert pid["rms_cross_track"] == pytest.approx(0.085, rel=0.3)


def test_command_delay_makes_the_seed_law_chatter_at_small_L():
    kw = dict(target="continuous", law="seed", lookahead=0.14)
    calm = pp.simulate(L_PATH, **kw).metrics
    delayed = pp.simulate(L_PATH, command_delay=0.1, **kw).metrics
    assert calm["w_sign_reversals"] <= 2
    assert delayed["w_sign_reversals"] > 10
    assert delayed["saturated_fraction"] > 3 * max(calm["saturated_fraction"], 0.01)


def test_sequential_supply_visits_every_waypoint_in_order():
    # seed section 5.8: the first, "erroneous" supply takes every local waypoint as target
    run = pp.simulate(DENSE_L, target="sequential", lookahead=0.3)
    idx = run.log.target_index.to_numpy()
    assert set(range(idx[0], len(DENSE_L))) <= set(idx.tolist())
    assert np.all(np.diff(idx) >= 0) and np.all(np.diff(idx) <= 1)
    assert run.metrics["reached_goal"]


def test_regulated_pure_pursuit_slows_down_in_the_corner():
    run = pp.simulate(DENSE_L, controller="regulated_pure_pursuit")
    log = run.log[~run.log.stop]
    near_corner = np.hypot(log.x - 2.0, log.y) < 0.3
    assert log.v[near_corner].min() < 0.5 * 0.22
    assert log.v.iloc[len(log) // 5] == pytest.approx(0.22)
    # Nav2's default floor 0.25 m/s is above the Burger's 0.22: the corner is taken at full speed
    nav2 = pp.simulate(DENSE_L, controller="regulated_pure_pursuit", regulated_min_speed=0.25)
    live = nav2.log[~nav2.log.stop]
    corner = np.hypot(live.x - 2.0, live.y) < 0.3
    assert live.v[corner].min() == pytest.approx(0.22)


# --------------------------------------------------------------------------- maps and collisions


def _walled_map(wall_x=1.0):
    occ = np.zeros((60, 80), np.int8)               # 4 m x 3 m, 0.05 m cells, origin (-1, -1.5)
    col = int((wall_x + 1.0) / 0.05)
    occ[:, col:col + 2] = 100
    return GridMap(occ, 0.05, (-1.0, -1.5, 0.0), name="wall")


@pytest.mark.parametrize("model", ["rectangle", "circle"])
def test_a_wall_across_the_path_stops_the_run_with_a_collision(model):
    gm = _walled_map(1.0)
    run = pp.simulate([[0.0, 0.0], [2.5, 0.0]], gridmap=gm, target="continuous",
                      footprint_model=model)
    m = run.metrics
    assert m["collided"] and m["stop_reason"] == "collision" and not m["reached_goal"]
    front = run.log.x.iloc[-1] + (0.069 if model == "rectangle" else RobotParams().circumscribed_radius)
    assert 1.0 - 0.01 <= front <= 1.0 + 0.011 + 0.05    # stops at the wall's face (one tick)
    assert m["min_clearance"] < 0.12


def test_circle_footprint_is_more_conservative_than_the_rectangle():
    gm = _walled_map(1.0)
    path = [[0.0, 0.0], [2.5, 0.0]]
    rect = pp.simulate(path, gridmap=gm, target="continuous", footprint_model="rectangle")
    circ = pp.simulate(path, gridmap=gm, target="continuous", footprint_model="circle")
    assert circ.log.t.iloc[-1] < rect.log.t.iloc[-1]


def _brute_clearance(gm, pts):
    """Distance [m] from each point to the nearest occupied cell square of a _walled_map, by brute force."""
    rr, cc = np.nonzero(gm.occupancy >= 65)
    lo = np.column_stack([-1 + cc * 0.05, -1.5 + rr * 0.05])
    hi = lo + 0.05
    e = np.maximum(np.maximum(lo[None] - pts[:, None], pts[:, None] - hi[None]), 0)
    return np.hypot(e[..., 0], e[..., 1]).min(axis=1)


def test_clearance_distances_match_brute_force():
    gm = _walled_map(1.0)
    cl = World(gm, robot=RobotParams())
    pts = np.random.default_rng(0).uniform([-1, -1.5], [3, 1.5], (200, 2))
    assert np.allclose(cl.clearance(pts), _brute_clearance(gm, pts), atol=1e-12)


def test_free_map_run_has_clearance_and_no_collision():
    gm = _walled_map(2.9)
    run = pp.simulate(DENSE_L * [0.5, 0.5], gridmap=gm, target="continuous")
    assert run.metrics["reached_goal"] and not run.metrics["collided"]
    expected = _brute_clearance(gm, run.log[["x", "y"]].to_numpy()).min()   # not the same class
    assert run.metrics["min_clearance"] == pytest.approx(expected)
    assert math.isnan(pp.simulate(DENSE_L).metrics["min_clearance"])


def test_start_pose_inside_an_obstacle_is_rejected():
    gm = _walled_map(1.0)
    with pytest.raises(ParameterError, match="occupied"):
        pp.simulate([[1.0, 0.0], [2.5, 0.0]], gridmap=gm)
    with pytest.raises(ParameterError, match="outside the map"):
        pp.simulate([[5.0, 0.0], [6.0, 0.0]], gridmap=gm)


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 30))
def test_cross_track_equals_the_exact_polyline_distance(seed, n):
    rng = np.random.default_rng(seed)
    path = np.cumsum(rng.normal(0, 0.5, (n, 2)), axis=0)
    pts = rng.uniform(path.min(0) - 1, path.max(0) + 1, (100, 2))
    assert np.allclose(cross_track(pts, path), point_to_polyline_distance(pts, path), atol=1e-12)


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("kwargs,word", [
    ({"lookahead": 0.0}, "lookahead"), ({"lookahead": -1.0}, "lookahead"),
    ({"lookahead": float("nan")}, "lookahead"), ({"waypoint_tolerance": -0.05}, "tolerance"),
    ({"dt": 0.0}, "dt"), ({"dt": -0.05}, "dt"), ({"controller": "mpc"}, "controller"),
    ({"lookahed": 0.3}, "lookahead"), ({"replan": "yes"}, "replan"),
    ({"obstacles": (object(),)}, "obstacles"), ({"time_limit": -1.0}, "time_limit"),
    ({"start_pose": (0.0, float("nan"), 0.0)}, "start_pose"),
])
def test_bad_simulate_arguments_raise_clear_errors(kwargs, word):
    with pytest.raises(PPBookError, match=word):
        pp.simulate(L_PATH, **kwargs)


@pytest.mark.parametrize("path,word", [([], "shape"), ([[0.0, 0.0]], "at least 2"),
                                       ([[0, 0], [0, 0]], "zero length"),
                                       ([[0, 0], [1, np.nan]], "NaN"),
                                       ([1.0, 2.0, 3.0], "shape"), ("abc", "path")])
def test_bad_paths_raise_clear_errors(path, word):
    with pytest.raises(PPBookError, match=word):
        pp.simulate(path)


# --------------------------------------------------------------------------- Run API and plots


def test_run_log_has_the_contract_columns():
    run = pp.simulate(DENSE_L)
    for col in ("t", "x", "y", "yaw", "v", "w", "target_index", "target_x", "target_y", "dy",
                "lookahead", "mode", "replan", "return_index", "stop"):
        assert col in run.log.columns
    assert (run.log["mode"] == 0).all() and (~run.log.replan).all()
    assert (run.log.return_index == -1).all()
    for key in ("reached_goal", "collided", "stop_reason", "time_to_goal", "rms_cross_track",
                "max_cross_track", "min_clearance", "saturated_fraction", "w_sign_reversals",
                "path_length_driven", "control_effort"):
        assert key in run.metrics
    # ∫w²dt against a bound it must meet (Cauchy-Schwarz: ∫w² ≥ (∫|w|)²/T ≥ (net turn)²/T) and
    # zero on a straight line driven from on the line
    turned = abs(run.log.yaw.iloc[-1] - run.log.yaw.iloc[0])
    assert run.metrics["control_effort"] >= turned**2 / run.log.t.iloc[-1] - 1e-9
    assert turned == pytest.approx(np.pi / 2, abs=0.2)
    straight = pp.simulate([[0, 0], [1.0, 0]], target="continuous")
    assert straight.metrics["control_effort"] == pytest.approx(0.0, abs=1e-12)
    assert run.params["lookahead"] == 0.2


def test_plots_draw_the_run():
    run = pp.simulate(DENSE_L * 0.5, gridmap=_walled_map(2.9))
    ax = run.plot(waypoints=L_PATH)
    assert len(ax.get_images()) == 1                    # the map underneath
    labels = [line.get_label() for line in ax.get_lines()]
    assert labels == ["local waypoints", "global waypoints", "odometry"]
    assert np.allclose(ax.get_lines()[2].get_xydata(), run.log[["x", "y"]].to_numpy())
    axes = run.plot_response()
    assert len(axes) == 2
    assert np.allclose(axes[1].get_lines()[0].get_ydata(), run.log.w)


def test_animation_and_gif(tmp_path):
    run = pp.simulate([[0, 0], [0.5, 0]], target="continuous")
    anim = run.animate(stride=10)
    frames = list(anim.new_frame_seq())
    assert frames[0] == 0 and frames[-1] == len(run.log) - 1
    assert "<script" in anim.to_jshtml()
    out = run.save_gif(tmp_path / "run.gif", stride=20, fps=5)
    assert out.exists() and out.read_bytes()[:3] == b"GIF"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_plan_input_is_interpolated():
    class FakePlan:
        waypoints = np.array(L_PATH)

    run = pp.simulate(FakePlan(), target="continuous")
    assert run.waypoints is not None and len(run.path) > 3
    assert run.metrics["reached_goal"]
