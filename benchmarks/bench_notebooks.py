"""The compute behind each notebook's findings, on a cold and on a warm study cache.

Run: ``python benchmarks/bench_notebooks.py [--modules n03 n06 ...] [--notebook 06] [--cache DIR]``.

For each lesson module ``ppbook.lessons.nXX_*`` a fresh Python process times ``findings()``
(every study behind the notebook's verdicts) with ``PPBOOK_CACHE`` on a new temporary folder
(cold: everything is simulated), then a second fresh process times it again on the same folder
(warm: what a second Run All, another pytest-xdist worker or a notebook kernel started by the
tests pays). Fresh processes, so no in-process memo counts; imports are not timed. Printed: cold,
warm and cold / warm per module, and the totals against the target (all nine notebooks'
compute <= 60 s on a warm cache, issue 17 §2).

``--notebook 06`` also executes that notebook twice with nbclient on one cache (PPBOOK_FAST=1;
``--full``: the full mode, a student's Run All) and prints both wall times and their cells' CPU
(the target: a second Run All of 06 <= 10 s).

``--cells [NN ...]`` executes each notebook (default all nine) with nbclient twice on one cache
(the first run fills it) and times the second, warm run cell by cell in the kernel: wall and
CPU time (the kernel process, its threads and its worker processes), the kernel's start, and
in a fresh process ``import ppbook`` and the numba kernels' load from their cache
(``ppbook.warmup``). Printed: each notebook's warm total and its slowest cells (``--top``),
then the slowest cells of all. PPBOOK_FAST=1 as the tests use it; ``--full`` runs the full mode
(the target of issue 17 §2: all nine notebooks <= 60 s of compute on a warm cache).
``--sample`` adds what the kernel spent its cells on (its stack sampled every 5 ms: imports,
numba, figures, checks, studies, ...).

``--compare-inline [NN ...]`` executes each notebook warm with and without its
``pp.plots.inline_figures()`` line (ppbook's canvas for the inline figures), alternating, and
prints the cells' CPU of both and their ratio.
"""

from __future__ import annotations

import argparse
import json
import warnings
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


def notebook_seconds(number: str, cache: str, *, full: bool = False) -> tuple[float, float]:
    """Executing notebook ``number`` with nbclient on ``cache``: wall time [s] of the whole
    execution (the kernel's start included) and the sum of its cells' CPU times [s]."""
    run = timed_cells(number, cache, full=full)
    return run["total"], sum(c[2] for c in run["cells"])


#: registered in the kernel before the notebook's cells: each cell's wall and CPU time [s] (the
#: kernel, its threads, its live and its finished worker processes)
_TIMER = """
def _ppbook_bench_timer(profile_dir):
    import cProfile, time, psutil
    me, records, start = psutil.Process(), [], {}

    def cpu():
        t = me.cpu_times()
        live = 0.0
        for child in me.children(recursive=True):
            try:
                c = child.cpu_times()
                live += c.user + c.system
            except psutil.Error:
                pass
        return t.user + t.system + t.children_user + t.children_system + live

    def pre(info):
        if profile_dir:
            start["profile"] = cProfile.Profile()
            start["profile"].enable()
        start.update(wall=time.perf_counter(), cpu=cpu())

    def post(result):
        if start:  # not the cell that registers the timer
            records.append((time.perf_counter() - start["wall"], cpu() - start["cpu"]))
            if profile_dir:
                start["profile"].disable()
                start["profile"].dump_stats(f"{profile_dir}/cell{len(records):03d}.prof")

    ip = get_ipython()
    ip.events.register("pre_run_cell", pre)
    ip.events.register("post_run_cell", post)
    return records
_ppbook_bench_records = _ppbook_bench_timer(%r)
"""
_REPORT = "import json; print(json.dumps(_ppbook_bench_records))"

