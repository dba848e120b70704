"""The 20 Hz control loop (the seed's ``Pure_Pursuit.py`` main loop + Gazebo) and :class:`Run`.

:func:`simulate` drives a TurtleBot3 Burger model (:mod:`ppbook.robot`) along a local path
with one of the controllers of :mod:`ppbook.controllers` and returns a :class:`Run`: a
per-tick pandas log whose columns are the seed's topics (``/cmd_vel`` -> ``v, w``,
``/odom`` -> ``x, y, yaw``, ``/replan``, ``/wp_return_index``, ``/parada`` -> ``stop``),
the metrics of :mod:`ppbook.metrics`, and plots.

The loop is scalar ``math`` on Python floats with the log appended as tuples and turned into
a DataFrame once at the end, so a 60 s mission costs a few milliseconds.

>>> import ppbook as pp
>>> run = pp.simulate([[0, 0], [2, 0], [2, 2]], target="continuous", law="textbook")
>>> run.metrics["reached_goal"], run.metrics["stop_reason"]
(True, 'goal')
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from .errors import ParameterError, require
from .robot import arc_step

COLUMNS = ("t", "x", "y", "yaw", "v", "w", "v_actual", "w_actual", "target_index", "target_x",
           "target_y", "dy", "lookahead", "mode", "replan", "return_index", "stop", "saturated",
           "odom_x", "odom_y", "odom_yaw")
_INT_COLUMNS = ("target_index", "mode", "return_index")
_BOOL_COLUMNS = ("replan", "stop", "saturated")
STOP_REASONS = ("goal", "time_limit", "collision", "left_map")


@dataclass(frozen=True, eq=False)
class Run:
    """One simulated mission.

    Attributes
    ----------
    log : pandas.DataFrame
        One row per control tick: ``t`` [s]; true pose ``x, y`` [m], ``yaw`` [rad];
        commanded ``v`` [m/s], ``w`` [rad/s] (after saturation, what ``/cmd_vel`` carries; 0 on
        stop rows); ``v_actual, w_actual`` applied over the tick (after delay and lag);
        ``target_index`` (local waypoint index of the target), ``target_x, target_y`` [m];
        ``dy`` target's lateral offset in the robot frame [m]; ``lookahead`` L used by the law
        [m] (nan for ``pid``); ``mode`` (replanner mode, 0), ``replan`` (False),
        ``return_index`` (-1), ``stop`` (``/parada``); ``saturated`` (command clipped);
        ``odom_x, odom_y, odom_yaw`` the pose the controller saw (equals the true pose
        without odometry noise).
    metrics : dict
        See :func:`ppbook.metrics.run_metrics`.
    params : ppbook.config.Params
        Every parameter of the run.
    path : np.ndarray (N, 2)
        The local waypoints followed.
    waypoints : np.ndarray (K, 2) or None
        The planner's global waypoints when the path came from a Plan.
    controller : str
    start_pose : tuple (x, y, yaw)
    time_limit : float [s]
    gridmap : GridMap or None
    """

    log: object
    metrics: dict
    params: object
    path: np.ndarray
    waypoints: np.ndarray | None = None
    controller: str = "pure_pursuit"
    start_pose: tuple = (0.0, 0.0, 0.0)
    time_limit: float = math.inf
    gridmap: object = field(default=None, repr=False)

    def plot(self, ax=None, **kwargs):
        """The seed's grafica.py figure: global waypoints red, local blue, odometry yellow."""
        from .plots.runs import plot_run

        return plot_run(self, ax=ax, **kwargs)

    def plot_response(self, axes=None, **kwargs):
        """The seed's figure 7.1.2: dy on top, commanded yaw rate below, against time."""
        from .plots.runs import plot_response

        return plot_response(self, axes=axes, **kwargs)

    def animate(self, stride: int = 4, **kwargs):
        """A matplotlib FuncAnimation of the run (see :func:`ppbook.plots.runs.animate_run`)."""
        from .plots.runs import animate_run

        return animate_run(self, stride=stride, **kwargs)

    def to_jshtml(self, stride: int = 4, **kwargs) -> str:
        """The animation as an HTML/JS player (for a notebook's ``HTML(...)``)."""
        from .plots.runs import animation_html

        return animation_html(self, stride=stride, **kwargs)

    def save_gif(self, path, stride: int = 4, fps: int = 10, **kwargs):
        """Write the animation as a GIF (PillowWriter, atomic); returns the path."""
        from .plots.runs import save_gif

        return save_gif(self, path, stride=stride, fps=fps, **kwargs)


