"""Notebook 08's exercise: the mode-3 return-point test (seed section 4.2.10)."""

from __future__ import annotations

import math

from ._grader import Exercise, Mistake


def return_point(start, heading, length, path, tolerance):
    """Index of the original-path point where the probe from ``start`` along ``heading`` meets
    the path: the points within ``tolerance`` [m] of the probe segment (0 to ``length`` [m]
    ahead), the one nearest along the probe; None when none is.

    Parameters
    ----------
    start : (float, float)
        Where the probe starts (the current global waypoint) [m].
    heading : float
        Its direction [rad] (world frame).
    length : float
        Its length [m].
    path : sequence of (float, float)
        The original path's local waypoints past the obstacle [m].
    tolerance : float
        How close a waypoint must be to the probe to count as met [m].
    """
    ux, uy = math.cos(heading), math.sin(heading)
    best, best_along = None, math.inf
    for k, (px, py) in enumerate(path):
        rx, ry = px - start[0], py - start[1]
        along, across = rx * ux + ry * uy, abs(rx * uy - ry * ux)
        if 0.0 <= along <= length and across <= tolerance and along < best_along:
            best, best_along = k, along
    return best


def _variant(keep, better):
    def model(start, heading, length, path, tolerance):
        ux, uy = math.cos(heading), math.sin(heading)
        best, score = None, None
        for k, (px, py) in enumerate(path):
            rx, ry = px - start[0], py - start[1]
            along, across = rx * ux + ry * uy, abs(rx * uy - ry * ux)
            if keep(along, across, length, tolerance):
                s = better(k, along)
                if score is None or s < score:
                    best, score = k, s
        return best
    return model


def _strategy():
    from hypothesis import strategies as st

    def case(seed):
        import numpy as np

        rng = np.random.default_rng(seed)
        xs = np.linspace(0.0, 4.0, 41)
        ys = rng.uniform(-0.3, 0.3) + 0.3 * np.sin(xs * rng.uniform(0.5, 2.0))
        path = tuple(zip(xs.round(3).tolist(), ys.round(3).tolist()))
        start = (float(rng.uniform(0.5, 3.5)), float(rng.uniform(0.8, 1.5)))
        heading = float(rng.uniform(-2.8, -0.3))
        return start, heading, float(rng.uniform(0.5, 3.0)), path, 0.05

    return st.integers(0, 10_000).map(case)


def _inside(along, across, length, tol):
    return 0.0 <= along <= length and across <= tol


EXERCISES = (Exercise(
    name="return_point", notebook="08",
    title="mode 3's return point: where the probe meets the original path",
    task="Write `return_point(start, heading, length, path, tolerance)`: the index of the path "
         "waypoint within `tolerance` of the probe segment from `start` (`length` metres along "
         "`heading`) that lies nearest along the probe, or None.",
    reference=return_point,
    cases=(((0.0, 1.0), -math.pi / 2, 2.0, ((-1.0, 0.0), (0.0, 0.0), (1.0, 0.0)), 0.05),
           ((0.0, 1.0), -math.pi / 4, 3.0, ((0.0, 0.0), (0.5, 0.5), (1.0, 0.0)), 0.05),
           ((0.0, 1.0), math.pi / 2, 2.0, ((0.0, 0.0), (1.0, 0.0)), 0.05),
           ((0.0, 1.0), -math.pi / 2, 0.5, ((0.0, 0.0),), 0.05)),
    strategy=_strategy,
    equal=lambda a, b: (a is None) == (b is None) and (a is None or a == b),
    mistakes=(
        Mistake("whole_line", "The probe is a segment: only points ahead of the start (along ≥ 0) "
                              "and within its length count.",
                _variant(lambda a, c, L, t: c <= t, lambda k, a: abs(a))),
        Mistake("first_index", "Of the waypoints the probe meets, take the one nearest along the "
                               "probe, not the lowest index.",
                _variant(_inside, lambda k, a: k)),
        Mistake("farthest", "Take the first waypoint the probe reaches (nearest along it), not "
                            "the farthest.", _variant(_inside, lambda k, a: -a)),
        Mistake("endpoint_only", "Test every waypoint's distance to the whole segment, not only "
                                 "to its far end.",
                _variant(lambda a, c, L, t: c <= t and abs(a - L) <= t, lambda k, a: a)),
    ),
),)
