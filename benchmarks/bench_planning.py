"""Speed and path quality of ppbook's planners against peers run in the same process.

1. Scale: Lazy Theta* on 100² to 1600² cells (20% random rectangles, ppbook.planning.random_grid
   seed 0, corner (0, 0) to the opposite corner), this tree against the search kernels of commits
   BEFORE (main before issue 17), PREVIOUS (its first round: corner-clearance jumps, 4-ary heap)
   and MAIN (its second round: inlined helpers, taut paths), each loaded from git into a
   temporary module and timed in this run, with the growth exponents of time and of expansions
   from 400² to 1600² (time ∝ side^k; the expansions' k is 2). Every row also checks that each
   kernel finds the same path and expansions as this tree. ``now`` plans again on the grid of
   its previous call (as a replanner does: the padding, pinch map and clearance plan_grid keeps
   are reused), ``cold`` on a grid it has not seen (all made anew each call).
2. The C++ original: on an idle machine the BEFORE kernel took 25.9 ms on the 400² map and the
   C++ Lazy Theta* 25 ms (FACTS.md), so its time in this run is estimated as BEFORE's x 25 / 25.9.
3. Peers on the 400² map (best of REPEATS): ppbook's Lazy Theta*, Theta* and A*; the
   `pathfinding` package's A* (cells, diagonal moves without corner cutting; its grid building is
   timed separately); and a plain heapq Lazy Theta* written the obvious way below.
4. When $PPBOOK_SHARED/realdata (or ../shared/realdata) is present, the MovingAI any-angle
   quality summary: mean length / optimum, this tree (plain and ``taut=True``, with the taut
   pass's time against the search's, also MAIN's taut pass) and BEFORE, and how many searches
   (path vertices or expansions) differ from BEFORE's and MAIN's.

Run:  python benchmarks/bench_planning.py
"""

from __future__ import annotations

from _timing import best_of

import heapq
import importlib.util
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ppbook import _search
from ppbook import planning
from ppbook.planning import _padded, _pinch, plan_grid, random_grid

REPEATS = 3
SHAPE = (400, 400)
SIDES = (100, 200, 400, 800, 1600)
BEFORE = "0d619fb"  # main before issue 17's planner work
PREVIOUS = "c2e59aa"  # main after the first round of it (corner-clearance jumps, 4-ary heap)
MAIN = "6a751e4"  # main after the second round (inlined helpers, lattice-move table, taut paths)
BASELINES = {"before": BEFORE, "previous": PREVIOUS, "main": MAIN}
CPP_MS, BEFORE_IDLE_MS = 25.0, 25.9  # 400² map, idle machine: C++ Lazy Theta*, BEFORE's kernel


# ---------------------------------------------------------------------------------------------
# the kernel of commit BEFORE, and this tree's, on the same query


