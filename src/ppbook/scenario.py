"""Scenarios: one mission's map, costmap, start, goal, obstacles and parameters, frozen and hashable.

A :class:`Scenario` builds its plan (and its world) once per process and then simulates
cheaply, so a sweep of hundreds of parameter sets plans once. The sweep (:mod:`ppbook.sweeps`),
the command line (:mod:`ppbook.cli`) and notebook 06 all take scenarios; the seed's missions
are registered by name (:func:`list_scenarios`, :func:`get_scenario`).

>>> import ppbook as pp
>>> s = pp.get_scenario("l_path")
>>> run = s.simulate(lookahead=0.35)
>>> run.metrics["reached_goal"], s.with_params(lookahead=0.35) == s.with_params(lookahead=0.35)
(True, True)

Registering more scenarios (the hook the chapter-6 experiments use)
-------------------------------------------------------------------
``register_scenario(name, factory)`` adds a named scenario; ``factory`` is a Scenario or a
zero-argument callable returning one (called on first use, so registering costs nothing), e.g.::

    register_scenario("alt1_test1", lambda: Scenario(
        "alt1_test1", map="alt1", start=(-4, -4), goal=(4, 4),
        obstacles=(Box((0, 0), (0.5, 0.5)),), replan=True,
        description="seed 6.1.1: one box on the straight line"))

The obstacles and ``replan`` flow unchanged into :func:`ppbook.simulate`.

The seed's experiments on the built-in maps (chapters 6 and 7: ``alt1_test1`` ...
``default_obstacle``, :data:`SEED_EXPERIMENTS`) are registered here too, each a Scenario
carrying its Plan, with obstacles placed along the planned path by a :class:`Placement`.
"""

from __future__ import annotations

import difflib
import functools
import hashlib
import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path

from .errors import ParameterError, PPBookError, require

#: the costmap setting that means the seed's planner costmap (:func:`ppbook.costmap.seed_costmap`)
SEED_COSTMAP = "seed"
#: the costmap setting that plans on the raw occupancy grid (no inflation)
NO_COSTMAP = "none"


class _MapRef:
    """A GridMap inside a frozen Scenario: compared and hashed by its content digest."""

    __slots__ = ("gridmap", "digest")

    def __init__(self, gridmap):
        import numpy as np

        self.gridmap = gridmap
        h = hashlib.sha256(np.ascontiguousarray(gridmap.occupancy).tobytes())
        h.update(repr((gridmap.occupancy.shape, float(gridmap.resolution),
                       tuple(gridmap.origin))).encode())
        self.digest = h.hexdigest()[:16]

    def __eq__(self, other):
        return isinstance(other, _MapRef) and other.digest == self.digest

    def __hash__(self):
        return hash(self.digest)

    def __repr__(self):
        return f"GridMap({self.gridmap.name or 'unnamed'}#{self.digest})"


def _pairs(value, what) -> tuple:
    """A dict (or pairs) as a sorted tuple of (name, value) pairs, hashable."""
    if value is None:
        return ()
    items = dict(value).items()
    for k, v in items:
        try:
            hash(v)
        except TypeError as exc:
            raise ParameterError(f"{what} value for {k!r} must be hashable (a number, string or "
                                 f"tuple), got {v!r}") from exc
    return tuple(sorted(items))


def _xy(value, name):
    if value is None:
        return None
    try:
        x, y = (float(c) for c in value)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{name} must be two numbers (x, y) [m], got {value!r}") from exc
    require(math.isfinite(x) and math.isfinite(y), f"{name} must be finite, got {value!r}")
    return (x, y)


