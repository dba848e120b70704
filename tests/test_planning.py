"""Planners on the corner lattice: validity, optimality bounds, trace, errors and the world level."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ppbook as pp
from ppbook.errors import NoPathError, ParameterError, PlanningError
from ppbook.planning import (
    ALGORITHMS,
    GridPlan,
    compare_planners,
    path_is_free,
    plan,
    plan_grid,
    random_grid,
    segment_is_free,
    segments_are_free,
    visibility_graph_path,
)

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def grid_queries(draw, max_side=12):
    """A random small grid with a start and goal corner that each touch a free cell."""
    rows = draw(st.integers(2, max_side))
    cols = draw(st.integers(2, max_side))
    fraction = draw(st.sampled_from([0.0, 0.05, 0.1, 0.2, 0.3, 0.4]))
    grid = random_grid((rows, cols), fraction, seed=draw(st.integers(0, 2**31 - 1)))
    pad = np.pad(grid, 1, constant_values=True)
    touches_free = ~(pad[:-1, :-1] & pad[:-1, 1:] & pad[1:, :-1] & pad[1:, 1:])
    corners = np.argwhere(touches_free)  # (y, x)
    if len(corners) == 0:
        grid[0, 0] = False
        return grid, (0, 0), (1, 1)
    i, j = draw(st.integers(0, len(corners) - 1)), draw(st.integers(0, len(corners) - 1))
    return grid, (int(corners[i][1]), int(corners[i][0])), (int(corners[j][1]), int(corners[j][0]))


def lattice_dijkstra(blocked, start, goal):
    """Shortest 8-neighbour lattice path length, written independently with scipy."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    rows, cols = blocked.shape
    pad = np.pad(blocked, 1, constant_values=True)  # cell (x, y) = pad[y + 1, x + 1]

    def cell(x, y):
        return pad[y + 1, x + 1]

    width = cols + 1
    src, dst, w = [], [], []
    for y in range(rows + 1):
        for x in range(cols + 1):
            for mx, my in [(1, 0), (0, 1), (1, 1), (-1, 1)]:
                nx, ny = x + mx, y + my
                if not (0 <= nx <= cols and 0 <= ny <= rows):
                    continue
                if mx and my:
                    ok = not cell(min(x, nx), y)
                elif mx:
                    ok = not (cell(x, y - 1) and cell(x, y))
                else:
                    ok = not (cell(x - 1, y) and cell(x, y))
                if ok:
                    src.append(y * width + x)
                    dst.append(ny * width + nx)
                    w.append(np.hypot(mx, my))
    n = (rows + 1) * width
    graph = coo_matrix((w, (src, dst)), shape=(n, n)).tocsr()
    dist = dijkstra(graph, directed=False, indices=start[1] * width + start[0])
    return dist[goal[1] * width + goal[0]]


# --------------------------------------------------------------------------------------------
# properties on random grids


@SETTINGS
@given(grid_queries(), st.sampled_from(["pass", "block"]))
def test_planners_valid_and_bounded_by_optimum_and_astar(query, double_corners):
    """Every planner, plain and pulled taut, against the visibility-graph optimum and the exact check."""
    grid, start, goal = query
    mode = dict(double_corners=double_corners)
    try:
        optimum = visibility_graph_path(grid, start, goal, **mode)
    except NoPathError:
        for algorithm in ALGORITHMS:
            with pytest.raises(NoPathError):
                plan_grid(grid, start, goal, algorithm, **mode)
        if double_corners == "pass":
            assert not np.isfinite(lattice_dijkstra(grid, start, goal))
        return
    assert path_is_free(grid, optimum.path, **mode)
    lengths = {}
    for algorithm in ALGORITHMS:
        result = plan_grid(grid, start, goal, algorithm, **mode)
        assert tuple(result.path[0]) == start and tuple(result.path[-1]) == goal
        assert path_is_free(grid, result.path, **mode), algorithm
        assert result.cost == pytest.approx(result.length, abs=1e-9)  # g of the goal = its path length
        assert result.length >= optimum.length - 1e-9, algorithm
        lengths[algorithm] = result.length
        tight = plan_grid(grid, start, goal, algorithm, taut=True, **mode)  # pulled taut: still valid, never longer
        assert tuple(tight.path[0]) == start and tuple(tight.path[-1]) == goal
        assert path_is_free(grid, tight.path, **mode), (algorithm, "taut")
        assert optimum.length - 1e-9 <= tight.length <= result.length + 1e-9, algorithm
        assert tight.cost == tight.length and (tight.expansions, tight.los_checks) == (result.expansions,
                                                                                      result.los_checks)
    assert lengths["theta_star"] <= lengths["astar"] + 1e-9
    assert lengths["lazy_theta_star"] <= lengths["astar"] + 1e-9
    if double_corners == "pass":
        assert lengths["astar"] == pytest.approx(lattice_dijkstra(grid, start, goal), abs=1e-9)
    else:
        assert lengths["astar"] >= lattice_dijkstra(grid, start, goal) - 1e-9


