"""Notebook 07's exercise: diff_drive's go-to-goal law (the seed's "PID", section 5.11)."""

from __future__ import annotations

import math

import numpy as np

from ..controllers import GoToGoalParams
from ._grader import Exercise, Mistake, Trial, close

#: diff_drive's gains (kp, ka, kb), the cases' and the simulator's
GAINS = (GoToGoalParams.kp, GoToGoalParams.ka, GoToGoalParams.kb)
#: the student's run passes when it reaches the goal, ends within this of the reference's final
#: error and never strays farther than this from the reference's trajectory [m]
FINAL_ERROR_MARGIN, PATH_TOLERANCE = 0.01, 0.05


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def go_to_goal(x, y, theta, gx, gy, gtheta, kp, ka, kb):
    """diff_drive's go-to-goal command (v [m/s], ω [rad/s]) from the pose (x, y, θ) to the goal
    (gx, gy, θg): ρ = distance, α = wrap(bearing to the goal − θ), β = wrap(θg − θ − α);
    v = kp·ρ, ω = ka·α + kb·β (no speed limits).

    Parameters
    ----------
    x, y, theta : float
        The robot's pose [m, m, rad].
    gx, gy, gtheta : float
        The goal pose [m, m, rad].
    kp, ka, kb : float
        Gains (diff_drive's defaults 3.0, 8.0, −1.5).
    """
    rho = math.hypot(gx - x, gy - y)
    alpha = (math.atan2(gy - y, gx - x) - theta + math.pi) % (2 * math.pi) - math.pi
    beta = (gtheta - theta - alpha + math.pi) % (2 * math.pi) - math.pi
    return kp * rho, ka * alpha + kb * beta


def _strategy():
    from hypothesis import strategies as st

    angle = st.floats(-3.1, 3.1)
    coord = st.floats(-3.0, 3.0)

    def away_from_pi(args):
        x, y, th, gx, gy, gth, *_ = args
        if math.hypot(gx - x, gy - y) < 0.05:
            return False
        a = _wrap(math.atan2(gy - y, gx - x) - th)
        return abs(abs(a) - math.pi) > 0.05 and abs(abs(_wrap(gth - th - a)) - math.pi) > 0.05

    return st.tuples(coord, coord, angle, coord, coord, angle,
                     *map(st.just, GAINS)).filter(away_from_pi)


def _model(alpha_of, beta_of, w_of=lambda ka, kb, a, b: ka * a + kb * b):
    def model(x, y, th, gx, gy, gth, kp, ka, kb):
        a = alpha_of(x, y, th, gx, gy)
        b = beta_of(th, gth, a)
        return kp * math.hypot(gx - x, gy - y), w_of(ka, kb, a, b)
    return model


def _alpha(x, y, th, gx, gy):
    return _wrap(math.atan2(gy - y, gx - x) - th)


def _beta(th, gth, a):
    return _wrap(gth - th - a)


EXERCISES = (Exercise(
    name="go_to_goal", notebook="07",
    title="diff_drive's go-to-goal law (ρ, α, β)",
    task="Write `go_to_goal(x, y, theta, gx, gy, gtheta, kp, ka, kb)` returning (v, ω) from "
         "the pose (x, y, θ) to the goal pose (gx, gy, θg) [m, rad]: ρ = distance to the goal, "
         "α = wrap(atan2(gy − y, gx − x) − θ), β = wrap(θg − θ − α), v = kp·ρ, ω = ka·α + kb·β, "
         "with wrap to [−π, π). No speed limits: the simulator scales the command into the "
         "robot's limits, as diff_drive does (seed section 5.11). The check passes "
         "diff_drive's gains (3.0, 8.0, −1.5), then drives section 2's map path goal by goal "
         "with your law.",
    reference=go_to_goal,
    cases=tuple((*pose_and_goal, *GAINS) for pose_and_goal in (
        (0, 0, 0, 1, 0, 0), (0, 0, 0, 1, 1, 1.5708), (0, 0, 3.0, 1, -0.5, 0), (1, 2, -2.5, -1, 0, 2.8))),
    strategy=_strategy,
    equal=lambda a, b: close(a, b, rtol=1e-6, atol=1e-7),
    mistakes=(
        Mistake("no_wrap", "Wrap α and β to [−π, π): a difference of two angles can reach "
                           "±2π, and unwrapped the robot turns the long way round (a goal "
                           "behind it, a heading across ±180°).",
                _model(lambda x, y, th, gx, gy: math.atan2(gy - y, gx - x) - th,
                       lambda th, gth, a: gth - th - a)),
        Mistake("beta_unwrapped", "β needs the wrap too: θg − θ − α can leave [−π, π) even "
                                  "when α is wrapped.",
                _model(_alpha, lambda th, gth, a: gth - th - a)),
        Mistake("world_bearing", "α is the bearing to the goal seen from the robot: subtract "
                                 "its heading θ.",
                _model(lambda x, y, th, gx, gy: _wrap(math.atan2(gy - y, gx - x)), _beta)),
        Mistake("beta_sign", "β = θg − θ − α (the goal's heading relative to the robot, less α).",
                _model(_alpha, lambda th, gth, a: _wrap(th - gth - a))),
        Mistake("gains_swapped", "ka multiplies α and kb multiplies β.",
                _model(_alpha, _beta, lambda ka, kb, a, b: kb * a + ka * b)),
        Mistake("kb_sign", "kb is already negative (−1.5): ω = ka·α + kb·β adds it; "
                           "subtracting it flips the sign of the β term.",
                _model(_alpha, _beta, lambda ka, kb, a, b: ka * a - kb * b)),
        Mistake("degrees", "α and β must stay in radians (atan2 gives radians): converting them "
                           "to degrees makes ω 57 times too large.",
                _model(_alpha, _beta, lambda ka, kb, a, b: ka * math.degrees(a) + kb * math.degrees(b))),
    ),
    simulation=lambda fn: simulated_trial(fn),
),)


