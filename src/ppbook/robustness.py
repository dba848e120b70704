"""The replanner in any placement: random obstacle families on planned missions of the shipped
maps, with a feasibility check and a collision check of their own (issue 14).

A *placement* is one planned mission (random start and goal on a shipped map, planned with
:func:`ppbook.plan` on the seed's costmap) plus obstacles the planner does not know, drawn by
one of the :data:`FAMILIES` with a fixed seed:

``single``
    one obstacle (a box or a cylinder, 0.1-0.8 m across, random yaw) on or beside the path;
``two_in_a_row``
    two such obstacles on the path, the second 0.8-3 m after the first;
``beside_wall``
    one obstacle on the path at its point nearest a wall, pushed toward the wall so that only
    the other side is open;
``corner``
    one obstacle at a corner of the planned path (a heading change > 30°);
``near_goal``
    one obstacle on the path 0.5-1.2 m before the goal;
``sudden``
    one obstacle on the path that appears when the robot (in the same mission without it) is
    0.5-3 m away from it.

A placement is *feasible* when a route exists for the robot's circumscribed disc on the true
world (map walls and obstacles, rasterised; planned with ppbook's planner from the start, or for
``sudden`` from where the robot is when the obstacle appears). Collisions are checked with an
exact footprint-polygon test of the logged poses (:func:`footprint_collisions`), independent of
the simulator's own. :func:`robustness_study` runs every strategy on every placement and
:meth:`RobustnessStudy.summary` gives, per strategy and family, reached / feasible with its
Wilson 95 % interval, collisions, stop reasons and the time overhead against the same mission
without obstacles; :func:`explain_miss` gives each feasible miss its reason (a rule at work, a
route narrower than the strategy's design width, or not explained) and
:meth:`RobustnessStudy.table` the table a reader reads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .errors import require

FAMILIES = ("single", "two_in_a_row", "beside_wall", "corner", "near_goal", "sudden")
MAPS = ("default", "alt1", "alt2")
#: the strategies compared, as simulate keywords
STRATEGIES = {
    "modes": {"strategy": "modes"},
    "costmap": {"strategy": "costmap"},
    "follow_the_gap": {"strategy": "follow_the_gap"},
    "modes (seed rules)": {"strategy": "modes", "variant": "seed"},
}
SIZE_RANGE = (0.1, 0.8)


def wilson_interval(successes: int, trials: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval of a proportion (95 % for the default ``z``); ``(nan, nan)`` for
    no trials. (:func:`ppbook.lessons.wilson_interval` uses it and refuses no trials.)

    Parameters
    ----------
    successes, trials : int
        Counts, 0 <= successes <= trials.
    z : float
        Normal quantile of the confidence level.

    >>> [round(v, 3) for v in wilson_interval(19, 20)]
    [0.764, 0.991]
    """
    require(0 <= successes <= trials, f"need 0 <= successes <= trials, got {successes}/{trials}")
    if trials == 0:
        return math.nan, math.nan
    p = successes / trials
    denom = 1.0 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


# --------------------------------------------------------------------------- missions


@dataclass(frozen=True, eq=False)
class Mission:
    """A planned mission on a shipped map and its run without obstacles.

    Attributes
    ----------
    map_name : str
    plan : Plan
    path : np.ndarray (N, 2)
        The local waypoints simulate drives [m].
    s : np.ndarray (N,)
        Arc length along ``path`` [m].
    plain : Run
        The mission without obstacles (and without the lidar, which has nothing to avoid).
    """

    map_name: str
    plan: object
    path: np.ndarray
    s: np.ndarray
    plain: object = field(repr=False)

    @property
    def gridmap(self):
        return self.plan.source.gridmap

    def at(self, s: float):
        """(point (2,), unit tangent (2,)) of the path at arc length ``s`` [m]."""
        k = int(np.clip(np.searchsorted(self.s, s), 1, len(self.path) - 1))
        a, b = self.path[k - 1], self.path[k]
        t = b - a
        n = float(np.hypot(*t))
        t = t / n if n > 0 else np.array([1.0, 0.0])
        f = (s - self.s[k - 1]) / max(self.s[k] - self.s[k - 1], 1e-12)
        return a + np.clip(f, 0.0, 1.0) * (b - a), t


