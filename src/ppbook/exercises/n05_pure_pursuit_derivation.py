"""Notebook 05's exercise: pure pursuit's curvature from the target in the robot frame (seed 5.2)."""

from __future__ import annotations

import math

from ._grader import Exercise, Mistake, Trial


def pure_pursuit_curvature(x, y):
    """Curvature κ [1/m] of the arc that leaves the robot tangent to its heading and ends on the
    target (x, y) in the robot frame (x ahead, y to the left); κ > 0 turns left (figure 5.3).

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


#: how far [m] the student's run may stray from the reference run's trajectory
PATH_TOLERANCE = 0.02
#: the lookahead [m] and time limit [s] of the simulated check
LOOKAHEAD, TIME_LIMIT = 0.3, 40.0

_REFERENCE_RUN = {}


def _run(curvature):
    """The L path (2 m, 90 degree turn, 2 m) driven with ``curvature`` (textbook law, L = 0.3 m)."""
    from ..lessons import l_path
    from ..sim import simulate

    return simulate(l_path(), controller=pursuit_with(curvature), lookahead=LOOKAHEAD,
                    time_limit=TIME_LIMIT)


def simulated_trial(fn) -> Trial:
    """``fn`` as pure pursuit's curvature on the L path, scored against the reference run.

    Passes when the student's run reaches the goal without a collision and never strays more
    than :data:`PATH_TOLERANCE` from the reference run's trajectory.

    Parameters
    ----------
    fn : callable
        The student's ``pure_pursuit_curvature``.
    """
    from scipy.spatial import cKDTree

    if "run" not in _REFERENCE_RUN:
        _REFERENCE_RUN["run"] = _run(pure_pursuit_curvature)
    ref, run = _REFERENCE_RUN["run"], _run(fn)
    xy_ref, xy = (r.log[["x", "y"]].to_numpy() for r in (ref, run))
    stray = float(cKDTree(xy_ref).query(xy)[0].max())
    m, r = run.metrics, ref.metrics
    passed = bool(m["reached_goal"]) and not m["collided"] and stray <= PATH_TOLERANCE
    summary = (f"on the L path (L = {LOOKAHEAD} m) your law {_outcome(m)}, farthest "
               f"{1e3 * stray:.0f} mm from the reference run (allowed {1e3 * PATH_TOLERANCE:.0f} "
               f"mm); the reference {_outcome(r)}.")
    return Trial(passed, summary, _trial_figure(ref, run, passed))


def _outcome(metrics) -> str:
    """What a run did, in words: reached the goal or why it stopped, time and RMS error."""
    where = "reached the goal" if metrics["reached_goal"] else f"stopped ({metrics['stop_reason']})"
    return (f"{where} in {metrics['duration']:.1f} s, RMS cross-track "
            f"{1e3 * metrics['rms_cross_track']:.1f} mm")


def _trial_figure(ref, run, passed):
    """Both runs on the L path."""
    import matplotlib.pyplot as plt

    from ..lessons import L_PATH_WAYPOINTS

    fig, ax = plt.subplots(figsize=(4.6, 4.0), layout="constrained")
    ax.plot(*zip(*L_PATH_WAYPOINTS), color="0.6", lw=6, alpha=0.4, label="path")
    ax.plot(ref.log["x"], ref.log["y"], "-", label="reference")
    ax.plot(run.log["x"], run.log["y"], "--", label="yours")
    ax.set(aspect="equal", xlabel="x [m]", ylabel="y [m]",
           title=f"your curvature in the simulator: {'passed' if passed else 'failed'}")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig


EXERCISES = (Exercise(
    name="pure_pursuit_curvature", notebook="05",
    title="pure pursuit's curvature toward the target point (figure 5.3)",
    task="Write `pure_pursuit_curvature(x, y)`: the curvature [1/m] of the circle through the "
         "robot, tangent to its heading, through the target (x, y) given in the robot frame "
         "(x ahead, y to the left, metres; the target need not be ahead). Positive curvature "
         "turns left, as a positive yaw rate does: ω = v·κ then steers the robot. Section 1 "
         "derives the circle (seed figure 5.3); the check then drives the L path with your "
         "curvature.",
    reference=pure_pursuit_curvature,
    simulation=simulated_trial,
    cases=((0.2, 0.0), (0.0, 0.2), (0.1, 0.1), (0.3, -0.1), (-0.1, 0.2)),
    strategy=_strategy,
    mistakes=(
        Mistake("no_two", "Your curvature is half the right one: solve x² + (r − y)² = r² for "
                          "the radius r again, step by step.", lambda x, y: y / (x * x + y * y)),
        Mistake("axes_swapped", "x is ahead and y to the LEFT: a target straight ahead (y = 0) "
                                "needs no turn, so κ = 0 there.",
                lambda x, y: 2.0 * x / (x * x + y * y)),
        Mistake("sign", "A target to the left (y > 0) needs a left turn: κ > 0 there.",
                lambda x, y: -2.0 * y / (x * x + y * y)),
        Mistake("L_not_squared", "Check the units: a curvature is in 1/m, and y over a distance "
                                 "has none. Which power of the target's distance L is in r?",
                lambda x, y: 2.0 * y / math.hypot(x, y)),
    ),
),)


