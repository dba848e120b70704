"""Issue 14 §1, the costmap strategy: it plans from where the robot really is, marks only what
the map does not know, and never appends a path that leaves the costmap's free space."""

from __future__ import annotations

import numpy as np
import pytest

import ppbook as pp
from ppbook.config import Params
from ppbook.costmap import INSCRIBED, seed_costmap
from ppbook.lidar import Lidar
from ppbook.reroute import CostmapReplanner
from ppbook.world import World


def _corridor():
    """A 6 x 4 m room with a wall block in the middle of its lower third."""
    occ = np.zeros((80, 120), np.int8)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = 100
    occ[1:25, 55:65] = 100
    return pp.GridMap(occ, 0.05, (0.0, 0.0, 0.0))


def _planner(gm, path):
    p = Params.build(strategy="costmap")
    return CostmapReplanner(path, p.replanner, costmap=seed_costmap(gm),
                            tolerance=p.pure_pursuit.waypoint_tolerance,
                            interpolation=p.interpolation, robot=p.robot, lidar=p.lidar,
                            lookahead=p.pure_pursuit.lookahead)


PATH = pp.interpolate([[0.8, 2.0], [5.2, 2.0]], 60)


def test_a_replan_from_inside_the_inscribed_radius_starts_where_the_robot_is():
    gm = _corridor()
    rp = _planner(gm, PATH)
    start = (2.55, 1.45)                       # 0.28 m from the block: inside the 0.55 m radius
    cost = seed_costmap(gm).cost
    assert cost[gm.world_to_cell(*start)] >= INSCRIBED
    pts, detail = rp._replan(np.empty((0, 2)), start)
    assert pts is not None, detail
    assert np.allclose(pts[0], start) and np.allclose(pts[-1], PATH[-1])


@pytest.mark.parametrize("start", [(2.43, 3.63), (2.21, 3.58), (4.17, 3.62), (3.93, 3.59)])
def test_a_replan_from_beside_a_wall_stays_in_the_free_space(start):
    """Starts 0.33-0.37 m from the top wall (inside the 0.55 m inscribed radius)."""
    gm = _corridor()
    rp = _planner(gm, PATH)
    pts, detail = rp._replan(np.empty((0, 2)), start)
    assert pts is not None, detail
    blocked = seed_costmap(gm).cost >= INSCRIBED
    rows, cols = gm.world_to_cell(pts[:, 0], pts[:, 1])
    lead = rp.map._lead_in(pts, start, rp.map._free_start(blocked, start))
    assert not blocked[rows[lead:], cols[lead:]].any()


def test_hits_on_the_maps_own_walls_are_not_marked():
    gm = _corridor()
    box = pp.Box((3.0, 2.0), (0.3, 0.3))
    world = World(gm, [box])
    lidar = Lidar(world)
    rp = _planner(gm, PATH)
    for k in range(200):
        pose = (0.8 + 0.011 * k, 2.0, 0.0)
        upd = rp.step(0.05 * k, pose, lidar.scan(pose), lidar.labels)
        if upd.append is not None:
            break
    assert upd.append is not None
    rows, cols = np.nonzero(rp.map.marks)
    xy = np.column_stack(gm.cell_to_world(rows, cols))
    assert len(xy) and box.distance(xy).max() < 0.1     # every mark is on the box