@SETTINGS
@given(grid_queries(max_side=9), st.lists(st.tuples(st.integers(0, 9), st.integers(0, 9),
                                                    st.integers(0, 9), st.integers(0, 9)),
                                          min_size=1, max_size=30),
       st.sampled_from(["pass", "block"]))
def test_line_of_sight_kernel_agrees_with_segment_is_free(query, segments, double_corners):
    from ppbook import _search
    from ppbook.planning import _pinch

    grid = query[0]
    rows, cols = grid.shape
    pad = np.pad(grid, 1, constant_values=True).astype(np.uint8)
    pinch = _pinch(grid, double_corners)
    seg = np.array(segments) % np.array([cols + 1, rows + 1, cols + 1, rows + 1])
    expected = segments_are_free(grid, seg[:, :2], seg[:, 2:], double_corners=double_corners)
    clear = _search.clearance(pad)
    no_jumps = np.zeros_like(clear)
    for (x0, y0, x1, y1), free in zip(seg, expected):
        for jumps in (clear, no_jumps):
            visible, _ = _search.line_of_sight(pad, pinch, jumps, np.zeros((1, 1)), False, x0, y0, x1, y1)
            assert visible == free, (grid.astype(int), (x0, y0, x1, y1), jumps is clear)
        assert _search.segments_visible(pad, pinch, clear, *np.array([[x0], [y0], [x1], [y1]]))[0] == free


@pytest.mark.parametrize("kind, fraction", [("cells", 0.01), ("cells", 0.05), ("rectangles", 0.2)])
def test_line_of_sight_jumps_agree_with_segment_is_free_in_open_space(kind, fraction):
    """Open grids, where the walk jumps across free squares: same answers as the exact check."""
    from ppbook import _search
    from ppbook.planning import _pinch

    grid = random_grid((40, 50), fraction, seed=7, kind=kind)
    pad = np.pad(grid, 1, constant_values=True).astype(np.uint8)
    clear = _search.clearance(pad)
    assert clear.max() >= 4  # there is open space to jump across
    seg = np.random.default_rng(1).integers(0, [51, 41, 51, 41], size=(3000, 4))
    for double_corners in ("pass", "block"):
        pinch = _pinch(grid, double_corners)
        expected = segments_are_free(grid, seg[:, :2], seg[:, 2:], double_corners=double_corners)
        assert 0.1 < expected.mean() < 0.9
        got = _search.segments_visible(pad, pinch, clear, *seg.T)
        np.testing.assert_array_equal(got, expected)


def _step_walk(pad, pinch, seg):
    """The line-of-sight walk without jumps (every cell in turn): the oracle of the jumping walk."""
    from ppbook import _search

    no_jumps = np.zeros((4, pad.shape[0] - 1, pad.shape[1] - 1), np.uint8)
    return _search.segments_visible(pad, pinch, no_jumps, *seg.T)


@pytest.mark.parametrize("kind", ["cells", "rectangles"])
def test_quadrant_jumps_agree_with_the_step_walk_on_random_grids(kind):
    """The jumping walk against the walk that visits every cell: random segments and segments
    from every blocked cell's corners (where the walk starts next to an obstacle and jumps into
    the open quadrant), on grids of several densities, with double corners passed and blocked."""
    from ppbook import _search
    from ppbook.planning import _pinch

    rng = np.random.default_rng(17)
    checked = 0
    for seed, fraction in enumerate([0.02, 0.05, 0.1, 0.2, 0.3, 0.45] * 2):
        rows, cols = rng.integers(20, 70, size=2)
        grid = random_grid((rows, cols), fraction, seed=seed, kind=kind)
        pad = np.pad(grid, 1, constant_values=True).astype(np.uint8)
        clear = _search.clearance(pad)
        corners = np.argwhere(np.pad(grid, 1)[:-1, :-1] | np.pad(grid, 1)[1:, 1:])[:, ::-1]  # (x, y)
        ends = np.concatenate([corners[rng.integers(0, len(corners), 1500)],
                               rng.integers(0, [cols + 1, rows + 1], size=(1500, 2))])
        seg = np.column_stack([ends[rng.permutation(len(ends))], rng.integers(0, [cols + 1, rows + 1],
                                                                             size=(len(ends), 2))])
        seg = np.concatenate([seg, seg[:, [2, 3, 0, 1]]])  # both directions
        for double_corners in ("pass", "block"):
            pinch = _pinch(grid, double_corners)
            np.testing.assert_array_equal(_search.segments_visible(pad, pinch, clear, *seg.T),
                                          _step_walk(pad, pinch, seg), err_msg=f"{kind} {fraction} {seed}")
            checked += len(seg)
    assert checked > 100_000