@dataclass(frozen=True)
class Scenario:
    """One mission, ready to simulate many times (the seed's launch file + parametros.yaml).

    Either ``map`` with ``start`` and ``goal`` (the path is planned with Lazy Theta* on the
    costmap, as the seed's planner node does), or explicit global ``waypoints`` (no planner;
    optionally with a ``map`` for collisions and drawing). The local path is the global waypoints
    interpolated with the run's ``points_per_m``, ``interp_dim`` and ``method`` (seed
    ``interpolar``), inside :func:`ppbook.simulate`.

    Parameters
    ----------
    name : str
        Label (the sweep's ``scenario`` column).
    map : str, path or GridMap, optional
        Built-in map name, a map_server YAML path, or a GridMap.
    start, goal : (x, y) [m], optional
        Planner query (needs ``map``).
    waypoints : sequence of (x, y) [m], optional
        Global waypoints instead of a planner query.
    costmap : "seed", "none" or dict
        ``"seed"``: :func:`ppbook.seed_costmap`; ``"none"``: plan on the occupancy grid; a dict
        is passed to :func:`ppbook.inflate` (``inflation_radius``, ``cost_scaling_factor``,
        ``robot_radius`` ...).
    planner : dict, optional
        Extra :func:`ppbook.plan` options (``algorithm``, ``cost_weight`` ...).
    obstacles : tuple of Box / Cylinder
        Obstacles the planner does not know, passed to :func:`ppbook.simulate`.
    replan : bool
        The seed's ``modo_replanificar``, passed to :func:`ppbook.simulate`.
    params : dict, optional
        Base parameters (any :func:`ppbook.config.parameter_names` name, or the seed's);
        :meth:`simulate`'s keywords override them. ``controller`` selects the controller.
    start_pose : (x, y, yaw), optional
        Default: the first local waypoint, heading along the path.
    time_limit : float [s], optional
        Default: :func:`ppbook.sim.default_time_limit`.
    description : str
        One line for tables and ``ppbook experiment --help``.
    """

    name: str
    map: object = None
    start: tuple | None = None
    goal: tuple | None = None
    waypoints: tuple | None = None
    costmap: object = SEED_COSTMAP
    planner: tuple = ()
    obstacles: tuple = ()
    replan: bool = False
    params: tuple = ()
    start_pose: tuple | None = None
    time_limit: float | None = None
    description: str = field(default="", compare=False)

    def __post_init__(self):
        from .config import Params

        set_ = functools.partial(object.__setattr__, self)
        require(isinstance(self.name, str) and self.name, "a Scenario needs a non-empty name")
        if self.map is not None and not isinstance(self.map, (str, _MapRef)):
            if isinstance(self.map, Path):
                set_("map", str(self.map))
            else:
                require(hasattr(self.map, "occupancy"), f"map must be a built-in map name, a YAML "
                        f"path or a GridMap, got {type(self.map).__name__}")
                set_("map", _MapRef(self.map))
        set_("start", _xy(self.start, "start"))
        set_("goal", _xy(self.goal, "goal"))
        if self.waypoints is not None:
            wp = tuple(_xy(p, "waypoint") for p in self.waypoints)
            require(len(wp) >= 2, "waypoints needs at least two points (x, y) [m]")
            set_("waypoints", wp)
        else:
            require(self.map is not None and self.start is not None and self.goal is not None,
                    f"scenario {self.name!r} needs either waypoints or a map with start and goal")
        if not isinstance(self.costmap, str):
            set_("costmap", _pairs(self.costmap, "costmap"))
        else:
            require(self.costmap in (SEED_COSTMAP, NO_COSTMAP),
                    f"costmap must be 'seed', 'none' or a dict of ppbook.inflate options, got "
                    f"{self.costmap!r}")
        set_("planner", _pairs(self.planner, "planner"))
        set_("obstacles", tuple(self.obstacles))
        set_("params", _pairs(self.params, "params"))
        Params.build(**dict(self.params))          # unknown names and bad values fail here
        if self.start_pose is not None:
            pose = tuple(float(c) for c in self.start_pose)
            require(len(pose) == 3 and all(map(math.isfinite, pose)),
                    f"start_pose must be three finite numbers (x, y, yaw), got {self.start_pose!r}")
            set_("start_pose", pose)
        require(isinstance(self.replan, bool), f"replan must be True or False, got {self.replan!r}")

    # ------------------------------------------------------------------ building (once)

    @property
    def gridmap(self):
        """The GridMap (loaded once per process), or None."""
        if self.map is None:
            return None
        if isinstance(self.map, _MapRef):
            return self.map.gridmap
        return _load_map(self.map)

    @property
    def plan(self):
        """The :class:`ppbook.Plan` (planned once per process), or None for explicit waypoints.

        :meth:`simulate` passes this Plan itself to :func:`ppbook.simulate`, so the run is
        interpolated on the plan's costmap (``source``) and the costmap replanner re-uses that
        costmap and the plan's ``cost_weight``: a Scenario and ``simulate(scenario.plan, ...)``
        are the same mission."""
        if self.waypoints is not None:
            return None
        return _plan(self)

    @property
    def global_waypoints(self):
        """The global waypoints (K, 2) [m]: the plan's or the explicit ones."""
        import numpy as np

        if self.waypoints is not None:
            return np.asarray(self.waypoints, dtype=float)
        return np.asarray(self.plan.waypoints, dtype=float)

    @property
    def world(self):
        """The :class:`ppbook.World` (map + obstacles), built once per process."""
        return _world(self)

    def build(self) -> Scenario:
        """Load the map and plan now (raises the planner's error); returns ``self``."""
        self.global_waypoints
        return self

    # ------------------------------------------------------------------ simulating (cheap)

    def parameters(self, **overrides):
        """The effective :class:`ppbook.config.Params` of a run: the scenario's ``replan``, its
        ``params`` and ``overrides`` (what :meth:`simulate` runs with)."""
        from .config import Params

        return Params.build(**{"replan": self.replan, **dict(self.params), **overrides})

    def simulate(self, **params):
        """Simulate the mission with ``params`` overriding the scenario's; returns a Run.

        ``controller`` and ``replan`` (e.g. from a parametros.yaml's ``modo_pid`` and
        ``modo_replanificar``) may be given as parameters and override the scenario's;
        everything else goes to :func:`ppbook.simulate` by name.
        """
        from .sim import simulate

        merged = {**dict(self.params), **params}
        controller = merged.pop("controller", "pure_pursuit")
        replan = merged.pop("replan", self.replan)
        time_limit = merged.pop("time_limit", self.time_limit)
        path = self.plan if self.waypoints is None else _PlanLike(self.global_waypoints)
        return simulate(path, start_pose=self.start_pose,
                        controller=controller, gridmap=self.gridmap, obstacles=self.obstacles,
                        replan=replan, time_limit=time_limit, **merged)

    def with_params(self, **params) -> Scenario:
        """A copy whose base parameters are updated with ``params``."""
        return replace(self, params={**dict(self.params), **params})

    # ------------------------------------------------------------------ identity

    def key(self) -> str:
        """A stable text identity (the sweep cache's key): every field that changes a run, the
        map by its content (the YAML's and the image's bytes, or a GridMap's cells)."""
        def enc(v):
            if isinstance(v, _MapRef):
                return f"gridmap:{v.digest}"
            if isinstance(v, str):
                return f"map:{v}:{map_content_digest(v)}" if v is self.map else repr(v)
            return repr(v)

        data = {f: enc(getattr(self, f)) for f in (
            "name", "map", "start", "goal", "waypoints", "costmap", "planner", "obstacles",
            "replan", "params", "start_pose", "time_limit")}
        return json.dumps(data, sort_keys=True)