def _as_path(path):
    """(local path (N, 2), global waypoints or None) from an array or a Plan."""
    waypoints = getattr(path, "waypoints", None)
    if waypoints is not None and not isinstance(path, np.ndarray):
        return None, np.asarray(waypoints, dtype=float)
    try:
        arr = np.asarray(path, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"path must be an (N, 2) array of waypoints [m] or a Plan; "
                             f"could not read it as numbers ({exc})") from exc
    return arr, None


def _check_path(arr):
    require(arr.ndim == 2 and arr.shape[1] == 2,
            f"path must have shape (N, 2) (x, y rows), got shape {arr.shape}")
    require(len(arr) >= 2, f"path needs at least 2 waypoints, got {len(arr)}; give a start "
                           f"and a goal")
    require(bool(np.all(np.isfinite(arr))), "path contains NaN or infinite coordinates")
    require(float(np.hypot(*(arr[-1] - arr[0]))) > 0 or
            float(np.max(np.hypot(*np.diff(arr, axis=0).T))) > 0,
            "path has zero length (all waypoints coincide)")


def _default_start(arr):
    d = np.diff(arr, axis=0)
    moving = np.flatnonzero(np.hypot(d[:, 0], d[:, 1]) > 0)
    dx, dy = d[moving[0]]
    return float(arr[0, 0]), float(arr[0, 1]), math.atan2(dy, dx)


def default_time_limit(path_xy, speed: float) -> float:
    """3 x the path length / speed + 20 s: the hard limit that stops a run that cannot finish."""
    from .geometry import polyline_lengths

    return 3.0 * float(polyline_lengths(path_xy)[-1]) / speed + 20.0


def simulate(path, *, start_pose=None, controller="pure_pursuit", gridmap=None, obstacles=(),
             replan=False, time_limit=None, params=None, **overrides) -> Run:
    """Simulate one mission of the Burger along ``path`` at 20 Hz; the seed's whole control side.

    Parameters
    ----------
    path : array (N, 2) or Plan
        Local waypoints [m] (``/waypoints_local``), or a Plan, whose waypoints are then
        interpolated with :func:`ppbook.interpolation.interpolate` with the parameters'
        ``points_per_m``, ``interp_dim``, ``method``, ``max_deviation`` (its defaults unless set).
    start_pose : (x, y, yaw), optional
        Default: the first waypoint, heading along the first segment.
    controller : {"pure_pursuit", "regulated_pure_pursuit", "pid", "lateral_pid"}
        ``"pid"`` is diff_drive's go-to-goal controller (the seed's ``modo_pid``).
    gridmap : GridMap, optional
        Checked for collisions with the footprint (``footprint_model``); gives ``min_clearance``.
    obstacles : tuple
        Obstacles the planner does not know; only ``()`` in this version.
    replan : bool
        The seed's ``modo_replanificar``; the replanner is not available in this version.
    time_limit : float, optional
        Hard stop [s]; default :func:`default_time_limit`.
    params : Params, dict or YAML path, optional
        Base parameters (e.g. :func:`ppbook.load_params`); ``overrides`` change single fields.
    **overrides
        Any parameter by name (``ppbook.config.parameter_names()``), e.g. ``lookahead=0.35,
        law="textbook", target="continuous", waypoint_tolerance=0.05, dt=0.05, kp=3.0``.

    Returns
    -------
    Run
    """
    from .config import Params
    from .controllers import make_controller
    from .metrics import Clearance, run_metrics
    from .robot import saturate

    p = Params.build(params, **overrides)
    require(not replan and not p.replan,
            "replan=True needs the obstacle replanner (SenseAndAvoid, modes 1-3), which is not "
            "available in this version of ppbook; use replan=False")
    require(len(tuple(obstacles)) == 0,
            "obstacles unknown to the planner (Box, Cylinder) are not available in this version "
            "of ppbook; pass obstacles=() and put static obstacles in the gridmap")
    local, waypoints = _as_path(path)
    if local is None:
        from .interpolation import interpolate

        local = np.asarray(interpolate(waypoints, **asdict(p.interpolation)), dtype=float)
    _check_path(local)

    if start_pose is None:
        start = _default_start(local)
    else:
        start = tuple(float(c) for c in np.asarray(start_pose, dtype=float).ravel())
        require(len(start) == 3 and all(math.isfinite(c) for c in start),
                f"start_pose must be three finite numbers (x, y, yaw), got {start_pose!r}")

    robot, dt = p.robot, p.sim.dt
    speed = p.go_to_goal.pid_max_speed if controller == "pid" else p.pure_pursuit.speed_normal
    ctrl = make_controller(controller, local, p, dt)
    if time_limit is None:
        time_limit = default_time_limit(local, min(speed, robot.max_speed))
    require(math.isfinite(float(time_limit)) and time_limit > 0,
            f"time_limit must be a positive number of seconds, got {time_limit!r}")
    time_limit = float(time_limit)

    clearance = Clearance(gridmap, robot) if gridmap is not None else None
    if clearance is not None:
        require(clearance.inside(start[0], start[1]),
                f"start pose {start[:2]} is outside the map; pick a start inside its extent "
                f"{gridmap.extent}")
        require(not clearance.collides(*start),
                f"start pose {start} puts the robot's footprint on an occupied cell; move the "
                f"start into free space")

    log, reason = _loop(ctrl, start, robot, dt, time_limit, clearance, saturate)
    import pandas as pd

    data = np.array(log, dtype=float)
    df = pd.DataFrame(data, columns=COLUMNS)
    for c in _INT_COLUMNS:
        df[c] = df[c].astype(np.int64)
    for c in _BOOL_COLUMNS:
        df[c] = df[c].astype(bool)
    metrics = run_metrics(df, local, reason, dt=dt, robot=robot, clearance=clearance)
    return Run(log=df, metrics=metrics, params=p, path=local, waypoints=waypoints,
               controller=controller, start_pose=start, time_limit=time_limit, gridmap=gridmap)


