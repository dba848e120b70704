"""The numba kernel behind :func:`ppbook.planning.plan_grid`: one best-first search for A*, Theta*
and Lazy Theta* on the corner lattice, with the Theta* paper's line-of-sight walk.

Private module: import it only inside functions (it imports numba). Every kernel here is
``@njit(cache=True, error_model="numpy")``, the helpers of the search loop with ``inline="always"``
(inlined where they are called: no call, no reference counting of the arrays they take);
``search.py_func`` runs the same search loop as plain Python (it still calls the compiled helpers),
which the tests use to check the compiled and interpreted runs agree.

Conventions (see :mod:`ppbook.planning`): vertex (x, y) is a cell corner, x = 0..cols, y = 0..rows,
vertex index ``y * (cols + 1) + x``. ``pad`` is the blocked grid padded with one ring of blocked
cells, so cell (x, y) is ``pad[y + 1, x + 1]`` and everything outside the grid is blocked.
``cost`` is padded the same way (normalised cell costs in [0, 1]; outside = 1). ``clear`` is the
vertices' quadrant clearance (:func:`clearance`): the line-of-sight walk jumps across free squares.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

ASTAR, THETA_STAR, LAZY_THETA_STAR = 0, 1, 2
MODES = {"astar": ASTAR, "theta_star": THETA_STAR, "lazy_theta_star": LAZY_THETA_STAR}

SQRT2 = np.sqrt(2.0)
# the 8 lattice moves
MOVE_X = np.array([1, 1, 0, -1, -1, -1, 0, 1], dtype=np.int64)
MOVE_Y = np.array([0, 1, 1, 1, 0, -1, -1, -1], dtype=np.int64)
# the walk jumps only when it saves at least this many steps (a jump costs a division)
MIN_JUMP = 2
MAX_CLEARANCE = 255


@njit(cache=True, error_model="numpy")
def clearance(pad):
    """Quadrant clearance, uint8 (4, rows + 1, cols + 1) indexed [k, y, x]: the side m (at most
    255) of the largest square of free cells with a corner at vertex (x, y) in quadrant k of it
    (k = 1 if towards +x, plus 2 if towards +y: k = 3 is the cells [x, x + m) x [y, y + m)); 0
    when the quadrant's cell at the vertex is blocked or outside the grid. The smallest of the
    four is the half-side of the largest free square centred on the vertex.

    Row by row, away from the quadrant: m = min(1 + m of the diagonal neighbour, the run of
    free cells from the vertex's cell along x, the run along y) (the maximal-square recurrence)."""
    rows = pad.shape[0] - 2
    cols = pad.shape[1] - 2
    width = cols + 1
    out = np.empty((4, rows + 1, width), np.uint8)
    run_x = np.empty(width, np.int32)
    run_y = np.empty(width, np.int32)
    for k in range(4):
        sx = 1 if k & 1 else -1
        sy = 1 if k & 2 else -1
        cx = (sx + 1) // 2  # the quadrant's cell at vertex (x, y) is pad[y + cy, x + cx]
        run_y[:] = 0
        q = out[k]
        for t in range(rows + 1):
            y = rows - t if sy == 1 else t
            cells = pad[y + (sy + 1) // 2]
            run = 0
            if sx == 1:
                for x in range(cols, -1, -1):
                    run = 0 if cells[x + cx] else run + 1
                    run_x[x] = run
            else:
                for x in range(width):
                    run = 0 if cells[x + cx] else run + 1
                    run_x[x] = run
            for x in range(width):
                run_y[x] = 0 if cells[x + cx] else run_y[x] + 1
            if t == 0:  # the row along the grid's edge: its cells in this quadrant are outside
                q[y] = 0
                continue
            row = q[y]
            diagonal = q[y + sy]
            for x in range(width):
                # blocked: run_x = 0; free: the cell is inside the grid, x + sx is a vertex
                d = np.int32(diagonal[x + sx]) + 1 if 0 <= x + sx <= cols else 1
                row[x] = min(d, run_x[x], run_y[x], MAX_CLEARANCE)
    return out


@njit(cache=True, error_model="numpy", inline="always")
def jump_ahead(clearance_here, a, b, f, da, db, sa, sb, a_end):
    """One jump of the line-of-sight walk along its major axis a (minor axis b, error term f,
    steps sa, sb, |deltas| da >= db > 0 or db = 0): from a vertex whose free square in the
    walk's quadrant has side m, m - 1 steps (at most to a_end) stay inside that square.
    Returns (jumped, a, b, f)."""
    jump = np.int64(clearance_here) - 1
    if jump < MIN_JUMP:
        return False, a, b, f
    jump = min(jump, (a_end - a) * sa)
    f += jump * db
    return True, a + sa * jump, b + sb * (f // da), f % da


@njit(cache=True, error_model="numpy", inline="always")
def line_of_sight(pad, pinch, clear, cost, weighted, x0, y0, x1, y1):
    """Exact corner-to-corner visibility by the integer walk of Daniel et al. (JAIR 2010, Alg. 4).

    Checks every cell whose interior the segment crosses, and for a segment along a grid line
    the two cells beside it (blocked only when both are). A segment through a corner where two
    blocked cells touch diagonally crosses no interior and is visible, unless that corner is
    marked in ``pinch`` (uint8, (rows + 1, cols + 1), indexed [y, x]): then passing through it
    (not ending at it) is not allowed.

    Unless ``weighted``, the walk jumps: at vertex (x, y), with m the side of the free square
    of cells at (x, y) in the quadrant the segment heads into (``clear[k, y, x]``, uint8
    (4, rows + 1, cols + 1), see :func:`clearance`; all zeros disables the jumps), the next
    m - 1 steps along the major axis stay inside that closed square: the segment crosses no
    cell outside it and passes through none of its four corners but (x, y), where a pinch was
    already checked, and every other corner of the square's cells touches two adjacent free
    cells, so it is not pinched. Those steps are skipped at once (same result; a segment
    leaving an obstacle's corner into open space costs a few steps, not one per cell).

    Returns ``(visible, mean_cost)``; ``mean_cost`` is the mean normalised cost of the cells the
    walk visits (for a piece along a grid line, the cheaper of the two cells beside it),
    computed only when ``weighted``.
    """
    dx = x1 - x0
    dy = y1 - y0
    sx = 1
    sy = 1
    if dx < 0:
        dx = -dx
        sx = -1
    if dy < 0:
        dy = -dy
        sy = -1
    # padded index of the cell ahead: cell (x + (sx - 1) / 2, y + (sy - 1) / 2) -> pad[y + oy, x + ox]
    ox = 1 if sx == 1 else 0
    oy = 1 if sy == 1 else 0
    quadrant = ox + 2 * oy  # the plane of ``clear`` ahead of the walk
    x = x0
    y = y0
    f = 0
    total = 0.0
    count = 0
    if dx >= dy:
        while x != x1:
            if not weighted:
                jumped, x, y, f = jump_ahead(clear[quadrant, y, x], x, y, f, dx, dy, sx, sy, x1)
                if jumped:
                    continue
            f += dy
            if f >= dx:
                if pad[y + oy, x + ox]:
                    return False, 0.0
                if weighted:
                    total += cost[y + oy, x + ox]
                    count += 1
                y += sy
                f -= dx
            if f != 0:
                if pad[y + oy, x + ox]:
                    return False, 0.0
                if weighted:
                    total += cost[y + oy, x + ox]
                    count += 1
            elif dy == 0:
                if pad[y + 1, x + ox] and pad[y, x + ox]:
                    return False, 0.0
                if weighted:
                    total += min(cost[y + 1, x + ox], cost[y, x + ox])
                    count += 1
            x += sx
            if f == 0 and x != x1 and pinch[y, x]:
                return False, 0.0
    else:
        while y != y1:
            if not weighted:
                jumped, y, x, f = jump_ahead(clear[quadrant, y, x], y, x, f, dy, dx, sy, sx, y1)
                if jumped:
                    continue
            f += dx
            if f >= dy:
                if pad[y + oy, x + ox]:
                    return False, 0.0
                if weighted:
                    total += cost[y + oy, x + ox]
                    count += 1
                x += sx
                f -= dy
            if f != 0:
                if pad[y + oy, x + ox]:
                    return False, 0.0
                if weighted:
                    total += cost[y + oy, x + ox]
                    count += 1
            elif dx == 0:
                if pad[y + oy, x + 1] and pad[y + oy, x]:
                    return False, 0.0
                if weighted:
                    total += min(cost[y + oy, x + 1], cost[y + oy, x])
                    count += 1
            y += sy
            if f == 0 and y != y1 and pinch[y, x]:
                return False, 0.0
    return True, (total / count if count > 0 else 0.0)


@njit(cache=True, error_model="numpy")
def segments_visible(pad, pinch, clear, x0, y0, x1, y1):
    """:func:`line_of_sight` of many lattice segments (x0[i], y0[i]) -> (x1[i], y1[i]); bool (N,)."""
    out = np.empty(x0.shape[0], np.bool_)
    no_cost = np.zeros((1, 1))
    for i in range(x0.shape[0]):
        out[i] = line_of_sight(pad, pinch, clear, no_cost, False, x0[i], y0[i], x1[i], y1[i])[0]
    return out


def move_is_valid(pad, x, y, mx, my):
    """A lattice move (mx, my) in {-1, 0, 1}^2 from vertex (x, y): a diagonal move needs the cell
    it crosses free; an axis move needs one of the two cells beside the edge free."""
    cx = x + min(mx, 0) + 1  # padded column of the cell(s) crossed
    cy = y + min(my, 0) + 1
    if mx != 0 and my != 0:
        return not pad[cy, cx]
    if my == 0:
        return not (pad[y, cx] and pad[y + 1, cx])
    return not (pad[cy, x] and pad[cy, x + 1])


def _valid_moves_table():
    """``VALID_MOVES[code]``: bit k is set when lattice move k is valid from a vertex whose four
    cells are blocked as ``code`` (bits 0..3: the cells south-west, south-east, north-west and north-east of it),
    by :func:`move_is_valid`."""
    table = np.zeros(16, np.uint8)
    for code in range(16):
        pad = np.ones((4, 4), np.uint8)  # vertex (1, 1) of a 2 x 2 grid, padded
        pad[1:3, 1:3] = [[code & 1, (code >> 1) & 1], [(code >> 2) & 1, (code >> 3) & 1]]
        for k in range(8):
            if move_is_valid(pad, 1, 1, MOVE_X[k], MOVE_Y[k]):
                table[code] |= 1 << k
    return table


VALID_MOVES = _valid_moves_table()



@njit(cache=True, error_model="numpy")
def edge_cost(pad, pinch, clear, cost, weight, x0, y0, x1, y1):
    """Cost of a visible segment: its length times (1 + weight * mean normalised cell cost)."""
    length = distance(x0, y0, x1, y1)
    if weight == 0.0:
        return length
    _, mean_cost = line_of_sight(pad, pinch, clear, cost, True, x0, y0, x1, y1)
    return length * (1.0 + weight * mean_cost)


@njit(cache=True, error_model="numpy")
def distance(x0, y0, x1, y1):
    """Euclidean distance between lattice points (integers: the square root is correctly rounded)."""
    dx = float(x1 - x0)
    dy = float(y1 - y0)
    return math.sqrt(dx * dx + dy * dy)


@njit(cache=True, error_model="numpy")
def heuristic(x, y, gx, gy, mode):
    """Octile distance for A*, Euclidean for the any-angle modes (admissible: costs >= lengths)."""
    if mode == ASTAR:
        dx = abs(gx - x)
        dy = abs(gy - y)
        return max(dx, dy) + (SQRT2 - 1.0) * min(dx, dy)
    return distance(x, y, gx, gy)


G, PARENT, SLOT = 0, 2, 3  # node[v, G]; link[v, PARENT], link[v, SLOT] (link: node as int32)
CLOSED = -2

# The open list: an indexed 4-ary min-heap (each vertex at most once, decrease-key in place;
# half the depth of a binary heap) ordered by f, ties to the larger g. ``keys[i] = (f, g)`` and
# ``vertex[i]`` of heap slot i; ``link[v, SLOT]`` is vertex v's slot, -1 when v is not in the heap
# (CLOSED once it is expanded).


@njit(cache=True, error_model="numpy", inline="always")
def heap_update(keys, vertex, link, size, f, g, v):
    """Insert v with key (f, g), or lower its key when it is queued (f never rises); returns size."""
    i = link[v, SLOT]
    if i < 0:
        i = size
        size += 1
    while i > 0:
        up = (i - 1) >> 2
        if keys[up, 0] < f or (keys[up, 0] == f and keys[up, 1] >= g):
            break
        keys[i, 0] = keys[up, 0]
        keys[i, 1] = keys[up, 1]
        w = vertex[up]
        vertex[i] = w
        link[w, SLOT] = i
        i = up
    keys[i, 0] = f
    keys[i, 1] = g
    vertex[i] = v
    link[v, SLOT] = i
    return size


@njit(cache=True, error_model="numpy", inline="always")
def heap_pop(keys, vertex, link, size):
    """Remove the smallest entry; returns (its vertex, new size)."""
    v = vertex[0]
    link[v, SLOT] = -1
    size -= 1
    if size == 0:
        return v, size
    lf = keys[size, 0]
    lg = keys[size, 1]
    lv = vertex[size]
    i = 0
    while True:
        first = 4 * i + 1
        if first >= size:
            break
        child = first
        cf = keys[first, 0]
        cg = keys[first, 1]
        last = min(first + 4, size)
        for c in range(first + 1, last):
            kf = keys[c, 0]
            kg = keys[c, 1]
            if kf < cf or (kf == cf and kg > cg):
                child = c
                cf = kf
                cg = kg
        if lf < cf or (lf == cf and lg >= cg):
            break
        keys[i, 0] = cf
        keys[i, 1] = cg
        w = vertex[child]
        vertex[i] = w
        link[w, SLOT] = i
        i = child
    keys[i, 0] = lf
    keys[i, 1] = lg
    vertex[i] = lv
    link[lv, SLOT] = i
    return v, size


@njit(cache=True, error_model="numpy")
def search(pad, pinch, clear, cost, weight, start_x, start_y, goal_x, goal_y, mode, trace):
    """Best-first search from start to goal on the corner lattice.

    Parameters
    ----------
    pad : uint8 (rows + 2, cols + 2)
        Blocked cells padded with a blocked ring.
    pinch : uint8 (rows + 1, cols + 1)
        Corners a path may not pass through (double corners, when they are to be blocked);
        such a corner is never expanded unless it is the start, and reached only as the goal.
    clear : uint8 (4, rows + 1, cols + 1)
        Quadrant clearance (:func:`clearance`) for the line-of-sight jumps; zeros walk every step.
    cost : float64, same shape as ``pad`` (or any 2-D array when ``weight == 0``)
        Normalised cell costs in [0, 1].
    weight : float
        cost_weight >= 0; 0 gives the plain shortest-path search.
    mode : int
        ASTAR, THETA_STAR or LAZY_THETA_STAR.
    trace : bool
        Record the expansion order and each expanded vertex's parent.

    Returns
    -------
    found, path (vertex indices start -> goal), cost of the path, expansions, los_checks,
    order (expanded vertex indices), order_parent (their parents at expansion time).
    """
    rows = pad.shape[0] - 2
    cols = pad.shape[1] - 2
    width = cols + 1
    n_vertices = (rows + 1) * width
    weighted = weight > 0.0
    pinched = pinch.any()  # no pinched corner: skip the per-neighbour look-up
    lazy = mode == LAZY_THETA_STAR
    # per vertex, in one 16-byte row (the few rows round an expansion share cache lines): g, and
    # beside it as two int32 the parent (Lazy Theta*: ~parent while its line of sight is
    # assumed, not checked) and the heap slot (-1: not queued, CLOSED: expanded)
    node = np.empty((n_vertices, 2), np.float64)
    link = node.view(np.int32)
    for v in range(n_vertices):
        node[v, G] = np.inf
        link[v, PARENT] = -1
        link[v, SLOT] = -1
    order = np.empty(n_vertices if trace else 0, np.int64)
    order_parent = np.empty(n_vertices if trace else 0, np.int64)
    keys = np.empty((n_vertices, 2), np.float64)
    vertex = np.empty(n_vertices, np.int32)
    size = 0

    start = start_y * width + start_x
    goal = goal_y * width + goal_x
    node[start, G] = 0.0
    link[start, PARENT] = start
    size = heap_update(keys, vertex, link, size, heuristic(start_x, start_y, goal_x, goal_y, mode), 0.0, start)
    expansions = 0
    los_checks = 0
    found = False
    while size > 0:
        s, size = heap_pop(keys, vertex, link, size)
        x = s % width
        y = s // width
        # the lattice moves out of s, from its four cells (see VALID_MOVES)
        valid = VALID_MOVES[pad[y, x] | (pad[y, x + 1] << 1) | (pad[y + 1, x] << 2) | (pad[y + 1, x + 1] << 3)]
        gs = node[s, G]
        if lazy and link[s, PARENT] < 0:
            # SetVertex (Nash et al. 2010): check the lazily assumed line of sight to the parent;
            # if it fails (or, with cell costs, the true edge is dearer than assumed), take the
            # argmin over closed neighbours, updating the running best.
            p = ~link[s, PARENT]
            px = p % width
            py = p // width
            los_checks += 1
            visible, mean_cost = line_of_sight(pad, pinch, clear, cost, weighted, px, py, x, y)
            best = np.inf
            best_parent = -1
            if visible:
                best = node[p, G] + distance(px, py, x, y) * (1.0 + weight * mean_cost)
                best_parent = p
            if best > gs:
                for k in range(8):
                    if not (valid >> k) & 1:
                        continue
                    mx = MOVE_X[k]
                    my = MOVE_Y[k]
                    n = (y + my) * width + x + mx
                    if link[n, SLOT] != CLOSED:
                        continue
                    candidate = node[n, G] + edge_cost(pad, pinch, clear, cost, weight, x + mx, y + my, x, y)
                    if candidate < best:
                        best = candidate
                        best_parent = n
            link[s, PARENT] = best_parent
            if best > gs:
                # the key was optimistic: re-queue with the true key, never expand on a stale one
                node[s, G] = best
                size = heap_update(keys, vertex, link, size, best + heuristic(x, y, goal_x, goal_y, mode),
                                   best, s)
                continue
        link[s, SLOT] = CLOSED
        if trace:
            order[expansions] = s
            order_parent[expansions] = link[s, PARENT]
        expansions += 1
        if s == goal:
            found = True
            break
        p = link[s, PARENT]
        px = p % width
        py = p // width
        gp = node[p, G]
        for k in range(8):
            if not (valid >> k) & 1:
                continue
            mx = MOVE_X[k]
            my = MOVE_Y[k]
            nx = x + mx
            ny = y + my
            n = ny * width + nx
            if link[n, SLOT] == CLOSED or (pinched and pinch[ny, nx] and n != goal):
                continue
            if lazy and p != s:
                # Lazy Theta*: assume line of sight to the parent; its length is a lower bound
                # of the edge cost, so the key stays optimistic until SetVertex checks it.
                candidate = gp + distance(px, py, nx, ny)
                candidate_parent = ~p  # assumed
            else:
                # the lattice move (Theta*: unless the path through the parent is shorter, below)
                if weighted:
                    candidate = gs + edge_cost(pad, pinch, clear, cost, weight, x, y, nx, ny)
                else:
                    candidate = gs + (SQRT2 if mx != 0 and my != 0 else 1.0)
                candidate_parent = s
                if mode == THETA_STAR and p != s:
                    los_checks += 1
                    visible, mean_cost = line_of_sight(pad, pinch, clear, cost, weighted, px, py, nx, ny)
                    if visible:
                        through_parent = gp + distance(px, py, nx, ny) * (1.0 + weight * mean_cost)
                        if weight == 0.0 or through_parent <= candidate:
                            candidate = through_parent
                            candidate_parent = p
            if candidate < node[n, G]:
                node[n, G] = candidate
                link[n, PARENT] = candidate_parent
                size = heap_update(keys, vertex, link, size,
                                   candidate + heuristic(nx, ny, goal_x, goal_y, mode), candidate, n)
    if not found:
        return (False, np.empty(0, np.int64), np.inf, expansions, los_checks,
                order[:expansions], order_parent[:expansions])
    length = 1
    v = goal
    while v != start:
        v = link[v, PARENT]
        length += 1
    path = np.empty(length, np.int64)
    v = goal
    for i in range(length - 1, -1, -1):
        path[i] = v
        v = link[v, PARENT]
    return True, path, node[goal, G], expansions, los_checks, order[:expansions], order_parent[:expansions]


# --------------------------------------------------------------------------------------------
# Taut-path refinement: pull a lattice path tight around the obstacle corners it wraps.


@njit(cache=True, error_model="numpy", inline="always")
def cross(ux, uy, wx, wy):
    """z of the cross product u x w (integers: exact)."""
    return ux * wy - uy * wx


@njit(cache=True, error_model="numpy", inline="always")
def strictly_inside(dx, dy, ux, uy, wx, wy):
    """Direction d strictly inside the cone spanned by u and w (not collinear, angle < 180°)."""
    if cross(ux, uy, wx, wy) < 0:
        ux, uy, wx, wy = wx, wy, ux, uy
    return cross(ux, uy, dx, dy) > 0 and cross(dx, dy, wx, wy) > 0


@njit(cache=True, error_model="numpy")
def wraps_blocked_cell(pad, x, y, ax, ay, vx, vy, bx, by, sigma):
    """Whether a blocked cell with corner (x, y) (a lattice point of the closed triangle a, v, b,
    not a or b) reaches into the triangle's interior. ``sigma`` = +1 for a counter-clockwise
    triangle, -1 otherwise. Local test at the point: the open quadrant of the cell against the
    triangle's interior cone there (whole plane, half-plane on an edge, wedge at v)."""
    e1 = sigma * cross(vx - ax, vy - ay, x - ax, y - ay)
    e2 = sigma * cross(bx - vx, by - vy, x - vx, y - vy)
    e3 = sigma * cross(ax - bx, ay - by, x - bx, y - by)
    for q in range(4):
        qx = 1 if q & 1 else -1  # quadrant q: cells south-west, south-east, north-west, north-east
        qy = 1 if q & 2 else -1
        if not pad[y + (qy + 1) // 2, x + (qx + 1) // 2]:
            continue
        if e1 > 0 and e2 > 0 and e3 > 0:
            return True
        if x == vx and y == vy:  # two open cones meet iff a boundary ray or axis of one is inside the other
            ux, uy, wx, wy = ax - vx, ay - vy, bx - vx, by - vy
            if (strictly_inside(qx, 0, ux, uy, wx, wy) or strictly_inside(0, qy, ux, uy, wx, wy)
                    or strictly_inside(qx, qy, ux, uy, wx, wy) or strictly_inside(ux, uy, qx, 0, 0, qy)
                    or strictly_inside(wx, wy, qx, 0, 0, qy) or strictly_inside(ux + wx, uy + wy, qx, 0, 0, qy)):
                return True
            continue
        # on an edge: the open quadrant meets the open half-plane of the interior (inward normal n)
        if e1 == 0:
            dx, dy = vx - ax, vy - ay
        elif e2 == 0:
            dx, dy = bx - vx, by - vy
        else:
            dx, dy = ax - bx, ay - by
        nx, ny = -sigma * dy, sigma * dx
        if nx * qx > 0 or ny * qy > 0:
            return True
    return False


@njit(cache=True, error_model="numpy")
def taut_chain(pad, clear, ax, ay, vx, vy, bx, by):
    """The shortest path from a to b homotopic to a -> v -> b inside the triangle (a, v, b):
    the convex hull of a, b and the corners of the blocked cells reaching into the triangle,
    on v's side. Returns its interior vertices (xs, ys); empty when a sees b.

    Only the leftmost and the rightmost such corner of each lattice row can be a hull vertex;
    a row is scanned from each end, jumping across free squares with the centred clearance
    ``clear`` (uint8 (rows + 1, cols + 1): the smallest of the four quadrants' of :func:`clearance`)."""
    turn = cross(vx - ax, vy - ay, bx - vx, by - vy)
    if turn == 0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    sigma = 1 if turn > 0 else -1
    y_lo = min(ay, vy, by)
    y_hi = max(ay, vy, by)
    px = np.empty(2 * (y_hi - y_lo + 1) + 2, np.int64)
    py = np.empty_like(px)
    m = 0
    ex0 = (ax, vx, bx)
    ey0 = (ay, vy, by)
    ex1 = (vx, bx, ax)
    ey1 = (vy, by, ay)
    for y in range(y_lo, y_hi + 1):
        lo = np.int64(1) << 40
        hi = -lo
        for e in range(3):
            x0, y0, x1, y1 = ex0[e], ey0[e], ex1[e], ey1[e]
            if y0 == y1:
                if y0 == y:
                    lo = min(lo, x0, x1)
                    hi = max(hi, x0, x1)
            elif min(y0, y1) <= y <= max(y0, y1):
                num = x0 * (y1 - y0) + (y - y0) * (x1 - x0)  # x = num / den, den > 0
                den = y1 - y0
                if den < 0:
                    num, den = -num, -den
                lo = min(lo, -((-num) // den))
                hi = max(hi, num // den)
        found_left = hi + 1
        x = lo
        while x <= hi:
            c = np.int64(clear[y, x])
            if c > 0:
                x += c
            elif (x == ax and y == ay) or (x == bx and y == by) or \
                    not wraps_blocked_cell(pad, x, y, ax, ay, vx, vy, bx, by, sigma):
                x += 1
            else:
                px[m] = x
                py[m] = y
                m += 1
                found_left = x
                break
        x = hi
        while x > found_left:
            c = np.int64(clear[y, x])
            if c > 0:
                x -= c
            elif (x == ax and y == ay) or (x == bx and y == by) or \
                    not wraps_blocked_cell(pad, x, y, ax, ay, vx, vy, bx, by, sigma):
                x -= 1
            else:
                px[m] = x
                py[m] = y
                m += 1
                break
    px[m] = ax
    py[m] = ay
    px[m + 1] = bx
    py[m + 1] = by
    m += 2
    # convex hull (Andrew's monotone chain, counter-clockwise, collinear points dropped)
    order = np.argsort(px[:m] * (np.int64(1) << 32) + py[:m])
    hull = np.empty(2 * m + 1, np.int64)
    k = 0
    for t in range(m):  # lower hull
        i = order[t]
        while k >= 2 and cross(px[hull[k - 1]] - px[hull[k - 2]], py[hull[k - 1]] - py[hull[k - 2]],
                               px[i] - px[hull[k - 2]], py[i] - py[hull[k - 2]]) <= 0:
            k -= 1
        hull[k] = i
        k += 1
    lower_end = k + 1
    for t in range(m - 2, -1, -1):  # upper hull
        i = order[t]
        while k >= lower_end and cross(px[hull[k - 1]] - px[hull[k - 2]], py[hull[k - 1]] - py[hull[k - 2]],
                                       px[i] - px[hull[k - 2]], py[i] - py[hull[k - 2]]) <= 0:
            k -= 1
        hull[k] = i
        k += 1
    k -= 1  # the last point repeats the first
    ia = -1
    ib = -1
    for t in range(k):
        if hull[t] == m - 2:
            ia = t
        elif hull[t] == m - 1:
            ib = t
    # v left of a -> b: the chain is the counter-clockwise walk b -> a, reversed; else a -> b
    left = cross(bx - ax, by - ay, vx - ax, vy - ay) > 0
    first, last = (ib, ia) if left else (ia, ib)
    n = (last - first) % k - 1
    cx = np.empty(max(n, 0), np.int64)
    cy = np.empty_like(cx)
    for t in range(n):
        j = hull[(first + 1 + t) % k]
        s = n - 1 - t if left else t
        cx[s] = px[j]
        cy[s] = py[j]
    return cx, cy


@njit(cache=True, error_model="numpy")
def taut_path(pad, clear, xs, ys):
    """Pull a valid lattice path taut: replace each interior vertex v (between a and b) by
    :func:`taut_chain` until no vertex changes. Every change keeps the path valid and makes it
    strictly shorter; the result bends only at corners of blocked cells, each wrapped tightly
    (locally shortest: the shortest path of its homotopy class). ``clear``: the centred
    clearance, as :func:`taut_chain` takes it. Returns (xs, ys)."""
    px = [xs[i] for i in range(xs.shape[0])]
    py = [ys[i] for i in range(ys.shape[0])]
    i = 1
    budget = 100 * xs.shape[0] + 10000  # a guard; each step shortens the path, so it ends anyway
    while i < len(px) - 1 and budget > 0:
        budget -= 1
        cx, cy = taut_chain(pad, clear, px[i - 1], py[i - 1], px[i], py[i], px[i + 1], py[i + 1])
        if cx.shape[0] == 1 and cx[0] == px[i] and cy[0] == py[i]:
            i += 1
            continue
        px.pop(i)
        py.pop(i)
        for t in range(cx.shape[0]):
            px.insert(i + t, cx[t])
            py.insert(i + t, cy[t])
        i = max(i - 1, 1)
    out_x = np.empty(len(px), np.int64)
    out_y = np.empty(len(py), np.int64)
    for t in range(len(px)):
        out_x[t] = px[t]
        out_y[t] = py[t]
    return out_x, out_y