def test_quadrant_jumps_at_the_corners_of_a_free_square():
    """Hand-made cases where a jump ends next to the edge of its free square: a pinched corner
    (two blocked cells touching diagonally) at the square's far corner, on a 45° diagonal through
    it; blocked cells just beyond the square's edges, passed along grid lines and at slopes that
    graze them; and the grid's border, passed along from inside."""
    from ppbook import _search
    from ppbook.planning import _pinch

    for m in (3, 4, 7):
        grid = np.zeros((2 * m + 3, 2 * m + 3), bool)
        grid[m, m - 1] = grid[m - 1, m] = True  # cells (m - 1, m) and (m, m - 1): they pinch corner (m, m)
        pad = np.pad(grid, 1, constant_values=True).astype(np.uint8)
        clear = _search.clearance(pad)
        assert clear[3, 0, 0] == m  # the free square at the origin: its far corner is the pinched one
        side = 2 * m + 3
        seg = np.array([(0, 0, 2 * m, 2 * m), (0, 0, m, m), (2 * m, 2 * m, 0, 0), (1, 1, m + 2, m + 2),
                        (0, m, side, m), (0, m - 1, side, m - 1), (0, m + 1, side, m + 1),
                        (m, 0, m, side), (m - 1, 0, m - 1, side), (0, 0, side, 0), (0, side, side, side),
                        (0, 0, 0, side), (side, 0, side, side), (0, 0, side, m), (0, 0, m, side),
                        (0, 1, side, m + 1), (0, 0, 2 * m, 2 * m - 1), (0, 0, 2 * m - 1, 2 * m)])
        for double_corners in ("pass", "block"):
            pinch = _pinch(grid, double_corners)
            expected = segments_are_free(grid, seg[:, :2], seg[:, 2:], double_corners=double_corners)
            np.testing.assert_array_equal(_search.segments_visible(pad, pinch, clear, *seg.T), expected)
            np.testing.assert_array_equal(_step_walk(pad, pinch, seg), expected)
        # through the pinched corner: visible only when double corners pass
        assert segment_is_free(grid, (0, 0), (2 * m, 2 * m))
        assert not segment_is_free(grid, (0, 0), (2 * m, 2 * m), double_corners="block")


def test_clearance_is_the_largest_free_square_in_each_quadrant():
    from ppbook import _search

    grid = random_grid((23, 31), 0.04, seed=2)
    grid[5:9, 3:20] = True  # a long block, so that the four quadrants differ
    pad = np.pad(grid, 1, constant_values=True)
    clear = _search.clearance(pad.astype(np.uint8))
    rows, cols = grid.shape
    assert clear.shape == (4, rows + 1, cols + 1) and clear.dtype == np.uint8

    def square(x, y, k, m):
        """The padded cells of the m x m square at vertex (x, y) in quadrant k (bit 0: +x, bit 1: +y)."""
        xs = slice(x + 1, x + m + 1) if k & 1 else slice(x - m + 1, x + 1)
        ys = slice(y + 1, y + m + 1) if k & 2 else slice(y - m + 1, y + 1)
        return pad[ys, xs]

    for y in range(rows + 1):
        for x in range(cols + 1):
            for k in range(4):
                m = int(clear[k, y, x])
                assert not square(x, y, k, m).any() and square(x, y, k, m + 1).any(), (x, y, k, m)
            m = int(clear[:, y, x].min())  # the largest free square centred on the vertex: half-side m
            assert not pad[y - m + 1:y + m + 1, x - m + 1:x + m + 1].any()
    assert (clear[:, 0, :] == 0)[[0, 1]].all() and (clear[:, :, 0] == 0)[[0, 2]].all()  # the border


def test_clearance_saturates_at_255_and_the_walk_stays_exact():
    """A free grid wider than the uint8 clearance: squares are capped at 255 cells, and the
    jumping walk still agrees with the step-by-step walk, also past the cap."""
    from ppbook import _search
    from ppbook.planning import _pinch

    grid = np.zeros((300, 310), bool)
    grid[270, 40:280] = True  # one wall across the top
    pad = np.pad(grid, 1, constant_values=True).astype(np.uint8)
    clear = _search.clearance(pad)
    assert clear[3, 0, 0] == 255 and clear[0, 300, 310] == 30  # the free square west of the wall's end
    pinch = _pinch(grid, "pass")
    seg = np.random.default_rng(5).integers(0, [311, 301, 311, 301], size=(4000, 4))
    jumped = _search.segments_visible(pad, pinch, clear, *seg.T)
    stepped = _search.segments_visible(pad, pinch, np.zeros_like(clear), *seg.T)
    np.testing.assert_array_equal(jumped, stepped)
    assert 0.1 < jumped.mean() < 0.95  # both answers, many times


