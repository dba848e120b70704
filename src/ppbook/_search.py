"""The numba kernel behind :func:`ppbook.planning.plan_grid`: one best-first search for A*, Theta*
and Lazy Theta* on the corner lattice, with the Theta* paper's line-of-sight walk.

Private module: import it only inside functions (it imports numba). Every function here is
``@njit(cache=True)``; ``search.py_func`` runs the same search loop as plain Python (it still
calls the compiled helpers), which the tests use to check the compiled and interpreted runs agree.

Conventions (see :mod:`ppbook.planning`): vertex (x, y) is a cell corner, x = 0..cols, y = 0..rows,
vertex index ``y * (cols + 1) + x``. ``pad`` is the blocked grid padded with one ring of blocked
cells, so cell (x, y) is ``pad[y + 1, x + 1]`` and everything outside the grid is blocked.
``cost`` is padded the same way (normalised cell costs in [0, 1]; outside = 1).
"""

from __future__ import annotations

import numpy as np
from numba import njit

ASTAR, THETA_STAR, LAZY_THETA_STAR = 0, 1, 2
MODES = {"astar": ASTAR, "theta_star": THETA_STAR, "lazy_theta_star": LAZY_THETA_STAR}

SQRT2 = np.sqrt(2.0)
# the 8 lattice moves
MOVE_X = np.array([1, 1, 0, -1, -1, -1, 0, 1], dtype=np.int64)
MOVE_Y = np.array([0, 1, 1, 1, 0, -1, -1, -1], dtype=np.int64)


