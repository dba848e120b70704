"""Speed of ``pp.sweep``: a 1,000-run sweep on 2 workers, the batched path against the old one,
in the same process; then the 200-run sweep of 60 s missions with 1 and 2 workers.

Run: ``python benchmarks/bench_sweep.py``.

1. The 1,000-run sweep (issue 17 §4, target <= 2 s on 2 workers): L (25 values, 0.2-0.5 m) x
   waypoint tolerance (10, 0.05-0.14 m) x law (2) x waypoint supply (2) on the L path, settings
   that reach the goal (a looping run lasts to its time limit), with a fresh cache folder each
   time. First what each run costs, one after another in this process (CPU time): the code
   before the compiled loop (``bench_sim.before``: the Python loop, nothing kept between runs)
   against now. ``old path`` is the engine before batching, rebuilt here as the baseline and run
   with that code before: a new pool of 2 processes per call (forked, so it inherits it), one
   submission and one reply per run, one cache file written per reply. ``new, first call`` is
   :func:`ppbook.sweep` starting the shared pool (:func:`ppbook.sweeps.shared_pool`); ``new, pool
   reused`` is a second call that finds the pool running; ``cached rerun`` reads all 1,000 files
   back. Each is the best of 2; the ratios are old / new. On a loaded machine the wall times
   count the other processes too: the per-run CPU times are the load-free figures.
2. The 200-run grid of 60 s missions (a serpentine, no map): wall time and runs per second for
   1 and 2 workers, and the scaling ratio.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import ppbook as pp
from ppbook import sweeps

from _timing import best_of
from bench_sim import before

GRID_1000 = {       # settings that reach the goal (a looping run lasts to its time limit)
    "lookahead": [round(float(x), 3) for x in np.linspace(0.2, 0.5, 25)],
    "waypoint_tolerance": [round(0.05 + 0.01 * k, 2) for k in range(10)],
    "law": ["seed", "textbook"],
    "target": ["seed", "continuous"],
}

GRID = {
    "lookahead": [0.1, 0.14, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5],
    "waypoint_tolerance": [0.02, 0.05, 0.1, 0.15, 0.3],
    "law": ["seed", "textbook"],
    "target": ["seed", "continuous"],
}


def old_sweep(grid, scenario, cache_dir, workers=2):
    """The engine before batching (the baseline): a fresh pool per call, one submission per run,
    one cache file written as each run's reply arrives."""
    import itertools

    names = list(grid)
    combos = [dict(zip(names, v)) for v in itertools.product(*grid.values())]
    tasks = [(scenario, p, sweeps.run_key(scenario, p)) for p in combos]
    results = [None] * len(tasks)
    with cf.ProcessPoolExecutor(workers) as pool:
        futures = {pool.submit(sweeps.run_one, s, p): i for i, (s, p, _) in enumerate(tasks)}
        for future in cf.as_completed(futures):
            i = futures[future]
            s, p, key = tasks[i]
            results[i] = future.result()
            label = {"scenario": s.name, "params": {k: repr(v) for k, v in p.items()}}
            sweeps._write_cache(Path(cache_dir) / f"{key}.json", key, label, results[i])
    return results


def sixty_second_scenario(seconds=60.0, speed=pp.robot.RobotParams.max_speed):
    """A serpentine of 0.5 m amplitude and 4 m wavelength, as 33 global waypoints, whose
    polyline takes ``seconds`` at ``speed``."""
    x = np.linspace(0.0, 1.0, 33)
    shape = np.column_stack([x, 0.5 * np.sin(2 * np.pi * x * 2.5)])
    target = speed * seconds
    scale = 1.0
    for _ in range(30):        # the x extent that makes the polyline ``target`` long
        pts = shape * [scale, 1.0]
        length = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
        scale *= target / length
    pts = np.round(shape * [scale, 1.0], 4)
    return pp.Scenario("sixty_seconds", waypoints=[tuple(p) for p in pts], params={"method": "linear"},
                       description="60 s serpentine (benchmark)")


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def per_run_cost(grid, scenario, every=5):
    """CPU time [s] of one run of ``grid`` on ``scenario`` (every ``every``-th combination, one
    after another in this process): with the code before the compiled loop, and now."""
    import itertools

    combos = [dict(zip(grid, v)) for v in itertools.product(*grid.values())][::every]

    def runs():
        t0 = time.process_time()
        for p in combos:
            sweeps.run_one(scenario, p)
        return (time.process_time() - t0) / len(combos)

    runs()
    with before():
        old = min(runs() for _ in range(2))
    return old, min(runs() for _ in range(2))


