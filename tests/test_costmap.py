"""costmap_2d inflation: FACTS check values, properties, and two independent references written
here (an exact brute force, and a port of costmap_2d's cell-by-cell propagation)."""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest

import ppbook as pp
from ppbook.costmap import (
    LETHAL_THRESHOLD,
    SEED_COST_SCALING_FACTOR,
    SEED_FOOTPRINT_HALF_SIDE,
    SEED_FOOTPRINT_PADDING,
    SEED_INFLATION_RADIUS,
    footprint_from_radius,
    footprint_radii,
    occupancy_translation_table,
    pad_footprint,
    square_footprint,
)
from ppbook.maps import GridMap

SEED = dict(footprint=square_footprint(SEED_FOOTPRINT_HALF_SIDE), footprint_padding=SEED_FOOTPRINT_PADDING)


def single_obstacle(n=41, res=0.05):
    occ = np.zeros((n, n), np.int8)
    occ[n // 2, n // 2] = 100
    return GridMap(occ, res)


# ----------------------------------------------------------------------------- references

def reference_cost(d_cells, res, inscribed, k):
    """costmap_2d computeCost, written out per cell."""
    if d_cells == 0:
        return 254
    if d_cells * res <= inscribed:
        return 253
    return int(252 * math.exp(-k * (d_cells * res - inscribed)))


def merge(old, cost, inflate_unknown):
    if old == 255 and (cost > 0 if inflate_unknown else cost >= 253):
        return cost
    return max(old, cost)


def static_cost(v):
    return 255 if v == -1 else 254 if v >= 100 else 0


def brute_force(occ, res, inscribed, k, radius, inflate_unknown=False):
    """Loop over every cell and every lethal cell: exact nearest distance."""
    rows, cols = occ.shape
    lethal = [(r, c) for r in range(rows) for c in range(cols) if occ[r, c] >= 100]
    cells = math.ceil(radius / res)
    out = np.zeros(occ.shape, np.uint8)
    for r in range(rows):
        for c in range(cols):
            old = static_cost(occ[r, c])
            d = min((math.hypot(r - a, c - b) for a, b in lethal), default=math.inf)
            cost = reference_cost(d, res, inscribed, k) if d <= cells else 0
            out[r, c] = merge(old, cost, inflate_unknown)
    return out


def ros_propagation(occ, res, inscribed, k, radius, inflate_unknown=False):
    """costmap_2d's InflationLayer::updateCosts: sources spread to 4-neighbours by distance."""
    rows, cols = occ.shape
    cells = math.ceil(radius / res)
    master = np.vectorize(static_cost)(occ).astype(np.uint8)
    seen = np.zeros(occ.shape, bool)
    queue, order = [], 0
    for r in range(rows):
        for c in range(cols):
            if master[r, c] == 254:
                queue.append((0.0, order, r, c, r, c))
                order += 1
    heapq.heapify(queue)
    while queue:
        _, _, r, c, sr, sc = heapq.heappop(queue)
        if seen[r, c]:
            continue
        seen[r, c] = True
        cost = reference_cost(math.hypot(r - sr, c - sc), res, inscribed, k)
        master[r, c] = merge(int(master[r, c]), cost, inflate_unknown)
        for nr, nc in ((r, c - 1), (r - 1, c), (r, c + 1), (r + 1, c)):
            if 0 <= nr < rows and 0 <= nc < cols and not seen[nr, nc]:
                d = math.hypot(nr - sr, nc - sc)
                if d <= cells:
                    heapq.heappush(queue, (d, order, nr, nc, sr, sc))
                    order += 1
    return master


def random_map(seed, shape=(24, 30)):
    rng = np.random.default_rng(seed)
    occ = rng.choice(np.array([0, 100, -1], np.int8), size=shape, p=[0.9, 0.05, 0.05])
    return GridMap(occ, 0.05)


# ----------------------------------------------------------------------------- check values

def test_facts_check_values():
    m = single_obstacle()
    cm = pp.inflate(m, 1.0, 5.0, footprint=square_footprint(0.1))
    assert cm.inscribed_radius == pytest.approx(0.1)
    row = cm.cost[20, 20:]
    assert row[0] == 254 and row[1] == 253 and row[2] == 253
    assert (row[3], row[4], row[6], row[10]) == (196, 152, 92, 34)


@pytest.mark.parametrize("seed", range(4))
def test_matches_brute_force(seed):
    m = random_map(seed)
    for inflate_unknown in (False, True):
        cm = pp.inflate(m, 0.4, 3.0, robot_radius=0.12, inflate_unknown=inflate_unknown)
        ref = brute_force(m.occupancy, 0.05, cm.inscribed_radius, 3.0, 0.4, inflate_unknown)
        assert np.array_equal(cm.cost, ref)


def test_against_costmap2d_propagation():
    """Cell-by-cell propagation almost always finds the nearest obstacle; where it does not,
    ppbook's exact distance gives the higher cost."""
    total = agree = 0
    for seed in range(3):
        m = random_map(seed, (30, 30))
        cm = pp.inflate(m, 0.6, 2.0, **SEED)
        ros = ros_propagation(m.occupancy, 0.05, cm.inscribed_radius, 2.0, 0.6)
        known = m.occupancy != -1
        assert (cm.cost[known] >= ros[known]).all()
        total += known.sum()
        agree += (cm.cost[known] == ros[known]).sum()
    assert agree / total > 0.98


def test_cost_non_increasing_with_distance():
    m = single_obstacle(61)
    cm = pp.inflate(m, 1.5, 1.2, robot_radius=0.2)
    r, c = np.indices(m.shape)
    d = np.hypot(r - 30, c - 30).ravel()
    order = np.argsort(d, kind="stable")
    cost = cm.cost.ravel()[order].astype(int)
    dd = d[order]
    # within equal distances the cost is equal; across increasing distances it never rises
    assert (np.diff(cost)[np.diff(dd) > 0] <= 0).all()
    assert (np.diff(cost)[np.diff(dd) == 0] == 0).all()


def test_cut_off_at_ceil_of_inflation_radius_in_cells():
    m = single_obstacle(41)
    # 0.5 m -> 10 cells: (10, 0) inflated, sqrt(101) cells not
    cm = pp.inflate(m, 0.5, 0.1)
    assert cm.cost[20, 30] > 0 and cm.cost[21, 30] == 0 and cm.cost[26, 28] > 0  # sqrt(100)
    assert cm.cost[20, 31] == 0
    # 0.52 m -> ceil(10.4) = 11 cells
    cm = pp.inflate(m, 0.52, 0.1)
    assert cm.cost[20, 31] > 0 and cm.cost[20, 32] == 0
    # no inflation at all with radius 0, not even the inscribed band
    cm = pp.inflate(m, 0.0, 1.0, robot_radius=0.3)
    assert set(np.unique(cm.cost).tolist()) == {0, 254}


# ----------------------------------------------------------------------------- footprints

def test_seed_footprint_radii_with_padding():
    padded = pad_footprint(SEED["footprint"], SEED_FOOTPRINT_PADDING)
    assert np.allclose(np.abs(padded), 0.55)        # the seed's ±0.5 m vertices, 0.05 m padding
    inscribed, circumscribed = footprint_radii(padded)
    assert inscribed == pytest.approx(0.55) and circumscribed == pytest.approx(0.55 * math.sqrt(2))
    cm = pp.inflate(single_obstacle(), 1.0, 1.0, **SEED)
    assert (cm.inscribed_radius, cm.circumscribed_radius) == (inscribed, circumscribed)


def test_the_seed_s_costmap_settings_live_in_one_place():
    """Section 3.1, Fig. 3.3: the numbers, and seed_costmap built from them."""
    assert (SEED_INFLATION_RADIUS, SEED_COST_SCALING_FACTOR, SEED_FOOTPRINT_HALF_SIDE,
            SEED_FOOTPRINT_PADDING, LETHAL_THRESHOLD) == (3.0, 1.2, 0.5, 0.05, 100)
    cm = pp.seed_costmap(single_obstacle())
    assert (cm.inflation_radius, cm.cost_scaling_factor) == (SEED_INFLATION_RADIUS,
                                                             SEED_COST_SCALING_FACTOR)
    assert np.allclose(np.abs(cm.footprint), SEED_FOOTPRINT_HALF_SIDE + SEED_FOOTPRINT_PADDING)


def test_radius_footprint_is_a_16_gon():
    poly = footprint_from_radius(0.2)
    assert poly.shape == (16, 2) and np.allclose(np.hypot(*poly.T), 0.2)
    inscribed, circumscribed = footprint_radii(poly)
    assert inscribed / 0.2 == pytest.approx(math.cos(math.pi / 16))
    assert round(inscribed / 0.2, 3) == 0.981
    assert circumscribed == pytest.approx(0.2)
    cm = pp.inflate(single_obstacle(), 1.0, 1.0, robot_radius=0.2)
    assert cm.inscribed_radius == pytest.approx(0.981 * 0.2, abs=1e-4)


def test_inscribed_radius_of_a_non_convex_origin_offset_polygon():
    # a rectangle 1 m x 0.4 m with the robot origin 0.1 m from its rear edge
    poly = [[0.9, 0.2], [0.9, -0.2], [-0.1, -0.2], [-0.1, 0.2]]
    assert footprint_radii(poly) == pytest.approx((0.1, math.hypot(0.9, 0.2)))


def test_neither_robot_radius_nor_footprint_is_a_point_robot():
    cm = pp.inflate(single_obstacle(), 0.3, 5.0)
    assert cm.inscribed_radius == 0.0 and cm.circumscribed_radius == 0.0
    assert cm.cost[20, 21] == int(252 * math.exp(-5 * 0.05))


# ----------------------------------------------------------------------------- unknown cells

def test_unknown_rules():
    occ = np.full((1, 30), -1, np.int8)
    occ[0, 0] = 100
    m = GridMap(occ, 0.05)
    kwargs = dict(footprint=square_footprint(0.1))  # inscribed 0.1 m = 2 cells
    cm = pp.inflate(m, 0.5, 5.0, **kwargs)
    assert cm.cost[0, :4].tolist() == [254, 253, 253, 255]  # >= 253 replaces unknown
    assert (cm.cost[0, 3:] == 255).all()
    cm = pp.inflate(m, 0.5, 5.0, inflate_unknown=True, **kwargs)
    assert cm.cost[0, 3] == 196 and cm.cost[0, 10] == 34  # any inflated cost replaces unknown
    assert (cm.cost[0, 11:] == 255).all()  # beyond the radius: still unknown
    cm = pp.inflate(m, 0.5, 5.0, track_unknown=False, **kwargs)
    assert cm.cost[0, 3] == 196 and cm.cost[0, 20] == 0


def test_unknown_is_not_an_obstacle_and_lethal_threshold():
    occ = np.zeros((5, 5), np.int8)
    occ[2, 2] = -1
    occ[0, 0] = 60
    cm = pp.inflate(GridMap(occ, 0.05), 0.5, 1.0, robot_radius=0.1)
    assert cm.cost[2, 2] == 255 and (np.delete(cm.cost.ravel(), 12) == 0).all()
    cm = pp.inflate(GridMap(occ, 0.05), 0.5, 1.0, robot_radius=0.1, lethal_threshold=50)
    assert cm.cost[0, 0] == 254 and cm.cost[0, 1] == 253


# ----------------------------------------------------------------------------- exports

def test_occupancy_grid_export():
    table = occupancy_translation_table()
    expected = [0] + [1 + (97 * (i - 1)) // 251 for i in range(1, 253)] + [99, 100, -1]
    assert table.tolist() == expected
    assert table[1] == 1 and table[252] == 98 and (np.diff(table[1:253].astype(int)) >= 0).all()
    cm = pp.inflate(random_map(5), 0.3, 2.0, robot_radius=0.1)
    occ = cm.to_occupancy()
    assert occ.dtype == np.int8 and occ.shape == cm.cost.shape
    assert ((occ == 100) == (cm.cost == 254)).all() and ((occ == -1) == (cm.cost == 255)).all()
    assert ((occ == 99) == (cm.cost == 253)).all() and ((occ == 0) == (cm.cost == 0)).all()
    g = cm.to_gridmap()
    assert g.resolution == 0.05 and np.array_equal(g.occupancy, occ)


def test_blocked():
    occ = np.array([[100, 0, 0, 0, -1]], np.int8)
    cm = pp.inflate(GridMap(occ, 0.05), 0.3, 5.0, footprint=square_footprint(0.05))
    assert cm.cost.tolist() == [[254, 253, 196, 152, 255]]
    assert cm.blocked().tolist() == [[True, True, False, False, True]]
    assert cm.blocked(unknown=False).tolist() == [[True, True, False, False, False]]
    assert cm.blocked(254).tolist() == [[True, False, False, False, True]]
    assert cm.blocked(150, unknown=False).tolist() == [[True, True, True, True, False]]
    with pytest.raises(pp.ParameterError):
        cm.blocked(0)


# ----------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("args, kwargs, match", [
    ((-0.1, 1.0), {}, "inflation_radius"),
    ((float("nan"), 1.0), {}, "inflation_radius"),
    ((1.0, 0.0), {}, "cost_scaling_factor"),
    ((1.0, -2.0), {}, "cost_scaling_factor"),
    ((1.0, 1.0), {"robot_radius": 0.2, "footprint": square_footprint(0.5)}, "not both"),
    ((1.0, 1.0), {"footprint": [[0, 0], [1, 0]]}, "at least 3"),
    ((1.0, 1.0), {"footprint": [[0, 0], [1, 0], [0, np.inf]]}, "finite"),
    ((1.0, 1.0), {"footprint": [1, 2, 3]}, "at least 3"),
    ((1.0, 1.0), {"robot_radius": -0.1}, "robot_radius"),
    ((1.0, 1.0), {"robot_radius": 0.2, "footprint_padding": -0.01}, "footprint_padding"),
    ((1.0, 1.0), {"lethal_threshold": 0}, "lethal_threshold"),
])
def test_bad_input(args, kwargs, match):
    with pytest.raises(pp.ParameterError, match=match):
        pp.inflate(single_obstacle(), *args, **kwargs)