def test_segment_is_free_conventions():
    blocked = np.zeros((3, 3), bool)
    blocked[1, 1] = True  # cell [1,2] x [1,2]
    assert segment_is_free(blocked, (0, 1), (3, 1))  # along its lower edge: one side free
    assert not segment_is_free(blocked, (1, 1), (2, 2))  # through the interior
    assert segment_is_free(blocked, (0, 0), (3, 0))  # along the grid boundary, inside free
    assert not segment_is_free(blocked, (-1, 0.5), (1, 0.5))  # leaves the grid
    two = np.zeros((3, 3), bool)
    two[1, :2] = True  # cells (0,1) and (1,1)
    assert segment_is_free(two, (0, 2), (2, 2))
    stacked = np.zeros((2, 3), bool)
    stacked[:, 1] = True  # cells (1,0) and (1,1) share the edge x in [1,2], y = 1
    assert not segment_is_free(stacked, (1, 1), (2, 1))
    double = np.array([[True, False], [False, True]])  # touching only at corner (1, 1)
    assert segment_is_free(double, (2, 0), (0, 2))  # passes exactly through that corner
    assert plan_grid(double, (2, 0), (0, 2)).length == pytest.approx(np.hypot(2, 2))
    assert not segment_is_free(double, (2, 0), (0, 2), double_corners="block")
    assert segment_is_free(double, (2, 0), (1, 1), double_corners="block")  # ending there is fine
    with pytest.raises(NoPathError):  # the only way is through the double corner
        plan_grid(double, (2, 0), (0, 2), double_corners="block")


# --------------------------------------------------------------------------------------------
# the kernel


def test_trace_is_consistent_and_matches_counters():
    grid = random_grid((30, 30), 0.25, seed=3)
    grid[0, 0] = grid[-1, -1] = False
    for algorithm in ALGORITHMS:
        result = plan_grid(grid, (0, 0), (30, 30), algorithm, trace=True)
        order = [tuple(v) for v in result.expansion_order]
        assert len(order) == len(set(order)) == result.expansions
        assert order[0] == (0, 0) and order[-1] == (30, 30)
        parents = result.expansion_parents
        assert tuple(parents[0]) == (0, 0)
        # every parent was expanded before its child, and sees it
        position = {v: i for i, v in enumerate(order)}
        for i, (p, v) in enumerate(zip(map(tuple, parents[1:]), order[1:]), start=1):
            assert position[p] < i
            assert segment_is_free(grid, p, v)
        assert tuple(parents[-1]) == tuple(result.path[-2])


def test_plans_reuse_the_last_grids_arrays_and_see_a_changed_grid():
    """plan_grid keeps what it derives from the last grid (padding, pinch maps, clearance) while
    the next grid is equal; a grid changed in place between plans is planned on as changed."""
    from ppbook import planning

    grid = np.zeros((10, 10), bool)
    assert len(plan_grid(grid, (0, 0), (10, 10)).path) == 2
    grid[3:7, 3:7] = True  # the caller's array, changed in place
    around = plan_grid(grid, (0, 0), (10, 10))
    assert len(around.path) > 2 and path_is_free(grid, around.path)
    kept = planning._last_grid
    assert plan_grid(grid.copy(), (0, 0), (10, 10)).length == around.length and planning._last_grid is kept
    double = np.array([[True, False], [False, True]])
    assert plan_grid(double, (2, 0), (0, 2)).length == pytest.approx(np.hypot(2, 2))
    with pytest.raises(NoPathError):  # the same grid, the other double_corners: its own pinch map
        plan_grid(double, (2, 0), (0, 2), double_corners="block")
    with pytest.raises(PlanningError, match="'pass' or 'block'"):
        plan_grid(double, (2, 0), (0, 2), double_corners=["block"])
    grid[3:7, 3:7] = False
    assert len(plan_grid(grid, (0, 0), (10, 10)).path) == 2


def test_pure_python_run_agrees_with_compiled():
    from ppbook import _search

    from ppbook.planning import _pinch

    grid = random_grid((6, 7), 0.3, seed=5)
    grid[0, 0] = grid[-1, -1] = False
    pad = np.pad(grid, 1, constant_values=True).astype(np.uint8)
    pinch = _pinch(grid, "block")
    assert pinch.any()  # the grid has double corners, so the blocking branch runs
    for name, mode in _search.MODES.items():
        clear = _search.clearance(pad)
        compiled = _search.search(pad, pinch, clear, np.zeros((1, 1)), 0.0, 0, 0, 7, 6, mode, True)
        python = _search.search.py_func(pad, pinch, clear, np.zeros((1, 1)), 0.0, 0, 0, 7, 6, mode, True)
        assert compiled[0] == python[0], name
        for a, b in zip(compiled[1:], python[1:]):
            np.testing.assert_array_equal(a, b)


