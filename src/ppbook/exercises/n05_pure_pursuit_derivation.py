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


def pursuit_with(curvature):
    """A controller for ``pp.simulate(..., controller=...)``: pure pursuit's target (the first
    waypoint ahead at >= L) steered by ``curvature(x, y)`` of the target in the robot frame,
    ω = v·κ (the textbook law).

    Parameters
    ----------
    curvature : callable
        ``curvature(x, y)`` [1/m], e.g. the student's ``pure_pursuit_curvature``.
    """
    import numpy as np

    def controller(obs):
        c, s = math.cos(obs.yaw), math.sin(obs.yaw)
        ex, ey = obs.path[:, 0] - obs.x, obs.path[:, 1] - obs.y
        ahead, left = c * ex + s * ey, -s * ex + c * ey
        dist = np.hypot(ahead, left)
        near = int(np.argmin(dist))
        far = np.flatnonzero((np.arange(len(dist)) >= near) & (dist >= obs.lookahead))
        k = int(far[0]) if len(far) else len(dist) - 1
        return obs.speed, obs.speed * float(curvature(float(ahead[k]), float(left[k])))

    controller.__name__ = getattr(curvature, "__name__", "curvature")
    return controller


def _figure(fn):
    """The robot driven by the student's curvature beside the reference (the L path, L = 0.3 m)."""
    import matplotlib.pyplot as plt

    from ..lessons import L_PATH_WAYPOINTS, l_path
    from ..sim import simulate

    path = l_path()
    fig, ax = plt.subplots(figsize=(4.6, 4.0), layout="constrained")
    ax.plot(*zip(*L_PATH_WAYPOINTS), color="0.6", lw=6, alpha=0.4, label="path")
    for law, label, style in ((pure_pursuit_curvature, "reference", "-"), (fn, "yours", "--")):
        run = simulate(path, controller=pursuit_with(law), lookahead=0.3, time_limit=40.0)
        ax.plot(run.log["x"], run.log["y"], style, label=label)
    ax.set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title="driven with each curvature law")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig


figure = {"pure_pursuit_curvature": _figure}