@njit(cache=True)
def line_of_sight(pad, pinch, cost, weighted, x0, y0, x1, y1):
    """Exact corner-to-corner visibility by the integer walk of Daniel et al. (JAIR 2010, Alg. 4).

    Checks every cell whose interior the segment crosses, and for a segment along a grid line
    the two cells beside it (blocked only when both are). A segment through a corner where two
    blocked cells touch diagonally crosses no interior and is visible, unless that corner is
    marked in ``pinch`` (uint8, (rows + 1, cols + 1), indexed [y, x]): then passing through it
    (not ending at it) is not allowed.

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
    x = x0
    y = y0
    f = 0
    total = 0.0
    count = 0
    if dx >= dy:
        while x != x1:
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


@njit(cache=True)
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


@njit(cache=True)
def edge_cost(pad, pinch, cost, weight, x0, y0, x1, y1):
    """Cost of a visible segment: its length times (1 + weight * mean normalised cell cost)."""
    length = np.hypot(x1 - x0, y1 - y0)
    if weight == 0.0:
        return length
    _, mean_cost = line_of_sight(pad, pinch, cost, True, x0, y0, x1, y1)
    return length * (1.0 + weight * mean_cost)


@njit(cache=True)
def heuristic(x, y, gx, gy, mode):
    """Octile distance for A*, Euclidean for the any-angle modes (admissible: costs >= lengths)."""
    dx = abs(gx - x)
    dy = abs(gy - y)
    if mode == ASTAR:
        return max(dx, dy) + (SQRT2 - 1.0) * min(dx, dy)
    return np.hypot(dx, dy)


@njit(cache=True)
def heap_push(hf, hg, hv, size, f, g, v):
    """Push (f, g, v) on the binary min-heap ordered by f, ties to the larger g; returns arrays, size."""
    if size == hf.shape[0]:
        nf = np.empty(2 * size, np.float64)
        ng = np.empty(2 * size, np.float64)
        nv = np.empty(2 * size, np.int64)
        nf[:size] = hf
        ng[:size] = hg
        nv[:size] = hv
        hf, hg, hv = nf, ng, nv
    i = size
    while i > 0:
        up = (i - 1) // 2
        if hf[up] < f or (hf[up] == f and hg[up] >= g):
            break
        hf[i], hg[i], hv[i] = hf[up], hg[up], hv[up]
        i = up
    hf[i], hg[i], hv[i] = f, g, v
    return hf, hg, hv, size + 1


@njit(cache=True)
def heap_pop(hf, hg, hv, size):
    """Pop the smallest entry; returns (f, g, v, new_size)."""
    f, g, v = hf[0], hg[0], hv[0]
    size -= 1
    lf, lg, lv = hf[size], hg[size], hv[size]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        right = child + 1
        if right < size and (hf[right] < hf[child] or (hf[right] == hf[child] and hg[right] > hg[child])):
            child = right
        if lf < hf[child] or (lf == hf[child] and lg >= hg[child]):
            break
        hf[i], hg[i], hv[i] = hf[child], hg[child], hv[child]
        i = child
    if size > 0:
        hf[i], hg[i], hv[i] = lf, lg, lv
    return f, g, v, size


@njit(cache=True)
def search(pad, pinch, cost, weight, start_x, start_y, goal_x, goal_y, mode, trace):
    """Best-first search from start to goal on the corner lattice.

    Parameters
    ----------
    pad : uint8 (rows + 2, cols + 2)
        Blocked cells padded with a blocked ring.
    pinch : uint8 (rows + 1, cols + 1)
        Corners a path may not pass through (double corners, when they are to be blocked);
        such a corner is never expanded unless it is the start, and reached only as the goal.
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
    g = np.full(n_vertices, np.inf)
    parent = np.full(n_vertices, -1, np.int64)
    closed = np.zeros(n_vertices, np.bool_)
    verified = np.zeros(n_vertices, np.bool_)  # Lazy Theta*: line of sight to parent confirmed
    order = np.empty(n_vertices if trace else 0, np.int64)
    order_parent = np.empty(n_vertices if trace else 0, np.int64)
    hf = np.empty(1024, np.float64)
    hg = np.empty(1024, np.float64)
    hv = np.empty(1024, np.int64)
    size = 0

    start = start_y * width + start_x
    goal = goal_y * width + goal_x
    g[start] = 0.0
    parent[start] = start
    verified[start] = True
    hf, hg, hv, size = heap_push(hf, hg, hv, size,
                                 heuristic(start_x, start_y, goal_x, goal_y, mode), 0.0, start)
    expansions = 0
    los_checks = 0
    found = False
    while size > 0:
        _, g_key, s, size = heap_pop(hf, hg, hv, size)
        if closed[s] or g_key != g[s]:
            continue  # stale entry (lazy deletion)
        x = s % width
        y = s // width
        if mode == LAZY_THETA_STAR and not verified[s]:
            # SetVertex (Nash et al. 2010): check the lazily assumed line of sight to the parent;
            # if it fails (or, with cell costs, the true edge is dearer than assumed), take the
            # argmin over closed neighbours, updating the running best.
            p = parent[s]
            px = p % width
            py = p // width
            los_checks += 1
            visible, mean_cost = line_of_sight(pad, pinch, cost, weighted, px, py, x, y)
            best = np.inf
            best_parent = -1
            if visible:
                best = g[p] + np.hypot(x - px, y - py) * (1.0 + weight * mean_cost)
                best_parent = p
            if best > g[s]:
                for k in range(8):
                    mx = MOVE_X[k]
                    my = MOVE_Y[k]
                    if not move_is_valid(pad, x, y, mx, my):
                        continue
                    n = (y + my) * width + x + mx
                    if not closed[n]:
                        continue
                    candidate = g[n] + edge_cost(pad, pinch, cost, weight, x + mx, y + my, x, y)
                    if candidate < best:
                        best = candidate
                        best_parent = n
            verified[s] = True
            parent[s] = best_parent
            if best > g[s]:
                # the key was optimistic: re-queue with the true key, never expand on a stale one
                g[s] = best
                hf, hg, hv, size = heap_push(hf, hg, hv, size,
                                             best + heuristic(x, y, goal_x, goal_y, mode), best, s)
                continue
        closed[s] = True
        if trace:
            order[expansions] = s
            order_parent[expansions] = parent[s]
        expansions += 1
        if s == goal:
            found = True
            break
        p = parent[s]
        px = p % width
        py = p // width
        for k in range(8):
            mx = MOVE_X[k]
            my = MOVE_Y[k]
            if not move_is_valid(pad, x, y, mx, my):
                continue
            nx = x + mx
            ny = y + my
            n = ny * width + nx
            if closed[n] or (pinch[ny, nx] and n != goal):
                continue
            if mode == ASTAR or p == s:
                candidate = g[s] + edge_cost(pad, pinch, cost, weight, x, y, nx, ny)
                candidate_parent = s
            elif mode == THETA_STAR:
                candidate = g[s] + edge_cost(pad, pinch, cost, weight, x, y, nx, ny)
                candidate_parent = s
                los_checks += 1
                visible, mean_cost = line_of_sight(pad, pinch, cost, weighted, px, py, nx, ny)
                if visible:
                    through_parent = g[p] + np.hypot(nx - px, ny - py) * (1.0 + weight * mean_cost)
                    if weight == 0.0 or through_parent <= candidate:
                        candidate = through_parent
                        candidate_parent = p
            else:
                # Lazy Theta*: assume line of sight to the parent; its length is a lower bound
                # of the edge cost, so the key stays optimistic until SetVertex checks it.
                candidate = g[p] + np.hypot(nx - px, ny - py)
                candidate_parent = p
            if candidate < g[n]:
                g[n] = candidate
                parent[n] = candidate_parent
                verified[n] = candidate_parent == s
                hf, hg, hv, size = heap_push(hf, hg, hv, size,
                                             candidate + heuristic(nx, ny, goal_x, goal_y, mode),
                                             candidate, n)
    if not found:
        return (False, np.empty(0, np.int64), np.inf, expansions, los_checks,
                order[:expansions], order_parent[:expansions])
    length = 1
    v = goal
    while v != start:
        v = parent[v]
        length += 1
    path = np.empty(length, np.int64)
    v = goal
    for i in range(length - 1, -1, -1):
        path[i] = v
        v = parent[v]
    return True, path, g[goal], expansions, los_checks, order[:expansions], order_parent[:expansions]
