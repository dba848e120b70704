"""simulate(..., controller=fn): a hand-written controller drives the same simulator as the
built-in ones, with the Burger's limits, the replanner, the log and the metrics unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ppbook as pp
from ppbook.lessons import l_path


def textbook_pursuit(obs):
    """Ten lines of pure pursuit: the first waypoint ahead at >= L, then w = v·2y/L²."""
    c, s = math.cos(obs.yaw), math.sin(obs.yaw)
    ex, ey = obs.path[:, 0] - obs.x, obs.path[:, 1] - obs.y
    ahead, lateral = c * ex + s * ey, -s * ex + c * ey
    dist = np.hypot(ahead, lateral)
    near = int(np.argmin(dist))
    far = np.flatnonzero((np.arange(len(dist)) >= near) & (dist >= obs.lookahead))
    k = far[0] if len(far) else len(dist) - 1
    d2 = max(dist[k] ** 2, 1e-9)
    return obs.speed, obs.speed * 2.0 * lateral[k] / d2


def test_a_hand_written_pure_pursuit_tracks_like_the_built_in_one():
    path = l_path()
    mine = pp.simulate(path, controller=textbook_pursuit, lookahead=0.35)
    built_in = pp.simulate(path, lookahead=0.35, law="textbook", target="continuous")
    assert mine.metrics["reached_goal"] and mine.controller == "textbook_pursuit"
    a, b = mine.metrics["rms_cross_track"], built_in.metrics["rms_cross_track"]
    assert abs(a - b) < 0.25 * b          # the same law on a discrete target: within 25 %
    assert abs(mine.metrics["time_to_goal"] - built_in.metrics["time_to_goal"]) < 1.0
    assert list(mine.log.columns) == list(built_in.log.columns)


def test_the_burger_s_limits_apply_to_a_user_controller():
    run = pp.simulate(l_path(), controller=lambda obs: (5.0, 10.0), time_limit=3.0)
    assert run.log["v"].max() <= 0.22 + 1e-12 and run.log["w"].abs().max() <= 2.84 + 1e-12
    assert run.log["saturated"].any()


def test_a_user_controller_goes_round_an_obstacle_with_the_replanner():
    box = pp.Box((4.0, 0.0), (0.6, 0.6))
    path = pp.lessons.straight_path(8.0)
    seen = []

    def pursuit_watching(obs):
        seen.append(None if obs.scan is None else bool(np.isfinite(obs.scan).any()))
        return textbook_pursuit(obs)

    run = pp.simulate(path, controller=pursuit_watching, obstacles=[box], replan=True,
                      lookahead=0.3)
    assert run.metrics["reached_goal"] and not run.metrics["collided"]
    assert run.log["replan"].any() and len(run.local_waypoints) > len(path)
    assert None not in seen and any(seen)       # a scan every tick; the box in some of them


@pytest.mark.parametrize("fn, message", [
    (lambda obs: 0.1, "must return two numbers"),
    (lambda obs: (math.nan, 0.0), "finite numbers"),
    (lambda obs: 1 / 0, "raised ZeroDivisionError"),
])
def test_a_broken_user_controller_gets_a_clear_error(fn, message):
    with pytest.raises(pp.ParameterError, match=message):
        pp.simulate(l_path(), controller=fn)
