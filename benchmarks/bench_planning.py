"""Speed and path quality of ppbook's planners against peers run in the same process.

Map: 400 x 400 cells, 20% random rectangles (ppbook.planning.random_grid, seed 0), corner (0, 0)
to corner (400, 400). Timed (best of REPEATS): ppbook's Lazy Theta*, Theta* and A*; the
`pathfinding` package's A* (cells, diagonal moves without corner cutting; its grid building is
timed separately); and a plain heapq Lazy Theta* written the obvious way below (the baseline).
When ../shared/realdata is present, also the MovingAI any-angle quality summary.

Run:  python benchmarks/bench_planning.py
"""

from __future__ import annotations

from _timing import best_of

import heapq
import math
import os
import time
from pathlib import Path

import numpy as np

from ppbook.planning import plan_grid, random_grid

REPEATS = 3
SHAPE = (400, 400)




# ---------------------------------------------------------------------------------------------
# the baseline: Lazy Theta* with heapq and Python sets, straight from Nash et al. (2010)


def baseline_lazy_theta_star(blocked, start, goal):
    """Plain-Python Lazy Theta* on the corner lattice (``blocked``: nested lists); returns (path, length)."""
    rows, cols = len(blocked), len(blocked[0])

    def cell_blocked(x, y):
        return not (0 <= x < cols and 0 <= y < rows) or blocked[y][x]

    def line_of_sight(a, b):
        (x0, y0), (x1, y1) = a, b
        dx, dy = x1 - x0, y1 - y0
        sx, sy = (1 if dx >= 0 else -1), (1 if dy >= 0 else -1)
        dx, dy = abs(dx), abs(dy)
        ox, oy = (sx - 1) // 2, (sy - 1) // 2
        f = 0
        if dx >= dy:
            while x0 != x1:
                f += dy
                if f >= dx:
                    if cell_blocked(x0 + ox, y0 + oy):
                        return False
                    y0 += sy
                    f -= dx
                if f != 0 and cell_blocked(x0 + ox, y0 + oy):
                    return False
                if dy == 0 and cell_blocked(x0 + ox, y0) and cell_blocked(x0 + ox, y0 - 1):
                    return False
                x0 += sx
        else:
            while y0 != y1:
                f += dx
                if f >= dy:
                    if cell_blocked(x0 + ox, y0 + oy):
                        return False
                    x0 += sx
                    f -= dy
                if f != 0 and cell_blocked(x0 + ox, y0 + oy):
                    return False
                if dx == 0 and cell_blocked(x0, y0 + oy) and cell_blocked(x0 - 1, y0 + oy):
                    return False
                y0 += sy
        return True

    def neighbours(v):
        x, y = v
        for mx in (-1, 0, 1):
            for my in (-1, 0, 1):
                if mx == my == 0:
                    continue
                cx, cy = x + min(mx, 0), y + min(my, 0)
                if mx and my:
                    ok = not cell_blocked(cx, cy)
                elif mx:
                    ok = not (cell_blocked(cx, y - 1) and cell_blocked(cx, y))
                else:
                    ok = not (cell_blocked(x - 1, cy) and cell_blocked(x, cy))
                if ok:
                    yield (x + mx, y + my)

    def dist(a, b):
        return math.hypot(a[0] - b[0], a[1] - b[1])

    g, parent = {start: 0.0}, {start: start}
    open_heap = [(dist(start, goal), start)]
    closed = set()
    while open_heap:
        _, s = heapq.heappop(open_heap)
        if s in closed:
            continue
        if not line_of_sight(parent[s], s):  # SetVertex
            best = min(((g[n] + dist(n, s), n) for n in neighbours(s) if n in closed))
            g[s], parent[s] = best
        if s == goal:
            path = [s]
            while path[-1] != start:
                path.append(parent[path[-1]])
            path.reverse()
            return path, sum(dist(a, b) for a, b in zip(path, path[1:]))
        closed.add(s)
        for n in neighbours(s):
            if n in closed:
                continue
            p = parent[s]
            candidate = g[p] + dist(p, n)
            if candidate < g.get(n, math.inf):
                g[n], parent[n] = candidate, p
                heapq.heappush(open_heap, (candidate + dist(n, goal), n))
    raise RuntimeError("no path")


# ---------------------------------------------------------------------------------------------


def pathfinding_astar(blocked, start_cell, goal_cell):
    """The `pathfinding` package's A* on cells (diagonals only when no obstacle is cut)."""
    from pathfinding.core.diagonal_movement import DiagonalMovement
    from pathfinding.core.grid import Grid
    from pathfinding.finder.a_star import AStarFinder

    t0 = time.perf_counter()
    grid = Grid(matrix=(~blocked).astype(int).tolist())
    build = time.perf_counter() - t0
    finder = AStarFinder(diagonal_movement=DiagonalMovement.only_when_no_obstacle)
    t0 = time.perf_counter()
    path, _ = finder.find_path(grid.node(*start_cell), grid.node(*goal_cell), grid)
    search = time.perf_counter() - t0
    pts = np.array([(n.x, n.y) for n in path], float)
    return build, search, float(np.hypot(*np.diff(pts, axis=0).T).sum())


