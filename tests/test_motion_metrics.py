"""The studies' motion metrics on constructed logs whose answer is known."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

import ppbook as pp
from ppbook import motion_metrics as mm


def _log(x, y, yaw, *, w=None, target=None, stop=None, dt=0.05):
    n = len(x)
    return pd.DataFrame({"t": np.arange(n) * dt, "x": x, "y": y, "yaw": yaw,
                         "w": np.zeros(n) if w is None else w,
                         "target_index": np.zeros(n, int) if target is None else target,
                         "stop": np.zeros(n, bool) if stop is None else stop})


def test_signed_offset_is_positive_on_the_left():
    s, e = mm.path_projection([[1.0, 0.3], [1.5, -0.2]], [[0, 0], [2, 0]])
    assert s == pytest.approx([1.0, 1.5], abs=0.01)
    assert e == pytest.approx([0.3, -0.2])


def test_overshoot_is_the_largest_lobe_after_the_first_crossing():
    lobe = np.sin(np.linspace(0, math.pi, 101))
    e = np.concatenate([0.1 * lobe, -0.06 * lobe, 0.03 * lobe])   # cut 0.1, swing 0.06, 0.03
    assert mm.overshoot(e) == pytest.approx(0.06)
    assert mm.overshoot(np.linspace(0.3, 0.0, 50)) == 0.0     # a converging approach: none


def test_a_robot_circling_one_target_counts_its_turns():
    t = np.arange(0, 30, 0.05)
    yaw = 0.8 * t                           # 24 rad = 3.8 turns while target 7 is held
    assert mm.loops_per_target(np.full(len(t), 7), yaw) == 3
    # the same heading change spread over many targets is path following, not a loop
    assert mm.loops_per_target(np.arange(len(t)) // 20, yaw) == 0
    # winding counts the net turn: a heading swinging back and forth is no loop
    assert mm.loops_per_target(np.zeros(len(t), int), np.sin(t) * 3) == 0


def test_stagnation_is_the_longest_stretch_without_progress():
    t = np.arange(0, 20, 0.05)
    x = np.where(t < 5, 0.1 * t, np.where(t < 13, 0.5, 0.5 + 0.1 * (t - 13)))
    xy = np.column_stack([x, np.zeros_like(x)])
    s, _ = mm.path_projection(xy, [[0, 0], [3, 0]])
    assert mm.longest_stall(t, s) == pytest.approx(8.0 + 0.2, abs=0.06)   # +eps/v to regain
    # driving backwards and forwards over covered ground is no progress either
    back = np.where(t < 5, 0.1 * t, 0.5 - 0.05 * np.abs(np.sin(t)))
    s2, _ = mm.path_projection(np.column_stack([back, 0 * t]), [[0, 0], [3, 0]])
    assert mm.longest_stall(t, s2) == pytest.approx(15.0, abs=0.06)


def test_travel_after_the_stop_and_distance_past_the_goal():
    x = np.concatenate([np.linspace(0, 2.0, 41), [2.03, 2.05, 2.06, 2.06]])
    n = len(x)
    stop = np.arange(n) >= 41
    log = _log(x, np.zeros(n), np.zeros(n), stop=stop)
    m = mm.motion_metrics(log, np.array([[0.0, 0.0], [2.0, 0.0]]))
    assert m["stop_travel"] == pytest.approx(0.03)   # from 2.03 m, where the stop came
    assert m["past_goal"] == pytest.approx(0.06)
    assert m["loops"] == 0 and not m["stagnated"]


def test_reversals_per_metre_from_a_zigzag_command():
    n = 200
    w = np.where((np.arange(n) // 10) % 2 == 0, 0.5, -0.5)      # 19 sign changes
    x = np.linspace(0, 4.0, n)
    m = mm.motion_metrics(_log(x, np.zeros(n), np.zeros(n), w=w), np.array([[0, 0], [4, 0.0]]))
    assert m["w_reversals_per_m"] == pytest.approx(19 / 4.0)


def test_run_metrics_carry_the_new_keys_and_the_textbook_law_loops():
    """Figure 5.10 in the simulator: the textbook law with the seed's supply circles a missed
    waypoint at L = 0.2 m on the L path; the seed's law does not."""
    path = pp.lessons.l_path()
    textbook = pp.simulate(path, law="textbook", target="seed", lookahead=0.2).metrics
    seed = pp.simulate(path, law="seed", target="seed", lookahead=0.2).metrics
    assert textbook["loops"] >= 1 and seed["loops"] == 0
    for key in ("w_reversals_per_m", "overshoot", "stagnation_time", "stagnated", "stop_travel",
                "past_goal"):
        assert key in seed
