"""The replanner in any placement (issue 14): every strategy on random obstacle families.

Run: ``python benchmarks/bench_replanner_robustness.py [--n N] [--quick] [--figure PNG]``.
Prints, per strategy (the seed's modes with ppbook's rules, the costmap strategy,
Follow-the-Gap, the modes with the seed's rules) and family (:data:`ppbook.robustness.FAMILIES`):
reached / feasible with the Wilson 95 % interval, collisions (exact footprint-polygon check, and
the simulator's own), the stop reasons of the feasible misses and why each happened
(:func:`ppbook.robustness.explain_miss`: a rule, a route narrower than the strategy's design
width, or not explained), the time overhead (duration over the same mission without obstacles:
median and max); then every feasible miss with the replanner's own account and the reason found,
and the speed of a mission avoiding two obstacles against the plain one (the bench_replanner.py
pattern; the bar is 8x), with where that mission spends its CPU (:func:`avoiding_split`). ``--n`` placements per family (default 75: a family's Wilson interval
clears 95 % only with no miss, n / (n + 1.96²) >= 0.95, from n = 73 on; 1,800 runs, about
15-40 min of one core); ``--quick`` is 2. ``--strategies`` picks some of
:data:`ppbook.robustness.STRATEGIES` (comma-separated names).
"""

from __future__ import annotations

import argparse
import time

import ppbook as pp
from ppbook import robustness as rb