def _loop(ctrl, start, robot, dt, time_limit, clearance, saturate):
    """The per-tick loop; returns (rows, stop_reason). Plain floats only."""
    x, y, yaw = start
    ox, oy, oyaw = start
    n_max = int(math.floor(time_limit / dt + 1e-9)) + 1
    delay = int(round(robot.command_delay / dt))
    queue = [(0.0, 0.0)] * delay
    alpha = 1.0 - math.exp(-dt / robot.actuator_tau) if robot.actuator_tau > 0 else 1.0
    noisy = robot.odometry_noise_linear > 0 or robot.odometry_noise_angular > 0
    if noisy:
        noise = np.random.default_rng(robot.seed).standard_normal((n_max, 2)).tolist()
    va = wa = 0.0
    rows = []
    append = rows.append
    reason = "time_limit"
    stopped = False
    for k in range(n_max):
        t = k * dt
        if clearance is not None and not stopped:
            if not clearance.inside(x, y):
                reason, stopped = "left_map", True
            elif clearance.collides(x, y, yaw):
                reason, stopped = "collision", True
        if not stopped:
            v, w = ctrl.step(ox, oy, oyaw)
            if ctrl.goal_reached:
                reason, stopped = "goal", True
        if stopped:
            v = w = 0.0
            sat = False
        else:
            v, w, sat = saturate(v, w, robot)
        # the command travels through the delay line and the first-order lag
        if delay:
            queue.append((v, w))
            va_cmd, wa_cmd = queue.pop(0)
        else:
            va_cmd, wa_cmd = v, w
        va += alpha * (va_cmd - va)
        wa += alpha * (wa_cmd - wa)
        append((t, x, y, yaw, v, w, va, wa, ctrl.target_index, ctrl.target_x, ctrl.target_y,
                ctrl.dy, ctrl.lookahead, 0, 0, -1, stopped, sat, ox, oy, oyaw))
        if stopped and (reason != "goal" or (abs(va) < 1e-3 and abs(wa) < 1e-3
                                               and not any(c != (0.0, 0.0) for c in queue))):
            break
        nx, ny, nyaw = arc_step(x, y, yaw, va, wa, dt)
        if noisy:
            ds = va * dt
            n1, n2 = noise[k]
            ds_m = ds * (1.0 + robot.odometry_noise_linear * n1)
            dyaw_m = wa * dt + robot.odometry_noise_angular * abs(ds) * n2
            ox, oy, oyaw = arc_step(ox, oy, oyaw, ds_m / dt, dyaw_m / dt, dt)
        else:
            ox, oy, oyaw = nx, ny, nyaw
        x, y, yaw = nx, ny, nyaw
    return rows, reason