def test_not_a_gridmap():
    with pytest.raises(pp.ParameterError, match="GridMap"):
        pp.inflate(np.zeros((3, 3)), 1.0, 1.0)


# ----------------------------------------------------------------------------- plots, widget

def test_costmap_plot():
    m = pp.load_map("default")
    cm = pp.seed_costmap(m)
    image = cm.plot()
    assert image.get_extent() == list(m.extent)
    assert np.array_equal(image.get_array(), cm.cost) and image.axes.get_ylabel() == "y [m]"


def test_cost_profile_plot_matches_the_costmap():
    from ppbook.plots.maps import plot_cost_profile

    cm = pp.inflate(single_obstacle(), 0.5, 5.0, footprint=square_footprint(0.1))
    line = plot_cost_profile(cm)[0]
    x, y = line.get_data()
    assert np.array_equal(y, cm.cost[20, 20:20 + len(y)])  # the profile is the costmap's row


def test_costmap_explorer_refresh():
    import matplotlib.pyplot as plt

    from ppbook.widgets.maps import costmap_explorer

    box = costmap_explorer(pp.load_map("alt1"))
    assert set(box.controls) == {"inflation_radius", "cost_scaling_factor", "half_side",
                                 "footprint_padding"}
    assert box.controls["inflation_radius"].value == 3.0
    plt.close("all")
    box.controls["half_side"].value = 0.3  # triggers a redraw
    box.refresh()
    assert box.last_error is None
    assert bytes(box.figures.children[0].value).startswith(b"\x89PNG")  # the explorer drew a figure
    assert not plt.get_fignums()  # and closed it once rendered


def test_obstacle_distance_is_the_exact_distance_to_the_nearest_obstacle_square():
    from ppbook.costmap import ObstacleDistance

    rng = np.random.default_rng(7)
    occ = np.where(rng.random((30, 40)) < 0.1, 100, 0).astype(np.int8)
    gm = pp.GridMap(occ, 0.05, (-1.0, 2.0, 0.0))
    points = rng.uniform([-1.2, 1.8], [1.2, 3.7], size=(300, 2))
    rows, cols = np.nonzero(occ == 100)
    lo = np.column_stack([-1.0 + cols * 0.05, 2.0 + rows * 0.05])     # lower-left corners
    gap = np.maximum(np.maximum(lo[None] - points[:, None], points[:, None] - (lo[None] + 0.05)), 0)
    brute = np.hypot(gap[..., 0], gap[..., 1]).min(axis=1)
    assert np.allclose(ObstacleDistance(gm)(points), brute, atol=1e-12)
    # a Costmap measures from its lethal cells, which are the map's occupied cells
    cm = pp.inflate(gm, 0.3, 5.0, robot_radius=0.1)
    assert np.allclose(ObstacleDistance(cm)(points), brute, atol=1e-12)