def drive_with(law):
    """A controller for ``pp.simulate(..., controller=...)``: diff_drive's go-to-goal driven
    goal by goal through the path's waypoints, each command from ``law``.

    Each waypoint after the first is a pose goal heading along the next segment (the last one
    along the final segment); within ``pid_linear_tolerance`` of a goal the robot takes the
    next. The command ``law(x, y, θ, gx, gy, θg, kp, ka, kb) -> (v, ω)`` (the run's gains) is
    scaled, curvature kept, into ``pid_max_speed`` and ``pid_max_yaw_rate`` as diff_drive does
    (seed section 5.11). Build one per run: it remembers its goal.

    Parameters
    ----------
    law : callable
        The go-to-goal law, e.g. the student's ``go_to_goal``.
    """
    goal = [1]

    def controller(obs):
        g, path = obs.params.go_to_goal, obs.path
        k = min(goal[0], len(path) - 1)
        while k < len(path) - 1 and math.hypot(*(path[k] - (obs.x, obs.y))) < g.pid_linear_tolerance:
            k += 1
        goal[0] = k
        ahead = path[k + 1] - path[k] if k + 1 < len(path) else path[k] - path[k - 1]
        v, w = (float(c) for c in law(obs.x, obs.y, obs.yaw, *path[k], math.atan2(ahead[1], ahead[0]),
                                      g.kp, g.ka, g.kb))
        vmax = min(g.pid_max_speed, obs.params.robot.max_speed)
        wmax = min(g.pid_max_yaw_rate, obs.params.robot.max_yaw_rate)
        scale = min(1.0, vmax / abs(v) if v else 1.0, wmax / abs(w) if w else 1.0)
        return v * scale, w * scale

    controller.__name__ = getattr(law, "__name__", "go_to_goal")
    return controller


def _scenario():
    """Notebook 07's map path: the seed's query (figure 3.4) planned on the default map."""
    from ..lessons.n07_pp_vs_pid import paths

    where = paths()
    return where.waypoints["map path"], where.gridmap["map path"]


def _run(law):
    from ..sim import simulate

    waypoints, gridmap = _scenario()
    return simulate(waypoints, controller=drive_with(law), gridmap=gridmap, time_limit=90.0)


_REFERENCE_RUN = {}


def simulated_trial(fn) -> Trial:
    """``fn`` as the go-to-goal law on notebook 07's map path, scored against the reference run.

    Passes when the student's run reaches the goal without a collision, ends within
    :data:`FINAL_ERROR_MARGIN` of the reference's final error and never strays more than
    :data:`PATH_TOLERANCE` from the reference's trajectory.

    Parameters
    ----------
    fn : callable
        The student's ``go_to_goal``.
    """
    if "run" not in _REFERENCE_RUN:
        _REFERENCE_RUN["run"] = _run(go_to_goal)
    ref, run = _REFERENCE_RUN["run"], _run(fn)
    ref_xy, xy = ref.log[["x", "y"]].to_numpy(), run.log[["x", "y"]].to_numpy()
    stray = float(np.sqrt(((xy[:, None, :] - ref_xy[None, :, :]) ** 2).sum(-1)).min(axis=1).max())
    m, r = run.metrics, ref.metrics
    passed = (bool(m["reached_goal"]) and not m["collided"]
              and m["final_goal_distance"] <= r["final_goal_distance"] + FINAL_ERROR_MARGIN
              and stray <= PATH_TOLERANCE)
    summary = (f"on section 2's map path (the seed's query, figure 3.4) your law {_outcome(m)}, "
               f"farthest {1e3 * stray:.0f} mm from the reference run "
               f"(allowed {1e3 * PATH_TOLERANCE:.0f} mm); the reference {_outcome(r)}.")
    return Trial(passed, summary, _trial_figure(ref, run, passed))


def _outcome(metrics) -> str:
    """What a run did, in words: reached the goal or why it stopped, time and final error."""
    where = "reached the goal" if metrics["reached_goal"] else f"stopped ({metrics['stop_reason']})"
    if metrics["collided"] and "collision" not in where:
        where += " after a collision"
    return (f"{where} in {metrics['duration']:.1f} s, final error "
            f"{1e3 * metrics['final_goal_distance']:.0f} mm")


def _trial_figure(ref, run, passed):
    """Both runs on notebook 07's map path."""
    import matplotlib.pyplot as plt

    waypoints, gridmap = _scenario()
    fig, ax = plt.subplots(figsize=(5.2, 4.4), layout="constrained")
    gridmap.plot(ax=ax, title="")
    ax.plot(waypoints[:, 0], waypoints[:, 1], "o:", color="0.5", ms=3, label="pose goals")
    ax.plot(ref.log["x"], ref.log["y"], "-", lw=3, alpha=0.6, label="reference")
    ax.plot(run.log["x"], run.log["y"], "--", lw=1.6, label="yours")
    pad = 0.4
    both = np.vstack([ref.log[["x", "y"]].to_numpy(), run.log[["x", "y"]].to_numpy(), waypoints])
    ax.set(xlim=(both[:, 0].min() - pad, both[:, 0].max() + pad),
           ylim=(both[:, 1].min() - pad, both[:, 1].max() + pad),
           title=f"your go-to-goal law in the simulator: {'passed' if passed else 'failed'}")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")
    return fig
