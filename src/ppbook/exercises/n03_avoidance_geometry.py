"""Notebook 03's exercise: the seed's avoidance margin e = d·tanα − b (section 4.2.8)."""

from __future__ import annotations

import math

from ._grader import Exercise, Mistake


def avoidance_margin(d, b, alpha):
    """The free space beside the obstacle, e = d·tan(alpha) − b [m] (seed figure 4.6).

    Parameters
    ----------
    d : float
        Distance [m] from the robot to the obstruction point when it is detected.
    b : float
        Distance [m] from the obstruction point to the obstacle's edge.
    alpha : float
        Half-width of the front window [rad] (the seed's 45°).
    """
    return d * math.tan(alpha) - b


def _strategy():
    from hypothesis import strategies as st

    return st.tuples(st.floats(0.3, 3.5), st.floats(0.0, 1.5), st.floats(0.05, 1.4))


EXERCISES = (Exercise(
    name="avoidance_margin", notebook="03",
    title="the seed's avoidance margin e = d·tanα − b",
    task="Write `avoidance_margin(d, b, alpha)`: d and b in metres, alpha in radians; the seed "
         "avoids an obstacle when e > 0.5 m (its bounding box).",
    reference=avoidance_margin,
    cases=((1.3, 0.5, math.pi / 4), (1.0, 0.5, math.pi / 4), (2.0, 0.3, math.pi / 6)),
    strategy=_strategy,
    mistakes=(
        Mistake("degrees", "alpha is in radians already: math.tan takes radians, do not convert "
                           "it with math.radians.",
                lambda d, b, a: d * math.tan(math.radians(a)) - b),
        Mistake("sin", "The side opposite α over the adjacent side d is a tangent: "
                       "tan α = (b + e) / d.", lambda d, b, a: d * math.sin(a) - b),
        Mistake("reversed", "e is what is left beside the obstacle: d·tanα minus b, not b minus "
                            "d·tanα.", lambda d, b, a: b - d * math.tan(a)),
        Mistake("no_b", "The obstacle takes b of the window's reach: subtract it.",
                lambda d, b, a: d * math.tan(a)),
    ),
),)
