"""The LDS-01 raycast against walls and obstacles, and the scan <-> world conversions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ppbook as pp
from ppbook.errors import PPBookError
from ppbook.lidar import Lidar, LidarParams, beam_angles, scan, scan_to_world, window_indices
from ppbook.world import World


def _march(world, pose, params=LidarParams(), step=0.002):
    """Independent reference: march every beam in small steps until it enters an obstacle."""
    x, y, yaw = pose
    out = np.full(params.lidar_beams, np.inf)
    r = np.arange(0.0, params.range_max + step, step)
    for i, a in enumerate(yaw + beam_angles(params.lidar_beams)):
        pts = np.column_stack([x + r * np.cos(a), y + r * np.sin(a)])
        d = world.clearance(pts)
        hit = np.flatnonzero(d <= 1e-12)
        if len(hit):
            out[i] = r[hit[0]]
    out[out < params.range_min] = np.nan
    return out


def test_scan_matches_ray_marching_on_a_real_map_with_obstacles():
    gm = pp.load_map("default")
    world = World(gm, [pp.Box((1.0, 0.6), (0.4, 0.3), yaw=0.4), pp.Cylinder((-0.8, 0.2), 0.25)])
    pose = (0.1, 0.2, 0.7)
    fast = Lidar(world).scan(pose)
    ref = _march(world, pose)
    assert np.array_equal(np.isinf(fast), np.isinf(ref))
    both = np.isfinite(fast) & np.isfinite(ref)
    assert both.sum() > 100
    assert np.max(np.abs(fast[both] - ref[both])) < 0.0025


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-1, 1), y=st.floats(-1, 1), yaw=st.floats(-3, 3), r=st.floats(0.1, 0.5))
def test_a_cylinder_is_seen_at_its_exact_distance(x, y, yaw, r):
    c = (2.0, 0.5)
    ranges = scan((x, y, yaw), obstacles=[pp.Cylinder(c, r)])
    bearing = math.atan2(c[1] - y, c[0] - x) - yaw
    i = int(round(math.degrees(bearing))) % 360
    a = yaw + math.radians(i)
    # distance along beam i to the circle, solved independently
    qx, qy = x - c[0], y - c[1]
    b = qx * math.cos(a) + qy * math.sin(a)
    disc = b * b - (qx * qx + qy * qy - r * r)
    if disc > 1e-9:
        assert ranges[i] == pytest.approx(-b - math.sqrt(disc), abs=1e-9)


def test_compiled_and_python_kernels_agree():
    gm = pp.load_map("alt1")
    world = World(gm, [pp.Box((0.5, 0.5), (0.3, 0.3))])
    for pose in [(0.0, 0.0, 0.0), (0.3, -0.4, 2.0), (-1.0, 1.0, -1.0)]:
        a = Lidar(world).scan(pose)
        b = Lidar(world, compiled=False).scan(pose)
        assert np.array_equal(a, b, equal_nan=True)


def test_range_limits_inf_beyond_and_nan_too_close():
    ranges = scan((0.0, 0.0, 0.0), obstacles=[pp.Box((0.15, 0.0), (0.1, 0.1))])
    assert math.isnan(ranges[0])                        # face at 0.10 m < range_min 0.12 m
    assert np.isinf(ranges[180])
    far = scan((0.0, 0.0, 0.0), obstacles=[pp.Box((3.6, 0.0), (0.1, 1.0))])
    assert np.isinf(far[0])                             # face at 3.55 m > range_max 3.5 m


def test_noise_is_seeded_and_unbiased():
    obs = [pp.Box((1.5, 0.0), (1.0, 6.0))]             # a wide face 1 m ahead
    exact = scan((0.0, 0.0, 0.0), obstacles=obs)
    a = scan((0.0, 0.0, 0.0), obstacles=obs, range_noise=0.01, lidar_seed=3)
    b = scan((0.0, 0.0, 0.0), obstacles=obs, range_noise=0.01, lidar_seed=3)
    c = scan((0.0, 0.0, 0.0), obstacles=obs, range_noise=0.01, lidar_seed=4)
    assert np.array_equal(a, b, equal_nan=True) and not np.array_equal(a, c, equal_nan=True)
    hit = np.isfinite(exact) & np.isfinite(a)
    err = a[hit] - exact[hit]
    assert len(err) > 100
    assert abs(err.mean()) < 0.003 and 0.007 < err.std() < 0.013


def test_inside_an_obstacle_every_reading_is_invalid():
    assert np.isnan(scan((0.0, 0.0, 0.0), obstacles=[pp.Box((0.0, 0.0), (6.0, 6.0))])).all()


def test_scan_points_land_on_the_obstacle_outline():
    box = pp.Box((1.5, 0.3), (0.4, 0.6), yaw=0.3)
    pose = (0.0, 0.0, 0.2)
    pts, idx = scan_to_world(scan(pose, obstacles=[box]), pose)
    assert len(idx) > 5
    assert np.max(box.distance(pts)) < 1e-9


def test_window_reorders_across_zero_like_the_seed():
    w = window_indices(0, 45)
    assert w[0] == 315 and w[-1] == 45 and len(w) == 91
    assert np.all(np.diff(np.degrees(beam_angles(360)[w])) > 0)


@pytest.mark.parametrize("kwargs, word", [
    ({"lidar_beams": 3}, "lidar_beams"), ({"range_max": -1.0}, "range_max"),
    ({"range_min": 4.0}, "range_min"), ({"range_noise": float("nan")}, "range_noise"),
])
def test_bad_lidar_parameters(kwargs, word):
    with pytest.raises(PPBookError, match=word):
        LidarParams(**kwargs)


def test_without_a_map_the_obstacles_are_seen_exactly_as_on_an_empty_one():
    """Without a map a beam's direction is computed only where an obstacle may meet it; on a map
    every beam's is computed for the grid walk. An empty map around the scene gives the same
    scan bit for bit (same directions, same hits), obstacles near, far, out of range, and
    around the sensor."""
    free = pp.GridMap(np.zeros((200, 200), dtype=np.int8), 0.05, origin=(-5.0, -5.0, 0.0))
    rng = np.random.default_rng(4)
    for k in range(40):
        obstacles = [pp.Box(tuple(rng.uniform(-3, 3, 2)), tuple(rng.uniform(0.1, 0.8, 2)),
                            yaw=float(rng.uniform(-3, 3))) for _ in range(int(rng.integers(0, 4)))]
        obstacles += [pp.Cylinder(tuple(rng.uniform(-3, 3, 2)), float(rng.uniform(0.05, 0.5)))
                      for _ in range(int(rng.integers(0, 3)))]
        bare, mapped = Lidar(World(None, obstacles)), Lidar(World(free, obstacles))
        for _ in range(10):
            pose = (*rng.uniform(-1.5, 1.5, 2), float(rng.uniform(-7, 7)))
            a = bare.scan(pose)
            assert np.array_equal(a, mapped.scan(pose), equal_nan=True)
            assert np.array_equal(bare.labels, mapped.labels)
    assert np.isfinite(a).any()