class _PlanLike:
    """Global waypoints that :func:`ppbook.simulate` interpolates with the run's settings."""

    __slots__ = ("waypoints",)

    def __init__(self, waypoints):
        self.waypoints = waypoints


def map_content_digest(map_ref) -> str:
    """Digest of a map's content: its YAML's bytes and its image's bytes (16 hex digits).

    Parameters
    ----------
    map_ref : str or os.PathLike
        A built-in map name or a map_server YAML path.

    Returns
    -------
    str
        ``"missing"`` when the YAML does not exist.
    """
    from .maps import _builtin_yaml

    text = str(map_ref)
    path = Path(text) if text.endswith((".yaml", ".yml")) else None
    if path is None:
        try:
            path = _builtin_yaml(text)
        except PPBookError:
            return "missing"
    if not path.is_file():
        return "missing"
    import yaml

    yaml_path = path
    raw = yaml_path.read_bytes()
    h = hashlib.sha256(raw)
    try:
        image = (yaml.safe_load(raw) or {}).get("image")
    except (yaml.YAMLError, AttributeError):
        image = None
    if isinstance(image, str):
        img = (yaml_path.parent / image)
        h.update(img.read_bytes() if img.is_file() else b"missing image")
    return h.hexdigest()[:16]


@functools.lru_cache(maxsize=32)
def _load_map(name_or_path):
    from .maps import load_map

    return load_map(name_or_path)


