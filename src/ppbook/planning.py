"""Grid path planners: A*, Theta* and Lazy Theta* on one search core (the seed's section 3).

The seed plans with Lazy Theta* from robotics-upo/Heuristic_path_planners on a costmap_2d
costmap and keeps a waypoint only where the heading changes. ppbook does the same on the
**corner lattice** used by the any-angle literature (Daniel et al., JAIR 2010; Nash, Koenig and
Tovey, AAAI 2010) and by the MovingAI any-angle benchmarks:

* a vertex (x, y) is a cell corner, x along columns (0..cols), y along rows (0..rows);
* cell (x, y) is the closed square [x, x+1] x [y, y+1], blocked when ``blocked[y, x]``;
  everything outside the grid counts as blocked;
* a segment is valid when it crosses the interior of no blocked cell and does not run along an
  edge shared by two blocked cells. A segment passing exactly through a corner where two blocked
  cells touch diagonally crosses no interior, so by default it is **allowed**
  (``double_corners="pass"``). Polyanya and Anya, whose optimal lengths the MovingAI any-angle
  benchmark lists, do not squeeze through such corners; ``double_corners="block"`` forbids
  passing through them (a path may still start or end there);
* lattice moves: 8 neighbours; a diagonal move is valid iff the cell it crosses is free, an axis
  move iff the two cells beside it are not both blocked.

:func:`plan_grid` searches a boolean grid; :func:`plan` plans between world points on a
:class:`~ppbook.maps.GridMap` or :class:`~ppbook.costmap.Costmap`. The search itself is one
numba kernel (``ppbook._search``), compiled on first use and cached on disk.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .costmap import (LETHAL_THRESHOLD, SEED_COST_SCALING_FACTOR, SEED_FOOTPRINT_HALF_SIDE,
                      SEED_FOOTPRINT_PADDING, SEED_INFLATION_RADIUS)
from .departures import departure
from .errors import NoPathError, ParameterError, PlanningError, require
from .geometry import polyline_length

ALGORITHMS = ("astar", "theta_star", "lazy_theta_star")

# cell cost normalisation: costmap_2d costs 0..252 are traversable, 252 -> 1.0
_MAX_TRAVERSABLE_COST = 252.0


@dataclass(frozen=True, eq=False)
class GridPlan:
    """A path on the corner lattice, returned by :func:`plan_grid`.

    Attributes
    ----------
    path : np.ndarray (K, 2) float
        Lattice vertices (x, y) [cells] from start to goal (K = 1 when start == goal).
    length : float
        Euclidean length of the path [cells].
    expansions : int
        Vertices expanded (closed), the goal included.
    los_checks : int
        Line-of-sight checks made (0 for A*).
    algorithm : str
        "astar", "theta_star", "lazy_theta_star" (or "visibility_graph").
    cost : float
        The searched cost: equal to ``length`` when ``cost_weight == 0``.
    expansion_order, expansion_parents : np.ndarray (E, 2) int or None
        With ``trace=True``: the vertices in the order the kernel expanded them, and the parent
        each had when it was expanded.
    """

    path: np.ndarray
    length: float
    expansions: int
    los_checks: int
    algorithm: str
    cost: float = float("nan")
    expansion_order: np.ndarray | None = field(default=None, repr=False)
    expansion_parents: np.ndarray | None = field(default=None, repr=False)

    def plot(self, ax=None, blocked=None, **kwargs):
        """Draw the path (over ``blocked`` when given); see :func:`ppbook.plots.paths.plot_grid_plan`."""
        from .plots.paths import plot_grid_plan

        return plot_grid_plan(self, ax=ax, blocked=blocked, **kwargs)


@dataclass(frozen=True, eq=False)
class Plan:
    """A planned path in world coordinates, returned by :func:`plan` (the seed's global waypoints).

    Attributes
    ----------
    waypoints : np.ndarray (N, 2)
        World points [m]: the requested start first, the requested goal last, and in between a
        waypoint only where the heading changes (the seed's ``/waypoints_planner_global``).
    length : float
        Length of the waypoint polyline [m].
    expansions, los_checks : int
        Search effort.
    algorithm : str
        The search used.
    grid_path : GridPlan
        The lattice path the waypoints come from, on :func:`centre_lattice` (vertex (x, y) is the
        centre of cell (x, y)).
    source : GridMap or Costmap
        The map planned on (for plotting).
    cost_weight : float
        The cell-cost weight used.
    """

    waypoints: np.ndarray
    length: float
    expansions: int
    los_checks: int
    algorithm: str
    grid_path: GridPlan = field(repr=False)
    source: object = field(default=None, repr=False)
    cost_weight: float = 0.0

    def plot(self, ax=None, **kwargs):
        """Draw the map or costmap and the red global waypoints, as the seed's RViz figure 3.4."""
        from .plots.paths import plot_plan

        return plot_plan(self, ax=ax, **kwargs)


# --------------------------------------------------------------------------------------------
# input checks


def _as_blocked(blocked) -> np.ndarray:
    arr = np.asarray(blocked)
    require(arr.ndim == 2 and arr.size > 0,
            f"blocked must be a non-empty 2-D array [rows, cols], got shape {arr.shape}", PlanningError)
    if arr.dtype != bool:
        require(np.issubdtype(arr.dtype, np.number) and np.isin(arr, (0, 1)).all(),
                "blocked must be a boolean array (True = blocked cell); convert with `grid > 0`",
                PlanningError)
    return arr.astype(bool)


def _check_algorithm(algorithm) -> str:
    require(isinstance(algorithm, str) and algorithm in ALGORITHMS,
            f"unknown algorithm {algorithm!r}; choose one of {', '.join(ALGORITHMS)}", PlanningError)
    return algorithm


def _check_weight(cost_weight) -> float:
    w = float(cost_weight)
    require(np.isfinite(w) and w >= 0, f"cost_weight must be a finite number >= 0, got {cost_weight!r}",
            ParameterError)
    return w


def _check_vertex(point, blocked: np.ndarray, name: str) -> tuple[int, int]:
    rows, cols = blocked.shape
    p = np.asarray(point, dtype=float)
    require(p.shape == (2,) and np.isfinite(p).all(),
            f"{name} must be a corner (x, y) with two finite numbers, got {point!r}", PlanningError)
    require(np.all(p == np.round(p)),
            f"{name} {tuple(p)} is not a lattice corner: x and y must be integers", PlanningError)
    x, y = int(p[0]), int(p[1])
    require(0 <= x <= cols and 0 <= y <= rows,
            f"{name} {(x, y)} is outside the corner lattice x in 0..{cols}, y in 0..{rows}", PlanningError)
    around = blocked[max(y - 1, 0):y + 1, max(x - 1, 0):x + 1]
    require(not around.all(),
            f"{name} {(x, y)} has no free cell around it (every adjacent cell is blocked); "
            "move it next to free space", PlanningError)
    return x, y


DOUBLE_CORNERS = ("pass", "block")


def _pinch(grid: np.ndarray, double_corners) -> np.ndarray:
    """uint8 (rows + 1, cols + 1): the corners a path may not pass through, [y, x]."""
    require(double_corners in DOUBLE_CORNERS,
            f"double_corners must be 'pass' or 'block', got {double_corners!r}", PlanningError)
    rows, cols = grid.shape
    if double_corners == "pass":
        return np.zeros((rows + 1, cols + 1), np.uint8)
    pad = _padded(grid, True, bool)
    sw, se, nw, ne = pad[:-1, :-1], pad[:-1, 1:], pad[1:, :-1], pad[1:, 1:]
    return ((sw & ne & ~se & ~nw) | (se & nw & ~sw & ~ne)).astype(np.uint8)


def _padded(array: np.ndarray, fill, dtype) -> np.ndarray:
    rows, cols = array.shape
    out = np.full((rows + 2, cols + 2), fill, dtype=dtype)
    out[1:-1, 1:-1] = array
    return out


class _GridArrays:
    """What the kernel derives from one grid, each made on first use and then kept: the padded
    cells, the pinch map of each ``double_corners``, the quadrant clearance and the centred one."""

    def __init__(self, grid: np.ndarray):
        self.grid = grid.copy()  # the key: a copy, so that changing the caller's array is seen
        self.pad = _padded(grid, 1, np.uint8)
        self._pinch = {}
        self._clearance = self._centred = None

    def pinch(self, double_corners) -> np.ndarray:
        if double_corners not in DOUBLE_CORNERS:
            return _pinch(self.grid, double_corners)  # raises the error that names the choices
        if double_corners not in self._pinch:
            self._pinch[double_corners] = _pinch(self.grid, double_corners)
        return self._pinch[double_corners]

    def clearance(self) -> np.ndarray:
        from . import _search

        if self._clearance is None:
            self._clearance = _search.clearance(self.pad)
        return self._clearance

    def centred_clearance(self) -> np.ndarray:
        """The half-side of the largest free square centred on each vertex (the taut pass's)."""
        if self._centred is None:
            self._centred = self.clearance().min(axis=0)
        return self._centred


_last_grid: _GridArrays | None = None


def _grid_arrays(grid: np.ndarray) -> _GridArrays:
    """The derived arrays of ``grid``, reused while the grids planned on stay equal (replanning on
    one map prepares it once; comparing it with the last one costs a few µs per 100k cells)."""
    global _last_grid
    last = _last_grid
    if last is None or last.grid.shape != grid.shape or not np.array_equal(last.grid, grid):
        last = _last_grid = _GridArrays(grid)
    return last


# --------------------------------------------------------------------------------------------
# the search


def plan_grid(blocked, start, goal, algorithm="lazy_theta_star", *, trace=False,
              cell_cost=None, cost_weight=0.0, double_corners="pass", taut=False) -> GridPlan:
    """Plan on a boolean grid's corner lattice with A*, Theta* or Lazy Theta*.

    Replaces the seed's planner core (Heuristic_path_planners ``LazyThetaStar::findPath``).
    All three algorithms are one kernel with an indexed 4-ary heap (decrease-key, each vertex
    queued once); ties between equal f go to the larger g. Lazy Theta* checks line of sight
    once per expanded vertex and does SetVertex as Nash et al. (2010); a vertex whose key turns
    out optimistic is re-queued with its true key instead of being expanded on a stale one. The
    line-of-sight walk visits every cell a segment crosses, except that it jumps across squares
    known to be free (the largest free square in each quadrant of each corner, computed once per
    grid and kept while the next plan is on an equal grid), so a long check in open space, or
    leaving an obstacle's corner into it, costs a few steps.

    Parameters
    ----------
    blocked : array_like of bool, shape (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).
    start, goal : (x, y) integers
        Lattice corners, 0 <= x <= cols, 0 <= y <= rows, each touching a free cell.
    algorithm : {"astar", "theta_star", "lazy_theta_star"}
        8-neighbour A* (octile heuristic) or an any-angle search (Euclidean heuristic).
    trace : bool
        Also record the expansion order and each expanded vertex's parent at that moment.
    cell_cost : array_like of float in [0, 1], shape (rows, cols), optional
        Normalised cell costs, used when ``cost_weight > 0``.
    cost_weight : float
        A segment costs its length times (1 + cost_weight * mean cell cost along it); 0 (the
        default) is the plain shortest-path search.
    double_corners : {"pass", "block"}
        Whether a path may pass through a corner where two blocked cells touch diagonally
        ("block" is the convention of Polyanya/Anya and the MovingAI any-angle lengths).
    taut : bool
        Pull the found path taut (``cost_weight == 0`` only): each interior vertex is replaced by
        the shortest way around the blocked cells inside the triangle it forms with its
        neighbours, until none changes. Exact, never longer, still valid; the path then bends
        only where it wraps a blocked corner (the shortest path of its homotopy class). On the
        MovingAI maps it brings Lazy Theta*'s mean length/optimum from 1.0004-1.0037 to at most
        1.001 for about 0.2-3% of the search's time (``benchmarks/bench_planning.py``).
        ``expansions``, ``los_checks`` and the trace stay those of the search.

    Returns
    -------
    GridPlan

    Raises
    ------
    NoPathError
        When the goal is not reachable from the start.
    PlanningError
        For an unknown algorithm, or a start or goal off the lattice or enclosed by blocked cells.
    ParameterError
        For ``taut=True`` with ``cost_weight > 0`` (the searched cost is then not the length).

    Examples
    --------
    >>> import numpy as np
    >>> blocked = np.zeros((3, 3), bool); blocked[1, 1] = True
    >>> p = plan_grid(blocked, (0, 0), (3, 3))
    >>> p.path.tolist(), round(p.length, 4)
    ([[0.0, 0.0], [2.0, 1.0], [3.0, 3.0]], 4.4721)
    """
    from . import _search
    from .kernels import note_if_compiling

    grid = _as_blocked(blocked)
    algorithm = _check_algorithm(algorithm)
    weight = _check_weight(cost_weight)
    sx, sy = _check_vertex(start, grid, "start")
    gx, gy = _check_vertex(goal, grid, "goal")
    if weight > 0:
        require(cell_cost is not None, "cost_weight > 0 needs cell_cost (normalised costs in [0, 1])",
                ParameterError)
        cc = np.asarray(cell_cost, dtype=float)
        require(cc.shape == grid.shape and np.isfinite(cc).all(),
                f"cell_cost must be finite with the grid's shape {grid.shape}, got {cc.shape}",
                ParameterError)
        cost = _padded(np.clip(cc, 0.0, 1.0), 1.0, np.float64)
    else:
        cost = np.zeros((1, 1))
    require(not (taut and weight > 0), "taut=True pulls the path to its shortest length; with cost_weight > 0 "
            "the search minimises another cost, so use one or the other", ParameterError)
    arrays = _grid_arrays(grid)
    pinch = arrays.pinch(double_corners)
    pad = arrays.pad
    # the line-of-sight walk jumps across free squares (A* walks only to weigh cells, never jumps)
    clear = arrays.clearance() if algorithm != "astar" else np.zeros((4, 1, 1), np.uint8)
    note_if_compiling(_search.search, _search.clearance, *((_search.taut_path,) if taut else ()))
    found, vertices, path_cost, expansions, los_checks, order, order_parent = _search.search(
        pad, pinch, clear, cost, weight, sx, sy, gx, gy, _search.MODES[algorithm], bool(trace))
    if not found:
        raise NoPathError(
            f"no path from start {(sx, sy)} to goal {(gx, gy)}: they lie in regions of free space "
            f"that blocked cells separate ({algorithm} expanded {expansions} vertices)")
    width = grid.shape[1] + 1
    xs, ys = vertices % width, vertices // width
    if taut:
        xs, ys = _search.taut_path(pad, arrays.centred_clearance(), xs, ys)
    path = np.column_stack([xs, ys]).astype(float)
    length = polyline_length(path)
    traced = {}
    if trace:
        traced = dict(expansion_order=np.column_stack([order % width, order // width]),
                      expansion_parents=np.column_stack([order_parent % width, order_parent // width]))
    return GridPlan(path=path, length=length, expansions=int(expansions), los_checks=int(los_checks),
                    algorithm=algorithm, cost=length if taut else float(path_cost), **traced)


# --------------------------------------------------------------------------------------------
# an independent exact validity check


def segments_are_free(blocked, p, q, *, double_corners="pass") -> np.ndarray:
    """Exact validity of many segments p[i] -> q[i] (any real endpoints, grid units).

    Independent of the search kernel: each segment is cut where it crosses the grid lines
    x = 0..cols and y = 0..rows; each piece is checked at its midpoint (the open cell it lies in
    must be free; a piece along a grid line needs one of the two cells beside it free).
    Outside the grid counts as blocked. Pieces shorter than 1e-9 cells are ignored, so a
    segment through a lattice corner is judged on the cells it really crosses. With
    ``double_corners="block"``, a segment that passes through (not ends at) a corner where two
    blocked cells touch diagonally is not free.

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
    p, q : array_like (N, 2) or (2,)
    double_corners : {"pass", "block"}
        See :func:`plan_grid`.

    Returns
    -------
    np.ndarray of bool (N,)
    """
    grid = _as_blocked(blocked)
    rows, cols = grid.shape
    p = np.atleast_2d(np.asarray(p, dtype=float))
    q = np.atleast_2d(np.asarray(q, dtype=float))
    require(p.shape == q.shape and p.shape[1] == 2,
            f"p and q must both be (N, 2) arrays of points, got {p.shape} and {q.shape}", PlanningError)
    pad = _padded(grid, True, bool)
    d = q - p
    seg_len = np.hypot(d[:, 0], d[:, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        tx = (np.arange(cols + 1)[None, :] - p[:, :1]) / d[:, :1]
        ty = (np.arange(rows + 1)[None, :] - p[:, 1:]) / d[:, 1:]
    crossings = np.concatenate([tx, ty], axis=1)
    crossings = np.where((crossings > 0) & (crossings < 1), crossings, 1.0)
    t = np.sort(np.concatenate([np.zeros((len(p), 1)), crossings, np.ones((len(p), 1))], axis=1), axis=1)
    t0, t1 = t[:, :-1], t[:, 1:]
    real = (t1 - t0) * seg_len[:, None] > 1e-9
    tm = 0.5 * (t0 + t1)
    mx = p[:, :1] + tm * d[:, :1]
    my = p[:, 1:] + tm * d[:, 1:]
    cx = np.clip(np.floor(mx), -1, cols).astype(int) + 1  # padded indices
    cy = np.clip(np.floor(my), -1, rows).astype(int) + 1
    bad = pad[cy, cx]
    on_column_line = (d[:, 0] == 0) & (p[:, 0] == np.round(p[:, 0]))
    on_row_line = (d[:, 1] == 0) & (p[:, 1] == np.round(p[:, 1]))
    if on_column_line.any():
        i = on_column_line
        line = np.clip(np.round(mx[i]), 0, cols).astype(int)  # cells line-1 and line beside it
        bad[i] = pad[cy[i], line] & pad[cy[i], line + 1]
    if on_row_line.any():
        i = on_row_line
        line = np.clip(np.round(my[i]), 0, rows).astype(int)
        bad[i] = pad[line, cx[i]] & pad[line + 1, cx[i]]
    free = ~(bad & real).any(axis=1)
    pinch = _pinch(grid, double_corners)
    if pinch.any():
        inner = (crossings < 1) & (crossings * seg_len[:, None] > 1e-9) & \
                ((1 - crossings) * seg_len[:, None] > 1e-9)
        vx = p[:, :1] + crossings * d[:, :1]
        vy = p[:, 1:] + crossings * d[:, 1:]
        rx, ry = np.round(vx), np.round(vy)
        at_corner = inner & (np.abs(vx - rx) < 1e-9) & (np.abs(vy - ry) < 1e-9) & \
            (rx >= 0) & (rx <= cols) & (ry >= 0) & (ry <= rows)
        hit = at_corner & pinch[np.clip(ry, 0, rows).astype(int), np.clip(rx, 0, cols).astype(int)].astype(bool)
        free &= ~hit.any(axis=1)
    # a zero-length segment is a point: free when in the grid and not inside a blocked cell
    point = seg_len == 0
    if point.any():
        x, y = p[point, 0], p[point, 1]
        inside = (x >= 0) & (x <= cols) & (y >= 0) & (y <= rows)
        interior = (x != np.round(x)) & (y != np.round(y))
        cell = pad[np.clip(np.floor(y), -1, rows).astype(int) + 1, np.clip(np.floor(x), -1, cols).astype(int) + 1]
        free[point] = inside & ~(interior & cell)
    return free


def segment_is_free(blocked, p, q, *, double_corners="pass") -> bool:
    """True when the segment p -> q (grid units) crosses no blocked cell's interior and runs
    along no edge shared by two blocked cells (outside the grid counts as blocked).

    The exact check the tests hold every planner to, independent of the planner's own line of
    sight; see :func:`segments_are_free`.

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).
    p, q : (x, y)
        Segment ends [cells].
    double_corners : {"pass", "block"}
        Whether a path may pass through a corner where two blocked cells touch diagonally.

    >>> import numpy as np
    >>> blocked = np.array([[False, True], [True, False]])   # a double corner at (1, 1)
    >>> segment_is_free(blocked, (0, 2), (2, 0)), segment_is_free(blocked, (0, 0), (2, 1))
    (False, False)
    >>> segment_is_free(blocked, (0, 0), (2, 2))             # through the touching corner
    True
    >>> segment_is_free(blocked, (0, 0), (2, 2), double_corners="block")
    False
    """
    return bool(segments_are_free(blocked, p, q, double_corners=double_corners)[0])


def path_is_free(blocked, path, *, double_corners="pass") -> bool:
    """True when every segment of a polyline (K, 2) [cells] passes :func:`segment_is_free`
    (with ``double_corners="block"``, interior vertices at double corners fail too).

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).
    path : array_like (K, 2)
        Polyline [cells].
    double_corners : {"pass", "block"}
        Whether a path may pass through a corner where two blocked cells touch diagonally.
    """
    pts = np.asarray(path, dtype=float)
    if len(pts) < 2:
        return bool(segments_are_free(blocked, pts[:1], pts[:1])[0])
    if not segments_are_free(blocked, pts[:-1], pts[1:], double_corners=double_corners).all():
        return False
    inner = pts[1:-1]
    on_lattice = (inner == np.round(inner)).all(axis=1)
    if not on_lattice.any():
        return True
    pinch = _pinch(_as_blocked(blocked), double_corners)
    v = inner[on_lattice].astype(int)
    return not pinch[v[:, 1], v[:, 0]].any()


def _lattice_segments_free(grid, p, q, double_corners) -> np.ndarray:
    """:func:`segments_are_free` for segments between lattice corners, by the compiled walk of
    the search kernel (the tests check the two agree); p, q (N, 2) integer-valued."""
    from . import _search
    from .kernels import note_if_compiling

    note_if_compiling(_search.segments_visible, _search.clearance)
    arrays = _grid_arrays(grid)
    p, q = np.asarray(p, np.int64), np.asarray(q, np.int64)
    return _search.segments_visible(arrays.pad, arrays.pinch(double_corners), arrays.clearance(),
                                    p[:, 0], p[:, 1], q[:, 0], q[:, 1])


# --------------------------------------------------------------------------------------------
# exact optimum on small grids


def visibility_graph_path(blocked, start, goal, *, double_corners="pass") -> GridPlan:
    """The exact shortest any-angle path, from a visibility graph (for small grids).

    Vertices: start, goal and the obstacle corners a shortest path can bend at (lattice points
    with exactly one blocked cell among their four, or, with ``double_corners="pass"``, two
    blocked cells touching diagonally);
    edges: the pairs joined by a valid segment (the compiled line-of-sight walk, which the tests
    hold to :func:`segments_are_free`), weighted by length; Dijkstra with ``scipy.sparse.csgraph``.
    The cost is O(n^2) segment checks for n corners.

    Returns a :class:`GridPlan` with ``algorithm="visibility_graph"``, ``expansions`` = graph
    vertices and ``los_checks`` = segments checked.

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).
    start, goal : (x, y) integers
        Lattice corners.
    double_corners : {"pass", "block"}
        Whether a path may pass through a corner where two blocked cells touch diagonally.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    grid = _as_blocked(blocked)
    s = _check_vertex(start, grid, "start")
    g = _check_vertex(goal, grid, "goal")
    pad = _padded(grid, True, bool)
    # four cells around every lattice vertex (x, y): cells (x-1..x, y-1..y) = pad[y..y+1, x..x+1]
    sw, se, nw, ne = pad[:-1, :-1], pad[:-1, 1:], pad[1:, :-1], pad[1:, 1:]
    count = sw.astype(int) + se + nw + ne
    corner = (count == 1) | ((count == 2) & (sw == ne) & (double_corners == "pass"))
    ys, xs = np.nonzero(corner)
    nodes = np.unique(np.vstack([[s, g], np.column_stack([xs, ys])]).astype(float), axis=0)
    i_start = int(np.flatnonzero((nodes == s).all(axis=1))[0])
    i_goal = int(np.flatnonzero((nodes == g).all(axis=1))[0])
    n = len(nodes)
    a, b = np.triu_indices(n, k=1)
    free = _lattice_segments_free(grid, nodes[a], nodes[b], double_corners)
    a, b = a[free], b[free]
    w = np.hypot(*(nodes[a] - nodes[b]).T)
    graph = coo_matrix((w, (a, b)), shape=(n, n)).tocsr()
    dist, pred = dijkstra(graph, directed=False, indices=i_start, return_predecessors=True)
    if not np.isfinite(dist[i_goal]):
        raise NoPathError(f"no path from start {s} to goal {g}: blocked cells separate them")
    chain = [i_goal]
    while chain[-1] != i_start:
        chain.append(int(pred[chain[-1]]))
    path = nodes[chain[::-1]] if s != g else nodes[[i_start]]
    return GridPlan(path=path, length=polyline_length(path), expansions=n, los_checks=len(free),
                    algorithm="visibility_graph", cost=float(dist[i_goal]))


# --------------------------------------------------------------------------------------------
# random grids and the path-length study


def random_grid(shape, blocked_fraction, *, seed, kind="cells") -> np.ndarray:
    """A random boolean grid (True = blocked) for studies and benchmarks.

    Parameters
    ----------
    shape : (rows, cols)
    blocked_fraction : float in [0, 1)
        Target fraction of blocked cells.
    seed : int
        Seed of ``numpy.random.default_rng``.
    kind : {"cells", "rectangles"}
        Independently blocked cells (as the Lazy Theta* paper's random grids), or axis-aligned
        rectangles of 1..max(2, min(shape) // 10) cells a side added until the fraction is reached.

    >>> random_grid((4, 5), 0.25, seed=1).shape
    (4, 5)
    """
    rows, cols = (int(v) for v in shape)
    require(rows > 0 and cols > 0, f"shape must be two positive integers, got {shape!r}", ParameterError)
    frac = float(blocked_fraction)
    require(0 <= frac < 1, f"blocked_fraction must be in [0, 1), got {blocked_fraction!r}", ParameterError)
    rng = np.random.default_rng(seed)
    if kind == "cells":
        return rng.random((rows, cols)) < frac
    require(kind == "rectangles", f"unknown kind {kind!r}; choose 'cells' or 'rectangles'", ParameterError)
    grid = np.zeros((rows, cols), bool)
    side = max(2, min(rows, cols) // 10)
    target = frac * rows * cols
    while grid.sum() < target:
        h, w = rng.integers(1, side + 1, size=2)
        y, x = rng.integers(0, rows - h + 1), rng.integers(0, cols - w + 1)
        grid[y:y + h, x:x + w] = True
    return grid


def blocked_cells(costmap_or_gridmap, *, blocked_cost=253, unknown_is_blocked=True):
    """Blocked-cell mask and normalised cell costs of a Costmap or GridMap (rows, cols).

    A Costmap's cells with cost >= ``blocked_cost`` are blocked, and its unknown cells (255)
    too unless ``unknown_is_blocked=False`` (then they count as free space, cost 0). A GridMap's
    cells are blocked when occupied (occupancy >= 100) or, with ``unknown_is_blocked``, unknown
    (-1); its cell cost is occupancy / 100 (non-zero only in map_server mode "scale").

    Parameters
    ----------
    costmap_or_gridmap : Costmap or GridMap
        The map to plan on.
    blocked_cost : int
        Costmap cells with cost >= this are blocked (253 = inscribed).
    unknown_is_blocked : bool
        Whether unknown cells are blocked.
    """
    from .costmap import NO_INFORMATION, Costmap
    from .maps import GridMap

    if isinstance(costmap_or_gridmap, Costmap):
        cost = np.asarray(costmap_or_gridmap.cost).astype(np.int64)
        unknown = cost == NO_INFORMATION
        blocked = (cost >= int(blocked_cost)) & ~unknown
        blocked |= unknown & bool(unknown_is_blocked)
        normalised = np.where(unknown, 0.0, np.minimum(cost, _MAX_TRAVERSABLE_COST) / _MAX_TRAVERSABLE_COST)
        return blocked, normalised
    require(isinstance(costmap_or_gridmap, GridMap),
            f"plan needs a GridMap or a Costmap, got {type(costmap_or_gridmap).__name__}", PlanningError)
    occ = np.asarray(costmap_or_gridmap.occupancy).astype(np.int64)
    blocked = (occ >= LETHAL_THRESHOLD) | ((occ < 0) & bool(unknown_is_blocked))
    return blocked, np.clip(occ, 0, 100) / 100.0


def _gridmap_of(costmap_or_gridmap):
    return getattr(costmap_or_gridmap, "gridmap", costmap_or_gridmap)


def centre_lattice(blocked) -> np.ndarray:
    """The cell-centre lattice of a grid, as a grid whose corner lattice :func:`plan_grid` searches.

    Corner (x, y) of the returned grid is the centre of cell (x, y) of ``blocked`` (grid units
    (x + 0.5, y + 0.5)); its cell (x, y), the square between the centres of cells x..x+1,
    y..y+1, is blocked when any of those four cells is. A path valid on this lattice never
    comes closer than half a cell to a blocked cell: the region it may not enter around a
    blocked cell is the 2 x 2 block of these squares around the cell's centre, whose interior
    edges are shared by two blocked squares. So the robot's centre never touches a blocked cell,
    not even along an edge or at a corner (Nav2's planners likewise move between cell centres).
    A corridor one free cell wide is closed on this lattice (every square along it has a
    blocked corner).

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).

    >>> import numpy as np
    >>> centre_lattice(np.array([[0, 0, 0], [0, 1, 0], [0, 0, 0]], bool)).astype(int).tolist()
    [[1, 1], [1, 1]]
    """
    b = _as_blocked(blocked)
    require(min(b.shape) >= 2, f"a map needs at least 2 x 2 cells to plan on, got {b.shape}", PlanningError)
    return b[:-1, :-1] | b[:-1, 1:] | b[1:, :-1] | b[1:, 1:]


def _snap(gridmap, blocked, point, name) -> tuple[tuple[int, int], np.ndarray]:
    """The cell containing a world point (its centre is a vertex of :func:`centre_lattice`), and
    the point in grid units; errors say what is wrong."""
    p = np.asarray(point, dtype=float)
    require(p.shape == (2,) and np.isfinite(p).all(),
            f"{name} must be a world point (x, y) [m] with two finite numbers, got {point!r}", PlanningError)
    rows, cols = blocked.shape
    gx, gy = gridmap.world_to_grid(p[0], p[1])
    left, right, bottom, top = gridmap.extent
    tol = 1e-9
    require(-tol <= gx <= cols + tol and -tol <= gy <= rows + tol,
            f"{name} ({p[0]:.3f}, {p[1]:.3f}) m is outside the map, which spans x {left:.3f}..{right:.3f} m, "
            f"y {bottom:.3f}..{top:.3f} m", PlanningError)
    cx, cy = min(max(int(np.floor(gx)), 0), cols - 1), min(max(int(np.floor(gy)), 0), rows - 1)
    require(not blocked[cy, cx],
            f"{name} ({p[0]:.3f}, {p[1]:.3f}) m lies in a blocked cell (row {cy}, col {cx}) of the map "
            f"(x {left:.3f}..{right:.3f} m, y {bottom:.3f}..{top:.3f} m); move it into free space "
            "or lower the inflation", PlanningError)
    return (cx, cy), np.array([gx, gy], float)


def simplify_polyline(points, tol=1e-9) -> np.ndarray:
    """Drop repeated points and interior vertices where the heading does not change [rad] > tol.

    Parameters
    ----------
    points : array_like (N, 2)
        Polyline vertices.
    tol : float
        Smallest heading change kept [rad].
    """
    from .geometry import heading_changes

    pts = np.asarray(points, dtype=float)
    if len(pts) > 1:
        step = np.hypot(*np.diff(pts, axis=0).T)
        pts = pts[np.concatenate([[True], step > 1e-12])]
    if len(pts) <= 2:
        return pts
    keep = np.concatenate([[True], heading_changes(pts) > tol, [True]])
    return pts[keep]


departure(
    "planner_cost_weight",
    what="planner edge cost (cost_weight)",
    seed="§3: Lazy Theta* of robotics-upo/Heuristic_path_planners on the costmap; the report does "
         "not say whether or how the cells' costs weigh in the search",
    ppbook="distance-only Lazy Theta* by default (cost_weight=0: only cost >= 253 blocks); with "
           "cost_weight > 0 an edge costs length x (1 + w x mean normalised cell cost)",
    why="plain Lazy Theta* is distance-only; the cost-aware option shows what the inflated costs "
        "can buy (clearance for length)",
    seed_setting="not determined by the seed; plan(..., cost_weight=w) chooses",
    notebooks=("01",))


def plan(costmap_or_gridmap, start_xy, goal_xy, algorithm="lazy_theta_star", *, cost_weight=0.0,
         blocked_cost=253, unknown_is_blocked=True, double_corners="pass", taut=False) -> Plan:
    """Plan between two world points on a Costmap or GridMap (the seed's section 3 planner).

    The seed's ``planner_ros_node`` with Lazy Theta*: the map's blocked cells (see
    :func:`blocked_cells`) are searched on the **cell-centre** lattice (:func:`centre_lattice`),
    so the robot's centre stays at least half a cell away from every blocked cell (cost >= 253 on
    a costmap: the centre never enters, touches or runs along the inscribed band). Start and goal
    snap to the centre of the free cell that contains them, and the waypoints keep the exact
    requested points at the ends (the centre stays as a waypoint only if the direct segment would
    come within half a cell of a blocked cell; the leg from the point to its cell's centre lies
    inside that free cell). Only vertices where the heading changes are kept, as the seed's
    ``/waypoints_planner_global``, start first (the seed had to reverse its vector).
    :func:`plan_grid` keeps the corner lattice of the any-angle literature, which the MovingAI
    benchmark's optimal lengths use.

    Parameters
    ----------
    costmap_or_gridmap : Costmap or GridMap
    start_xy, goal_xy : (x, y) [m]
        World points (map frame; origin and yaw are handled by the map).
    algorithm : {"astar", "theta_star", "lazy_theta_star"}
    cost_weight : float
        Edge cost = length * (1 + cost_weight * mean normalised cost along it), computed on the
        lattice squares the line-of-sight walk visits, each costing the mean of its four cells
        (costs 0..252 map to 0..1); 0 = shortest path.
    blocked_cost : int
        Costmap cells with cost >= this are blocked (253 = INSCRIBED: the robot's centre must not
        enter the inscribed radius).
    unknown_is_blocked : bool
        Whether unknown cells (255 / -1) are blocked.
    double_corners : {"pass", "block"}
        See :func:`plan_grid`.
    taut : bool
        Pull the lattice path taut (``cost_weight == 0`` only); see :func:`plan_grid`.

    Returns
    -------
    Plan

    Raises
    ------
    PlanningError
        Start or goal outside the map or in a blocked cell (the message gives the point and the
        map's extent); an unknown algorithm.
    NoPathError
        Start and goal are not connected.
    """
    gridmap = _gridmap_of(costmap_or_gridmap)
    blocked, cell_cost = blocked_cells(costmap_or_gridmap, blocked_cost=blocked_cost,
                                       unknown_is_blocked=unknown_is_blocked)
    algorithm = _check_algorithm(algorithm)
    weight = _check_weight(cost_weight)
    s, s_grid = _snap(gridmap, blocked, start_xy, "start")
    g, g_grid = _snap(gridmap, blocked, goal_xy, "goal")
    lattice = centre_lattice(blocked)
    # a lattice square's cost: the mean of its four cells (the cells the robot's centre crosses)
    square_cost = 0.25 * (cell_cost[:-1, :-1] + cell_cost[:-1, 1:] + cell_cost[1:, :-1] + cell_cost[1:, 1:])
    try:
        grid_plan = plan_grid(lattice, s, g, algorithm, cost_weight=weight,
                              cell_cost=square_cost if weight > 0 else None, double_corners=double_corners,
                              taut=taut)
    except PlanningError as exc:
        if isinstance(exc, NoPathError):
            raise
        raise PlanningError(f"{exc}. On the map: the cell of the start or goal has blocked cells on "
                            "every side, so the robot's centre cannot leave it without touching one; "
                            "move the point or lower the inflation") from exc
    # exact requested ends (lattice units = grid units - 0.5); the cell centre the search
    # started from stays a waypoint only when the direct segment would come within half a cell
    # of a blocked cell
    centres = list(grid_plan.path)
    s_lat, g_lat = s_grid - 0.5, g_grid - 0.5
    mode = dict(double_corners=double_corners)
    if segment_is_free(lattice, s_lat, centres[1] if len(centres) > 1 else g_lat, **mode):
        centres = centres[1:]
    if centres and segment_is_free(lattice, centres[-2] if len(centres) > 1 else s_lat, g_lat, **mode):
        centres = centres[:-1]
    grid_points = simplify_polyline(np.vstack([s_grid, *(np.asarray(centres).reshape(-1, 2) + 0.5), g_grid]))
    wx, wy = gridmap.grid_to_world(grid_points[:, 0], grid_points[:, 1])
    waypoints = np.column_stack([wx, wy])
    waypoints[0], waypoints[-1] = np.asarray(start_xy, float), np.asarray(goal_xy, float)
    return Plan(waypoints=waypoints, length=polyline_length(waypoints),
                expansions=grid_plan.expansions, los_checks=grid_plan.los_checks,
                algorithm=algorithm, grid_path=grid_plan, source=costmap_or_gridmap,
                cost_weight=weight)


def compare_planners(costmap_or_gridmap, start_xy, goal_xy, *, algorithms=ALGORITHMS, cost_weight=0.0,
                     repeats=3, **plan_options):
    """A*, Theta* and Lazy Theta* on one world query: a table of path quality and effort.

    Each planner runs once to warm up (numba compile or cache load), then ``repeats`` times;
    the time is the best run [ms].

    Parameters
    ----------
    costmap_or_gridmap : Costmap or GridMap
    start_xy, goal_xy : (x, y) [m]
    algorithms : sequence of str
        Names from :data:`ALGORITHMS`.
    cost_weight : float
        See :func:`plan`.
    repeats : int
        Timed runs per planner (the best counts).
    **plan_options
        ``blocked_cost``, ``unknown_is_blocked``, ``double_corners``, ``taut`` of :func:`plan`; any
        other name raises :class:`~ppbook.errors.ParameterError`.

    Returns
    -------
    pandas.DataFrame
        Columns algorithm, length_m, waypoints, expansions, los_checks, time_ms.
    """
    import time

    import pandas as pd

    from .errors import check_keywords

    check_keywords(plan_options, ("blocked_cost", "unknown_is_blocked", "double_corners", "taut", "algorithms",
                                  "cost_weight", "repeats"), "compare_planners")
    rows = []
    for algorithm in algorithms:
        result = plan(costmap_or_gridmap, start_xy, goal_xy, algorithm, cost_weight=cost_weight,
                      **plan_options)
        best = np.inf
        for _ in range(max(1, int(repeats))):
            t0 = time.perf_counter()
            plan(costmap_or_gridmap, start_xy, goal_xy, algorithm, cost_weight=cost_weight, **plan_options)
            best = min(best, time.perf_counter() - t0)
        rows.append(dict(algorithm=algorithm, length_m=result.length, waypoints=len(result.waypoints),
                         expansions=result.expansions, los_checks=result.los_checks,
                         time_ms=1e3 * best))
    return pd.DataFrame(rows)


def path_clearance(result, costmap):
    """Clearance [m] from the lethal cells, sampled every half cell along a plan's waypoints.

    Parameters
    ----------
    result : Plan
        A world plan.
    costmap : Costmap or GridMap
        The map whose obstacle cells (occupancy >= 100) the distance is measured to
        (:class:`ppbook.costmap.ObstacleDistance`).

    Returns
    -------
    np.ndarray
        Distance [m] of each sample to the nearest obstacle cell's square.
    """
    from .costmap import ObstacleDistance
    from .interpolation import interpolate

    samples = interpolate(result.waypoints, points_per_m=2.0 / costmap.resolution, method="linear")
    return ObstacleDistance(costmap)(samples)


def plan_inflated(gridmap, start_xy, goal_xy, *, inflation_radius=SEED_INFLATION_RADIUS,
                  cost_scaling_factor=SEED_COST_SCALING_FACTOR, cost_weight=5.0, robot_radius=None,
                  footprint=None, footprint_padding=SEED_FOOTPRINT_PADDING,
                  algorithm="lazy_theta_star") -> Plan:
    """Inflate ``gridmap`` with the given settings and plan on it (one call for an explorer).

    Parameters
    ----------
    gridmap : GridMap
    start_xy, goal_xy : (x, y) [m]
    inflation_radius : float
        [m], as :func:`ppbook.inflate`.
    cost_scaling_factor : float
        [1/m], as :func:`ppbook.inflate`.
    cost_weight : float
        As :func:`plan`; 0 ignores the inflated costs (only cost >= 253 blocks).
    robot_radius, footprint, footprint_padding
        The footprint, as :func:`ppbook.inflate` takes it (default: the seed's ±0.5 m square,
        0.05 m padding).
    algorithm : str
        One of :data:`ALGORITHMS`.

    Returns
    -------
    Plan
        Its ``source`` is the inflated Costmap.
    """
    from .costmap import inflate, square_footprint

    if robot_radius is None and footprint is None:
        footprint = square_footprint(SEED_FOOTPRINT_HALF_SIDE)
    costmap = inflate(gridmap, inflation_radius, cost_scaling_factor, robot_radius=robot_radius,
                      footprint=footprint, footprint_padding=footprint_padding)
    return plan(costmap, start_xy, goal_xy, algorithm, cost_weight=cost_weight)
