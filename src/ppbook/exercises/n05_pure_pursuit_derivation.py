"""Notebook 05's exercise: pure pursuit's curvature from the target in the robot frame (seed 5.2)."""

from __future__ import annotations

import math

from ._grader import Exercise, Mistake


def pure_pursuit_curvature(x, y):
    """Curvature κ [1/m] of the arc from the robot to the target (x, y) in the robot frame
    (x ahead, y to the left): κ = 2y / (x² + y²), i.e. 2y/L² with L the target's distance.

    Parameters
    ----------
    x, y : float
        The target in the robot frame [m].
    """
    return 2.0 * y / (x * x + y * y)


def _strategy():
    from hypothesis import strategies as st

    coord = st.floats(-1.5, 1.5).filter(lambda v: abs(v) > 1e-3)
    return st.tuples(coord, coord)


EXERCISES = (Exercise(
    name="pure_pursuit_curvature", notebook="05",
    title="pure pursuit's curvature κ = 2y/L²",
    task="Write `pure_pursuit_curvature(x, y)`: the curvature [1/m] of the circle through the "
         "robot, tangent to its heading, through the target (x, y) given in the robot frame "
         "(x ahead, y to the left, metres). ω = v·κ then steers the robot.",
    reference=pure_pursuit_curvature,
    cases=((0.2, 0.0), (0.0, 0.2), (0.1, 0.1), (0.3, -0.1), (-0.1, 0.2)),
    strategy=_strategy,
    mistakes=(
        Mistake("no_two", "The circle through the robot and the target has radius L²/(2y): the "
                          "curvature has a factor 2.", lambda x, y: y / (x * x + y * y)),
        Mistake("axes_swapped", "y is the target's offset to the LEFT of the heading (x is "
                                "ahead): κ uses y in the numerator.",
                lambda x, y: 2.0 * x / (x * x + y * y)),
        Mistake("sign", "A target to the left (y > 0) needs a left turn: κ > 0 there.",
                lambda x, y: -2.0 * y / (x * x + y * y)),
        Mistake("L_not_squared", "κ = 2y / L², with L² = x² + y² (not L).",
                lambda x, y: 2.0 * y / math.hypot(x, y)),
    ),
),)


def _figure(fn):
    """The robot driven by the student's curvature beside the reference (the L path, L = 0.3 m)."""
    import matplotlib.pyplot as plt

    from ..lessons import L_PATH_WAYPOINTS, l_path

    path = l_path()
    fig, ax = plt.subplots(figsize=(4.6, 4.0), layout="constrained")
    ax.plot(*zip(*L_PATH_WAYPOINTS), color="0.6", lw=6, alpha=0.4, label="path")
    for law, label, style in ((pure_pursuit_curvature, "reference", "-"), (fn, "yours", "--")):
        xy = drive(law, path)
        ax.plot(xy[:, 0], xy[:, 1], style, label=label)
    ax.set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title="driven with each curvature law")
    ax.legend(loc="upper left")
    return fig


def drive(curvature, path, *, lookahead=0.3, speed=0.22, dt=0.05, time_limit=40.0):
    """Drive a unicycle along ``path`` with pure pursuit whose curvature law is ``curvature(x, y)``.

    The target is the first path point at least ``lookahead`` [m] away, ahead of the last target;
    ω = v·κ is clipped to the Burger's 2.84 rad/s. Returns the (n, 2) positions [m].

    Parameters
    ----------
    curvature : callable
        ``curvature(x, y)`` of the target in the robot frame [1/m].
    path : array (N, 2)
        Local waypoints [m].
    lookahead, speed, dt, time_limit : float
        L [m], v [m/s], the period [s] and the longest drive [s].
    """
    import numpy as np

    px, py = path[:, 0], path[:, 1]
    x, y = float(px[0]), float(py[0])
    yaw = math.atan2(py[1] - py[0], px[1] - px[0])
    i, out = 0, [(x, y)]
    for _ in range(int(time_limit / dt)):
        while i < len(px) - 1 and math.hypot(px[i] - x, py[i] - y) < lookahead:
            i += 1
        if i == len(px) - 1 and math.hypot(px[i] - x, py[i] - y) < 0.05:
            break
        ex, ey = px[i] - x, py[i] - y
        tx, ty = math.cos(yaw) * ex + math.sin(yaw) * ey, -math.sin(yaw) * ex + math.cos(yaw) * ey
        w = float(np.clip(speed * float(curvature(tx, ty)), -2.84, 2.84))
        x, y, yaw = x + speed * math.cos(yaw) * dt, y + speed * math.sin(yaw) * dt, yaw + w * dt
        out.append((x, y))
    return np.array(out)


figure = {"pure_pursuit_curvature": _figure}