@functools.lru_cache(maxsize=64)
def _plan(scenario: Scenario):
    from .costmap import inflate, seed_costmap
    from .planning import plan

    gridmap = scenario.gridmap
    if scenario.costmap == SEED_COSTMAP:
        grid = seed_costmap(gridmap)
    elif scenario.costmap == NO_COSTMAP:
        grid = gridmap
    else:
        options = dict(scenario.costmap)
        grid = inflate(gridmap, options.pop("inflation_radius"),
                       options.pop("cost_scaling_factor"), **options)
    return plan(grid, scenario.start, scenario.goal, **dict(scenario.planner))


@functools.lru_cache(maxsize=64)
def _world(scenario: Scenario):
    from .world import World

    return World(scenario.gridmap, scenario.obstacles, scenario.parameters().robot)


# ---------------------------------------------------------------------- the named scenarios

_REGISTRY: dict = {}


def register_scenario(name: str, factory, *, replace: bool = False) -> None:
    """Register a named scenario: ``factory`` is a Scenario or a callable returning one.

    The hook for missions defined elsewhere (the chapter-6 experiments with obstacles and the
    replanner); ``replace=True`` overwrites an existing name.

    Parameters
    ----------
    name : str
        The name :func:`get_scenario` and ``ppbook experiment NAME`` use.
    factory : Scenario or callable
        The scenario, or a zero-argument callable returning one (called on first use).
    replace : bool
        Overwrite a scenario already registered under ``name`` (otherwise that raises
        ParameterError).
    """
    require(isinstance(name, str) and name, "a scenario name must be a non-empty string")
    require(replace or name not in _REGISTRY,
            f"a scenario named {name!r} is already registered; pass replace=True to overwrite it")
    _REGISTRY[name] = factory
    _resolve.cache_clear()


def list_scenarios() -> list[str]:
    """Names of the registered scenarios (the seed's missions first)."""
    return list(_REGISTRY)


def get_scenario(name) -> Scenario:
    """The named scenario (a Scenario passes through); unknown names list close matches.

    Parameters
    ----------
    name : str or Scenario
        A registered name (:func:`list_scenarios`), or a Scenario, returned unchanged.

    Returns
    -------
    Scenario

    Raises
    ------
    ParameterError
        ``name`` is not registered (the message names close matches).
    """
    if isinstance(name, Scenario):
        return name
    if name not in _REGISTRY:
        close = difflib.get_close_matches(str(name), list(_REGISTRY), n=3, cutoff=0.5)
        hint = f" Did you mean {', '.join(map(repr, close))}?" if close else ""
        raise ParameterError(f"unknown scenario {name!r}.{hint} ppbook.list_scenarios() lists "
                             f"them: {', '.join(_REGISTRY)}")
    return _resolve(name)


@functools.lru_cache(maxsize=None)
def _resolve(name):
    entry = _REGISTRY[name]
    scenario = entry if isinstance(entry, Scenario) else entry()
    if not isinstance(scenario, Scenario):
        raise PPBookError(f"the factory registered as {name!r} returned "
                          f"{type(scenario).__name__}, not a Scenario")
    return scenario


def _curvy_waypoints():
    """Seven waypoints on a sine of amplitude 0.6 m and wavelength 3 m along x (0..4.5 m)."""
    xs = [0.0, 0.75, 1.5, 2.25, 3.0, 3.75, 4.5]
    return tuple((x, round(0.6 * math.sin(2.0 * math.pi * x / 3.0), 6)) for x in xs)


#: the seed's L-shaped test path of ppbook's notebooks 05 and 07 (2 m, left turn, 2 m)
L_PATH = ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0))
#: "trayectoria propuesta simple" (seed 5.10, figures 5.12-5.14): a straight run with one
#: double bend, as a planner's polyline around one obstacle
SIMPLE_PATH = ((0.0, 0.0), (1.5, 0.0), (2.5, 1.0), (4.0, 1.0))

