"""Notebook 02's exercise: which monotonicity case a waypoint triple is (seed section 4.1)."""

from __future__ import annotations

from ._grader import Exercise, Mistake


def monotonic_case(p0, p1, p2):
    """The seed's case of three consecutive global waypoints: ``"x-monotone"`` when the x
    coordinates strictly increase or strictly decrease (checked first), else ``"y-monotone"``
    when the y coordinates do, else ``"neither"``.

    Parameters
    ----------
    p0, p1, p2 : (float, float)
        The waypoints (x, y) [m].
    """
    for axis, case in ((0, "x-monotone"), (1, "y-monotone")):
        a, b, c = p0[axis], p1[axis], p2[axis]
        if a < b < c or a > b > c:
            return case
    return "neither"


def _strict(cmp):
    def model(p0, p1, p2):
        for axis, case in ((0, "x-monotone"), (1, "y-monotone")):
            if cmp(p0[axis], p1[axis], p2[axis]):
                return case
        return "neither"
    return model


def _y_first(p0, p1, p2):
    for axis, case in ((1, "y-monotone"), (0, "x-monotone")):
        a, b, c = p0[axis], p1[axis], p2[axis]
        if a < b < c or a > b > c:
            return case
    return "neither"


def _strategy():
    from hypothesis import strategies as st

    point = st.tuples(st.integers(-3, 3).map(float), st.integers(-3, 3).map(float))
    return st.tuples(point, point, point)


EXERCISES = (Exercise(
    name="monotonic_case", notebook="02",
    title="which of the seed's monotonicity cases three waypoints are",
    task="Write `monotonic_case(p0, p1, p2)` returning 'x-monotone' (x strictly increasing or "
         "decreasing: fit y = f(x); checked first), 'y-monotone' (the same in y: fit x = f(y)) or "
         "'neither' (the seed falls back to straight lines).",
    reference=monotonic_case,
    cases=(((0, 0), (1, 2), (2, 1)), ((2, 0), (1, 1), (0, 3)), ((0, 0), (0, 1), (1, 2)),
           ((0, 0), (1, 1), (0, 0.5)), ((0, 0), (1, 0), (1, 1)), ((0, 0), (1, 1), (2, 2))),
    strategy=_strategy,
    equal=lambda a, b: a == b,
    mistakes=(
        Mistake("y_first", "The seed tries x first: a triple monotone in both x and y is "
                           "'x-monotone'.", _y_first),
        Mistake("non_strict", "Equal coordinates are not monotone (a vertical or horizontal "
                              "segment cannot be a function of that axis): use strict < and >.",
                _strict(lambda a, b, c: a <= b <= c or a >= b >= c)),
        Mistake("increasing_only", "Decreasing coordinates count too: x1 > x2 > x3 is "
                                   "'x-monotone'.", _strict(lambda a, b, c: a < b < c)),
        Mistake("first_pair_only", "All three points matter: compare p1 with p2 as well as p0 "
                                   "with p1.", _strict(lambda a, b, c: a != b)),
    ),
),)
