"""Cost of notebook 03's verdicts (the avoidance condition): one case, each study, the findings.

Fast mode never shrinks the data behind a verdict, so this is what CI and a student both pay.
Prints the best time of one avoided and one stopped case, then each study's wall time under
both rule sets (``variant="seed"`` and ``"ppbook"``), the knife-edge re-runs, and the number of
simulations (a case shared by two studies is simulated once: :func:`records` memoises it and
runs the rest on the shared process pool). The cache is a fresh temporary folder, so every
figure is a cold one.

Run: ``python benchmarks/bench_lessons_n03.py``.
"""

from __future__ import annotations

import os
import tempfile
import time

from _timing import best_of

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ["PPBOOK_CACHE"] = tempfile.mkdtemp(prefix="bench-n03-")   # a cold cache

from ppbook.lessons import n03_avoidance_geometry as n03  # noqa: E402


def main():
    for label, (b, d) in (("avoided (b = 0.5 m, d = 1.3 m)", (0.5, 1.3)),
                          ("stopped (b = 1.0 m, d = 0.8 m)", (1.0, 0.8))):
        t, run = best_of(lambda: n03.simulate_case(b, d), repeat=3)
        print(f"one case, {label}: {t * 1e3:.0f} ms ({run.metrics['ticks']} ticks)")
    total = time.perf_counter()
    studies = {}
    for variant in n03.VARIANTS:
        parts = {}
        for name, fn in (("grid", n03.designed_grid), ("design", n03.design_sweep),
                         ("family", n03.random_family), ("alpha", n03.alpha_sweep)):
            t0 = time.perf_counter()
            parts[name] = fn(variant)
            print(f"{variant:>6} {name:>6}: {len(parts[name].table):3d} cases, "
                  f"{time.perf_counter() - t0:5.1f} s")
        studies[variant] = n03.Studies(variant, **parts)
    t0 = time.perf_counter()
    edge = n03.knife_edge([*list(studies["seed"])[:3], *list(studies["ppbook"])[:3]])
    print(f"knife edge: {len(edge)} failures re-run twice, {time.perf_counter() - t0:.1f} s")
    t0 = time.perf_counter()
    table = n03.findings(studies["seed"], studies["ppbook"], edge)
    print(f"findings from the studies: {1e3 * (time.perf_counter() - t0):.0f} ms; "
          f"{len(table)} verdicts")
    print(f"total {time.perf_counter() - total:.0f} s, {len(n03._RECORDS)} simulations")


if __name__ == "__main__":
    main()
