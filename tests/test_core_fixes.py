"""Issue 8's core fixes on the simulation side: Params.controller, the plan's costmap, the
continuous target's nearest-point search, too-short L, Nav2's approach rule, clear errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ppbook as pp
from ppbook.config import Params
from ppbook.controllers import ContinuousTarget, RegulatedPurePursuit
from ppbook.errors import PPBookError

L_PATH = pp.interpolate([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]], 60)


def test_continuous_target_beside_a_later_leg_aims_ahead_not_behind():
    tg = ContinuousTarget(L_PATH)
    x, y = 2.05, 1.0                                       # beside the second leg, heading +y
    tg.update(x, y, 0.3, math.pi / 2)
    assert tg.tx == pytest.approx(2.0, abs=1e-9) and tg.ty > y
    run = pp.simulate(L_PATH, start_pose=(x, y, math.pi / 2), target="continuous", law="textbook")
    assert run.metrics["reached_goal"]
    assert run.log["y"].min() > y - 0.05                    # never drove back to the first leg


def test_continuous_target_searches_again_after_a_follow():
    tg = ContinuousTarget(L_PATH)
    tg.update(0.0, 0.0, 0.3)
    tg.extend([[5.0, 0.0], [6.0, 0.0], [7.0, 0.0]])
    tg.follow(len(L_PATH), len(L_PATH) + 2)
    tg.update(5.5, 0.1, 0.3)
    assert tg.tx == pytest.approx(5.5 + math.sqrt(0.09 - 0.01))


def test_simulate_of_a_plan_interpolates_on_the_plans_costmap():
    gm = pp.load_map("default")
    cm = pp.seed_costmap(gm)
    plan = pp.plan(cm, (0.0, 0.0), (1.0, 3.0))
    run = pp.simulate(plan, gridmap=gm, method="smooth")
    expected = pp.interpolate(plan.waypoints, method="smooth", costmap=cm)
    assert np.allclose(run.path, expected)


def test_nav2_approach_scaling_uses_the_straight_line_distance_to_the_end():
    p = Params.build(controller="regulated_pure_pursuit")
    path = pp.interpolate([[0.0, 0.0], [2.0, 0.0]], 60)
    ctrl = RegulatedPurePursuit(path, p.pure_pursuit, p.regulated, p.robot.max_yaw_rate, 0.05)
    v, _ = ctrl.step(1.7, 0.0, 0.0)                          # 0.3 m from the end
    assert v == pytest.approx(0.22 * 0.3 / 0.6)
    v, _ = ctrl.step(1.92, 0.0, 0.0)                         # floor: min_approach_speed
    assert v == pytest.approx(0.05)


def test_rotate_to_heading_respects_the_angular_acceleration_limit():
    p = Params.build(controller="regulated_pure_pursuit")
    ctrl = RegulatedPurePursuit(L_PATH, p.pure_pursuit, p.regulated, p.robot.max_yaw_rate, 0.05)
    ws = [ctrl.step(0.0, 0.0, math.pi)[1] for _ in range(20)]   # facing away from the path
    steps = np.diff([0.0, *ws])
    assert np.all(np.abs(steps) <= 3.2 * 0.05 + 1e-12)
    assert abs(ws[-1]) == pytest.approx(1.8)


@pytest.mark.parametrize("kwargs, word", [
    ({"time_limit": "x"}, "time_limit"), ({"params": 123}, "params"),
    ({"lookahead": "0.2"}, "lookahead"), ({"start_pose": "origin"}, "start_pose"),
    ({"obstacles": [(1, 2)]}, "obstacles"),
])
def test_bad_simulate_inputs_raise_ppbook_errors(kwargs, word):
    with pytest.raises(PPBookError, match=word):
        pp.simulate(L_PATH, **kwargs)