def process_cpu(pid) -> float:
    """CPU time [s] (user + system) a process has used so far (Linux ``/proc``; nan elsewhere)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return math.nan
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def cpu_split(fn, pool):
    """Run ``fn()``; (CPU time [s] of this process, of each of ``pool``'s workers) it took."""
    pids = list(pool._processes)
    before_workers, before_self = [process_cpu(p) for p in pids], time.process_time()
    fn()
    return (time.process_time() - before_self,
            [process_cpu(p) - b for p, b in zip(pids, before_workers)])


def thousand_runs():
    scenario = pp.get_scenario("l_path")
    runs = math.prod(len(v) for v in GRID_1000.values())
    print(f"{runs}-run sweep on the L path, 2 workers ({os.cpu_count()} cores visible)")
    old_run, new_run = per_run_cost(GRID_1000, scenario)
    print(f"  one run, one after another (CPU): {1000 * old_run:5.2f} ms before, "
          f"{1000 * new_run:5.2f} ms now ({old_run / new_run:.1f}x); 1,000 runs over 2 workers: "
          f"{runs * new_run / 2:.2f} s of each worker's time (was {runs * old_run / 2:.2f} s)")

    def fresh(fn):
        def call():
            with tempfile.TemporaryDirectory() as cache:
                return fn(cache)
        return call

    with before():
        old, _ = best_of(fresh(lambda c: old_sweep(GRID_1000, scenario, c)), repeat=2)
    sweeps._shutdown_pool()
    first, _ = timed(fresh(lambda c: pp.sweep(GRID_1000, scenario, executor=sweeps.shared_pool(2),
                                              cache_dir=c, progress=False)))
    reused, df = best_of(fresh(lambda c: pp.sweep(GRID_1000, scenario,
                                                  executor=sweeps.shared_pool(2), cache_dir=c,
                                                  progress=False)), repeat=2)
    parent, workers = cpu_split(fresh(lambda c: pp.sweep(
        GRID_1000, scenario, executor=sweeps.shared_pool(2), cache_dir=c, progress=False)),
        sweeps.shared_pool(2))
    with tempfile.TemporaryDirectory() as cache:
        pp.sweep(GRID_1000, scenario, executor=sweeps.shared_pool(2), cache_dir=cache,
                 progress=False)
        again, hit = best_of(lambda: pp.sweep(GRID_1000, scenario, cache_dir=cache,
                                              progress=False), repeat=2)
    print(f"  old path (pool per call, a submission per run): {old:6.2f} s")
    print(f"  new, first call (starts the shared pool):       {first:6.2f} s  "
          f"{old / first:4.1f}x faster")
    print(f"  new, pool reused:                               {reused:6.2f} s  "
          f"{old / reused:4.1f}x faster  (reached goal {df['reached_goal'].mean():.0%})")
    print(f"  cached rerun ({hit.attrs['cached']} runs from the cache):      {again:6.2f} s  "
          f"{old / again:4.0f}x faster")
    print(f"  target <= 2 s on 2 workers (pool reused): {reused <= 2.0} "
          f"(wall time on this machine's load)")
    idle = max(max(workers), (parent + sum(workers)) / 2)
    print(f"  its CPU time: this process {parent:.2f} s (tasks, cache files, table), workers "
          + ", ".join(f"{w:.2f} s" for w in workers)
          + f" -> at least {idle:.2f} s of wall time on 2 idle cores (target 2 s)")


def sixty_second_missions():
    scenario = sixty_second_scenario()
    runs = math.prod(len(v) for v in GRID.values())
    print(f"{runs}-run sweep, mission: {scenario.simulate().metrics['time_to_goal']:.1f} s at "
          f"the default L")
    rates = {}
    for workers in (1, 2):
        with cf.ProcessPoolExecutor(workers) as ex:
            seconds, df = timed(lambda: pp.sweep(GRID, scenario, executor=ex, progress=False))
        rates[workers] = runs / seconds
        print(f"  {workers} worker{'s' if workers > 1 else ' '}: {seconds:6.2f} s  "
              f"{rates[workers]:6.1f} runs/s  (reached goal {df['reached_goal'].mean():.0%}, "
              f"mean simulated {df['duration'].mean():.1f} s)")
    print(f"  scaling 2 workers / 1 worker: {rates[2] / rates[1]:.2f}x")


def main():
    thousand_runs()
    sixty_second_missions()


if __name__ == "__main__":
    main()