def test_lazy_theta_star_checks_line_of_sight_less_than_theta_star():
    grid = random_grid((120, 120), 0.2, seed=11, kind="rectangles")
    grid[0, 0] = grid[-1, -1] = False
    lazy = plan_grid(grid, (0, 0), (120, 120), "lazy_theta_star")
    theta = plan_grid(grid, (0, 0), (120, 120), "theta_star")
    astar = plan_grid(grid, (0, 0), (120, 120), "astar")
    assert lazy.los_checks < theta.los_checks / 2
    assert lazy.los_checks <= lazy.expansions * 2  # about one check per expanded vertex
    assert astar.los_checks == 0
    assert lazy.length < astar.length and theta.length < astar.length


def test_any_angle_is_straight_in_open_space():
    grid = np.zeros((10, 20), bool)
    for algorithm in ("theta_star", "lazy_theta_star"):
        result = plan_grid(grid, (0, 0), (20, 7), algorithm)
        assert len(result.path) == 2 and result.length == pytest.approx(np.hypot(20, 7))
    astar = plan_grid(grid, (0, 0), (20, 7), "astar")
    assert astar.length == pytest.approx(13 + 7 * np.sqrt(2))


def test_start_equals_goal():
    result = plan_grid(np.zeros((3, 3), bool), (1, 1), (1, 1))
    assert result.path.shape == (1, 2) and result.length == 0


def test_cost_weight_zero_is_the_plain_search_and_weight_avoids_cost():
    # two routes round a wall: the short one through a costly band, the long one through free space
    grid = np.zeros((20, 20), bool)
    grid[2:16, 10] = True  # a wall; the way round its top end is shorter
    cost = np.zeros(grid.shape)
    cost[12:, 6:15] = 1.0  # a costly area round the top end
    start, goal = (5, 10), (15, 10)
    for algorithm in ALGORITHMS:
        plain = plan_grid(grid, start, goal, algorithm)
        zero = plan_grid(grid, start, goal, algorithm, cell_cost=cost, cost_weight=0.0)
        np.testing.assert_array_equal(plain.path, zero.path)
        assert plain.expansions == zero.expansions
        weighted = plan_grid(grid, start, goal, algorithm, cell_cost=cost, cost_weight=10.0)
        assert path_is_free(grid, weighted.path)
        assert plain.path[:, 1].max() >= 16  # the short way, through the costly area
        assert weighted.path[:, 1].max() <= 12 and weighted.path[:, 1].min() <= 2, algorithm
        assert weighted.cost >= weighted.length


# --------------------------------------------------------------------------------------------
# errors


def test_enclosed_goal_raises_no_path():
    grid = np.zeros((9, 9), bool)
    grid[3:6, 3:6] = True
    grid[4, 4] = False  # a free pocket, walled in
    for algorithm in ALGORITHMS:
        with pytest.raises(NoPathError, match="no path"):
            plan_grid(grid, (0, 0), (4, 4), algorithm)
    with pytest.raises(NoPathError):
        visibility_graph_path(grid, (0, 0), (4, 4))


@pytest.mark.parametrize("kwargs, match", [
    (dict(algorithm="dijkstra"), "astar, theta_star, lazy_theta_star"),
    (dict(start=(-1, 0)), "outside the corner lattice"),
    (dict(goal=(5, 9)), "outside the corner lattice"),
    (dict(start=(0.5, 0)), "not a lattice corner"),
    (dict(start=(0, 0, 0)), "two finite numbers"),
    (dict(goal=(2, 2)), "no free cell around it"),
])
def test_bad_queries_raise_planning_error(kwargs, match):
    grid = np.zeros((4, 5), bool)
    grid[1:3, 1:3] = True
    args = dict(blocked=grid, start=(0, 0), goal=(5, 4), algorithm="lazy_theta_star") | kwargs
    with pytest.raises(PlanningError, match=match):
        plan_grid(args["blocked"], args["start"], args["goal"], args["algorithm"])


def test_bad_grid_and_weight():
    with pytest.raises(PlanningError, match="2-D"):
        plan_grid(np.zeros((2, 2, 2), bool), (0, 0), (1, 1))
    with pytest.raises(PlanningError, match="boolean"):
        plan_grid(np.full((2, 2), 7), (0, 0), (1, 1))
    with pytest.raises(ParameterError, match="cost_weight"):
        plan_grid(np.zeros((2, 2), bool), (0, 0), (1, 1), cost_weight=-1)
    with pytest.raises(ParameterError, match="cell_cost"):
        plan_grid(np.zeros((2, 2), bool), (0, 0), (1, 1), cost_weight=1)


