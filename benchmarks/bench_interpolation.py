"""Speed of ``pp.interpolate`` on a long path against a per-piece Python loop (the seed's style).

The baseline walks the waypoints exactly as ``method="seed"`` does, but builds one
``scipy.interpolate.CubicSpline`` per triple and samples every piece by arc length in its own
Python iteration (dense table + ``np.interp``), as the seed's ``interpolar()`` loops over pieces.
Both run in this process; the script prints the measured times and their ratio.

Run: ``python benchmarks/bench_interpolation.py [n_waypoints]``
"""

from __future__ import annotations

from _timing import best_of

import sys

import numpy as np
from scipy.interpolate import CubicSpline

import ppbook as pp
from ppbook.interpolation import monotonicity_case


def zigzag_path(n, seed=0):
    """A random any-angle-like path: n waypoints, 0.2-3 m segments, turns up to 120 deg."""
    rng = np.random.default_rng(seed)
    heading = np.cumsum(rng.uniform(-2.1, 2.1, n - 1))
    step = rng.uniform(0.2, 3.0, n - 1)
    return np.vstack([[0.0, 0.0], np.cumsum(np.c_[step * np.cos(heading), step * np.sin(heading)], axis=0)])


def per_piece_loop(w, points_per_m):
    """The baseline: one Python iteration (and one spline object) per piece."""
    out, i = [w[0][None]], 0
    while i < len(w) - 1:
        case = monotonicity_case(*w[i:i + 3]) if i + 2 < len(w) else "neither"
        if case == "neither":
            knots, f, axis = w[i:i + 2], None, None
            i += 1
        else:
            axis = 0 if case == "x-monotone" else 1
            knots = w[i:i + 3]
            order = np.argsort(knots[:, axis])
            f = CubicSpline(knots[order, axis], knots[order, 1 - axis])
            i += 2
        for a, b in zip(knots[:-1], knots[1:]):
            if f is None:
                dense = a + np.linspace(0, 1, 2)[:, None] * (b - a)
            else:
                u = np.linspace(a[axis], b[axis], 257)
                dense = np.empty((257, 2))
                dense[:, axis], dense[:, 1 - axis] = u, f(u)
            s = np.concatenate([[0], np.cumsum(np.hypot(*np.diff(dense, axis=0).T))])
            n = max(1, int(np.ceil(s[-1] * points_per_m)))
            target = np.arange(1, n + 1) * s[-1] / n
            out.append(np.c_[np.interp(target, s, dense[:, 0]), np.interp(target, s, dense[:, 1])])
    return np.vstack(out)




def main(n=2000, points_per_m=pp.interpolation.InterpolationParams.points_per_m):
    w = zigzag_path(n)
    pp.interpolate(w[:10], points_per_m)  # warm up imports
    t_loop, loop = best_of(lambda: per_piece_loop(w, points_per_m))
    print(f"{n} waypoints, {pp.geometry.polyline_lengths(w)[-1]:.0f} m, {points_per_m:g} points/m")
    print(f"per-piece Python loop (seed style): {t_loop * 1e3:8.1f} ms, {len(loop)} points")
    for method in ("seed", "linear", "best_triples", "smooth"):
        t, pts = best_of(lambda: pp.interpolate(w, points_per_m, method))
        print(f"pp.interpolate method={method:13s}: {t * 1e3:8.1f} ms, {len(pts)} points, "
              f"loop / this = {t_loop / t:5.2f}x")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 2000)