register_scenario("l_path", Scenario(
    "l_path", waypoints=L_PATH, params={"method": "linear"},
    description="the L-shaped test path (2 m, 90° left, 2 m), linearly interpolated"))
register_scenario("seed_query", lambda: Scenario(
    "seed_query", map="default", start=(0.0, 0.0), goal=(1.0, 3.0), costmap=SEED_COSTMAP,
    description="the seed's planner query (0, 0) -> (1, 3) on the default map, seed costmap"))
register_scenario("simple", Scenario(
    "simple", waypoints=SIMPLE_PATH,
    description="seed 5.10 simple path (figs 5.12-5.14): straight, a 45° double bend, straight"))
register_scenario("curvy", lambda: Scenario(
    "curvy", waypoints=_curvy_waypoints(),
    description="seed 5.10 curvilinear path (figs 5.15-5.17): 1.5 periods of a 0.6 m sine"))
register_scenario("demanding", lambda: Scenario(
    "demanding", map="alt2", start=(-7.0, -4.0), goal=(7.0, 4.0), costmap=SEED_COSTMAP,
    description="seed 5.10 demanding path (figs 5.18-5.21): 20 m across the office map, "
                "through doors and the corridor"))



@dataclass(frozen=True)
class Placement:
    """An obstacle placed relative to the planned path (the seed's experiments describe where
    obstacles stand on the path, not their coordinates).

    Parameters
    ----------
    s : float
        Arc length [m] along the interpolated planned path of the obstacle's centre.
    size : (w, h) or float
        A box's side lengths [m] along and across the path, or a cylinder's radius [m].
    lateral : float
        Shift [m] of the centre to the left of the path (negative: right).
    appear_at : float or None
        Time [s] at which it appears.
    """

    s: float
    size: object
    lateral: float = 0.0
    appear_at: float | None = None

    def resolve(self, local):
        """The Box / Cylinder for the local path (M, 2) [m], turned to the path's heading."""
        import numpy as np

        from .geometry import polyline_lengths
        from .world import Box, Cylinder

        arc = polyline_lengths(local)
        require(0 <= self.s <= arc[-1], f"placement s = {self.s} m is off the path "
                                        f"(0..{arc[-1]:.2f} m)")
        k = int(min(np.searchsorted(arc, self.s), len(local) - 2))
        p, q = local[k], local[k + 1]
        h = math.atan2(q[1] - p[1], q[0] - p[0])
        frac = (self.s - arc[k]) / max(arc[k + 1] - arc[k], 1e-12)
        c = p + frac * (q - p) + self.lateral * np.array([-math.sin(h), math.cos(h)])
        if np.ndim(self.size) == 0:
            return Cylinder(tuple(c), float(self.size), appear_at=self.appear_at)
        return Box(tuple(c), tuple(self.size), yaw=h, appear_at=self.appear_at)