# --------------------------------------------------------------------------------------------
# exact optimum, random grids, the study


def test_visibility_graph_known_optimum():
    blocked = np.zeros((3, 3), bool)
    blocked[1, 1] = True
    best = visibility_graph_path(blocked, (0, 0), (3, 3))
    assert best.length == pytest.approx(2 * np.sqrt(5))
    assert plan_grid(blocked, (0, 0), (3, 3)).length == pytest.approx(best.length)


@pytest.mark.parametrize("double_corners", ["pass", "block"])
def test_visibility_graph_check_agrees_with_segments_are_free(double_corners):
    """The compiled check behind visibility_graph_path against the exact oracle, on every pair
    of lattice corners of a small grid with double corners."""
    from ppbook.planning import _lattice_segments_free, _pinch

    grid = random_grid((9, 11), 0.3, seed=4)
    assert _pinch(grid, "block").any()
    ys, xs = np.mgrid[0:10, 0:12]
    corners = np.column_stack([xs.ravel(), ys.ravel()])
    a, b = np.triu_indices(len(corners), k=1)
    expected = segments_are_free(grid, corners[a], corners[b], double_corners=double_corners)
    assert 0.05 < expected.mean() < 0.95
    np.testing.assert_array_equal(_lattice_segments_free(grid, corners[a], corners[b], double_corners), expected)


def test_random_grid_fraction_and_determinism():
    for kind in ("cells", "rectangles"):
        a = random_grid((100, 80), 0.2, seed=1, kind=kind)
        np.testing.assert_array_equal(a, random_grid((100, 80), 0.2, seed=1, kind=kind))
        assert a.mean() == pytest.approx(0.2, abs=0.03)
    with pytest.raises(ParameterError):
        random_grid((10, 10), 1.5, seed=0)
    with pytest.raises(ParameterError, match="kind"):
        random_grid((10, 10), 0.1, seed=0, kind="mazes")


# --------------------------------------------------------------------------------------------
# world level


def _world(yaw=0.0):
    occ = np.zeros((40, 60), np.int8)
    occ[10:30, 25:28] = 100  # a wall in the middle
    occ[0:3, 50:] = -1
    return pp.GridMap(occ, 0.05, (-1.0, 2.0, yaw), name="test")


@pytest.mark.parametrize("yaw", [0.0, 0.4])
def test_plan_on_gridmap_world_points(yaw):
    gm = _world(yaw)
    start, goal = gm.grid_to_world(10.3, 20.6), gm.grid_to_world(50.2, 21.1)
    result = plan(gm, start, goal)
    w = result.waypoints
    np.testing.assert_allclose(w[0], start)
    np.testing.assert_allclose(w[-1], goal)
    assert len(w) >= 3  # the wall is in the way
    from ppbook.geometry import heading_changes, polyline_lengths

    assert (heading_changes(w) > 1e-9).all()  # a waypoint only where the heading changes
    assert result.length == pytest.approx(polyline_lengths(w)[-1])
    gx, gy = gm.world_to_grid(w[:, 0], w[:, 1])
    blocked = gm.occupancy >= 100
    # back on the lattice (the rotation round trip leaves ~1e-15 noise on corners along walls)
    assert path_is_free(blocked, np.round(np.column_stack([gx, gy]), 9))
    assert isinstance(result.grid_path, GridPlan)


def test_plan_on_costmap_blocks_inscribed_and_unknown():
    occ = np.zeros((30, 30), np.int8)
    cost = np.zeros((30, 30), np.uint8)
    cost[:, 14] = 253  # inscribed band: blocked at the default blocked_cost
    cost[:5, 14] = 200
    costmap = pp.Costmap(cost, pp.GridMap(occ, 0.1), 0.1, 0.15)
    result = plan(costmap, (0.5, 2.5), (2.5, 2.5))
    gx, gy = np.array(result.waypoints).T / 0.1
    assert path_is_free(cost >= 253, np.column_stack([gx, gy]))
    assert np.min(gy) <= 5 + 1e-9  # had to go through the gap
    straight = plan(costmap, (0.5, 2.5), (2.5, 2.5), blocked_cost=254)
    assert len(straight.waypoints) == 2
    cost[:5, 14] = 255
    unknown = pp.Costmap(cost, pp.GridMap(occ, 0.1), 0.1, 0.15)
    with pytest.raises(NoPathError):
        plan(unknown, (0.5, 2.5), (2.5, 2.5))
    assert plan(unknown, (0.5, 2.5), (2.5, 2.5), unknown_is_blocked=False).length > 0