#: registered in the kernel with ``--sample``: a thread that looks at the main thread's stack
#: every few ms and counts what it is doing (the first category whose marker is on the stack)
_SAMPLER = """
def _ppbook_bench_sampler(interval):
    import collections, sys, threading, time
    main, counts = threading.main_thread().ident, collections.Counter()
    markers = %r

    def what(frame):
        names = []
        while frame is not None:
            names.append(frame.f_code.co_filename + ":" + frame.f_code.co_name)
            frame = frame.f_back
        stack = "\\n".join(names)
        if "interactiveshell.py:run_cell" not in stack:
            return None                                 # idle between cells
        for label, needles in markers:
            if any(n in stack for n in needles):
                return label
        for name in names:                  # innermost first: the package it is in
            for root in ("site-packages/", "src/ppbook/"):
                if root in name:
                    return "other: " + name.split(root)[1].split("/")[0].split(":")[0]
        return "other"

    def loop():
        while True:
            time.sleep(interval)
            frame = sys._current_frames().get(main)
            label = what(frame) if frame is not None else None
            if label is not None:
                counts[label] += 1

    threading.Thread(target=loop, daemon=True).start()
    return counts
_ppbook_bench_samples = _ppbook_bench_sampler(0.005)
"""
_SAMPLE_REPORT = "import json; print(json.dumps(dict(_ppbook_bench_samples)))"
#: ``--sample``'s categories, first match wins (a marker: part of a frame's "file:function")
SAMPLE_CATEGORIES = (
    ("import", ("<frozen importlib._bootstrap>:_find_and_load",)),
    ("numba load/compile", ("numba/core/dispatcher.py:",)),
    ("exercises.check", ("ppbook/exercises/_grader.py:grade",)),
    ("figure: print (inline PNG)", ("pylabtools.py:print_figure",)),
    ("figure: pyplot's redraw / layout", ("matplotlib/pyplot.py:_draw_all_if_interactive",
                                          "ppbook/plots/inline.py:_lay_out_changed_figures")),
    ("figure: explorers' PNG", ("ppbook/widgets/_common.py:figure_png",)),
    ("figure: plotting", ("/ppbook/plots/", "matplotlib/axes/", "matplotlib/pyplot.py:subplots",
                          "matplotlib/figure.py:")),
    ("pandas display", ("pandas/io/formats/",)),
    ("widgets", ("ipywidgets/",)),
    ("sweeps / studies", ("ppbook/sweeps.py:",)),
    ("simulation", ("ppbook/sim.py:", "ppbook/replanner.py:")),
)

_IMPORT_CHILD = """
import importlib, json, time
t0 = time.perf_counter(); c0 = time.process_time()
import ppbook
for name in ("sim", "planning", "replanner", "analysis", "lessons", "plots.maps",
             "plots.replanner", "widgets.control"):
    importlib.import_module("ppbook." + name)
import matplotlib.pyplot
t1 = time.perf_counter(); c1 = time.process_time()
ppbook.warmup()
t2 = time.perf_counter(); c2 = time.process_time()
print(json.dumps({"import": [t1 - t0, c1 - c0], "kernels": [t2 - t1, c2 - c1]}))
"""


def _notebook_path(number: str) -> Path:
    (path,) = (REPO / "notebooks").glob(f"{number}_*.ipynb")
    return path


def timed_cells(number: str, cache: str, *, full: bool = False, profile: str | None = None,
                sample: bool = False, without: str | None = None) -> dict:
    """Execute notebook ``number`` with nbclient on ``cache``, as tests/test_notebooks.py does
    (the inline backend, widget state stored); returns the kernel's start [s] and, per code
    cell, ``(index, wall [s], cpu [s], first source line)``. With ``profile`` (a folder), each
    cell's cProfile statistics go to ``profile/cellKKK.prof`` (K counts the code cells from 1).
    With ``sample``, also ``samples``: what the kernel's main thread was doing, sampled every
    5 ms (:data:`SAMPLE_CATEGORIES` -> count). ``without``: the notebook's code lines that start
    with it are left out (``--compare-inline``)."""
    import nbformat
    from nbclient import NotebookClient

    path = _notebook_path(number)
    env = {"PPBOOK_CACHE": cache, "MPLBACKEND": "module://matplotlib_inline.backend_inline"}
    saved = {k: os.environ.get(k) for k in (*env, "PPBOOK_FAST")}
    os.environ.update(env)
    if full:
        os.environ.pop("PPBOOK_FAST", None)
    else:
        os.environ["PPBOOK_FAST"] = "1"
    nb = nbformat.read(path, as_version=4)
    warnings.filterwarnings("ignore", message="Cell is missing an id field")
    if without:
        for cell in nb.cells:
            if cell.cell_type == "code":
                cell.source = "\n".join(line for line in cell.source.split("\n")
                                        if not line.startswith(without))
    code = [(i, c.source) for i, c in enumerate(nb.cells) if c.cell_type == "code"]
    head = [nbformat.v4.new_code_cell(_TIMER % profile)]
    tail = [nbformat.v4.new_code_cell(_REPORT)]
    if sample:
        head.append(nbformat.v4.new_code_cell(_SAMPLER % (SAMPLE_CATEGORIES,)))
        tail.append(nbformat.v4.new_code_cell(_SAMPLE_REPORT))
    nb.cells = head + nb.cells + tail
    times = {}
    client = NotebookClient(nb, timeout=1200, kernel_name="python3", store_widget_state=True,
                            resources={"metadata": {"path": str(path.parent)}},
                            on_notebook_start=lambda **_: times.setdefault(
                                "ready", time.perf_counter()))
    try:
        t0 = time.perf_counter()
        client.execute()
        total = time.perf_counter() - t0
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    def printed(cell):
        return "".join(o.get("text", "") for o in cell.outputs if o.get("name") == "stdout")

    records = json.loads(printed(nb.cells[-len(tail)]))
    if sample:
        samples = json.loads(printed(nb.cells[-1]))
        records = records[1:]                       # the sampler's own cell
    assert len(records) == len(code), (len(records), len(code))
    cells = [(i, wall, cpu, (src.strip().splitlines() or [""])[0][:60])
             for (i, src), (wall, cpu) in zip(code, records)]
    out = {"kernel_start": times["ready"] - t0, "total": total, "cells": cells}
    if sample:
        out["samples"] = samples
    return out