def before_kernel(commit=BEFORE):
    """The ``_search`` module of ``commit`` (from git), or None when git cannot give it."""
    repo = Path(__file__).resolve().parents[1]
    try:
        source = subprocess.run(["git", "-C", str(repo), "show", f"{commit}:src/ppbook/_search.py"],
                                capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    path = Path(tempfile.gettempdir()) / f"ppbook_bench_search_{commit}.py"
    if not path.is_file() or path.read_text() != source:  # rewrite only when it changed: numba's cache stays valid
        path.write_text(source)
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # numba's cache finds the kernel's module by name
    spec.loader.exec_module(module)
    return module


def before_plan(kernel, blocked, start, goal, double_corners="pass"):
    """Lazy Theta* of an earlier kernel, with that commit's plan_grid input preparation;
    (length, expansions, los, path (n, 2))."""
    pad = _padded(blocked, 1, np.uint8)
    clear = (kernel.clearance(pad),) if hasattr(kernel, "clearance") else ()  # PREVIOUS has the jumps
    found, vertices, _, expansions, los, _, _ = kernel.search(
        pad, _pinch(blocked, double_corners), *clear, np.zeros((1, 1)), 0.0,
        *start, *goal, kernel.LAZY_THETA_STAR, False)
    width = blocked.shape[1] + 1
    path = np.column_stack([vertices % width, vertices // width]).astype(float)
    return float(np.hypot(*np.diff(path, axis=0).T).sum()), int(expansions), int(los), path


def interleaved_cpu_best(runs, repeats):
    """Best CPU time [s] of this thread (``time.thread_time``: the time other processes take
    from a loaded machine is not counted) of each of ``runs`` {name: fn}, run in turn ``repeats``
    times so that the load weighs on all alike; returns ({name: time}, {name: last result})."""
    times, results = {name: math.inf for name in runs}, {}
    for _ in range(repeats):
        for name, fn in runs.items():
            t0 = time.thread_time()
            results[name] = fn()
            times[name] = min(times[name], time.thread_time() - t0)
    return times, results


def plan_cold(blocked, start, goal):
    """plan_grid on a grid it has not seen: the padding, pinch map and clearance made anew
    (``now`` plans again on the grid of its previous call, as a replanner does, and reuses them)."""
    planning._last_grid = None
    return plan_grid(blocked, start, goal)


def corner_query(side):
    blocked = random_grid((side, side), 0.2, seed=0, kind="rectangles")
    blocked[0, 0] = blocked[-1, -1] = False
    return blocked, (0, 0), (side, side)


def scale_table(kernels):
    """Lazy Theta* from 100² to 1600²: times (this tree and each of ``kernels`` {name: module or
    None}), expansions, growth exponents."""
    names = list(kernels)
    print(f"\nLazy Theta* at scale (20% random rectangles, corner to corner), this tree against commits "
          + ", ".join(f"{BASELINES[n]} ({n})" for n in names)
          + "; CPU time of this thread, best of 7 interleaved (1600²: 3):")
    print(f"{'cells':>6} " + " ".join(f"{n + ' [ms]':>13}" for n in names) + f" {'now [ms]':>9} {'cold':>6} "
          + " ".join(f"{'x ' + n:>10}" for n in names) + f" {'expanded':>9} {'LOS':>8}")
    rows = {}
    for side in SIDES:
        blocked, start, goal = corner_query(side)
        runs = {"now": lambda b=blocked, s=start, g=goal: plan_grid(b, s, g),
                "cold": lambda b=blocked, s=start, g=goal: plan_cold(b, s, g)}
        for name, old in kernels.items():
            if old is not None:
                runs[name] = lambda b=blocked, s=start, g=goal, k=old: before_plan(k, b, s, g)
        times, results = interleaved_cpu_best(runs, 3 if side >= 1600 else 7)
        now, result = times["now"], results["now"]
        for name in names:
            if name in results:
                length, expansions, _, path = results[name]
                if not np.array_equal(path, result.path) or expansions != result.expansions:
                    print(f"  ({side}²: the {name} kernel's path differs: length {length:.4f} vs "
                          f"{result.length:.4f}, expanded {expansions} vs {result.expansions})")
        old_times = [times.get(n, math.nan) for n in names]
        rows[side] = (*old_times, now, result.expansions, times["cold"])
        print(f"{side:>5}² " + " ".join(f"{1e3 * t:13.1f}" for t in old_times)
              + f" {1e3 * now:9.1f} {1e3 * times['cold']:6.1f} "
              + " ".join(f"{t / now:9.2f}x" for t in old_times) + f" {result.expansions:9d} {result.los_checks:8d}")
    k = {name: math.log(rows[1600][i] / rows[400][i]) / math.log(4)
         for i, name in enumerate((*names, "now", "expanded", "cold"))}
    print("growth exponent 400² -> 1600² (time ∝ side^k): now " + f"{k['now']:.2f} (cold {k['cold']:.2f}), "
          + ", ".join(f"{n} {k[n]:.2f}" for n in reversed(names)) + f", expansions {k['expanded']:.2f}")
    if kernels.get("before") is not None:
        before, now, cold = rows[400][names.index("before")], rows[400][len(names)], rows[400][-1]
        cpp = before * CPP_MS / BEFORE_IDLE_MS
        print(f"400²: the C++ original's time in this run ≈ BEFORE's {1e3 * before:.1f} ms x {CPP_MS:g} / "
              f"{BEFORE_IDLE_MS:g} = {1e3 * cpp:.1f} ms; ppbook {1e3 * now:.1f} ms = {cpp / now:.2f}x faster "
              f"than the C++ original (target 2x; on a grid not seen before {1e3 * cold:.1f} ms = "
              f"{cpp / cold:.2f}x); on an idle machine ≈ {BEFORE_IDLE_MS * now / before:.1f} ms "
              f"({BEFORE_IDLE_MS * cold / before:.1f} ms)")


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


def movingai_summary(kernels, rows_per_map=40):
    """Any-angle quality on the MovingAI maps (this tree, plain and pulled taut, and BEFORE), the
    taut pass's cost (this tree's and MAIN's, each against this tree's search), and how many
    searches differ from BEFORE's and MAIN's (path vertices or expansions)."""
    shared = Path(os.environ.get("PPBOOK_SHARED", Path(__file__).resolve().parents[2] / "shared"))
    bench = shared / "realdata" / "movingai"
    if not bench.is_dir():
        print("\n(MovingAI summary skipped: $PPBOOK_SHARED/realdata not present)")
        return
    import pandas as pd

    from ppbook.maps import load_movingai

    before, main = kernels.get("before"), kernels.get("main")
    table = pd.read_csv(bench / "anyangle_benchmark" / "expected_lengths.csv")
    print(f"\nMovingAI any-angle benchmark, mean length / optimal (Polyanya), {rows_per_map} trusted rows "
          "per map, double_corners='block' (goal: Lazy Theta* <= 1.001):")
    print(f"{'map':<16} {'A*':>9} {'Lazy Theta*':>12} {'taut':>9} {'taut cost':>10} {'main taut':>10} "
          f"{'before':>9} {'ref Theta*':>11} {'changed vs before':>18} {'vs main':>8}")
    for name in ("AR0500SR", "maze512-2-5", "Milan_1_1024", "random512-20-0"):
        path = bench / "anyangle_benchmark" / "maps" / f"{name}.map"
        blocked = load_movingai(path if path.is_file() else bench / name / f"{name}.map")
        rows = table[(table["map"] == f"{name}.map") & (table["polyanya_anya_agree"] == 1)
                     & (table["theta_star_length"] >= table["polyanya_length"] - 1e-6)]
        rows = rows.iloc[np.linspace(0, len(rows) - 1, rows_per_map).round().astype(int)]
        ratios = {"astar": [], "lazy_theta_star": [], "taut": [], "before": []}
        changed = {"before": 0, "main": 0}
        search_s = taut_s = main_taut_s = 0.0
        pad = _padded(blocked, 1, np.uint8)
        clear = _search.clearance(pad).min(axis=0)  # the centred clearance plan_grid's taut pass takes
        main_clear = main.clearance(pad) if main is not None else None
        for kernel, c in ((_search, clear), (main, main_clear)):  # compiled before timing
            if kernel is not None:
                kernel.taut_path(pad, c, np.zeros(1, np.int64), np.zeros(1, np.int64))
        for r in rows.itertuples():
            start, goal = (r.start_x, r.start_y), (r.goal_x, r.goal_y)
            for algorithm in ("astar", "lazy_theta_star"):
                t0 = time.thread_time()
                result = plan_grid(blocked, start, goal, algorithm, double_corners="block")
                search_s += (time.thread_time() - t0) * (algorithm == "lazy_theta_star")
                ratios[algorithm].append(result.length / r.polyanya_length)
            # contiguous, as plan_grid passes them (a strided view would be another signature for numba,
            # compiled or loaded from its cache inside the timed call: that, not the pass, was the 560 %
            # once reported for AR0500SR)
            vertices = [np.ascontiguousarray(c, np.int64) for c in result.path.T]
            # the pass plan_grid(..., taut=True) makes on this path, and MAIN's: best of 2 interleaved
            # (the first run of either pays for bringing the path's rows into the cache)
            passes = {"now": lambda: _search.taut_path(pad, clear, *vertices)}
            if main is not None:
                passes["main"] = lambda: main.taut_path(pad, main_clear, *vertices)
            times, tight = interleaved_cpu_best(passes, 2)
            xs, ys = tight["now"]
            taut_s += times["now"]
            ratios["taut"].append(float(np.hypot(np.diff(xs), np.diff(ys)).sum()) / r.polyanya_length)
            if main is not None:
                main_taut_s += times["main"]
                changed["main"] += not (np.array_equal(tight["main"][0], xs) and np.array_equal(tight["main"][1], ys))
            for key, kernel in (("before", before), ("main", main)):
                if kernel is not None:
                    length, expansions, _, old_path = before_plan(kernel, blocked, start, goal, "block")
                    changed[key] += not np.array_equal(old_path, result.path) or expansions != result.expansions
                    if key == "before":
                        ratios["before"].append(length / r.polyanya_length)
        reference = (rows["theta_star_length"] / rows["polyanya_length"]).mean()
        print(f"{name:<16} {np.mean(ratios['astar']):9.4f} {np.mean(ratios['lazy_theta_star']):12.5f} "
              f"{np.mean(ratios['taut']):9.5f} {100 * taut_s / search_s:9.1f}% "
              f"{100 * main_taut_s / search_s if main is not None else math.nan:9.1f}% "
              f"{np.mean(ratios['before']) if before is not None else math.nan:9.5f} {reference:11.5f} "
              f"{changed['before'] if before is not None else '?':>18} "
              f"{changed['main'] if main is not None else '?':>8}")
    print("(taut: the pass plan_grid(..., taut=True) adds, on the same Lazy Theta* paths; its cost is its CPU "
          "time (best of 2) against this tree's plan_grid, also for MAIN's pass; changed: searches whose path "
          "vertices or expansions differ from that kernel's, or (vs main) whose taut path differs)")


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
    kernels = {name: before_kernel(commit) for name, commit in BASELINES.items()}
    for name, old in kernels.items():
        if old is None:
            print(f"(commit {BASELINES[name]} not available from git: no figures for it)")
        else:
            t0 = time.perf_counter()
            before_plan(old, blocked, start, goal)
            print(f"first call of the {BASELINES[name]} kernel ({name}): {time.perf_counter() - t0:.2f} s")
    scale_table(kernels)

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
    movingai_summary(kernels)


if __name__ == "__main__":
    main()
