"""Speed of ``pp.sweep``: a 200-run sweep of 60 s missions with 1 and 2 worker processes, and
its cached rerun.

Run: ``python benchmarks/bench_sweep.py``. The grid is L (10 values) x waypoint tolerance (5) x
law (2) x waypoint supply (2) on a serpentine whose length takes 60 s at 0.22 m/s (no map, no
obstacles). Each timing includes starting the worker processes (each imports ppbook and
numpy/scipy/pandas once). Printed: wall time and runs per second for 1 and 2 workers, the
scaling ratio (2 workers against 1), and the cached rerun against the first 2-worker run.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import ppbook as pp

GRID = {
    "lookahead": [0.1, 0.14, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5],
    "waypoint_tolerance": [0.02, 0.05, 0.1, 0.15, 0.3],
    "law": ["seed", "textbook"],
    "target": ["seed", "continuous"],
}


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


def main():
    scenario = sixty_second_scenario()
    runs = math.prod(len(v) for v in GRID.values())
    print(f"{runs}-run sweep, mission: {scenario.simulate().metrics['time_to_goal']:.1f} s at "
          f"the default L; {os.cpu_count()} cores visible")
    rates = {}
    for workers in (1, 2):
        with ProcessPoolExecutor(workers) as ex:
            seconds, df = timed(lambda: pp.sweep(GRID, scenario, executor=ex, progress=False))
        rates[workers] = runs / seconds
        print(f"  {workers} worker{'s' if workers > 1 else ' '}: {seconds:6.2f} s  "
              f"{rates[workers]:6.1f} runs/s  (reached goal {df['reached_goal'].mean():.0%}, "
              f"mean simulated {df['duration'].mean():.1f} s)")
    print(f"  scaling 2 workers / 1 worker: {rates[2] / rates[1]:.2f}x")
    with tempfile.TemporaryDirectory() as cache:
        first, _ = timed(lambda: pp.sweep(GRID, scenario, cache_dir=cache, progress=False))
        again, df = timed(lambda: pp.sweep(GRID, scenario, cache_dir=cache, progress=False))
    print(f"  first run with the cache (default pool): {first:6.2f} s; cached rerun: {again:6.3f} s "
          f"({df.attrs['cached']} runs from the cache) -> {first / again:.0f}x faster")
    print(f"  under 20 s on 2 workers: {runs / rates[2] < 20}")


if __name__ == "__main__":
    main()