def import_seconds() -> dict:
    """Wall and CPU [s] of ``import ppbook`` with the modules a notebook uses (the package is
    lazy: numpy, pandas, matplotlib, numba come with them) and of loading every numba kernel from its cache
    (``ppbook.warmup``, run once first so the cache is warm), each in a fresh process."""
    run = lambda: json.loads(subprocess.run(  # noqa: E731
        [sys.executable, "-c", _IMPORT_CHILD], check=True, capture_output=True,
        text=True, env={**os.environ, "MPLBACKEND": "Agg"}).stdout.strip().splitlines()[-1])
    run()
    return run()


def cells_report(numbers, *, full=False, top=5, profile=None, sample=False):
    """Print each notebook's warm execution cell by cell (see the module's docstring); with
    ``sample``, also what the kernel spent its cells on (:data:`SAMPLE_CATEGORIES`)."""
    mode = "full mode" if full else "PPBOOK_FAST=1"
    fixed = import_seconds()
    print(f"fresh process: import ppbook and its modules {fixed['import'][0]:.2f} s wall / "
          f"{fixed['import'][1]:.2f} s CPU; numba kernels from their cache (ppbook.warmup) "
          f"{fixed['kernels'][0]:.2f} s / {fixed['kernels'][1]:.2f} s CPU")
    print(f"warm cache, {mode}: per notebook, the second nbclient execution")
    every, sums, shares = [], {"wall": 0.0, "cpu": 0.0, "start": 0.0}, {}
    for number in numbers:
        with tempfile.TemporaryDirectory(prefix="bench-notebooks-") as cache:
            cold = timed_cells(number, cache, full=full)
            folder = None
            if profile:
                folder = Path(profile) / number
                folder.mkdir(parents=True, exist_ok=True)
            warm = timed_cells(number, cache, full=full, profile=folder and str(folder),
                               sample=sample)
        wall = sum(c[1] for c in warm["cells"])
        cpu = sum(c[2] for c in warm["cells"])
        sums["wall"] += wall
        sums["cpu"] += cpu
        sums["start"] += warm["kernel_start"]
        print(f"{number}: cells {wall:6.1f} s wall / {cpu:6.1f} s CPU (first run "
              f"{sum(c[1] for c in cold['cells']):.1f} s wall); kernel start "
              f"{warm['kernel_start']:.1f} s; nbclient in all {warm['total']:.1f} s", flush=True)
        for index, w, c, line in sorted(warm["cells"], key=lambda r: -r[2])[:top]:
            print(f"    cell {index:3d}: {w:6.2f} s wall {c:6.2f} s CPU  {line}")
        if sample:
            counts = warm["samples"]
            n = sum(counts.values()) or 1
            for label, k in sorted(counts.items(), key=lambda kv: -kv[1]):
                shares[label] = shares.get(label, 0.0) + k / n * cpu
            print("    spent on (share of the samples): " + ", ".join(
                f"{label} {100 * k / n:.0f} %" for label, k in
                sorted(counts.items(), key=lambda kv: -kv[1])), flush=True)
        every += [(number, *cell) for cell in warm["cells"]]
    print(f"all: cells {sums['wall']:.1f} s wall / {sums['cpu']:.1f} s CPU, kernel starts "
          f"{sums['start']:.1f} s")
    if shares:
        print("all: the cells' CPU by what the kernel was doing (each notebook's samples "
              "weighted by its CPU): " + ", ".join(
                  f"{label} {sec:.1f} s" for label, sec in sorted(shares.items(),
                                                                  key=lambda kv: -kv[1])))
    if len(numbers) == len(MODULES):
        print(f"all nine notebooks ({mode}) <= 60 s of compute on a warm cache: "
              f"{sums['cpu'] <= 60}")
    print(f"the {top * 2} slowest cells (CPU):")
    for number, index, w, c, line in sorted(every, key=lambda r: -r[3])[:top * 2]:
        print(f"  {number} cell {index:3d}: {w:6.2f} s wall {c:6.2f} s CPU  {line}")


