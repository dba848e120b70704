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


# issue 14's benchmark, corner family, placement 0: a box at a corner of a planned path on
# alternative map 1; the gap follower keeps to the open side beside a wall and never rejoins.
CORNER_START, CORNER_GOAL = (2.425, -4.425), (-4.175, -0.725)
CORNER_BOX = pp.Box((-2.7524, 0.4097), (0.325, 0.322), yaw=0.9398)


def _corner(**kw):
    gm = pp.load_map("alt1")
    route = pp.plan(pp.seed_costmap(gm), CORNER_START, CORNER_GOAL)
    return pp.simulate(route, gridmap=gm, obstacles=[CORNER_BOX], replan=True,
                       strategy="follow_the_gap", **kw)


def test_at_a_path_corner_the_gap_follower_alone_finds_no_rejoin():
    assert _corner(recovery=False).metrics["stop_reason"] == "no_return_point"


def test_at_a_path_corner_the_recovery_replans_and_the_goal_is_reached():
    from ppbook.robustness import footprint_collisions

    run = _corner()
    assert run.metrics["reached_goal"] and footprint_collisions(run) == 0
    assert run.events["detail"].str.contains("recovery 1 \\(no_return_point").any()