def _missions(map_name, n, rng, min_length=5.0, max_length=10.0):
    """``n`` random feasible missions on ``map_name`` whose plain run reaches the goal."""
    from .costmap import seed_costmap
    from .errors import NoPathError, PlanningError
    from .geometry import polyline_lengths
    from .maps import load_map
    from .planning import plan
    from .sim import simulate

    gm = load_map(map_name)
    cm = seed_costmap(gm)
    free = np.argwhere(cm.cost < 200)
    out, tries = [], 0
    while len(out) < n and tries < 50 * n:
        tries += 1
        a, b = free[rng.integers(len(free), size=2)]
        pa, pb = (_cell_centre(gm, *a), _cell_centre(gm, *b))
        if not min_length <= math.dist(pa, pb) <= max_length:
            continue
        try:
            route = plan(cm, pa, pb)
        except (NoPathError, PlanningError):
            continue
        if route.length > 1.5 * max_length:
            continue
        plain = simulate(route, gridmap=gm)       # no obstacles: the lidar would change nothing
        if not plain.metrics["reached_goal"]:
            continue
        out.append(Mission(map_name, route, plain.path, polyline_lengths(plain.path), plain))
    return out


def _cell_centre(gm, row, col):
    ox, oy, _ = gm.origin
    return (ox + (col + 0.5) * gm.resolution, oy + (row + 0.5) * gm.resolution)


# --------------------------------------------------------------------------- placements


@dataclass(frozen=True, eq=False)
class Placement:
    """One mission with obstacles of one family.

    Attributes
    ----------
    family : str
    index : int
    mission : Mission
    obstacles : tuple of Box / Cylinder
    feasible : bool
        A route exists for the circumscribed disc (module docstring).
    """

    family: str
    index: int
    mission: Mission = field(repr=False)
    obstacles: tuple
    feasible: bool


def random_obstacle(rng, center, yaw=None, size_range=SIZE_RANGE):
    """A box (w, h each in ``size_range``, random yaw) or a cylinder (diameter in ``size_range``)
    at ``center``, with equal odds.

    Parameters
    ----------
    rng : numpy.random.Generator
    center : (x, y)
        Centre [m].
    yaw : float, optional
        Box yaw [rad]; default random.
    size_range : (float, float)
        Sizes [m].
    """
    from .world import Box, Cylinder

    lo, hi = size_range
    if rng.random() < 0.5:
        return Cylinder(tuple(center), 0.5 * rng.uniform(lo, hi))
    return Box(tuple(center), (rng.uniform(lo, hi), rng.uniform(lo, hi)),
               yaw=float(rng.uniform(0, math.pi) if yaw is None else yaw))


def _on_path(rng, mission, s, spread=0.3, size_range=SIZE_RANGE):
    p, t = mission.at(s)
    n = np.array([-t[1], t[0]])
    return random_obstacle(rng, p + rng.uniform(-spread, spread) * n, size_range=size_range)


def _wall_distance(mission, point, direction, reach=1.5, step=0.02):
    """Distance [m] from ``point`` along ``direction`` to the first wall cell (inf within reach)."""
    from .world import static_map

    st = static_map(mission.gridmap)
    r = np.arange(step, reach, step)
    q = point + r[:, None] * direction
    gx, gy = st.to_grid(q[:, 0], q[:, 1])
    col, row = np.floor(gx / st.res).astype(int), np.floor(gy / st.res).astype(int)
    ok = (row >= 0) & (row < st.rows) & (col >= 0) & (col < st.cols)
    hit = np.ones(len(r), dtype=bool)
    hit[ok] = st.occupied[row[ok], col[ok]]
    k = np.flatnonzero(hit)
    return float(r[k[0]]) if len(k) else math.inf