def test_plan_bad_points_name_the_point_and_extent():
    gm = _world()
    with pytest.raises(PlanningError, match=r"goal \(9\.000, 9\.000\) m is outside the map.*x -1\.000\.\.2\.000"):
        plan(gm, (0.0, 3.0), (9.0, 9.0))
    wall = gm.cell_to_world(20, 26)
    with pytest.raises(PlanningError, match="start .* lies in a blocked cell"):
        plan(gm, wall, (0.0, 3.0))
    with pytest.raises(PlanningError, match="GridMap or a Costmap"):
        plan(np.zeros((3, 3)), (0, 0), (1, 1))
    with pytest.raises(PlanningError, match="unknown algorithm"):
        plan(gm, (0.0, 3.0), (0.2, 3.0), "rrt")


def test_compare_planners_table():
    gm = _world()
    table = compare_planners(gm, gm.grid_to_world(10, 20), gm.grid_to_world(50, 21), repeats=1)
    assert list(table.columns) == ["algorithm", "length_m", "waypoints", "expansions", "los_checks", "time_ms"]
    row = table.set_index("algorithm")
    assert row.loc["lazy_theta_star", "length_m"] <= row.loc["astar", "length_m"]
    assert row.loc["lazy_theta_star", "los_checks"] < row.loc["theta_star", "los_checks"]
    assert (table["time_ms"] > 0).all()


def test_default_map_plan_across_the_map():
    """Corner to corner of the built-in map: a valid path, not shorter than the straight line and
    with a waypoint only where the heading changes (timing is the benchmark's job)."""
    from ppbook.geometry import heading_changes

    gm = pp.load_map("default")
    free = np.argwhere(gm.occupancy == 0)
    start, goal = gm.cell_to_world(*free[0]), gm.cell_to_world(*free[-1])
    result = plan(gm, start, goal)
    assert result.length >= np.hypot(*(np.subtract(goal, start))) - 1e-9
    gx, gy = gm.world_to_grid(*result.waypoints.T)
    assert path_is_free(gm.occupancy >= 100, np.round(np.column_stack([gx, gy]), 9))
    assert (heading_changes(result.waypoints) > 1e-9).all()


# --------------------------------------------------------------------------------------------
# figures and widget


def test_plots_and_widget():
    from ppbook.plots import paths

    grid = random_grid((15, 15), 0.2, seed=4)
    grid[0, 0] = grid[-1, -1] = False
    plans = [plan_grid(grid, (0, 0), (15, 15), a, trace=True) for a in ALGORITHMS]
    line = plans[0].plot(blocked=grid)[0]
    assert np.allclose(line.get_xydata(), plans[0].path)
    lines = paths.compare_grid_plans(plans, grid)
    drawn = [a for a in lines if len(a.get_xydata()) > 1]
    assert len(drawn) == len(plans)
    same = np.allclose(plans[1].path, plans[2].path) if plans[1].path.shape == plans[2].path.shape else False
    assert ("same path as" in drawn[2].get_label()) == same       # an identical path is named
    trace = paths.plot_expansion_trace(plans[2], grid, upto=10)
    assert len(trace[-1].get_offsets()) == 10                      # the first 10 expansions
    with pytest.raises(ParameterError, match="trace=True"):
        paths.plot_expansion_trace(plan_grid(grid, (0, 0), (15, 15)), grid)
    gm = _world()
    world = plan(gm, gm.grid_to_world(10, 20), gm.grid_to_world(50, 21))
    artists = world.plot()
    assert np.allclose(artists[0].get_xydata(), world.waypoints)     # the path is drawn as planned
    assert artists[0].get_color() not in ("red", "tab:red", "#d62728")  # not in the costmap's red
    assert len(artists[0].axes.get_images()) == 1                    # over its map
    from ppbook.widgets.planning import planner_explorer

    box = planner_explorer(gm, gm.grid_to_world(10, 20), gm.grid_to_world(50, 21))
    box.controls["algorithm"].value = "astar"
    box.controls["start_x"].value = gm.cell_to_world(20, 26)[0]  # into the wall: message, no crash
    box.refresh()
    assert box.last_error is None and not box.figures.children  # a message instead of a figure


def _corner_to_corner_optima(seeds=range(40)):
    """(seed, grid, optimal length) of 25 x 25 random grids (30% cells) from corner (0, 0) to (25, 25)
    that have a path."""
    for seed in seeds:
        grid = random_grid((25, 25), 0.3, seed=seed)
        grid[0, 0] = grid[-1, -1] = False
        try:
            yield seed, grid, visibility_graph_path(grid, (0, 0), (25, 25)).length
        except NoPathError:
            continue