_BOX = (0.4, 0.4)
#: the seed's experiments on the built-in maps: name -> (section, situation, how it was set up,
#: map, start, goal, placements along the planned path)
SEED_EXPERIMENTS = {
    "alt1_test1": (
        "6.1.1", "alternative map 1: a path on which two obstacles are placed that interfere",
        "start and goal in opposite corners of the open area so the plan has one long diagonal; "
        "two 0.4 m boxes on it, 3.8 m and 9.0 m along the path, far enough apart that the robot "
        "has rejoined the path before it sees the second",
        "alt1", (-4.5, -4.5), (4.5, 4.5), (Placement(3.8, _BOX), Placement(9.0, _BOX))),
    "alt1_test2": (
        "6.1.2", "alternative map 1: a series of obstacles one behind another obstructing a "
        "longer stretch of the path",
        "the same start and goal; three 0.4 m boxes in a row on the diagonal, 0.6 m apart "
        "(5.0, 5.6, 6.2 m along the path): 1.6 m of path blocked",
        "alt1", (-4.5, -4.5), (4.5, 4.5),
        (Placement(5.0, _BOX), Placement(5.6, _BOX), Placement(6.2, _BOX))),
    "alt2_test1": (
        "6.2.1", "alternative map 2 (an office without furniture): one obstacle on the path",
        "from the north-middle room to the south-middle one through the corridor; a 0.4 m box in "
        "the north room, 3.0 m along the path, where the room leaves space on both sides",
        "alt2", (-2.5, 6.0), (2.5, -6.0), (Placement(3.0, _BOX),)),
    "alt2_test2": (
        "6.2.2", "alternative map 2: consecutive obstacles interfering with the path",
        "the same start and goal; in the south room, a 0.4 m box on the path 10.0 m along it and "
        "a second one 0.9 m further and 0.35 m to the left, so the robot meets the second while "
        "it is still going round the first",
        "alt2", (-2.5, 6.0), (2.5, -6.0),
        (Placement(10.0, _BOX), Placement(10.9, _BOX, lateral=0.35))),
    "alt2_corridor": (
        "6.2", "alternative map 2: an obstacle in the 2 m corridor (not in the seed; the office's "
        "narrow part)",
        "the same start and goal; a 0.3 m box in the corridor, 6.7 m along the path",
        "alt2", (-2.5, 6.0), (2.5, -6.0), (Placement(6.7, (0.3, 0.3)),)),
    "default_no_obstacle": (
        "7.1", "default map: the planned path followed without obstacle",
        "a long plan across the default map (two straight stretches, 13 m), no obstacle",
        "default", (-2.0, -3.0), (6.0, 7.5), ()),
    "default_obstacle": (
        "7.2", "default map: the same path with an obstacle; detection at 25 s, mode 2 at 45 s, "
        "return at 70 s in the seed's figure 7.2.2",
        "the same path; a 0.5 m box centred 7.0 m along it, so its face is 1.3 m ahead (the "
        "detection distance) after about 25 s at 0.22 m/s, as in the seed",
        "default", (-2.0, -3.0), (6.0, 7.5), (Placement(7.0, (0.5, 0.5)),)),
    "alt1_segment_length": (
        "4.2.13", "figure 4.17: a badly chosen mode-2 segment length leaves the robot lost",
        "alternative map 1's row of three boxes (test 2) moved 2 m further along the diagonal "
        "(7.0, 7.6, 8.2 m), where the wall x = 3 m and the wall y = 3.1 m close in on the "
        "diversion; run with several mode2_segment_length values",
        "alt1", (-4.5, -4.5), (4.5, 4.5),
        (Placement(7.0, _BOX), Placement(7.6, _BOX), Placement(8.2, _BOX))),
}


def seed_experiment(name: str, placements=None) -> Scenario:
    """The seed's experiment ``name`` (:data:`SEED_EXPERIMENTS`) as a Scenario carrying its Plan.

    The obstacles are resolved on the plan's default interpolation; with obstacles the
    scenario replans (``replan=True``, the seed's modes unless ``strategy`` says otherwise).

    Parameters
    ----------
    name : str
        A key of :data:`SEED_EXPERIMENTS`.
    placements : sequence of Placement, optional
        Other obstacles for the same mission (default: the experiment's own).
    """
    import numpy as np

    from .interpolation import interpolate

    require(name in SEED_EXPERIMENTS, f"unknown seed experiment {name!r}; choose one of "
                                      f"{list(SEED_EXPERIMENTS)}")
    section, situation, _how, map_name, start, goal, own = SEED_EXPERIMENTS[name]
    base = Scenario(name, map=map_name, start=start, goal=goal,
                    description=f"seed {section}: {situation}")
    placed = own if placements is None else tuple(placements)
    local = np.asarray(interpolate(base.plan.waypoints), dtype=float)
    obstacles = tuple(p.resolve(local) for p in placed)
    return replace(base, obstacles=obstacles, replan=bool(obstacles))


for _name in SEED_EXPERIMENTS:
    register_scenario(_name, functools.partial(seed_experiment, _name))

__all__ = ["Scenario", "get_scenario", "list_scenarios", "register_scenario", "L_PATH",
           "SIMPLE_PATH", "Placement", "SEED_EXPERIMENTS", "seed_experiment"]