def movingai_summary(rows_per_map=40):
    shared = Path(os.environ.get("PPBOOK_SHARED", Path(__file__).resolve().parents[2] / "shared"))
    bench = shared / "realdata" / "movingai"
    if not bench.is_dir():
        print("\n(MovingAI summary skipped: ../shared/realdata not present)")
        return
    import pandas as pd

    from ppbook.maps import load_movingai

    table = pd.read_csv(bench / "anyangle_benchmark" / "expected_lengths.csv")
    print(f"\nMovingAI any-angle benchmark, mean length / optimal (Polyanya), {rows_per_map} trusted rows "
          "per map, double_corners='block':")
    print(f"{'map':<16} {'A*':>9} {'Lazy Theta*':>12} {'ref Theta*':>11}")
    for name in ("AR0500SR", "maze512-2-5", "Milan_1_1024", "random512-20-0"):
        path = bench / "anyangle_benchmark" / "maps" / f"{name}.map"
        blocked = load_movingai(path if path.is_file() else bench / name / f"{name}.map")
        rows = table[(table["map"] == f"{name}.map") & (table["polyanya_anya_agree"] == 1)
                     & (table["theta_star_length"] >= table["polyanya_length"] - 1e-6)]
        rows = rows.iloc[np.linspace(0, len(rows) - 1, rows_per_map).round().astype(int)]
        ratios = {"astar": [], "lazy_theta_star": []}
        for r in rows.itertuples():
            for algorithm in ratios:
                length = plan_grid(blocked, (r.start_x, r.start_y), (r.goal_x, r.goal_y), algorithm,
                                   double_corners="block").length
                ratios[algorithm].append(length / r.polyanya_length)
        reference = (rows["theta_star_length"] / rows["polyanya_length"]).mean()
        print(f"{name:<16} {np.mean(ratios['astar']):9.4f} {np.mean(ratios['lazy_theta_star']):12.5f} "
              f"{reference:11.5f}")


def main():
    blocked = random_grid(SHAPE, 0.2, seed=0, kind="rectangles")
    rows, cols = SHAPE
    start, goal = (0, 0), (cols, rows)
    blocked[0, 0] = blocked[-1, -1] = False
    print(f"grid {rows}x{cols}, {blocked.mean():.1%} blocked (random rectangles, seed 0), "
          f"corner {start} -> corner {goal}; best of {REPEATS}")

    t0 = time.perf_counter()
    plan_grid(blocked, start, goal)
    print(f"first call (numba compile or cache load): {time.perf_counter() - t0:.2f} s")

    results = {}
    for algorithm in ("lazy_theta_star", "theta_star", "astar"):
        t, r = best_of(lambda a=algorithm: plan_grid(blocked, start, goal, a), REPEATS)
        results[f"ppbook {algorithm}"] = (t, r.length, r.expansions, r.los_checks)
    runs = [pathfinding_astar(blocked, (0, 0), (cols - 1, rows - 1)) for _ in range(REPEATS)]
    build, search, pf_length = min(r[0] for r in runs), min(r[1] for r in runs), runs[0][2]
    results["pathfinding A* (search)"] = (search, pf_length, None, None)
    results["pathfinding A* (+ grid build)"] = (search + build, pf_length, None, None)
    t, (_, base_length) = best_of(lambda: baseline_lazy_theta_star(blocked.tolist(), start, goal), 1)
    results["heapq Lazy Theta* (baseline)"] = (t, base_length, None, None)

    lazy_t = results["ppbook lazy_theta_star"][0]
    print(f"\n{'planner':<32} {'time [ms]':>10} {'x Lazy':>8} {'length':>10} {'expanded':>9} {'LOS':>8}")
    for name, (t, length, expanded, los) in results.items():
        print(f"{name:<32} {1e3 * t:10.1f} {t / lazy_t:8.1f} {length:10.2f} "
              f"{'' if expanded is None else expanded:>9} {'' if los is None else los:>8}")
    lazy, theta = results["ppbook lazy_theta_star"], results["ppbook theta_star"]
    astar = results["ppbook astar"]
    print(f"\nLOS checks: Theta* {theta[3]} / Lazy Theta* {lazy[3]} = {theta[3] / lazy[3]:.2f}x fewer")
    print(f"8-neighbour A* path {100 * (astar[1] / lazy[1] - 1):.2f}% longer than Lazy Theta*; "
          f"pathfinding A* (cell centres) {pf_length:.2f}")
    print(f"Lazy Theta* is {results['pathfinding A* (search)'][0] / lazy_t:.1f}x faster than pathfinding's "
          f"A* search ({results['pathfinding A* (+ grid build)'][0] / lazy_t:.1f}x with its grid build) "
          f"and {results['heapq Lazy Theta* (baseline)'][0] / lazy_t:.1f}x faster than the heapq baseline")
    movingai_summary()


if __name__ == "__main__":
    main()