def _family_obstacles(family, rng, mission):
    """The obstacles of one placement of ``family`` on ``mission`` (module docstring)."""
    from .world import static_map

    L = float(mission.s[-1])
    lo, hi = 1.8, L - 1.3
    if family == "single":
        return (_on_path(rng, mission, rng.uniform(lo, hi), spread=0.4),)
    if family == "two_in_a_row":
        s1 = rng.uniform(lo, max(lo, L - 4.0))
        s2 = min(s1 + rng.uniform(0.8, 3.0), L - 1.0)
        return (_on_path(rng, mission, s1, 0.2), _on_path(rng, mission, s2, 0.2))
    if family == "near_goal":
        return (_on_path(rng, mission, L - rng.uniform(0.5, 1.2), 0.2),)
    if family == "corner":
        wps = mission.plan.waypoints
        turns = []
        for k in range(1, len(wps) - 1):
            a, b = wps[k] - wps[k - 1], wps[k + 1] - wps[k]
            ang = abs(math.atan2(a[0] * b[1] - a[1] * b[0], a @ b))
            d0 = float(np.hypot(*(wps[k] - wps[0])))
            if ang > math.radians(30) and d0 > lo and float(np.hypot(*(wps[-1] - wps[k]))) > 1.3:
                turns.append(k)
        if not turns:
            return None
        k = turns[int(rng.integers(len(turns)))]
        # the path's nearest point to the corner (the interpolated path cuts it)
        j = int(np.argmin(np.hypot(*(mission.path - wps[k]).T)))
        return (_on_path(rng, mission, float(mission.s[j]), 0.15),)
    if family == "beside_wall":
        s_grid = np.linspace(lo, hi, 60)
        pts = np.array([mission.at(s)[0] for s in s_grid])
        d = static_map(mission.gridmap).distances(pts)
        k = int(np.argmin(d + rng.uniform(0, 0.2, len(d))))
        p, t = mission.at(float(s_grid[k]))
        n = np.array([-t[1], t[0]])
        left, right = _wall_distance(mission, p, n), _wall_distance(mission, p, -n)
        side = n if left <= right else -n
        wall = min(left, right)
        ob = random_obstacle(rng, p, size_range=SIZE_RANGE)
        half = ob.bounding_radius
        # its far edge 0-0.15 m from the wall (no room for the robot there), or on the path
        shift = max(0.0, min(wall - half - rng.uniform(0.0, 0.15), half))
        return (replace(ob, center=tuple(p + shift * side)),)
    if family == "sudden":
        s0 = rng.uniform(max(lo, 3.2), hi) if hi > max(lo, 3.2) else hi
        ob = _on_path(rng, mission, s0, 0.2)
        gap = rng.uniform(0.5, 3.0)
        log = mission.plain.log
        travelled = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(log["x"]), np.diff(log["y"])))])
        k = int(np.searchsorted(travelled, max(0.0, s0 - gap)))
        t = float(log["t"].iloc[min(k, len(log) - 1)])
        return (replace(ob, appear_at=t),)
    raise ValueError(f"unknown family {family!r}")


def disc_route_exists(gridmap, obstacles, start, goal, radius) -> bool:
    """Whether a route exists for a disc of ``radius`` [m] from ``start`` to ``goal`` on the map
    with ``obstacles`` rasterised into it (cells within half a diagonal of an obstacle), planned
    with :func:`ppbook.plan` (blocked: the disc touches a lethal cell).

    Parameters
    ----------
    gridmap : GridMap
    obstacles : sequence of Box / Cylinder
    start, goal : (x, y)
        [m].
    radius : float
        The disc's radius [m] (the robot's circumscribed radius).
    """
    from .costmap import footprint_from_radius, inflate
    from .errors import NoPathError, PlanningError
    from .maps import GridMap
    from .planning import plan

    occ = np.asarray(gridmap.occupancy).copy()
    rows, cols = occ.shape
    res = gridmap.resolution
    ox, oy, _ = gridmap.origin
    for ob in obstacles:
        r = ob.bounding_radius + res
        c0, c1 = int((ob.center[0] - r - ox) / res), int((ob.center[0] + r - ox) / res) + 1
        r0, r1 = int((ob.center[1] - r - oy) / res), int((ob.center[1] + r - oy) / res) + 1
        c0, r0, c1, r1 = max(c0, 0), max(r0, 0), min(c1, cols), min(r1, rows)
        if c0 >= c1 or r0 >= r1:
            continue
        cc, rr = np.meshgrid(np.arange(c0, c1), np.arange(r0, r1))
        centres = np.column_stack([ox + (cc.ravel() + 0.5) * res, oy + (rr.ravel() + 0.5) * res])
        inside = ob.distance(centres) <= res / math.sqrt(2.0)
        occ[rr.ravel()[inside], cc.ravel()[inside]] = 100
    cm = inflate(GridMap(occ, res, gridmap.origin), radius + res, 1.0,
                 footprint=footprint_from_radius(radius))
    try:
        plan(cm, tuple(start), tuple(goal))
    except (NoPathError, PlanningError):
        return False
    return True