def test_lazy_theta_star_near_optimal_on_random_grids():
    """Catches a SetVertex that does not keep the running best (the seed's planner's defect):
    with it, the mean ratio here rises from about 1.0035 to about 1.008 and A* wins on some grids."""
    ratios = []
    for seed, grid, optimum in _corner_to_corner_optima():
        lazy = plan_grid(grid, (0, 0), (25, 25)).length
        assert lazy <= plan_grid(grid, (0, 0), (25, 25), "astar").length + 1e-9, seed
        ratios.append(lazy / optimum)
    assert len(ratios) >= 20
    assert np.mean(ratios) < 1.005


def test_compare_planners_rejects_unknown_keywords():
    gm = _world()
    with pytest.raises(ParameterError, match="cost_weigth.*did you mean 'cost_weight'"):
        compare_planners(gm, gm.grid_to_world(10, 20), gm.grid_to_world(50, 21), cost_weigth=1.0)
    with pytest.raises(ParameterError, match="did you mean 'blocked_cost'"):
        compare_planners(gm, gm.grid_to_world(10, 20), gm.grid_to_world(50, 21), blocked_cots=250)


def test_compile_note_once_and_only_for_a_cold_cache(monkeypatch, capsys):
    from ppbook import _search, kernels

    class Index:
        def __init__(self, entries):
            self._cache_file = self
            self.entries = entries

        def _load_index(self):
            return self.entries

    class Kernel:
        def __init__(self, signatures, entries):
            self.signatures, self._cache = signatures, Index(entries)

    monkeypatch.setattr(kernels, "_noted", False)
    warm, loaded, cold = Kernel([], {"sig": "file"}), Kernel(["sig"], {}), Kernel([], {})
    assert not kernels.cache_is_cold(warm) and not kernels.cache_is_cold(loaded) and kernels.cache_is_cold(cold)
    assert not kernels.cache_is_cold(object())  # no numba internals to read: no note
    assert not kernels.note_if_compiling(warm, loaded)
    assert capsys.readouterr().err == ""
    assert kernels.note_if_compiling(warm, cold)
    assert not kernels.note_if_compiling(cold)  # once per process
    assert capsys.readouterr().err.strip() == kernels.COMPILING_NOTE
    # the search kernels are cached (compiled in this process by now, or on disk)
    plan_grid(np.zeros((2, 2), bool), (0, 0), (2, 2))
    assert not kernels.cache_is_cold(_search.search)


# --------------------------------------------------------------------------------------------
# taut paths


def test_taut_wraps_the_corners_the_search_bent_beside():
    """A wall with one gap (a single homotopy class): the searches bend at lattice points off the
    gap's corners; pulled taut, every path is the visibility-graph optimum, bending only there."""
    grid = np.zeros((10, 12), bool)
    grid[:, 5:7] = True
    grid[3:5, 5:7] = False  # the gap: cells y 3..4, corners (5, 3), (7, 3), (5, 5), (7, 5)
    for start, goal in [((0, 9), (12, 0)), ((0, 0), (12, 10)), ((1, 4), (11, 4)), ((2, 9), (9, 9))]:
        optimum = visibility_graph_path(grid, start, goal)
        for algorithm in ALGORITHMS:
            tight = plan_grid(grid, start, goal, algorithm, taut=True)
            assert tight.length == pytest.approx(optimum.length, abs=1e-9), (algorithm, start, goal)
            assert {tuple(v) for v in tight.path[1:-1]} <= {(5, 3), (7, 3), (5, 5), (7, 5)}


def test_taut_reaches_the_optimum_on_random_grids():
    ratios = []
    for _, grid, optimum in _corner_to_corner_optima():
        ratios.append([plan_grid(grid, (0, 0), (25, 25), taut=taut).length / optimum for taut in (False, True)])
    loose, tight = np.array(ratios).T
    assert len(ratios) >= 20
    assert (tight <= loose + 1e-12).all()
    assert np.mean(tight) - 1 < 0.5 * (np.mean(loose) - 1)  # at least half the excess length gone
    assert np.mean(tight - 1 < 1e-12) > 0.6 > np.mean(loose - 1 < 1e-12)  # most reach the optimum


def test_taut_with_cost_weight_is_refused():
    grid = np.zeros((4, 4), bool)
    with pytest.raises(ParameterError, match="taut=True.*cost_weight"):
        plan_grid(grid, (0, 0), (4, 4), cell_cost=np.zeros((4, 4)), cost_weight=1.0, taut=True)


def test_taut_world_plan_is_never_longer_and_keeps_the_ends():
    gm = _world()
    start, goal = gm.grid_to_world(10, 20), gm.grid_to_world(50, 21)
    loose, tight = plan(gm, start, goal), plan(gm, start, goal, taut=True)
    assert tight.length <= loose.length + 1e-9
    np.testing.assert_allclose(tight.waypoints[[0, -1]], loose.waypoints[[0, -1]])
    lattice = pp.planning.centre_lattice(pp.planning.blocked_cells(gm)[0])
    assert path_is_free(lattice, tight.grid_path.path)
