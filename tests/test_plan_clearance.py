"""World planning keeps the robot's centre off every blocked cell (cost >= 253), edges and corners
included, on the project's maps and on a real ROS map (../shared/realdata, skipped when absent).

The clearance is measured by brute force (distance from dense samples of the waypoint polyline
to every blocked cell square), independent of the planner's own line-of-sight code.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

import ppbook as pp
from ppbook.errors import NoPathError, PlanningError


def _square_distance(points, cells, res):
    """Exact distance [m] from each point (N, 2) [grid units] to the nearest cell square (rows, cols)."""
    centres = cells[:, ::-1] + 0.5                     # (x, y) of each cell centre
    tree = cKDTree(centres)
    nearest, _ = tree.query(points)
    out = np.empty(len(points))
    for i, (p, d) in enumerate(zip(points, nearest)):
        near = centres[tree.query_ball_point(p, d + 0.75)]
        gap = np.maximum(np.abs(near - p) - 0.5, 0.0)
        out[i] = np.hypot(gap[:, 0], gap[:, 1]).min()
    return out * res


def _samples(plan, gridmap):
    w = plan.waypoints
    seg = np.linalg.norm(np.diff(w, axis=0), axis=1)
    pts = [w[:1]]
    for a, b, n in zip(w[:-1], w[1:], np.ceil(seg / (0.2 * gridmap.resolution)).astype(int) + 1):
        pts.append(a + np.linspace(0, 1, n)[1:, None] * (b - a))
    gx, gy = gridmap.world_to_grid(*np.vstack(pts).T)
    return np.column_stack([gx, gy])


def _check_plans(costmap, n_queries, seed, min_length=1.0):
    gridmap = costmap.gridmap
    res = gridmap.resolution
    cost = np.asarray(costmap.cost).astype(int)
    blocked = np.argwhere(cost >= 253)
    lethal = np.argwhere(cost == 254)
    free = np.argwhere(cost < 253)
    rng = np.random.default_rng(seed)
    r_ins = costmap.inscribed_radius / res                         # [cells]
    # the design's bound on the lethal clearance: a lattice square's corners are free cell
    # centres, each more than r_ins from every lethal cell centre
    lethal_bound = (np.sqrt(max(r_ins**2 - 0.25, 0.0)) - np.sqrt(0.5)) * res
    checked = 0
    while checked < n_queries:
        a, b = free[rng.integers(len(free), size=2)]
        start = gridmap.grid_to_world(a[1] + rng.random(), a[0] + rng.random())
        goal = gridmap.grid_to_world(b[1] + rng.random(), b[0] + rng.random())
        try:
            result = pp.plan(costmap, start, goal)
        except (NoPathError, PlanningError):
            continue
        if result.length < min_length:
            continue
        pts = _samples(result, gridmap)
        to_blocked = _square_distance(pts, blocked, res)
        # every sample of the path is clear of cost >= 253 cells (not even touching an edge)
        assert to_blocked.min() > 0, (start, goal, to_blocked.min())
        # away from the two end legs (each inside its own free cell), at least half a cell
        ends = (np.hypot(*(pts - pts[0]).T) < 1.0) | (np.hypot(*(pts - pts[-1]).T) < 1.0)
        assert to_blocked[~ends].min() >= 0.5 * res - 1e-9
        if len(lethal) and r_ins > 0:
            assert _square_distance(pts[~ends], lethal, res).min() >= lethal_bound - 1e-9
        checked += 1


def test_default_map_seed_costmap_clear_of_inscribed_cells():
    _check_plans(pp.seed_costmap(pp.load_map("default")), n_queries=6, seed=1)


def test_default_map_burger_radius_clear_of_inscribed_cells():
    _check_plans(pp.inflate(pp.load_map("default"), 0.5, 3.0, robot_radius=0.1), n_queries=6, seed=2)


def test_real_ros_map_clear_of_inscribed_cells(realdata):
    gridmap = pp.load_map(realdata / "ros_maps" / "turtlebot3_world" / "map.yaml")
    _check_plans(pp.inflate(gridmap, 0.5, 3.0, robot_radius=0.1), n_queries=8, seed=3)


def test_no_squeeze_along_a_blocked_edge():
    """A corner-lattice path would run along the wall's edge (clearance 0); the centre lattice
    keeps half a cell."""
    occ = np.zeros((20, 20), np.int8)
    occ[5:15, 10] = 100
    gm = pp.GridMap(occ, 0.1)
    result = pp.plan(gm, (0.55, 1.0), (1.55, 1.0))
    pts = _samples(result, gm)
    assert _square_distance(pts, np.argwhere(occ >= 100), 0.1).min() >= 0.05 - 1e-9
    corner = pp.plan_grid(occ >= 100, (5, 10), (15, 10))   # the grid-level corner lattice touches
    dense = np.vstack([a + np.linspace(0, 1, 200)[:, None] * (b - a)
                       for a, b in zip(corner.path[:-1], corner.path[1:])])
    assert _square_distance(dense, np.argwhere(occ >= 100), 1.0).min() == pytest.approx(0.0)
    assert result.length > 1.2                                   # round the wall, not through it
