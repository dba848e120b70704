"""Controllers in isolation: the pure pursuit law and its waypoint supplies, RPP, go-to-goal."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ppbook.config import Params
from ppbook.controllers import (
    ContinuousTarget,
    GoToGoal,
    GoToGoalParams,
    PurePursuit,
    PurePursuitParams,
    SeedTarget,
    SequentialTarget,
    make_controller,
)
from ppbook.errors import ParameterError
from ppbook.geometry import point_to_polyline_distance, polyline_lengths, world_to_robot
from ppbook.robot import RobotParams

LINE = np.column_stack([np.linspace(0, 5, 101), np.zeros(101)])
ARC = np.column_stack([np.cos(np.linspace(0, 2, 200)), np.sin(np.linspace(0, 2, 200))]) * 2


@settings(max_examples=20, deadline=None)
@given(x=st.floats(0.0, 3.0), y=st.floats(-0.15, 0.15), yaw=st.floats(-0.6, 0.6),
       L=st.floats(0.2, 1.5))
def test_textbook_curvature_is_two_y_over_L_squared(x, y, yaw, L):
    pp = PurePursuitParams(lookahead=L, law="textbook", target="continuous",
                           adaptive_end_lookahead=False)
    ctrl = PurePursuit(LINE, pp)
    v, w = ctrl.step(x, y, yaw)
    y_robot = world_to_robot([ctrl.target_x, ctrl.target_y], (x, y, yaw))[1]
    assert v == pp.speed_normal
    assert w / v == pytest.approx(2 * y_robot / L**2, rel=1e-9, abs=1e-12)
    # the carrot is on the lookahead circle and on the path
    assert math.hypot(ctrl.target_x - x, ctrl.target_y - y) == pytest.approx(L, rel=1e-9)
    assert point_to_polyline_distance([[ctrl.target_x, ctrl.target_y]], LINE)[0] < 1e-9


def test_seed_law_has_no_speed_factor():
    pp = PurePursuitParams(lookahead=0.2, law="seed", target="continuous")
    v, w = PurePursuit(LINE, pp).step(0.0, -0.05, 0.0)
    y_robot = world_to_robot([0.2 * math.cos(math.asin(0.25)), 0.0], (0.0, -0.05, 0.0))[1]
    assert w == pytest.approx(2 * y_robot / 0.2**2)


def test_continuous_carrot_progress_is_monotone_along_a_curve():
    tg = ContinuousTarget(ARC)
    s_path = polyline_lengths(ARC)
    last = -1.0
    for ang in np.linspace(0.0, 1.6, 60):       # the robot wobbles around the arc
        r = 2.0 + 0.05 * math.sin(7 * ang)
        tg.update(r * math.cos(ang), r * math.sin(ang), 0.4)
        k, u = tg.cseg, tg.cu
        s = s_path[k] + u * (s_path[k + 1] - s_path[k])
        assert s >= last - 1e-12
        last = s


def test_continuous_carrot_holds_when_robot_is_far_from_the_path():
    tg = ContinuousTarget(LINE)
    tg.update(1.0, 2.0, 0.3)       # 2 m away: no intersection, the carrot is the projection
    assert (tg.tx, tg.ty) == pytest.approx((1.0, 0.0))


def test_seed_target_picks_first_waypoint_beyond_L_and_holds_it():
    tg = SeedTarget(LINE, tolerance=0.05)
    tg.update(0.0, 0.0, 0.2)
    first = tg.index
    d = np.hypot(*(LINE - [0.0, 0.0]).T)
    assert first == int(np.argmax(d >= 0.2))
    tg.update(0.1, 0.0, 0.2)                    # target now 0.1 m away: still held
    assert tg.index == first
    tg.update(LINE[first, 0] - 0.04, 0.0, 0.2)  # within tolerance: the next one beyond L
    assert tg.index > first
    assert np.hypot(*(LINE[tg.index] - [LINE[first, 0] - 0.04, 0.0])) >= 0.2


def test_sequential_target_advances_at_most_one_waypoint_per_tick():
    tg = SequentialTarget(LINE)
    indices = []
    for x in np.linspace(0, 5, 30):
        tg.update(x, 0.0, 1.0)
        indices.append(tg.index)
    assert np.all(np.diff(indices) <= 1)
    assert np.all(np.diff(indices) >= 0)


def test_go_to_goal_scales_v_and_w_by_the_same_factor():
    pid = GoToGoalParams()
    ctrl = GoToGoal([[0, 0], [3, 1], [3, 2]], pid, RobotParams())
    x, y, yaw = 0.0, 0.0, 0.0
    v, w = ctrl.step(x, y, yaw)
    rho = math.hypot(3, 1)
    alpha = math.atan2(1, 3)
    theta = yaw - math.atan2(1, 0)
    beta = -theta - alpha
    v_raw, w_raw = pid.kp * rho, pid.ka * alpha + pid.kb * beta
    assert w / v == pytest.approx(w_raw / v_raw)
    assert abs(v) <= 0.2 + 1e-12 and abs(w) <= 1.0 + 1e-12
    assert max(abs(v) / 0.2, abs(w) / 1.0) == pytest.approx(1.0)


def test_go_to_goal_goal_headings_follow_the_path():
    ctrl = GoToGoal([[0, 0], [2, 0], [2, 2]], GoToGoalParams(), RobotParams())
    headings = [g[2] for g in ctrl.goals]
    assert headings == pytest.approx([math.pi / 2, math.pi / 2])


def test_go_to_goal_turns_in_place_at_the_goal():
    ctrl = GoToGoal([[0, 0], [1, 0], [1, 1]], GoToGoalParams(), RobotParams())
    v, w = ctrl.step(1.0, 0.01, 0.0)     # on goal 1, facing 90 degrees off
    assert v == 0.0 and w > 0


@pytest.mark.parametrize("kwargs,word", [({"lookahead": 0.0}, "lookahead"),
                                         ({"lookahead": -0.2}, "lookahead"),
                                         ({"lookahead": float("nan")}, "lookahead"),
                                         ({"waypoint_tolerance": -0.01}, "waypoint_tolerance"),
                                         ({"law": "magic"}, "law"),
                                         ({"target": "nearest"}, "target")])
def test_bad_pure_pursuit_parameters(kwargs, word):
    with pytest.raises(ParameterError, match=word):
        PurePursuitParams(**kwargs)


def test_unknown_controller_suggests_a_close_name():
    with pytest.raises(ParameterError, match="pure_pursuit"):
        make_controller("pure_pursiut", LINE, Params(), 0.05)


# --------------------------------------------------------------- the protocol and the pure rules


@pytest.mark.parametrize("name", ["pure_pursuit", "regulated_pure_pursuit", "pid", "lateral_pid"])
def test_every_controller_satisfies_the_loops_protocol(name):
    from ppbook.controllers import Controller

    ctrl = make_controller(name, LINE, Params(), 0.05)
    assert isinstance(ctrl, Controller)
    ctrl.configure(speed=0.1, lookahead=0.3, release_passed=True)
    v, w = ctrl.step(0.0, 0.05, 0.0)
    assert 0.0 <= v <= 0.1 + 1e-12 and math.isfinite(w)
    if name == "pid":                         # go-to-goal has no L: no dummy attributes either
        assert not hasattr(ctrl, "lookahead_override") and not hasattr(ctrl, "release_passed")


def test_the_pure_pursuit_law_is_one_function_shared_with_analysis():
    from ppbook import analysis
    from ppbook.controllers import law_gain, pursuit_curvature

    for v, L, law in [(0.22, 0.2, "textbook"), (0.1, 0.35, "seed")]:
        k_e, k_psi = analysis.law_gains(v, L, law)
        assert k_e == pytest.approx(law_gain(v, L, law)) and k_psi == pytest.approx(k_e * L)
        ctrl = PurePursuit(LINE, PurePursuitParams(lookahead=L, law=law, target="continuous"))
        ctrl.configure(speed=v)
        _, w = ctrl.step(0.0, -0.05, 0.0)
        assert w == pytest.approx(law_gain(v, L, law) * ctrl.dy)
    g = analysis.pursuit_geometry(0.6, 0.2)
    assert g.curvature == pytest.approx(pursuit_curvature(g.target[1], 0.2))


def test_rpp_rules_are_pure_functions():
    from ppbook.controllers import (approach_regulated_speed, curvature_regulated_speed,
                                    rotate_to_heading_rate, should_rotate_to_heading)

    assert curvature_regulated_speed(0.2, 0.5, 0.9) == 0.2          # radius 2 m: no slow-down
    assert curvature_regulated_speed(0.2, -2.0, 0.9) == pytest.approx(0.2 * 0.5 / 0.9)
    assert approach_regulated_speed(0.2, 1.0, 1.0, 0.6, 0.05) == 0.2
    assert approach_regulated_speed(0.2, 0.06, 0.06, 0.6, 0.05) == 0.05
    assert approach_regulated_speed(0.2, 0.3, 0.3, 0.0, 0.05) == 0.2   # 0 disables it
    assert should_rotate_to_heading(-0.1, 0.01, 0.785)                # carrot behind
    assert not should_rotate_to_heading(0.3, -0.2, 0.785)
    w = 0.0
    for _ in range(20):                                               # the accel limit ramps
        w2 = rotate_to_heading_rate(-0.1, w, 1.8, 2.84, 0.16)
        assert w - 0.16 - 1e-12 <= w2 <= w
        w = w2
    assert w == pytest.approx(-1.8)


def test_lateral_pid_logs_the_L_in_use_and_restarts_its_integral_on_follow():
    p = Params.build(controller="lateral_pid", lateral_ki=2.0, lookahead=0.2)
    ctrl = make_controller("lateral_pid", LINE, p, 0.05)
    ctrl.configure(speed=0.1, lookahead=0.5)          # the replanner's mode-1 L
    for _ in range(5):
        ctrl.step(0.0, 0.1, 0.0)
    assert ctrl.lookahead == 0.5
    assert ctrl.integral != 0.0
    ctrl.follow(10, 100)
    assert ctrl.integral == 0.0 and ctrl.previous is None
    run = pp_simulate_lateral()
    assert (run.log["lookahead"] == run.log["lookahead"].iloc[0]).all()


def pp_simulate_lateral():
    import ppbook as pp

    return pp.simulate(LINE[:40], controller="lateral_pid", lookahead=0.3)
