"""The world: obstacles unknown to the planner, one collision check and one clearance for both."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ppbook as pp
from ppbook.errors import PPBookError
from ppbook.robot import RobotParams
from ppbook.world import World, static_map


def _brute_box_distance(box, pts):
    """Distance to a box by sampling its outline densely (independent of Box.distance)."""
    c = box.corners()
    outline = np.vstack([np.linspace(c[k], c[(k + 1) % 4], 2001) for k in range(4)])
    d = np.hypot(*(pts[:, None, :] - outline[None]).transpose(2, 0, 1)).min(axis=1)
    inside = np.array([_inside_convex(c, p) for p in pts])
    return np.where(inside, 0.0, d)


def _inside_convex(c, p):
    e, q = np.roll(c, -1, axis=0) - c, p - c
    s = e[:, 0] * q[:, 1] - e[:, 1] * q[:, 0]
    return all(v >= 0 for v in s) or all(v <= 0 for v in s)


@settings(max_examples=30, deadline=None)
@given(yaw=st.floats(-math.pi, math.pi), w=st.floats(0.1, 1.5), h=st.floats(0.1, 1.5))
def test_box_distance_matches_its_outline(yaw, w, h):
    box = pp.Box((0.3, -0.2), (w, h), yaw=yaw)
    pts = np.random.default_rng(1).uniform(-2, 2, (40, 2))
    assert np.allclose(box.distance(pts), _brute_box_distance(box, pts), atol=2e-3)


def _footprint_points(pose, robot, n=60):
    hx, hy = robot.footprint_length / 2, robot.footprint_width / 2
    g = np.stack(np.meshgrid(np.linspace(-hx, hx, n), np.linspace(-hy, hy, n)), -1).reshape(-1, 2)
    return pp.geometry.robot_to_world(g, pose)


@settings(max_examples=60, deadline=None)
@given(x=st.floats(-0.5, 0.5), y=st.floats(-0.5, 0.5), yaw=st.floats(-math.pi, math.pi),
       oyaw=st.floats(-1.5, 1.5), kind=st.sampled_from(["box", "cylinder"]))
def test_footprint_collision_agrees_with_a_sampled_footprint(x, y, yaw, oyaw, kind):
    ob = (pp.Box((0.0, 0.0), (0.4, 0.2), yaw=oyaw) if kind == "box"
          else pp.Cylinder((0.0, 0.0), 0.15))
    robot = RobotParams()
    inside = ob.distance(_footprint_points((x, y, yaw), robot)).min()
    hit = World(obstacles=[ob]).collides(x, y, yaw)
    if inside == 0.0:
        assert hit
    elif inside > 0.01:
        assert not hit


def test_obstacles_appear_at_their_time():
    w = World(obstacles=[pp.Cylinder((1.0, 0.0), 0.2, appear_at=5.0)])
    assert not w.collides(0.9, 0.0, 0.0, t=4.9) and w.collides(0.9, 0.0, 0.0, t=5.0)
    assert w.clearance([[0.0, 0.0]], t=1.0)[0] == math.inf
    assert w.clearance([[0.0, 0.0]], t=6.0)[0] == pytest.approx(0.8)


def test_clearance_is_the_nearest_of_walls_and_obstacles():
    occ = np.zeros((40, 40), np.int8)
    occ[:, 30] = 100                                   # a wall at x in [1.5, 1.55]
    gm = pp.GridMap(occ, 0.05)
    w = World(gm, [pp.Box((0.5, 1.0), (0.2, 0.2))])
    d = w.clearance([[1.0, 1.0], [0.5, 1.3]])
    assert d == pytest.approx([0.4, 0.2])


def test_static_part_is_built_once_per_map():
    gm = pp.load_map("default")
    assert static_map(gm) is static_map(gm)
    assert World(gm).static is World(gm, [pp.Box((0, 0), (1, 1))]).static


@pytest.mark.parametrize("bad, word", [
    (lambda: pp.Box((0, 0), (0, 1)), "size"), (lambda: pp.Box((0, "a"), (1, 1)), "center"),
    (lambda: pp.Cylinder((0, 0), -1), "radius"), (lambda: pp.Box((0, 0), (1, 1), appear_at=-2), "appear_at"),
    (lambda: World(obstacles=[(1, 2)]), "obstacles"), (lambda: World(obstacles=3), "obstacles"),
])
def test_bad_obstacles_raise_clear_errors(bad, word):
    with pytest.raises(PPBookError, match=word):
        bad()


def test_avoidance_margin_is_the_seeds_condition():
    # d·tanα − b > 0.5 at α = 45°, b = 0.5 m  <=>  d > 1 m (section 4.2.8)
    d = np.array([0.9, 1.0, 1.1, 1.3])
    e = pp.avoidance_margin(d, 0.5, math.pi / 4)
    assert (e > 0.5).tolist() == [False, False, True, True]
    assert float(pp.avoidance_margin(1.3, 0.5, math.pi / 4)) == pytest.approx(0.8)