def placements(family: str, n: int, *, seed: int = 0, maps=MAPS, missions_per_map: int = 4):
    """``n`` placements of ``family`` (module docstring), drawn with ``seed`` on ``maps``.

    Parameters
    ----------
    family : str
        One of :data:`FAMILIES`.
    n : int
        Placements.
    seed : int
        The random seed (one stream per family).
    maps : sequence of str
        Shipped map names.
    missions_per_map : int
        Missions drawn per map; placements cycle over them.
    """
    require(family in FAMILIES, f"family must be one of {FAMILIES}, got {family!r}")
    require(isinstance(n, int) and n >= 1, f"n must be a whole number >= 1, got {n!r}")
    pool = _mission_pool(tuple(maps), missions_per_map, seed)
    rng = np.random.default_rng([seed, FAMILIES.index(family)])
    out, tries = [], 0
    while len(out) < n and tries < 20 * n:
        mission = pool[tries % len(pool)]
        tries += 1
        obs = _family_obstacles(family, rng, mission)
        if obs is None:
            continue
        out.append(Placement(family, len(out), mission, obs, _feasible(mission, obs)))
    return out


_POOLS: dict = {}


def _mission_pool(maps, per_map, seed):
    key = (maps, per_map, seed)
    if key not in _POOLS:
        rng = np.random.default_rng([seed, 99])
        _POOLS[key] = [m for name in maps for m in _missions(name, per_map, rng)]
    return _POOLS[key]


def _route_start(mission, obstacles):
    """Where a route must start: the mission's start, or for an obstacle that appears, where the
    robot is (in the mission without it) when it appears."""
    appear = [ob.appear_at for ob in obstacles if ob.appear_at is not None]
    if not appear:
        return mission.path[0]
    log = mission.plain.log
    row = log[log["t"] <= min(appear)].iloc[-1]
    return np.array([row["x"], row["y"]])


def route_exists(mission, obstacles, radius) -> bool:
    """Whether a disc of ``radius`` [m] has a route on the true world (map + ``obstacles``) from
    the route's start (:func:`_route_start`) to the goal (:func:`disc_route_exists`).

    Parameters
    ----------
    mission : Mission
    obstacles : sequence of Box / Cylinder
    radius : float
        [m]
    """
    start = _route_start(mission, obstacles)
    if any(ob.distance([start])[0] <= radius for ob in obstacles):
        return False
    return disc_route_exists(mission.gridmap, obstacles, start, mission.path[-1], radius)


def _feasible(mission, obstacles):
    from .robot import RobotParams

    return route_exists(mission, obstacles, RobotParams().circumscribed_radius)


