"""The 20 Hz control loop (the seed's ``Pure_Pursuit.py`` main loop + Gazebo) and :class:`Run`.

:func:`simulate` drives a TurtleBot3 Burger model (:mod:`ppbook.robot`) along a local path
with one of the controllers of :mod:`ppbook.controllers` and returns a :class:`Run`: a
per-tick pandas log whose columns are the seed's topics (``/cmd_vel`` -> ``v, w``,
``/odom`` -> ``x, y, yaw``, ``/replan``, ``/wp_return_index``, ``/parada`` -> ``stop``),
the metrics of :mod:`ppbook.metrics`, and plots.

The loop is scalar ``math`` on Python floats; it records the log as one flat list of values,
the metrics read the columns they need as numpy arrays, and the DataFrame ``Run.log`` is built
only when it is first read (a sweep never builds one). A run without the lidar (no replanner)
with a built-in tracker (pure pursuit, lateral PID, Regulated PP) runs the same loop compiled
(:mod:`ppbook._tracking`, equal bit for bit), then the world's checks and the early stop on the
recorded poses, so a 60 s mission costs a few milliseconds.

>>> import ppbook as pp
>>> run = pp.simulate([[0, 0], [2, 0], [2, 2]], target="continuous", law="textbook")
>>> run.metrics["reached_goal"], run.metrics["stop_reason"]
(True, 'goal')
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import NamedTuple

import numpy as np

from .errors import ParameterError, finite_numbers, require
from .replanner import REPLANNER_STOPS
from .robot import arc_step

class Tick(NamedTuple):
    """One control tick of the log (the seed's topics; see :class:`Run`)."""

    t: float
    x: float
    y: float
    yaw: float
    v: float
    w: float
    v_actual: float
    w_actual: float
    target_index: int
    target_x: float
    target_y: float
    dy: float
    lookahead: float
    mode: int
    replan: bool
    return_index: int
    stop: bool
    saturated: bool
    odom_x: float
    odom_y: float
    odom_yaw: float


class Sensing(NamedTuple):
    """What the loop senses and decides with when replanning (None without the replanner)."""

    lidar: object
    """The :class:`ppbook.lidar.Lidar` scanning every tick."""
    planner: object
    """The replanner (:class:`ppbook.replanner.Replanner` or ``CostmapReplanner``)."""
    monitor: object = None
    """The :class:`ppbook.replanner.CollisionMonitor`, or None when it is off."""


COLUMNS = Tick._fields
_INT_COLUMNS = ("target_index", "mode", "return_index")
_BOOL_COLUMNS = ("replan", "stop", "saturated")
#: stop reasons of a robot that halted in front of an obstacle: the collision monitor's and the
#: replanner's (:data:`ppbook.replanner.REPLANNER_STOPS`)
OBSTACLE_STOPS = ("safety_stop", *REPLANNER_STOPS)
#: every stop reason of a run (``Run.metrics["stop_reason"]``), the one list: the loop's own
#: (``stagnated``: see ``stagnation_stop`` of :class:`ppbook.config.SimParams`) and
#: :data:`OBSTACLE_STOPS`
STOP_REASONS = ("goal", "time_limit", "stagnated", "collision", "left_map", *OBSTACLE_STOPS,
                "start_blocked")
#: columns of Run.events (the replanner's decisions)
EVENT_COLUMNS = ("t", "event", "mode", "angle_deg", "window_center_deg", "window_half_deg", "x",
                 "y", "return_index", "detail")
#: stop reasons after which the drive still coasts to rest (and may still collide)
_SOFT_STOPS = ("goal", *OBSTACLE_STOPS)


class _Table:
    """A table as the loop recorded it, until its DataFrame is needed: the log's flat values
    (one row after another), its rows as one float array (the compiled loop's), or the
    replanner's event rows (dicts).

    ``table[name]`` is one column as a numpy array, made on first use and kept (what the metrics
    read: no pandas, and only the columns they need); :meth:`frame` builds the DataFrame
    (:class:`Run` does, once, when it is first read).
    """

    __slots__ = ("names", "flat", "rows", "block", "dtypes", "columns")

    def __init__(self, names, *, flat=None, rows=None, block=None, dtypes=None):
        self.names, self.flat, self.rows, self.block = tuple(names), flat, rows, block
        self.dtypes, self.columns = dtypes or {}, {}

    def __len__(self):
        if self.block is not None:
            return len(self.block)
        return len(self.rows) if self.flat is None else len(self.flat) // len(self.names)

    def __getitem__(self, name):
        column = self.columns.get(name)
        if column is None:
            if self.block is not None:
                column = np.ascontiguousarray(self.block[:, self.names.index(name)])
            elif self.flat is None:
                column = np.array([row.get(name) for row in self.rows])
            else:
                values = self.flat[self.names.index(name)::len(self.names)]
                column = np.array(values, dtype=float)
            if name in self.dtypes:
                column = column.astype(self.dtypes[name])
            self.columns[name] = column
        return column

    def frame(self):
        """The pandas DataFrame of the table."""
        import pandas as pd

        if self.flat is None and self.block is None:
            return pd.DataFrame(self.rows, columns=list(self.names))
        return pd.DataFrame({name: self[name] for name in self.names}, columns=list(self.names))


class _Lazy:
    """A :class:`Run` field that may hold a :class:`_Table`: reading it gives the table's
    DataFrame, built on the first read and kept (in the instance's ``_<name>``)."""

    def __init__(self, default=None, *, required=False):
        self.default, self.required = default, required

    def __set_name__(self, owner, name):
        self.slot = "_" + name

    def __get__(self, run, owner=None):
        if run is None:
            if self.required:                 # the dataclass then gives the field no default
                raise AttributeError(self.slot[1:])
            return self
        value = run.__dict__[self.slot]
        if isinstance(value, _Table):
            value = run.__dict__[self.slot] = value.frame()
        return value

    def __set__(self, run, value):
        # a dataclass passes the field's default, this descriptor, when the field is not given
        run.__dict__[self.slot] = self.default if value is self else value


#: dtypes of the log's columns that are not float
_DTYPES = {**{c: np.int64 for c in _INT_COLUMNS}, **{c: bool for c in _BOOL_COLUMNS}}


@dataclass(frozen=True, eq=False)
class Run:
    """One simulated mission.

    Attributes
    ----------
    log : pandas.DataFrame
        Built from the loop's record when first read (the metrics do not need it). One row per
        control tick: ``t`` [s]; true pose ``x, y`` [m], ``yaw`` [rad];
        commanded ``v`` [m/s], ``w`` [rad/s] (after saturation, what ``/cmd_vel`` carries; 0 on
        stop rows); ``v_actual, w_actual`` applied over the tick (after delay and lag);
        ``target_index`` (local waypoint index of the target), ``target_x, target_y`` [m];
        ``dy`` target's lateral offset in the robot frame [m]; ``lookahead`` L used by the law
        [m] (nan for ``pid``); ``mode`` (replanner mode 0-3, see :mod:`ppbook.replanner`),
        ``replan`` (``/replan``), ``return_index`` (``/waypoint_return_index``, -1 when none),
        ``stop`` (``/parada``); ``saturated`` (command clipped); ``odom_x, odom_y, odom_yaw``
        the pose the controller saw (equals the true pose without odometry noise).
    metrics : dict
        See :func:`ppbook.metrics.run_metrics`.
    params : ppbook.config.Params
        Every parameter of the run.
    path : np.ndarray (N, 2)
        The original local waypoints (``/waypoints_local`` before any replanning).
    waypoints : np.ndarray (K, 2) or None
        The planner's global waypoints when the path came from a Plan.
    controller : str
    start_pose : tuple (x, y, yaw)
    time_limit : float [s]
    gridmap : GridMap or None
    obstacles : tuple of Box / Cylinder
        The obstacles the planner did not know.
    local_waypoints : np.ndarray (M, 2)
        The local-waypoint vector at the end (the original ones, then every appended segment;
        figure 4.17).
    segments : tuple of (first, last)
        Index spans of ``local_waypoints`` appended by the replanner, in order.
    scans : np.ndarray (ticks, beams) float32 or None
        Every lidar scan, one per log row (None when the lidar was off).
    costmap : Costmap or None
        The planner's costmap when the path came from a Plan on one (the bag's
        ``/global_costmap/costmap``).
    events : pandas.DataFrame
        The replanner's decisions (:data:`EVENT_COLUMNS`): time, event (``sighted, mode1, mode2,
        mode3, rejoined, replanned, turn, stop``), mode, the chosen opening's angle and the scan window
        it was searched in [deg, robot frame], the new global waypoint ``x, y`` [m] (for
        ``sighted``: the obstruction point), the return index, and a note.
    """

    log: object = _Lazy(required=True)
    metrics: dict
    params: object
    path: np.ndarray
    waypoints: np.ndarray | None = None
    controller: str = "pure_pursuit"
    start_pose: tuple = (0.0, 0.0, 0.0)
    time_limit: float = math.inf
    gridmap: object = field(default=None, repr=False)
    obstacles: tuple = ()
    local_waypoints: np.ndarray | None = field(default=None, repr=False)
    segments: tuple = ()
    scans: np.ndarray | None = field(default=None, repr=False)
    events: object = field(default=_Lazy(), repr=False)
    costmap: object = field(default=None, repr=False)

    @property
    def appended(self) -> list:
        """The replanner's appended segments as arrays (k, 2) [m]."""
        return [self.local_waypoints[a:b + 1] for a, b in self.segments]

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

    def to_rosbag(self, path, **kwargs):
        """Write the run as a ROS 2 bag folder (mcap by default; /odom, /cmd_vel, /tf, /map,
        /plan, /scan ...): see :func:`ppbook.bag.to_rosbag` (needs the ``bag`` extra)."""
        from .bag import to_rosbag

        return to_rosbag(self, path, **kwargs)


def _as_path(path):
    """(local path (N, 2), global waypoints or None) from an array or a Plan."""
    waypoints = getattr(path, "waypoints", None)
    if waypoints is not None and not isinstance(path, np.ndarray):
        return None, np.asarray(waypoints, dtype=float)
    require(not isinstance(path, (str, bytes, dict)),
            f"path must be an (N, 2) array of waypoints [m] or a Plan, got {type(path).__name__}")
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
    """3 x the path length / speed + 20 s: the hard limit that stops a run that cannot finish.

    Parameters
    ----------
    path_xy : array_like (N, 2)
        The local waypoints [m].
    speed : float
        Expected speed [m/s] (:func:`simulate` passes the slowest of the controller's cruise
        speed, ``max_speed`` and, when replanning, ``speed_replan``).
    """
    from .geometry import polyline_lengths

    return 3.0 * float(polyline_lengths(path_xy)[-1]) / speed + 20.0


def _time_limit(time_limit, local, speed):
    if time_limit is None:
        return default_time_limit(local, speed)
    from .errors import is_finite_number

    require(is_finite_number(time_limit) and float(time_limit) > 0,
            f"time_limit must be a positive number of seconds, got {time_limit!r}")
    return float(time_limit)


#: the last interpolations of global waypoints: (waypoints, settings, costmap's id) -> (local
#: waypoints, the costmap, kept so that its id is not reused while the entry lives)
_LOCAL_PATHS: dict = {}


def _local_path(path, p):
    """The original local waypoints and the global ones (a Plan is interpolated on its costmap,
    so ``method="smooth"`` keeps its clearance guarantee; the last 16 interpolations are kept,
    so the runs of a sweep interpolate their path once)."""
    local, waypoints = _as_path(path)
    if local is None:
        from .interpolation import interpolate
        from .metrics import kept

        costmap = _plan_costmap(path)
        local = kept(_LOCAL_PATHS, (waypoints.tobytes(), waypoints.shape, p.interpolation,
                                    id(costmap)),
                     lambda: (np.asarray(interpolate(waypoints, **asdict(p.interpolation),
                                                     costmap=costmap), dtype=float), costmap))[0].copy()
    _check_path(local)
    return local, waypoints


def _mission_costmap(path, gridmap, local):
    """The costmap re-planning re-uses: the Plan's, else the seed's settings on the gridmap,
    else on an empty canvas 4 m around the path (an open plane)."""
    from .costmap import Costmap, seed_costmap
    from .maps import GridMap

    source = getattr(path, "source", None)
    if isinstance(source, Costmap):
        return source
    if gridmap is None:
        res, margin = 0.05, 4.0
        lo = local.min(axis=0) - margin
        shape = np.ceil((local.max(axis=0) + margin - lo) / res).astype(int)[::-1]
        gridmap = GridMap(np.zeros(tuple(shape), np.int8), res, (float(lo[0]), float(lo[1]), 0.0))
    return seed_costmap(gridmap)


def _check_lookahead(p, controller, speed, dt):
    """Refuse an L the robot covers in less than one tick (the target would sit behind it)."""
    if controller not in ("pure_pursuit", "lateral_pid"):
        return
    r = p.replanner
    used = [("lookahead", p.pure_pursuit.lookahead)]
    if p.pure_pursuit.curvature_gain > 0:
        used.append(("curvature_min_lookahead", p.pure_pursuit.curvature_min_lookahead))
    if p.replan and r.adaptive_lookahead:
        used += [(f"lookahead_mode{k}", getattr(r, f"lookahead_mode{k}")) for k in (1, 2, 3)]
    for name, L in used:
        require(L > speed * dt,
                f"{name} = {L} m is shorter than one tick of travel (v·dt = {speed * dt:.4f} m): "
                f"the target would fall behind the robot every tick; use {name} > {speed * dt:.4f}")


def simulate(path, *, start_pose=None, controller=None, gridmap=None, obstacles=(),
             replan=None, time_limit=None, params=None, opening_finder=None, **overrides) -> Run:
    """Simulate one mission of the Burger along ``path`` at 20 Hz; the seed's whole control side.

    Parameters
    ----------
    path : array (N, 2) or Plan
        Local waypoints [m] (``/waypoints_local``), or a Plan, whose waypoints are then
        interpolated with :func:`ppbook.interpolation.interpolate` with the parameters'
        ``points_per_m``, ``interp_dim``, ``method``, ``max_deviation`` (and the plan's costmap).
    start_pose : (x, y, yaw), optional
        Default: the first waypoint, heading along the first segment.
    controller : {"pure_pursuit", "regulated_pure_pursuit", "pid", "lateral_pid"} or callable, optional
        ``"pid"`` is diff_drive's go-to-goal controller (the seed's ``modo_pid``). Default: the
        parameters' ``controller`` (``"pure_pursuit"`` unless ``params`` says otherwise); an
        explicit value overrides ``params``. A function ``fn(obs) -> (v, w)`` is your own
        controller: ``obs`` is a :class:`ppbook.controllers.Observation` (pose, time, the local
        waypoints to track, the scan, the cruise speed and L asked for, the parameters); the
        Burger's limits, the replanner, the monitor, the log and the metrics work unchanged.
    gridmap : GridMap, optional
        The walls: checked for collisions with the footprint (``footprint_model``), seen by the
        lidar, and giving ``min_clearance``.
    obstacles : sequence of Box / Cylinder
        Obstacles the planner does not know (:mod:`ppbook.world`), each present from its
        ``appear_at`` on; checked for collisions and seen by the lidar.
    replan : bool, optional
        The seed's ``modo_replanificar``: the lidar replanner (:mod:`ppbook.replanner`) and the
        collision monitor run every tick. Default: the parameters' ``replan``.
    time_limit : float, optional
        Hard stop [s]; default :func:`default_time_limit`. The parameter ``stagnation_stop``
        [s] (:class:`ppbook.config.SimParams`, default 0: off) ends a run earlier, stop reason
        ``"stagnated"``, once its progress along the path has stalled that long (the
        ``stagnation_time`` metric's rule, checked every simulated second).
    params : Params, dict or YAML path, optional
        Base parameters (e.g. :func:`ppbook.load_params`); ``overrides`` change single fields.
    opening_finder : callable, optional
        Your own ``widest_opening(open_beams) -> index or None`` (the seed's ``encuentra_max``)
        for the replanner's modes 1-2 (``strategy="modes"``, ``replan=True``); default
        :func:`ppbook.replanner.widest_opening`. A module-level function pickles for sweeps.
    **overrides
        Any parameter by name (``ppbook.config.parameter_names()``), e.g. ``lookahead=0.35,
        law="textbook", target="continuous", waypoint_tolerance=0.05, dt=0.05, kp=3.0,
        detect_distance=1.3, mode2_segment_length=1.0``.

    Returns
    -------
    Run
    """
    from .config import Params, warn_ignored
    from .controllers import make_controller
    from .world import World, check_obstacles

    require(params is None or isinstance(params, (Params, dict, str)) or hasattr(params, "__fspath__"),
            f"params must be a Params, a dict of parameters or a parametros.yaml path, got "
            f"{type(params).__name__}")
    user_fn = controller if callable(controller) else None
    top = {k: v for k, v in (("controller", None if user_fn else controller), ("replan", replan))
           if v is not None}
    p = Params.build(params, **overrides, **top)
    if user_fn is None:
        warn_ignored(p, [*overrides, *(params if isinstance(params, dict) else ())])
    controller = "pure_pursuit" if user_fn else p.controller
    obstacles = check_obstacles(obstacles)
    local, waypoints = _local_path(path, p)

    if start_pose is None:
        start = _default_start(local)
    else:
        start = finite_numbers(start_pose, 3, f"start_pose must be three finite numbers "
                                              f"(x, y, yaw), got {start_pose!r}")

    robot, dt = p.robot, p.sim.dt
    speed = p.go_to_goal.pid_max_speed if controller == "pid" else p.pure_pursuit.speed_normal
    if user_fn is None:
        _check_lookahead(p, controller, speed, dt)
        ctrl = make_controller(controller, local, p, dt)
    else:
        from .controllers import FunctionController

        ctrl = FunctionController(user_fn, local, p, dt)
    time_limit = _time_limit(time_limit, local, min(speed, robot.max_speed,
                                                    *([p.pure_pursuit.speed_replan] if p.replan else [])))

    world = World(gridmap, obstacles, robot)
    require(world.inside(start[0], start[1]),
            f"start pose {start[:2]} is outside the map; pick a start inside its extent "
            f"{getattr(gridmap, 'extent', None)}")
    require(world.static is None or not world.static.collides(*start, world.footprint),
            f"start pose {start} puts the robot's footprint on an occupied cell; move the "
            f"start into free space")

    sensing = None
    require(opening_finder is None or p.replan,
            "opening_finder is used by the replanner: pass replan=True with it")
    if p.replan:
        from .lidar import Lidar
        from .replanner import CollisionMonitor, Replanner

        lidar = Lidar(world, p.lidar)
        common = dict(tolerance=p.pure_pursuit.waypoint_tolerance, interpolation=p.interpolation,
                      robot=robot, lidar=p.lidar, lookahead=p.pure_pursuit.lookahead,
                      opening_finder=opening_finder)
        if p.replanner.strategy == "costmap":
            from .reroute import CostmapReplanner

            planner = CostmapReplanner(local, p.replanner, costmap=_mission_costmap(path, gridmap, local),
                                       cost_weight=getattr(path, "cost_weight", 0.0), **common)
        elif p.replanner.strategy == "follow_the_gap":
            from .follow_gap import FollowGap

            planner = FollowGap(local, p.replanner, gridmap=gridmap, **common)
        else:
            planner = Replanner(local, p.replanner, gridmap=gridmap, **common)
        monitor = CollisionMonitor(p.replanner, robot, p.lidar) if p.replanner.collision_monitor else None
        sensing = Sensing(lidar, planner, monitor)
    speeds = (speed, min(speed, p.pure_pursuit.speed_replan))
    stall = _StallWatch(local, p.sim.stagnation_stop, dt) if p.sim.stagnation_stop > 0 else None
    if (sensing is None and _compiled_kinds(ctrl) is not None
            and _drive(robot, dt, time_limit)[0] <= COMPILED_TICKS):
        log, reason, projection = _tracked(ctrl, start, robot, dt, time_limit, world, speed,
                                           p.pure_pursuit.release_passed_target, stall, local)
        scans, chunks = None, []
    else:
        flat, reason, scans, chunks = _loop(ctrl, start, robot, dt, time_limit, world, sensing,
                                            speeds, p.pure_pursuit.release_passed_target, stall)
        log, projection = _Table(COLUMNS, flat=flat, dtypes=_DTYPES), None
    from .metrics import run_metrics

    vector = np.vstack([local, *chunks]) if chunks else local
    spans, first = [], len(local)
    for c in chunks:
        spans.append((first, first + len(c) - 1))
        first += len(c)
    events = _Table(EVENT_COLUMNS, rows=list(sensing.planner.events) if sensing is not None else [])
    metrics = run_metrics(log, local, reason, dt=dt, world=world,
                          segments=[local, *chunks], events=events, projection=projection)
    return Run(log=log, metrics=metrics, params=p, path=local, waypoints=waypoints,
               controller=controller if user_fn is None else getattr(user_fn, "__name__", "custom"),
               start_pose=start, time_limit=time_limit, gridmap=gridmap,
               obstacles=obstacles, local_waypoints=vector, segments=tuple(spans),
               scans=None if scans is None else np.asarray(scans, dtype=np.float32),
               events=events, costmap=_plan_costmap(path))


def _plan_costmap(path):
    """The Plan's costmap (its ``source``), or None."""
    from .costmap import Costmap

    source = getattr(path, "source", None)
    return source if isinstance(source, Costmap) else None


class _StallWatch:
    """``stagnation_stop`` online: the stall of :func:`ppbook.motion_metrics.longest_stall`
    (best progress along the path grown by less than :data:`~ppbook.motion_metrics.PROGRESS_EPS`)
    kept up to date from the log, checked every simulated second.

    Parameters
    ----------
    path : array (N, 2)
        The original local waypoints [m] (progress is measured along them, as the metric does).
    limit : float
        The stall [s] that ends the run.
    dt : float
        Control period [s].
    """

    def __init__(self, path, limit, dt):
        from .metrics import PathProjector

        self.projector = PathProjector.of(path)
        self.progress = self.projector.progress
        self.limit, self.every = limit, max(1, int(round(1.0 / dt)))
        self.seen = 0                       # ticks of the log already counted
        self.best = self.anchor_best = self.anchor_t = None

    def stalled(self, flat) -> bool:
        """Count the log's new ticks (``flat``, :data:`COLUMNS` values a tick); whether the
        current stall has lasted ``limit`` seconds."""
        width = len(COLUMNS)
        start = self.seen * width
        ts = flat[start::width]
        s = self.progress(np.column_stack([flat[start + 1::width], flat[start + 2::width]]))
        return self.advance(ts, s.tolist())

    def advance(self, ts, progress) -> bool:
        """Count the new ticks at times ``ts`` [s] with their ``progress`` [m] along the path;
        whether the current stall has lasted ``limit`` seconds."""
        from .motion_metrics import PROGRESS_EPS

        self.seen += len(ts)
        best, anchor_best, anchor_t = self.best, self.anchor_best, self.anchor_t
        for t, p in zip(ts, progress):
            if best is None:
                best, anchor_best, anchor_t = p, p, t
            elif p > best:
                best = p
                if best - anchor_best >= PROGRESS_EPS:
                    anchor_best, anchor_t = best, t
        self.best, self.anchor_best, self.anchor_t = best, anchor_best, anchor_t
        return ts[-1] - anchor_t >= self.limit

    def first_stop(self, t, xy, stop):
        """The row at which the loop, checking every ``every`` ticks, would end a run whose log
        has times ``t`` (n,) [s], positions ``xy`` (n, 2) [m] and stop flags ``stop`` (n,); None
        when it would not."""
        t = np.asarray(t, dtype=float).tolist()
        progress = self.progress(xy).tolist() if len(t) else []
        for k in range(self.every - 1, len(t), self.every):
            if stop[k]:               # after the stop signal every tick is a stop tick
                return None
            if self.advance(t[self.seen:k + 1], progress[self.seen:k + 1]):
                return k
        return None


#: the most ticks the compiled loop records (its log is allocated whole: 42 MB); a longer time
#: limit runs the Python loop
COMPILED_TICKS = 250_000


def _drive(robot, dt, time_limit):
    """(ticks at most, delay in ticks, lag factor per tick) of the loop."""
    n_max = int(math.floor(time_limit / dt + 1e-9)) + 1
    delay = int(round(robot.command_delay / dt))
    alpha = 1.0 - math.exp(-dt / robot.actuator_tau) if robot.actuator_tau > 0 else 1.0
    return n_max, delay, alpha


def _compiled_kinds(ctrl):
    """(waypoint supply, controller) codes of :mod:`ppbook._tracking` for a controller the
    compiled loop runs (pure pursuit, lateral PID, Regulated PP), else None."""
    from .controllers import (ContinuousTarget, LateralPID, PurePursuit, RegulatedPurePursuit,
                              SeedTarget, SequentialTarget)

    controller = {PurePursuit: 0, LateralPID: 1, RegulatedPurePursuit: 2}.get(type(ctrl))
    target = {SeedTarget: 0, SequentialTarget: 1, ContinuousTarget: 2}.get(
        type(getattr(ctrl, "target", None)))
    return None if controller is None or target is None else (target, controller)


def _tracked(ctrl, start, robot, dt, time_limit, world, speed, release_rule, stall, local):
    """A run without the lidar: the loop compiled (:func:`ppbook._tracking.track`), then the
    world's checks and the early stop applied to the recorded poses (they only end such a run:
    the row where the loop would have stopped is the last). Returns (log, stop reason,
    projection of the trajectory onto ``local``)."""
    from . import _tracking as tk
    from .kernels import note_if_compiling
    from .metrics import PathProjector

    note_if_compiling(tk.track)
    n_max, delay, alpha = _drive(robot, dt, time_limit)
    kinds = np.zeros(8, dtype=np.int64)
    kinds[tk.TARGET], kinds[tk.CONTROLLER] = _compiled_kinds(ctrl)
    pp, tg = ctrl.pp, ctrl.target
    kinds[tk.TEXTBOOK], kinds[tk.END_ADAPTIVE] = pp.law == "textbook", pp.adaptive_end_lookahead
    kinds[tk.RELEASE], kinds[tk.TICKS], kinds[tk.DELAY] = release_rule == "always", n_max, delay
    prm = np.zeros(24)
    prm[[tk.LOOKAHEAD, tk.GOAL_TOL, tk.WAYPOINT_TOL, tk.SPEED, tk.DT, tk.ALPHA]] = (
        pp.lookahead, pp.goal_tolerance, pp.waypoint_tolerance, speed, dt, alpha)
    prm[[tk.MAX_V, tk.MAX_W, tk.NOISE_LIN, tk.NOISE_ANG]] = (
        robot.max_speed, robot.max_yaw_rate, robot.odometry_noise_linear,
        robot.odometry_noise_angular)
    for name, index in (("kp", tk.KP), ("ki", tk.KI), ("kd", tk.KD)):
        prm[index] = getattr(ctrl, name, 0.0)
    rpp = getattr(ctrl, "rpp", None)
    if rpp is not None:
        kinds[tk.VELOCITY_SCALED] = rpp.use_velocity_scaled_lookahead
        prm[tk.LOOK_TIME:tk.ROT_STEP + 1] = (
            rpp.lookahead_time, rpp.min_lookahead, rpp.max_lookahead, rpp.regulated_min_radius,
            rpp.regulated_min_speed, rpp.approach_distance, rpp.min_approach_speed,
            rpp.rotate_to_heading_angle, rpp.rotate_to_heading_rate, ctrl.max_yaw_rate, ctrl.dw)
    noisy = robot.odometry_noise_linear > 0 or robot.odometry_noise_angular > 0
    noise = (np.random.default_rng(robot.seed).standard_normal((n_max, 2)) if noisy
             else np.zeros((0, 2)))
    out = np.empty((n_max, len(COLUMNS)))
    cum = getattr(tg, "cum", None)
    rows, goal = tk.track(np.array(tg.px), np.array(tg.py),
                          np.array(cum) if cum is not None else np.zeros(len(tg.px)),
                          np.array(ctrl.schedule if ctrl.schedule is not None else [], dtype=float),
                          kinds, prm, noise, np.array(start, dtype=float), out)
    block, reason = out[:rows], "goal" if goal else "time_limit"
    hit = (world.first_hit(block[:, 1], block[:, 2], block[:, 3], block[:, 0])
           if world.static is not None or world.obstacles else None)
    end = rows if hit is None else hit[0] + 1
    cut = stall.first_stop(block[:end - (hit is not None), 0], block[:end - (hit is not None), 1:3],
                           block[:, 16]) if stall is not None else None
    if cut is not None:
        end, reason = cut + 1, "stagnated"
    elif hit is not None:
        k = hit[0]
        reason = "start_blocked" if hit[1] == "collision" and k == 0 else hit[1]
        if not block[k, 16]:
            _stop_row(block, k, ctrl, delay, alpha)
    block = np.array(block[:end])
    projector = stall.projector if stall is not None else PathProjector.of(local)
    return _Table(COLUMNS, block=block, dtypes=_DTYPES), reason, projector.project(block[:, 1:3])


def _stop_row(block, k, ctrl, delay, alpha):
    """Row ``k`` of the compiled loop's record made what the loop records when its checks stop
    the run there: no command, the controller's fields of the tick before, the drive's lag fed
    by what leaves the delay line."""
    row = block[k]
    row[4] = row[5] = row[17] = 0.0
    row[16] = 1.0
    row[8:13] = (block[k - 1, 8:13] if k else
                 (ctrl.target_index, ctrl.target_x, ctrl.target_y, ctrl.dy, ctrl.lookahead))
    va, wa = (block[k - 1, 6], block[k - 1, 7]) if k else (0.0, 0.0)
    cv, cw = (block[k - delay, 4], block[k - delay, 5]) if delay and k >= delay else (0.0, 0.0)
    row[6], row[7] = va + alpha * (cv - va), wa + alpha * (cw - wa)


def _loop(ctrl, start, robot, dt, time_limit, world, sensing, speeds, release_rule, stall=None):
    """The per-tick loop; returns (flat values, stop_reason, scans or None, appended chunks).

    ``ctrl`` is any :class:`ppbook.controllers.Controller`; ``sensing`` a :class:`Sensing`
    record (None without the replanner); ``speeds`` the cruise speeds (normal, replanning);
    ``stall`` a :class:`_StallWatch` (None: no early stop). The log is recorded as one flat
    list, :data:`COLUMNS` values a tick (:class:`_Table`).

    Per tick: collision and map checks, then (with the replanner) a scan, the replanner's
    update applied to the controller, the controller's command, the collision monitor, the
    Burger's limits, the delay line and lag, and the exact arc integration. Plain floats.
    """
    from .robot import saturate

    x, y, yaw = start
    ox, oy, oyaw = start
    n_max, delay, alpha = _drive(robot, dt, time_limit)
    queue = [(0.0, 0.0)] * delay
    noisy = robot.odometry_noise_linear > 0 or robot.odometry_noise_angular > 0
    if noisy:
        noise = np.random.default_rng(robot.seed).standard_normal((n_max, 2)).tolist()
    checks = world.static is not None or bool(world.obstacles)
    checked = frozenset((*_SOFT_STOPS, "time_limit"))    # reasons under which checks go on
    lidar, planner, monitor = sensing if sensing is not None else Sensing(None, None)
    scans = [] if lidar else None
    observe = getattr(ctrl, "observe", None)     # a user's controller sees each scan
    chunks = []
    ctrl.configure(speed=speeds[0], release_passed=release_rule == "always")
    step = ctrl.step
    mode, replanning, return_index = 0, False, -1
    va = wa = 0.0
    flat = []
    record = flat.extend
    reason = "time_limit"
    stopped = False
    for k in range(n_max):
        t = k * dt
        if checks and reason in checked:
            if not world.inside(x, y):
                reason, stopped = "left_map", True
            elif world.collides(x, y, yaw, t):
                reason, stopped = ("start_blocked" if k == 0 else "collision"), True
        if lidar is not None:
            ranges = lidar.scan((x, y, yaw), t)
            scans.append(ranges)
            if observe is not None:
                observe(ranges)
        if not stopped and planner is not None:
            upd = planner.step(t, (ox, oy, oyaw), ranges, lidar.labels)
            if upd.append is not None:
                ctrl.extend(upd.append)
                chunks.append(upd.append)
            if upd.follow is not None:
                ctrl.follow(*upd.follow)
            mode, replanning, return_index = upd.mode, upd.replan, upd.return_index
            cruise = (speeds[1] if replanning else speeds[0]) * (1.0 if upd.speed_scale is None else upd.speed_scale)
            ctrl.configure(speed=cruise, lookahead=upd.lookahead,
                           release_passed=release_rule == "always"
                           or (release_rule == "replan" and replanning))
            if upd.stop is not None:
                reason, stopped = upd.stop, True
        if not stopped:
            v, w = step(ox, oy, oyaw)
            if ctrl.goal_reached:
                reason, stopped = "goal", True
            elif monitor is not None and monitor.triggered(ranges, v):
                planner.record(t, "stop", detail="safety_stop: scan points inside the monitor zone")
                reason, stopped = "safety_stop", True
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
        record((t, x, y, yaw, v, w, va, wa, ctrl.target_index, ctrl.target_x, ctrl.target_y,
                ctrl.dy, ctrl.lookahead, mode, replanning, return_index, stopped, sat,
                ox, oy, oyaw))
        if stopped and (reason not in _SOFT_STOPS or (abs(va) < 1e-3 and abs(wa) < 1e-3
                                                      and not any(c != (0.0, 0.0) for c in queue))):
            break
        if stall is not None and not stopped and (k + 1) % stall.every == 0 and stall.stalled(flat):
            reason = "stagnated"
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
    return flat, reason, scans, chunks
