"""The compute behind each notebook's findings, on a cold and on a warm study cache.

Run: ``python benchmarks/bench_notebooks.py [--modules n03 n06 ...] [--notebook 06] [--cache DIR]``.

For each lesson module ``ppbook.lessons.nXX_*`` a fresh Python process times ``findings()``
(every study behind the notebook's verdicts) with ``PPBOOK_CACHE`` on a new temporary folder
(cold: everything is simulated), then a second fresh process times it again on the same folder
(warm: what a second Run All, another pytest-xdist worker or a notebook kernel started by the
tests pays). Fresh processes, so no in-process memo counts; imports are not timed. Printed: cold,
warm and cold / warm per module, and the totals against the target (all nine notebooks'
compute <= 60 s on a warm cache, issue 17 §2).

``--notebook 06`` also executes that notebook twice with nbclient on one cache (PPBOOK_FAST=1)
and prints both wall times (the target: a second Run All of 06 <= 10 s).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MODULES = ("n00_overview", "n01_costmap_and_lazy_theta_star", "n02_interpolation_monotonicity",
           "n03_avoidance_geometry", "n04_replanner_modes", "n05_pure_pursuit_derivation",
           "n06_lookahead_and_tolerance_studies", "n07_pp_vs_pid", "n08_map_experiments")

_CHILD = """
import importlib, json, sys, time
mod = importlib.import_module("ppbook.lessons." + sys.argv[1])
t0 = time.perf_counter()
table = mod.findings()
print(json.dumps({"seconds": time.perf_counter() - t0, "verdicts": table.verdicts}))
"""


def findings_seconds(module: str, cache: str) -> tuple[float, dict]:
    """Wall time [s] of ``module.findings()`` in a fresh process on ``cache``, and its verdicts."""
    env = {**os.environ, "PPBOOK_CACHE": cache, "PPBOOK_FAST": "1", "MPLBACKEND": "Agg"}
    out = subprocess.run([sys.executable, "-c", _CHILD, module], env=env, check=True,
                         capture_output=True, text=True).stdout
    doc = json.loads(out.strip().splitlines()[-1])
    return doc["seconds"], doc["verdicts"]


def notebook_seconds(number: str, cache: str) -> float:
    """Wall time [s] of executing notebook ``number`` with nbclient on ``cache``."""
    import nbformat
    from nbclient import NotebookClient

    (path,) = (REPO / "notebooks").glob(f"{number}_*.ipynb")
    os.environ.update(PPBOOK_CACHE=cache, PPBOOK_FAST="1")
    nb = nbformat.read(path, as_version=4)
    t0 = time.perf_counter()
    NotebookClient(nb, timeout=1200, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    return time.perf_counter() - t0


def main(argv=None):
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--modules", nargs="*", default=None,
                      help="module prefixes, e.g. n03 n06 (default: all nine)")
    args.add_argument("--notebook", default=None, help="also execute this notebook twice, e.g. 06")
    args.add_argument("--cache", default=None,
                      help="use this cache folder instead of a new one (kept; the first column is "
                           "then the first call on it, not a cold one)")
    opts = args.parse_args(argv)
    modules = [m for m in MODULES if not opts.modules or any(m.startswith(p) for p in opts.modules)]
    total = {"cold": 0.0, "warm": 0.0}
    print(f"{'module':40s} {'cold [s]':>9s} {'warm [s]':>9s} {'cold/warm':>10s}  same verdicts")
    for module in modules:
        with tempfile.TemporaryDirectory(prefix="bench-notebooks-") as fresh:
            cache = opts.cache or fresh
            cold, v1 = findings_seconds(module, cache)
            warm, v2 = findings_seconds(module, cache)
        total["cold"] += cold
        total["warm"] += warm
        print(f"{module:40s} {cold:9.1f} {warm:9.2f} {cold / warm:9.0f}x  {v1 == v2}", flush=True)
    print(f"{'total':40s} {total['cold']:9.1f} {total['warm']:9.2f} "
          f"{total['cold'] / total['warm']:9.0f}x")
    if len(modules) == len(MODULES):
        print(f"all nine notebooks' compute on a warm cache <= 60 s: {total['warm'] <= 60}")
    if opts.notebook:
        with tempfile.TemporaryDirectory(prefix="bench-notebooks-") as cache:
            first = notebook_seconds(opts.notebook, cache)
            second = notebook_seconds(opts.notebook, cache)
        print(f"notebook {opts.notebook}: first Run All {first:.1f} s, second {second:.1f} s "
              f"({first / second:.1f}x); second <= 10 s: {second <= 10}")


if __name__ == "__main__":
    main()
