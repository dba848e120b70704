"""Latency of every explorer of the workbook: a slider move -> the new PNG in the Image widget.

For each explorer (built as its notebook builds it), one slider is moved back and forth and
the callback is timed (median of ``REPEAT`` moves; ``continuous_update=False``, so one move is
one callback). The baseline, timed in the same process and the same callbacks, is the bare
matplotlib render of the same figure (``savefig`` to PNG, what any figure costs to show); the
ratio says how much the explorer adds on top (compute + plot + widget update). Moving back and
forth finds each setting computed already (explorers keep them); the "new setting" column moves
the slider to values never seen (one step further each time, as a key press in the browser
does), so it includes the computation.

The browser adds the PNG's trip over the websocket and its decode (a few ms for 50-100 kB);
tests/test_browser.py measures key press -> new image in Chromium.

``--baseline REF`` also builds every explorer from the package as of git ``REF`` (imported from
a temporary copy as another package) and times both in turn in this process: the last columns
give the old CPU time and new/old.

Run: ``python benchmarks/bench_widgets.py [--baseline main]``.
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import io
import os
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

import ppbook  # noqa: E402

REPEAT = 7
NEW_MOVES = 3
TARGET_MS = 150.0
"""Issue 15's target for a slider move, checked on the CPU time (the wall time of a loaded
machine includes waiting for a core)."""


def baseline_package(ref):
    """ppbook as of git ``ref``, imported from a temporary copy as the package ``ppbook_baseline``
    (its maps read from this repository's data/maps)."""
    root = Path(__file__).resolve().parents[1]
    archive = subprocess.run(["git", "-C", str(root), "archive", ref, "src/ppbook"],
                             capture_output=True, check=True).stdout
    folder = Path(tempfile.mkdtemp(prefix="ppbook-baseline-"))
    atexit.register(shutil.rmtree, folder, ignore_errors=True)
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    (folder / "src" / "ppbook").rename(folder / "src" / "ppbook_baseline")
    (folder / "data").symlink_to(root / "data")
    sys.path.insert(0, str(folder / "src"))
    return importlib.import_module("ppbook_baseline")


def explorers(pp=ppbook):
    """(notebook, name, explorer VBox, control key to move) for every explorer of the workbook,
    built with the package ``pp`` (this ppbook, or :func:`baseline_package`)."""
    def widgets(name):
        return importlib.import_module(f"{pp.__name__}.widgets.{name}")

    lessons = importlib.import_module(f"{pp.__name__}.lessons")
    avoidance, control, experiments, interpolation, maps, overview, planning, replanner, studies = (
        widgets(n) for n in ("avoidance", "control", "experiments", "interpolation", "maps",
                             "overview", "planning", "replanner", "studies"))
    gridmap = pp.load_map("default")
    costmap = pp.seed_costmap(gridmap)
    plan00 = pp.plan(costmap, (-5.5, -4.5), (-5.5, 6.2))
    plan02 = pp.plan(costmap, (0.0, 0.0), (1.0, 3.0))
    small = pp.planning.random_grid((16, 24), 0.2, seed=3, kind="rectangles")
    local07 = pp.interpolate(plan02.waypoints)
    yield "00", "lookahead_explorer (plan on map)", overview.lookahead_explorer(plan00, gridmap), "lookahead"
    yield "01", "costmap_explorer", maps.costmap_explorer(gridmap), "inflation_radius"
    yield "01", "planner_explorer", planning.planner_explorer(costmap, (-5.5, -4.5), (6.5, 7.0)), "cost_weight"
    yield "01", "inflation_planner_explorer", planning.inflation_planner_explorer(
        gridmap, (-5.5, -4.5), (6.5, 7.0)), "cost_weight"
    yield "01", "trace_explorer", planning.trace_explorer(small, (0, 0), (24, 16)), "step"
    yield "02", "triple_explorer", interpolation.triple_explorer(), "y1"
    yield "02", "density_explorer", interpolation.density_explorer(plan02.waypoints), "lookahead"
    yield "03", "geometry_explorer (avoidance)", avoidance.geometry_explorer(), "d"
    yield "03", "case_explorer", avoidance.case_explorer(), "b"
    yield "04", "replanner_explorer", replanner.replanner_explorer(), "x"
    yield "05", "geometry_explorer", control.geometry_explorer(), "bearing_deg"
    yield "05", "law_explorer (L path)", control.law_explorer(lessons.l_path()), "lookahead"
    import pandas as pd

    cells = pd.DataFrame([dict(scenario="l_path", law=law, target="seed", lookahead=L,
                               waypoint_tolerance=0.05)
                          for law in ("seed", "textbook") for L in (0.2, 0.3, 0.4, 0.5)])
    yield "06", "cell_explorer (sweep cell)", studies.cell_explorer(cells), "lookahead"
    yield "07", "gains_explorer", control.gains_explorer(lessons.L_PATH_WAYPOINTS), "kp"
    yield "07", "law_explorer (map path)", control.law_explorer(local07, gridmap=gridmap), "lookahead"
    yield "08", "experiment_explorer", experiments.experiment_explorer(), "s"


def _two_values(widget):
    """Two values one slider step either side of the default (a real move each time)."""
    value = widget.value
    step = getattr(widget, "step", None)
    if step is None:  # a dropdown: flip between its first two options
        options = [o[1] if isinstance(o, tuple) else o for o in widget.options]
        return options[0], options[1]
    up = min(widget.max, value + step)
    return value, (up if up != value else max(widget.min, value - step))


def measure(box, key, pp=ppbook):
    """(median callback [ms], median render [ms], PNG kB, CSS size, median CPU [ms]) over REPEAT
    moves back and forth, and the median callback and CPU [ms] of NEW_MOVES moves to new
    settings (``pp``: the package that built ``box``)."""
    _common = importlib.import_module(f"{pp.__name__}.widgets._common")
    renders = []
    original = _common.figure_png

    def timed(fig, **kwargs):
        t0 = time.perf_counter()
        out = original(fig, **kwargs)
        renders.append(time.perf_counter() - t0)
        return out

    widget = box.controls[key]
    a, b = _two_values(widget)
    totals, per_call, cpu = [], [], []
    _common.figure_png = timed
    try:
        for i in range(REPEAT):
            renders.clear()
            t0, c0 = time.perf_counter(), time.process_time()
            widget.value = b if i % 2 == 0 else a
            totals.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            per_call.append(sum(renders))
            if box.last_error is not None:
                raise box.last_error
    finally:
        _common.figure_png = original
    image = box.figures.children[0]
    size = f"{image.layout.width} x {image.layout.height}"
    fresh, fresh_cpu = [], []
    for value in _new_values(widget, NEW_MOVES, {a, b}):
        t0, c0 = time.perf_counter(), time.process_time()
        widget.value = value
        fresh.append(time.perf_counter() - t0)
        fresh_cpu.append(time.process_time() - c0)
        if box.last_error is not None:
            raise box.last_error
    return (1e3 * statistics.median(totals), 1e3 * statistics.median(per_call),
            len(image.value) / 1e3, size, 1e3 * statistics.median(cpu),
            1e3 * statistics.median(fresh) if fresh else float("nan"),
            1e3 * statistics.median(fresh_cpu) if fresh_cpu else float("nan"))


def _new_values(widget, n, seen):
    """Up to ``n`` slider values not in ``seen``: step by step up from the current one (then down)."""
    step = getattr(widget, "step", None)
    if step is None:
        options = [o[1] if isinstance(o, tuple) else o for o in widget.options]
        return [o for o in options if o not in seen][:n]
    out = []
    for direction in (1, -1):
        value = widget.value
        while len(out) < n and widget.min <= value + direction * step <= widget.max:
            value = round(value + direction * step, 9)
            if value not in seen:
                out.append(value)
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", metavar="REF", help="also time the explorers of git REF")
    args = parser.parse_args(argv)
    old = baseline_package(args.baseline) if args.baseline else None
    rows, olds = [], []
    pairs = zip(explorers(), explorers(old)) if old else ((e, None) for e in explorers())
    for (notebook, name, box, key), before in pairs:
        total, render, kb, size, cpu, fresh, fresh_cpu = measure(box, key)
        rows.append((notebook, name, key, total, render, total / render, kb, size, cpu, fresh,
                     fresh_cpu))
        if before is not None:       # the old explorer timed right after the new one
            olds.append(measure(before[2], before[3], old)[4])
    print(f"explorer latency: slider move -> new PNG (median of {REPEAT}); baseline = bare "
          f"matplotlib render of the same figure, same process; pixel ratio "
          f"{importlib.import_module('ppbook.widgets._common').PIXEL_RATIO}")
    print("CPU ms: the callback's CPU time in this process (on a busy, shared machine the wall "
          "time includes waiting for a core; the CPU time is what an idle core needs)")
    print(f"{'nb':<3} {'explorer':<34} {'slider':<17} {'callback ms':>11} {'CPU ms':>7} "
          f"{'render ms':>10} {'ratio':>6} {'new setting ms':>14} {'its CPU':>7} {'PNG kB':>7}  "
          f"{'CSS size':<16} {'CPU<150':<7}"
          + (f" {args.baseline + ' CPU ms':>12} {'new/old':>7}" if old else ""))
    for k, (notebook, name, key, total, render, ratio, kb, size, cpu, fresh, fresh_cpu) in enumerate(rows):
        ok = "yes" if cpu < TARGET_MS else "NO"
        print(f"{notebook:<3} {name:<34} {key:<17} {total:>11.0f} {cpu:>7.0f} {render:>10.0f} "
              f"{ratio:>6.2f} {fresh:>14.0f} {fresh_cpu:>7.0f} {kb:>7.0f}  {size:<16} {ok:<7}"
              + (f" {olds[k]:>12.0f} {cpu / olds[k]:>7.2f}" if old else ""))
    slow = [r for r in rows if r[8] >= TARGET_MS]
    print(f"{len(rows) - len(slow)} of {len(rows)} explorers answer a move back and forth in under "
          f"{TARGET_MS:.0f} ms of CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main())