def explain_miss(placement: Placement, row: dict, params) -> str:
    """Why a feasible placement was not reached (one reason per stop), from checks of its own:

    * the stop is one of the replanner's rules at work (the seed's stop for an obstacle first
      seen inside ``detect_distance``; ppbook's where the seed's condition fails at that range);
    * ``narrow``: every route passes a gap narrower than the replanner's own design width, a disc
      of radius ``clearance`` (the seed's 0.5 m bounding box, which the openings' bubble and the
      return points keep free), or for the costmap strategy its costmap's inscribed radius (the
      seed's 1 m footprint + padding): :func:`route_exists` with that radius fails;
    * otherwise ``not explained``, with the replanner's own stop detail.

    Parameters
    ----------
    placement : Placement
    row : dict
        :func:`run_placement`'s row (``stop_reason``, ``detail``).
    params : Params
        The run's parameters.
    """
    reason, detail = row["stop_reason"], row["detail"]
    r = params.replanner
    if reason == "stopped_obstacle":
        return f"rule: {detail.split(': ', 1)[-1]}"
    if r.strategy == "costmap":
        width = placement.mission.plan.source.inscribed_radius
        what = "the mission costmap's inscribed radius"
    else:
        width, what = r.clearance, "clearance (the seed's 0.5 m bounding box)"
    key = (id(placement), round(width, 6))
    if key not in _WIDE:
        _WIDE[key] = route_exists(placement.mission, placement.obstacles, width)
    if not _WIDE[key]:
        return f"narrow: no route for a disc of {what}, {width:.2f} m"
    where = _stop_context(row.get("run")) if reason == "safety_stop" else ""
    return f"not explained: a route for a {width:.2f} m disc exists ({detail or reason}{where})"


def _stop_context(run) -> str:
    """Where the collision monitor stopped ``run``: how far from a wall or the obstacle, and how
    long after the replanner's last decision."""
    if run is None:
        return ""
    from .world import static_map

    last = run.log.iloc[-1]
    xy = np.array([[last["x"], last["y"]]])
    wall = float(static_map(run.gridmap).distances(xy)[0]) if run.gridmap is not None else math.inf
    obs = min((float(ob.distance(xy)[0]) for ob in run.obstacles), default=math.inf)
    near = f"{min(wall, obs):.2f} m from {'a wall' if wall < obs else 'the obstacle'}"
    ev = run.events[run.events["event"] != "stop"] if run.events is not None else None
    if ev is None or not len(ev):
        return f"; centre {near}"
    e = ev.iloc[-1]
    return f"; centre {near}, {float(last['t']) - float(e['t']):.1f} s after '{e['event']}'"


_WIDE: dict = {}


# --------------------------------------------------------------------------- the exact check


def _rect(pose, hx, hy):
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    loc = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    return np.column_stack([x + c * loc[:, 0] - s * loc[:, 1], y + s * loc[:, 0] + c * loc[:, 1]])


def _segments_cross(p, q):
    """Whether any edge of convex polygon ``p`` (n, 2) crosses any edge of ``q`` (m, 2)."""
    a, b = p, np.roll(p, -1, axis=0)
    c, d = q, np.roll(q, -1, axis=0)

    def orient(u, v, w):
        return ((v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1])
                - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0]))

    A, B = a[:, None, :], b[:, None, :]
    C, D = c[None, :, :], d[None, :, :]
    o1, o2 = orient(A, B, C), orient(A, B, D)
    o3, o4 = orient(C, D, A), orient(C, D, B)
    return bool(np.any((o1 * o2 <= 0) & (o3 * o4 <= 0)))


def _inside_convex(points, poly):
    """Which ``points`` (k, 2) lie in the convex counter-clockwise polygon ``poly`` (edges count)."""
    a, b = poly, np.roll(poly, -1, axis=0)
    cross = ((b[None, :, 0] - a[None, :, 0]) * (points[:, None, 1] - a[None, :, 1])
             - (b[None, :, 1] - a[None, :, 1]) * (points[:, None, 0] - a[None, :, 0]))
    return np.all(cross >= 0, axis=1)


def _polygons_touch(p, q):
    return (_segments_cross(p, q) or bool(_inside_convex(p[:1], q).any())
            or bool(_inside_convex(q[:1], p).any()))


def _disc_touches_polygon(centre, radius, poly):
    if _inside_convex(np.asarray([centre]), poly)[0]:
        return True
    a, b = poly, np.roll(poly, -1, axis=0)
    ab = b - a
    u = np.clip(((centre - a) * ab).sum(1) / (ab * ab).sum(1), 0, 1)
    return bool(np.hypot(*(a + u[:, None] * ab - centre).T).min() <= radius)


