"""Follow-the-Gap on the path (strategy="follow_the_gap"): the same lidar, monitor, metrics and
events as the other strategies."""

from __future__ import annotations

import numpy as np
import pytest

import ppbook as pp
from ppbook.follow_gap import MIN_SPEED_SCALE
from ppbook.replanner import STRATEGIES

PATH = pp.interpolate([[0.0, 0.0], [8.0, 0.0]], 60)


def _ftg(obstacles, **kw):
    return pp.simulate(PATH, obstacles=obstacles, replan=True, strategy="follow_the_gap", **kw)


def test_it_is_a_strategy_of_simulate():
    assert "follow_the_gap" in STRATEGIES
    run = _ftg([])
    assert run.metrics["reached_goal"] and run.metrics["replans"] == 0 and len(run.events) == 0


@pytest.mark.parametrize("obstacles", [
    [pp.Box((4.0, 0.0), (0.4, 0.4))],
    [pp.Box((4.0, 0.1), (0.8, 0.6), yaw=0.5)],
    [pp.Cylinder((4.0, -0.1), 0.3)],
    [pp.Box((3.0, 0.0), (0.4, 0.4)), pp.Box((5.5, 0.0), (0.4, 0.4))],
    [pp.Box((7.4, 0.0), (0.4, 0.4))],
])
def test_it_diverts_round_obstacles_rejoins_and_reaches_the_goal(obstacles):
    run = _ftg(obstacles)
    m = run.metrics
    assert m["reached_goal"] and not m["collided"], m["stop_reason"]
    assert m["obstacles_avoided"] == len(obstacles)
    kinds = run.events["event"].tolist()
    assert kinds[0] == "sighted" and kinds[-1] == "rejoined" and "mode3" in kinds
    # the rejoin is on the original path past the obstacles, and it drives on along it
    ret = int(run.events.loc[run.events.event == "mode3", "return_index"].iloc[-1])
    assert run.path[ret, 0] > max(o.center[0] for o in obstacles)
    assert m["min_clearance"] > 0.2
    # diverting is slower, scaled by the gap's depth, never below the floor
    div = run.log[run.log["mode"] == 1]
    assert div["v"].max() <= 0.1 + 1e-9 and div.loc[div["v"] > 0, "v"].min() >= 0.1 * MIN_SPEED_SCALE - 1e-9


def test_it_does_not_divert_for_an_obstacle_off_the_path():
    run = _ftg([pp.Box((4.0, 0.8), (0.4, 0.4))])
    assert run.metrics["reached_goal"] and run.metrics["replans"] == 0


def test_a_closed_way_ends_with_a_stated_stop_and_no_contact():
    run = _ftg([pp.Box((4.0, 0.0), (0.4, 6.0))])
    assert run.metrics["stop_reason"] in ("no_opening", "no_return_point", "safety_stop")
    assert not run.metrics["collided"]
    goal = _ftg([pp.Box((8.0, 0.0), (0.4, 0.4))])
    assert goal.metrics["stop_reason"] == "goal_blocked"
