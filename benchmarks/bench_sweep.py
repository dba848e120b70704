"""Speed of ``pp.sweep``: a 1,000-run sweep on 2 workers, the batched cache files against the
previous release's path, in the same process; then the 200-run sweep of 60 s missions with 1 and
2 workers.

Run: ``python benchmarks/bench_sweep.py``.

1. The 1,000-run sweep (issue 17 §4, target <= 2 s on 2 workers): L (25 values, 0.2-0.5 m) x
   waypoint tolerance (10, 0.05-0.14 m) x law (2) x waypoint supply (2) on the L path, settings
   that reach the goal (a looping run lasts to its time limit), with a fresh cache folder each
   time. First what each run costs, one after another in this process (CPU time): the code
   before the compiled loop (``bench_sim.before``: the Python loop, nothing kept between runs)
   against now. Then the sweep on the shared pool of 2 workers, already running:
   ``previous`` is the previous release's engine (:func:`previous`: one cache file per run,
   written by this process, a read attempt per run, about four equal chunks per worker; the
   same run keys as now, which this release assembles 1.8x faster), ``new`` :func:`ppbook.sweep`
   as it is (a file per batch, chunks that shrink at the end); 4 repeats each, run alternately,
   each figure the least of its repeats. Beside the wall time, the CPU time of this process
   (keys, cache files, the table) and of each worker; ``idle estimate`` is what 2 idle cores
   would need, the largest of this process's CPU, the busiest worker's and half the total. Then
   the rerun from each cache. On a loaded machine the wall times count the other processes,
   and even the CPU times grow with the load (shared caches): the ratios and this process's
   CPU are the figures to read.
2. The 200-run grid of 60 s missions (a serpentine, no map): wall time and runs per second for
   1 and 2 workers, and the scaling ratio.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import ppbook as pp
from ppbook import sweeps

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


class PerRunFiles(sweeps._RunFiles):
    """The previous release's cache: every finished run its own file ``<key>.json``, written by
    the calling process as each batch's reply arrives; each run looked up by trying to read its
    file."""

    def write(self, records):
        for key, label, result in records:
            sweeps._write_cache(self.folder / f"{key}.json", key, label, result)

    def read(self, keys):
        found, damage = {}, []
        for key in keys:
            try:
                result = sweeps._read_cache(self.folder / f"{key}.json", key)
            except ValueError as exc:
                damage.append((self.folder / f"{key}.json", str(exc), [key]))
                continue
            if result is not None:
                found[key] = result
        return found, damage


def equal_chunks(todo, executor):
    """The previous release's schedule: about four equal chunks per worker, at most 64 tasks."""
    size = max(1, min(64, -(-len(todo) // (4 * sweeps._workers_of(executor)))))
    return [todo[i:i + size] for i in range(0, len(todo), size)]


@contextlib.contextmanager
def previous():
    """The previous release's sweep engine in this process: per-run cache files, equal chunks."""
    saved = sweeps._RunFiles, sweeps._batches
    sweeps._RunFiles, sweeps._batches = PerRunFiles, equal_chunks
    try:
        yield
    finally:
        sweeps._RunFiles, sweeps._batches = saved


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
    """Run ``fn()``; (its wall time [s], CPU time [s] of this process, of each of ``pool``'s
    workers, ``fn()``'s result). A pool not started yet is measured from its new workers' start."""
    pids = list(pool._processes)
    before_workers, before_self = [process_cpu(p) for p in pids], time.process_time()
    t0 = time.perf_counter()
    out = fn()
    wall, parent = time.perf_counter() - t0, time.process_time() - before_self
    started = {p: 0.0 for p in pool._processes if p not in pids}
    workers = {**dict(zip(pids, before_workers)), **started}
    return wall, parent, [process_cpu(p) - b for p, b in workers.items()], out


def sweep_in(scenario, pool):
    """``fn(cache)``: the 1,000-run sweep on ``pool`` into the folder ``cache``."""
    return lambda cache: pp.sweep(GRID_1000, scenario, executor=pool, cache_dir=cache,
                                  progress=False)


def in_fresh_folder(fn):
    """``fn(folder)`` in a new temporary folder, as a call without arguments."""
    def call():
        with tempfile.TemporaryDirectory() as folder:
            return fn(folder)
    return call


def show(name, measured, baseline=None):
    wall, parent, workers, _ = measured
    idle = max(parent, *workers, (parent + sum(workers)) / 2)
    ratio = "" if baseline is None else f"  {baseline[0] / wall:4.1f}x wall, " \
        f"{(baseline[1] + sum(baseline[2])) / (parent + sum(workers)):4.2f}x CPU"
    print(f"  {name:<34} wall {wall:5.2f} s   CPU: here {parent:5.2f} s, workers "
          + ", ".join(f"{w:4.2f}" for w in workers) + f" s -> idle estimate {idle:4.2f} s{ratio}")
    return idle


def best(measures):
    """Each figure's least over the repeats (the least disturbed by the load): the wall time,
    this process's CPU, the workers' CPU of the repeat where they used least; the last table."""
    walls, parents, workers, outs = zip(*measures)
    return min(walls), min(parents), min(workers, key=sum), outs[-1]


def thousand_runs():
    scenario = pp.get_scenario("l_path")
    runs = math.prod(len(v) for v in GRID_1000.values())
    print(f"{runs}-run sweep on the L path, 2 workers ({os.cpu_count()} cores visible, load "
          f"average {os.getloadavg()[0]:.1f})")
    old_run, new_run = per_run_cost(GRID_1000, scenario)
    print(f"  one run, one after another (CPU): {1000 * old_run:5.2f} ms before the compiled "
          f"loop, {1000 * new_run:5.2f} ms now ({old_run / new_run:.1f}x); 1,000 runs over 2 "
          f"workers: {runs * new_run / 2:.2f} s of each worker's time")

    sweeps._shutdown_pool()
    pool = sweeps.shared_pool(2)
    in_fresh_folder(lambda c: pp.sweep({"lookahead": [0.2, 0.3]}, scenario, executor=pool,
                                       cache_dir=c, progress=False))()      # the pool runs
    old, new = [], []
    for _ in range(4):
        with previous():
            old.append(cpu_split(in_fresh_folder(sweep_in(scenario, pool)), pool))
        new.append(cpu_split(in_fresh_folder(sweep_in(scenario, pool)), pool))
    print("  on the running shared pool (least of 4 alternate repeats, each figure):")
    old, new = best(old), best(new)
    show("previous (a file per run)", old)
    idle = show("new (a file per batch)", new, old)
    print(f"  target <= 2 s on 2 workers: idle estimate {idle:.2f} s -> {idle <= 2.0}; wall "
          f"{new[0]:.2f} s on this machine's load -> {new[0] <= 2.0}"
          f" (reached goal {new[3]['reached_goal'].mean():.0%})")

    print("  the rerun from the cache (all 1,000 runs read back):")
    reruns = {}
    pool = sweeps.shared_pool(2)
    for name, context in (("previous", previous), ("new", contextlib.nullcontext)):
        with context(), tempfile.TemporaryDirectory() as cache:
            sweep_in(scenario, pool)(cache)
            reruns[name] = best([cpu_split(lambda: sweep_in(scenario, pool)(cache), pool)
                                 for _ in range(3)])
            assert reruns[name][3].attrs["cached"] == runs
    show("previous (1,000 files)", reruns["previous"])
    show("new (batch files)", reruns["new"], reruns["previous"])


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
