"""The one timing helper of the benchmark scripts (run them as ``python benchmarks/bench_*.py``)."""

from __future__ import annotations

import time


def best_of(fn, repeat=5):
    """Run ``fn`` ``repeat`` times; return (best wall time [s], the last result)."""
    times, out = [], None
    for _ in range(max(1, int(repeat))):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out