def footprint_collisions(run, robot=None) -> int:
    """Logged ticks at which the footprint rectangle touches a wall cell or an obstacle present
    then: an exact polygon test (edge crossings and containment), independent of the simulator's
    separating-axis check.

    Parameters
    ----------
    run : Run
    robot : RobotParams, optional
        Default: the run's.
    """
    from scipy.spatial import cKDTree

    from .world import Box, static_map

    robot = robot or run.params.robot
    hx, hy = 0.5 * robot.footprint_length, 0.5 * robot.footprint_width
    reach = math.hypot(hx, hy)
    log = run.log
    poses = log[["x", "y", "yaw"]].to_numpy()
    times = log["t"].to_numpy()
    walls, tree, half = None, None, 0.0
    if run.gridmap is not None:
        st = static_map(run.gridmap)
        rr, cc = np.nonzero(st.occupied)
        if len(rr):
            ox, oy, _ = run.gridmap.origin
            res = st.res
            walls = np.column_stack([ox + (cc + 0.5) * res, oy + (rr + 0.5) * res])
            tree, half = cKDTree(walls), 0.5 * res
    # only ticks within reach of a wall cell or an obstacle need the polygon test
    near = np.zeros(len(poses), dtype=bool)
    if tree is not None:
        near |= tree.query(poses[:, :2])[0] <= reach + half * math.sqrt(2) + 1e-9
    for ob in run.obstacles:
        near |= np.hypot(*(poses[:, :2] - ob.center).T) <= reach + ob.bounding_radius
    count = 0
    for pose, t in zip(poses[near], times[near]):
        rect = _rect(pose, hx, hy)
        hit = False
        if tree is not None:
            for k in tree.query_ball_point(pose[:2], reach + half * math.sqrt(2) + 1e-9):
                cx, cy = walls[k]
                sq = np.array([[cx + half, cy + half], [cx - half, cy + half],
                               [cx - half, cy - half], [cx + half, cy - half]])
                if _polygons_touch(rect, sq):
                    hit = True
                    break
        for ob in run.obstacles:
            if hit:
                break
            if not ob.present(t) or math.dist(ob.center, pose[:2]) > reach + ob.bounding_radius:
                continue
            if isinstance(ob, Box):
                hit = _polygons_touch(rect, ob.corners())
            else:
                hit = _disc_touches_polygon(np.asarray(ob.center), ob.radius, rect)
        count += hit
    return count


# --------------------------------------------------------------------------- the study


def run_placement(placement: Placement, settings=None) -> dict:
    """Simulate ``placement`` with the parameters ``settings``; one row of the study.

    Parameters
    ----------
    placement : Placement
    settings : dict, optional
        Parameters by name for :func:`ppbook.simulate` (e.g. ``{"strategy": "costmap"}``).
    """
    from .sim import simulate

    m = placement.mission
    run = simulate(m.plan, gridmap=m.gridmap, obstacles=placement.obstacles, replan=True,
                   **dict(settings or {}))
    met = run.metrics
    ev = run.events
    stops = ev[ev["event"] == "stop"]["detail"] if ev is not None and len(ev) else []
    row = {"family": placement.family, "index": placement.index, "map": m.map_name,
           "feasible": placement.feasible, "reached": bool(met["reached_goal"]),
           "stop_reason": met["stop_reason"], "collided": bool(met["collided"]),
           "exact_collisions": footprint_collisions(run),
           "duration": float(met["duration"]), "plain_duration": float(m.plain.metrics["duration"]),
           "detail": "; ".join(stops) if len(stops) else "", "run": run}
    row["explanation"] = (explain_miss(placement, row, run.params)
                          if placement.feasible and not row["reached"] else "")
    return row