def _cpu_best_of(fn, repeat):
    """(best process CPU time [s], the last result): on a shared machine the CPU time of a run
    moves less with the other processes' load than its wall time."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t0)
    return best, out


def two_obstacle_speed(repeat=9):
    """Ratio of best-of-``repeat`` process CPU times: a 60 s mission avoiding two boxes / the
    plain mission, per strategy (the plain mission timed between the avoiding runs, so a change
    of the machine's load meets both; its best time of all is the baseline)."""
    length = 0.22 * 60.0
    path = pp.interpolate([[0.0, 0.0], [length, 0.0]], 60)
    boxes = [pp.Box((length / 3, 0.0), (0.4, 0.4)), pp.Box((2 * length / 3, 0.0), (0.4, 0.4))]
    plain_t = _cpu_best_of(lambda: pp.simulate(path), 2)[0]
    out = []
    for name, kw in rb.STRATEGIES.items():
        t, run = float("inf"), None
        for _ in range(repeat):
            once, run = _cpu_best_of(lambda: pp.simulate(path, obstacles=boxes, replan=True,
                                                         speed_replan=0.22, **kw), 1)
            t = min(t, once)
            plain_t = min(plain_t, _cpu_best_of(lambda: pp.simulate(path), 1)[0])
        out.append((name, t, run.metrics["stop_reason"], run.metrics["obstacles_avoided"]))
    return plain_t, [(name, t / plain_t, reason, avoided) for name, t, reason, avoided in out]


#: what :func:`avoiding_split` times: (label, owner, method); indented labels are parts of the
#: unindented one above them
SPLIT = (("lidar scans", "ppbook.lidar:Lidar", "scan"),
         ("replanner (every tick)", "ppbook.replanner:PathWatch", "step"),
         ("  detection (mode 0)", "ppbook.replanner:Replanner", "_detect"),
         ("  going round (mode changes)", "ppbook.replanner:Replanner", "_go_round"),
         ("  interpolating new segments", "ppbook.replanner:Replanner", "_new_span"),
         ("collision monitor", "ppbook.replanner:CollisionMonitor", "triggered"),
         ("world checks", "ppbook.world:World", "collides"),
         ("controller", "ppbook.controllers:PurePursuit", "step"),
         ("metrics", "ppbook.metrics:", "run_metrics"))


def avoiding_split(repeat=7):
    """Where the two-box mission of :func:`two_obstacle_speed` (strategy "modes") spends its CPU:
    (label, share of the run) per :data:`SPLIT` entry and the rest (the loop, setup, the log).

    Each timed method is wrapped to add up its thread CPU time; a wrapper's own cost per call
    (measured on an empty function) is taken off, and each total is the least of ``repeat``
    runs, as is the run's."""
    import collections
    import importlib

    length = 0.22 * 60.0
    path = pp.interpolate([[0.0, 0.0], [length, 0.0]], 60)
    boxes = [pp.Box((length / 3, 0.0), (0.4, 0.4)), pp.Box((2 * length / 3, 0.0), (0.4, 0.4))]
    clock = time.thread_time
    spent, calls = collections.Counter(), collections.Counter()

    def timed(fn, label):
        def wrapper(*args, **kwargs):
            t0 = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[label] += clock() - t0
                calls[label] += 1
        return wrapper

    empty = timed(lambda: None, "empty")
    t0 = clock()
    for _ in range(20000):
        empty()
    overhead = (clock() - t0) / 20000 - spent.pop("empty") / calls.pop("empty")  # outside the clock
    saved = []
    for label, owner, name in SPLIT:
        module, _, cls = owner.partition(":")
        obj = getattr(importlib.import_module(module), cls) if cls else importlib.import_module(module)
        saved.append((obj, name, getattr(obj, name)))
        setattr(obj, name, timed(getattr(obj, name), label))
    try:
        least, total = collections.defaultdict(lambda: float("inf")), float("inf")
        for _ in range(repeat + 1):                 # the first run compiles what is not cached
            spent.clear()
            calls.clear()
            t0 = clock()
            pp.simulate(path, obstacles=boxes, replan=True, speed_replan=0.22)
            run = clock() - t0 - overhead * sum(calls.values())
            total = min(total, run)
            for label, value in spent.items():
                least[label] = min(least[label], max(value - 0.5 * overhead * calls[label], 0.0))
    finally:
        for obj, name, fn in saved:
            setattr(obj, name, fn)
    shares = [(label, least[label] / total) for label, _, _ in SPLIT]
    rest = 1.0 - sum(share for label, share in shares if not label.startswith(" "))
    return shares + [("rest (loop, setup, log)", rest)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=75, help="placements per family")
    ap.add_argument("--strategies", help="comma-separated strategy names (default: all)")
    ap.add_argument("--quick", action="store_true", help="2 placements per family")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--figure", help="save the summary figure to this PNG")
    args = ap.parse_args(argv)
    n = 2 if args.quick else args.n
    import pandas as pd

    pd.set_option("display.width", 200)
    pd.set_option("display.max_columns", 20)
    pd.set_option("display.max_colwidth", 160)
    t0 = time.perf_counter()
    names = args.strategies.split(",") if args.strategies else list(rb.STRATEGIES)
    if not set(names) <= set(rb.STRATEGIES):
        ap.error(f"--strategies: unknown {sorted(set(names) - set(rb.STRATEGIES))}; pick from "
                 f"{list(rb.STRATEGIES)}")
    study = rb.robustness_study(n, seed=args.seed, strategies={k: rb.STRATEGIES[k] for k in names})
    wall = time.perf_counter() - t0
    s = study.summary()
    cols = ["strategy", "family", "feasible", "reached", "reached %", "95% low %", "95% high %",
            "collisions", "sim collisions", "overhead median", "overhead max"]
    print(f"{len(study.runs)} runs ({n} placements per family x {len(rb.FAMILIES)} families x "
          f"{len(names)} strategies) in {wall:.0f} s\n")
    print(s[cols].to_string(index=False, float_format=lambda v: f"{v:.1f}"))
    print("\nstop reasons of the feasible misses, and why (rule / narrow / not explained):")
    print(s.loc[s["misses"] != "", ["strategy", "family", "misses", "why"]].to_string(index=False))
    print(f"\nfeasible misses not explained: {int(s['unexplained'].sum())}")
    infeasible = study.runs[~study.runs["feasible"]].drop_duplicates(["family", "index"])
    print(f"\ninfeasible placements (no route for the circumscribed disc): {len(infeasible)}")
    misses = study.misses()
    print(f"\nevery feasible miss ({len(misses)}), the replanner's account and the reason found:")
    print(misses.to_string(index=False) if len(misses) else "(none)")
    plain_t, speed = two_obstacle_speed()
    print(f"\na 60 s mission avoiding two boxes against the plain mission ({plain_t * 1e3:.1f} ms of "
          f"CPU, best of 9, interleaved):")
    for name, ratio, reason, avoided in speed:
        print(f"  {name:20s} {ratio:5.1f}x ({reason}, {avoided} avoided)")
    print("where the modes' two-box mission spends its CPU:")
    for label, share in avoiding_split():
        print(f"  {label:32s} {100 * share:5.1f} %")
    if args.figure:
        import matplotlib

        matplotlib.use("Agg")
        study.plot().figure.savefig(args.figure, dpi=100)
        print(f"figure: {args.figure}")


if __name__ == "__main__":
    main()