INLINE_LINE = "pp.plots.inline_figures()"
"""The setup line of every notebook that draws its figures on ppbook's canvas."""


def compare_inline(numbers, *, full=False, repeats=2):
    """Print, per notebook, its warm cells' CPU with and without its :data:`INLINE_LINE` (the
    two alternating, ``repeats`` each, the least of each cell's times summed) and the ratio."""
    mode = "full mode" if full else "PPBOOK_FAST=1"
    print(f"warm cache, {mode}: cells' CPU without / with {INLINE_LINE} (least of {repeats} "
          f"alternating runs per cell)")
    totals = [0.0, 0.0]
    for number in numbers:
        with tempfile.TemporaryDirectory(prefix="bench-notebooks-") as cache:
            timed_cells(number, cache, full=full)                 # fills the cache
            runs = {INLINE_LINE: [], None: []}
            for k in range(repeats):
                for without in ((INLINE_LINE, None) if k % 2 == 0 else (None, INLINE_LINE)):
                    runs[without].append([c[2] for c in timed_cells(
                        number, cache, full=full, without=without)["cells"]])
        plain, ours = (sum(min(cell) for cell in zip(*runs[w])) for w in (INLINE_LINE, None))
        totals[0] += plain
        totals[1] += ours
        print(f"{number}: {plain:6.1f} s -> {ours:6.1f} s CPU ({ours / plain:.2f}x)", flush=True)
    print(f"all: {totals[0]:.1f} s -> {totals[1]:.1f} s CPU ({totals[1] / totals[0]:.2f}x)")


def main(argv=None):
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--modules", nargs="*", default=None,
                      help="module prefixes, e.g. n03 n06 (default: all nine)")
    args.add_argument("--notebook", default=None, help="also execute this notebook twice, e.g. 06")
    args.add_argument("--cache", default=None,
                      help="use this cache folder instead of a new one (kept; the first column is "
                           "then the first call on it, not a cold one)")
    args.add_argument("--cells", nargs="*", default=None,
                      help="time each notebook's warm execution cell by cell, e.g. 01 06 "
                           "(no number: all nine); skips the findings() table")
    args.add_argument("--full", action="store_true",
                      help="--cells and --notebook in full mode (no PPBOOK_FAST)")
    args.add_argument("--profile", default=None,
                      help="--cells: write each warm cell's cProfile statistics to "
                           "PROFILE/NN/cellKKK.prof")
    args.add_argument("--top", type=int, default=5, help="--cells: slowest cells shown per notebook")
    args.add_argument("--sample", action="store_true",
                      help="--cells: sample the kernel's stack every 5 ms and print what its "
                           "cells spent their time on (imports, numba, figures, checks, ...)")
    args.add_argument("--compare-inline", nargs="*", default=None,
                      help="each notebook's warm cells' CPU with and without its "
                           "inline_figures() line, alternating (no number: all nine)")
    args.add_argument("--repeats", type=int, default=2, help="--compare-inline: runs of each")
    opts = args.parse_args(argv)
    if opts.compare_inline is not None:
        compare_inline(opts.compare_inline or [m[1:3] for m in MODULES], full=opts.full,
                       repeats=opts.repeats)
        return
    if opts.cells is not None:
        numbers = opts.cells or [m[1:3] for m in MODULES]
        cells_report(numbers, full=opts.full, top=opts.top, profile=opts.profile,
                     sample=opts.sample)
        return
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
        mode = "full mode" if opts.full else "PPBOOK_FAST=1"
        with tempfile.TemporaryDirectory(prefix="bench-notebooks-") as cache:
            first, first_cpu = notebook_seconds(opts.notebook, cache, full=opts.full)
            second, second_cpu = notebook_seconds(opts.notebook, cache, full=opts.full)
        print(f"notebook {opts.notebook} ({mode}): first Run All {first:.1f} s "
              f"({first_cpu:.1f} s CPU in its cells), second {second:.1f} s ({second_cpu:.1f} s "
              f"CPU; {first / second:.1f}x); second <= 10 s: {second <= 10}")


if __name__ == "__main__":
    main()