@dataclass(frozen=True, eq=False)
class RobustnessStudy:
    """Every strategy on every placement.

    Attributes
    ----------
    runs : pandas.DataFrame
        One row per (strategy, placement): :func:`run_placement`'s columns plus ``strategy``.
    """

    runs: object

    def summary(self):
        """Per strategy and family: feasible placements, reached, the Wilson 95 % interval,
        collisions (exact check), stop reasons of the feasible misses and their explanations
        (:func:`explain_miss`: ``rule``, ``narrow`` or ``not explained``, counted), and the median
        time overhead (duration / plain duration) of the reached runs."""
        import pandas as pd

        rows = []
        for (strategy, family), g in self.runs.groupby(["strategy", "family"], sort=False):
            f = g[g["feasible"]]
            k, n = int(f["reached"].sum()), len(f)
            lo, hi = wilson_interval(k, n)
            reached = f[f["reached"]]
            ratio = (reached["duration"] / reached["plain_duration"])
            misses = f.loc[~f["reached"], "stop_reason"].value_counts()
            why = f.loc[~f["reached"], "explanation"].str.split(":").str[0].value_counts()
            rows.append({"strategy": strategy, "family": family, "placements": len(g),
                         "feasible": n, "reached": k, "reached %": 100.0 * k / n if n else math.nan,
                         "95% low %": 100 * lo, "95% high %": 100 * hi,
                         "collisions": int((g["exact_collisions"] > 0).sum()),
                         "sim collisions": int(g["collided"].sum()),
                         "misses": ", ".join(f"{r} {c}" for r, c in misses.items()),
                         "why": ", ".join(f"{r} {c}" for r, c in why.items()),
                         "unexplained": int(why.get("not explained", 0)),
                         "overhead median": float(ratio.median()) if len(ratio) else math.nan,
                         "overhead max": float(ratio.max()) if len(ratio) else math.nan})
        return pd.DataFrame(rows)

    def table(self):
        """The summary as a reader reads it: per strategy and family, reached / feasible, the
        95 % interval [%], collisions, the stop reasons of the feasible misses with their
        explanations, and the median overhead (× the plain mission's time)."""
        import pandas as pd

        s = self.summary()
        return pd.DataFrame({
            "strategy": s["strategy"], "family": s["family"],
            "reached / feasible": [f"{k} / {n}" for k, n in zip(s["reached"], s["feasible"])],
            "95 % interval": [f"{lo:.0f}-{hi:.0f} %" if n else "-"
                              for lo, hi, n in zip(s["95% low %"], s["95% high %"], s["feasible"])],
            "collisions": s["collisions"],
            "stop reasons": s["misses"].replace("", "-"),
            "why": s["why"].replace("", "-"),
            "overhead": [f"{v:.2f}×" if v == v else "-" for v in s["overhead median"]],
        }).set_index(["strategy", "family"])

    def misses(self):
        """The feasible placements not reached: strategy, family, index, map, stop reason, the
        replanner's own account (its stop event) and the reason found (:func:`explain_miss`)."""
        r = self.runs
        return r.loc[r["feasible"] & ~r["reached"],
                     ["strategy", "family", "index", "map", "stop_reason", "detail", "explanation"]]

    def plot(self, ax=None):
        """Reached / feasible per family and strategy with the 95 % intervals
        (:func:`ppbook.plots.robustness.plot_robustness`)."""
        from .plots.robustness import plot_robustness

        return plot_robustness(self.summary(), ax=ax)


def robustness_study(n: int = 10, *, families=FAMILIES, strategies=None, seed: int = 0,
                     maps=MAPS, keep_runs: bool = False) -> RobustnessStudy:
    """Run every strategy on ``n`` placements of every family.

    Parameters
    ----------
    n : int
        Placements per family.
    families : sequence of str
        From :data:`FAMILIES`.
    strategies : dict, optional
        Name -> simulate keywords; default :data:`STRATEGIES`.
    seed : int
        Random seed of the missions and placements.
    maps : sequence of str
        Shipped maps.
    keep_runs : bool
        Keep each Run in the ``run`` column (memory); otherwise the column is dropped.
    """
    import pandas as pd

    strategies = STRATEGIES if strategies is None else strategies
    rows = []
    for family in families:
        for pl in placements(family, n, seed=seed, maps=maps):
            for name, kw in strategies.items():
                row = run_placement(pl, kw)
                row["strategy"] = name
                if not keep_runs:
                    row.pop("run")
                rows.append(row)
    return RobustnessStudy(pd.DataFrame(rows))


__all__ = ["FAMILIES", "MAPS", "STRATEGIES", "Mission", "Placement", "RobustnessStudy",
           "disc_route_exists", "explain_miss", "footprint_collisions", "placements",
           "random_obstacle", "robustness_study", "route_exists", "run_placement",
           "wilson_interval"]
