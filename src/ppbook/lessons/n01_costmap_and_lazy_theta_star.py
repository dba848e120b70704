"""Notebook 01 (costmap and Lazy Theta*, seed section 3): its studies and its findings.

The studies, in the notebook's order: the footprint and inflation settings against the plans
(:func:`footprint_study`, :func:`inflation_study`), what a cost weight buys
(:func:`cost_weight_study`), and path lengths on random grids against the exact optimum
(:func:`path_length_study`). :data:`CLAIMS` are declared before any of them runs;
:func:`findings` decides them.

ppbook's planner (:func:`ppbook.plan`) is plain, distance-only Lazy Theta* (Nash, Koenig and
Tovey 2010) by default, ``cost_weight=0``: every cell with cost below 253 is free and equal.
With ``cost_weight > 0`` it **weighs the cells' costs**: an edge costs its length x
(1 + cost_weight x the mean normalised cell cost along it). The seed does not say whether or how
its planner weighs the costs; the claims below say which planner each one runs.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..costmap import SEED_COST_SCALING_FACTOR, SEED_FOOTPRINT_PADDING, SEED_INFLATION_RADIUS
from ..errors import NoPathError, PlanningError, require
from ..robot import RobotParams
from . import SEED_QUERY, Claim, Proportion, at_least, at_most, findings_table, is_true
from ..sweeps import cached_study

#: the query of the planner comparison (across the default map) [m]
QUERY = ((-5.5, -4.5), (6.5, 7.0))
#: the Burger's body (ROBOTIS): 0.138 m long x 0.178 m wide [m]
BURGER_SIZE = (RobotParams.footprint_length, RobotParams.footprint_width)
#: the cost weight of the cost-aware planner in the studies
COST_AWARE_WEIGHT = 5.0
#: the random-grid family behind the verdicts (the same in fast and full mode)
GRID_FAMILY = dict(shapes=((20, 20), (30, 30)), fractions=(0.05, 0.1, 0.2, 0.3), n_trials=5, seed=0)
#: the smallest and the seed's inflation radius compared [m]
INFLATION_RADII = (0.6, 1.0, 2.0, SEED_INFLATION_RADIUS)

# ------------------------------------------------------------------------------ claims

CLAIMS = (
    Claim("footprint_twice",
          "The footprint is a square of 0.5 m side, practically twice the robot's real dimensions.",
          at_most(2.5, partly=3.0, unit="x"), source="seed", section="3.1",
          quote="un cuadrado en el plano de 0.5 m de lado, prácticamente el doble que las "
                "dimensiones reales del robot",
          scenarios="the footprint of figure 3.3 as costmap_2d reads it (vertices ±0.5 m, "
                    "padding 0.05 m)",
          measure="side of the padded footprint / the Burger's largest body dimension (0.178 m)"),
    Claim("footprint_safer",
          "With the enlarged footprint the generated paths are safer.",
          at_least(0.05, unit="m"), source="seed", section="3.1",
          quote="Con ambos cambios, se logran unas trayectorias generadas más seguras",
          scenarios="two queries (the map crossing and the seed's (0, 0) -> (1, 3)), distance-only "
                    "Lazy Theta* (cost_weight 0), seed inflation",
          measure="closest approach to a wall cell with the seed's footprint minus with the "
                  "Burger's own (robot_radius 0.1126 m), the smaller of the two queries"),
    Claim("inflation_safer",
          "With the adjusted inflation_radius the generated paths are safer.",
          at_least(0.05, unit="m"), source="seed", section="3.1",
          quote="se necesitó ajustar el valor del parámetro “inflation_radius”. Con ambos "
                "cambios, se logran unas trayectorias generadas más seguras",
          scenarios="the map crossing, seed footprint, cost_scaling_factor 1.2, Lazy Theta* "
                    "weighing the cells' costs (cost_weight 5). The distance-only planner "
                    "(cost_weight 0) is not a test: inflation only changes costs 1..252, which "
                    "it ignores, so its path is the same at every radius (shown in the detail)",
          measure="gain in closest approach to a wall [m] from inflation_radius 0.6 m (about "
                  "costmap_2d's default 0.55 m) to the seed's 3.0 m"),
    Claim("centre_clearance",
          "The planned path keeps the robot's centre at least the inscribed radius from every "
          "wall cell.",
          at_least(0.0, unit="m"),
          scenarios="two queries, distance-only Lazy Theta*, seed costmap",
          measure="closest approach of the path to a wall cell minus the inscribed radius"),
    Claim("cost_weight_trade",
          "Weighing the cells' costs (cost_weight 5) buys clearance from walls for path length.",
          at_least(0.05, unit="m"),
          scenarios="the map crossing, seed costmap, Lazy Theta* with cost_weight 0 and 5",
          measure="gain in closest approach to a wall [m] (the length price in the detail)"),
    Claim("waypoints_at_heading_changes",
          "The planner stores as waypoints only the points where the slope changes; a long "
          "straight has one waypoint at its start and one at its end.",
          is_true(), source="seed", section="3.1",
          quote="el planificador sólo almacena como “waypoints” aquellos puntos donde se produce "
                "un cambio de pendiente",
          scenarios="two queries on the seed costmap",
          measure="every interior waypoint turns the path (heading change > 1e-6 rad)"),
    Claim("lazy_fewer_checks",
          "Lazy Theta* makes fewer line-of-sight checks than Theta* (Nash, Koenig & Tovey 2010).",
          at_least(0.9, partly=0.5, unit="%"),
          scenarios="the map crossing and a random family of 40 grids (20x20 and 30x30, 5-30 % "
                    "blocked, seed 0)",
          measure="share of cases with fewer checks"),
    Claim("lazy_as_short",
          "Lazy Theta*'s paths are about as short as Theta*'s (within 1 % on average).",
          at_most(1.01, partly=1.03, unit="x"),
          scenarios="the random family of 40 grids",
          measure="mean length ratio Lazy Theta* / Theta*"),
    Claim("astar_bound",
          "8-neighbour A* paths are at most sqrt(4 - 2 sqrt 2) = 1.0824 times the shortest path.",
          at_most(float(np.sqrt(4 - 2 * np.sqrt(2))) + 1e-12, unit="x"),
          scenarios="the random family of 40 grids, exact optimum from a visibility graph",
          measure="worst A* length ratio to the optimum"),
    Claim("any_angle_not_optimal",
          "Theta* and Lazy Theta* are not optimal: on some grid each is longer than the optimum.",
          is_true(),
          scenarios="the random family of 40 grids",
          measure="worst ratio of each above 1"),
)
_BY_KEY = {c.key: c for c in CLAIMS}


# ------------------------------------------------------------------------------ studies


@cached_study
def footprint_study(gridmap, queries=(QUERY, SEED_QUERY)):
    """The seed's footprint against the Burger's own, distance-only Lazy Theta*, seed inflation
    (a study: computed once, then read back).

    Parameters
    ----------
    gridmap : GridMap
        The map (the default map in the notebook).
    queries : sequence of ((x, y), (x, y))
        Start and goal [m].

    Returns
    -------
    pandas.DataFrame
        One row per (footprint, query): inscribed radius [m], length [m], closest approach of
        the path to a wall cell [m].
    """
    import pandas as pd

    from ..costmap import inflate, seed_costmap
    from ..planning import path_clearance, plan
    from ..robot import RobotParams

    burger = RobotParams().circumscribed_radius
    costmaps = {"seed ±0.5 m square + 0.05 m": seed_costmap(gridmap),
                f"Burger circle r {burger:.4f} m": inflate(gridmap, SEED_INFLATION_RADIUS, SEED_COST_SCALING_FACTOR, robot_radius=burger)}
    rows = []
    for name, cm in costmaps.items():
        for start, goal in queries:
            p = plan(cm, start, goal)
            rows.append({"footprint": name, "query": f"{tuple(start)} -> {tuple(goal)}",
                         "inscribed radius [m]": cm.inscribed_radius, "length [m]": p.length,
                         "closest to a wall [m]": float(path_clearance(p, cm).min())})
    return pd.DataFrame(rows)


def cost_weight_study(costmap, start_xy, goal_xy, weights=(0.0, 1.0, 2.0, 5.0, 10.0), *,
                      algorithm="lazy_theta_star"):
    """What the cost weight buys: path length against clearance from walls, one query.

    ppbook's planner weighs the cells' costs when ``cost_weight > 0`` (an edge costs its length
    x (1 + w x mean normalised cost)); 0 is distance-only Lazy Theta*. Clearance is sampled
    along the waypoint polyline every half cell, from the costmap's lethal cells.

    Parameters
    ----------
    costmap : Costmap
        The costmap to plan on.
    start_xy, goal_xy : (x, y)
        World points [m].
    weights : sequence of float
        Cost weights to try.
    algorithm : {"astar", "theta_star", "lazy_theta_star"}
        The search.

    Returns
    -------
    pandas.DataFrame
        One row per weight: cost_weight, length_m, waypoints, min_clearance_m,
        mean_clearance_m, expansions.
    """
    import pandas as pd

    from ..planning import path_clearance, plan

    rows = []
    for weight in weights:
        result = plan(costmap, start_xy, goal_xy, algorithm, cost_weight=weight)
        clearance = path_clearance(result, costmap)
        rows.append(dict(cost_weight=float(weight), length_m=result.length,
                         waypoints=len(result.waypoints), min_clearance_m=float(clearance.min()),
                         mean_clearance_m=float(clearance.mean()), expansions=result.expansions))
    return pd.DataFrame(rows)


@cached_study
def inflation_study(gridmap, start_xy, goal_xy, *, inflation_radii=INFLATION_RADII,
                    cost_scaling_factors=(SEED_COST_SCALING_FACTOR, 5.0), cost_weights=(0.0, COST_AWARE_WEIGHT),
                    robot_radius=None, footprint=None, footprint_padding=SEED_FOOTPRINT_PADDING,
                    algorithm="lazy_theta_star"):
    """What the inflation settings do to a plan (the seed's section 3.1): one query planned on
    costmaps built with each ``inflation_radius`` x ``cost_scaling_factor``, with each
    ``cost_weight``.

    The inflation settings only shape the costs 1..252 around the inscribed band; the blocked
    cells (cost >= 253) depend on the footprint alone. So with ``cost_weight = 0`` (the plain,
    distance-only shortest path) every setting gives the same path, and only a cost-aware search
    (weight > 0) turns the settings into distance from the walls.

    Parameters
    ----------
    gridmap : GridMap
    start_xy, goal_xy : (x, y) [m]
    inflation_radii : sequence of float
        ``inflation_radius`` values [m].
    cost_scaling_factors : sequence of float
        ``cost_scaling_factor`` values [1/m].
    cost_weights : sequence of float
        Weights of :func:`ppbook.plan`.
    robot_radius, footprint, footprint_padding
        The footprint, as :func:`ppbook.inflate` takes it (default: the seed's ±0.5 m square
        with 0.05 m padding).
    algorithm : str
        One of :data:`ppbook.planning.ALGORITHMS`.

    Returns
    -------
    pandas.DataFrame
        One row per (inflation_radius, cost_scaling_factor, cost_weight): length_m,
        min_clearance_m and mean_clearance_m (from lethal cells, sampled every half cell), and
        ``same_as_shortest`` (the waypoints equal those of weight 0 on the same costmap).
    """
    import pandas as pd

    from ..planning import path_clearance, plan, plan_inflated

    rows = []
    for radius in inflation_radii:
        for scaling in cost_scaling_factors:
            shortest = plan_inflated(gridmap, start_xy, goal_xy, inflation_radius=radius,
                                     cost_scaling_factor=scaling, cost_weight=0.0,
                                     robot_radius=robot_radius, footprint=footprint,
                                     footprint_padding=footprint_padding, algorithm=algorithm)
            costmap = shortest.source
            for weight in cost_weights:
                result = plan(costmap, start_xy, goal_xy, algorithm, cost_weight=weight)
                clearance = path_clearance(result, costmap)
                same = (result.waypoints.shape == shortest.waypoints.shape
                        and np.allclose(result.waypoints, shortest.waypoints))
                rows.append(dict(inflation_radius=float(radius), cost_scaling_factor=float(scaling),
                                 cost_weight=float(weight), length_m=result.length,
                                 min_clearance_m=float(clearance.min()),
                                 mean_clearance_m=float(clearance.mean()), same_as_shortest=same))
    return pd.DataFrame(rows)


def random_free_corner(blocked, rng) -> tuple[int, int]:
    """A uniformly random lattice corner that touches at least one free cell.

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).
    rng : numpy.random.Generator
        The random generator.
    """
    grid = np.asarray(blocked, dtype=bool)
    pad = np.pad(grid, 1, constant_values=True)
    ok = ~(pad[:-1, :-1] & pad[:-1, 1:] & pad[1:, :-1] & pad[1:, 1:])
    ys, xs = np.nonzero(ok)
    require(len(xs) > 0, "the grid has no free cell", PlanningError)
    i = rng.integers(len(xs))
    return int(xs[i]), int(ys[i])


def _reachable_query(shape, fraction, rng):
    """A random grid with a start and goal (distinct, mutually reachable) and the optimal length."""
    from ..planning import random_grid, visibility_graph_path

    while True:
        grid = random_grid(shape, fraction, seed=int(rng.integers(2**31)))
        if grid.all():
            continue
        s, g = random_free_corner(grid, rng), random_free_corner(grid, rng)
        if s == g:
            continue
        try:
            return grid, s, g, visibility_graph_path(grid, s, g).length
        except NoPathError:
            continue


@cached_study
def path_length_study(shapes=((10, 10), (20, 20), (30, 30)), fractions=(0.05, 0.1, 0.2, 0.3),
                      n_trials=10, seed=0):
    """Path lengths of A*, Theta* and Lazy Theta* against the exact optimum on random grids.

    In the manner of Nash, Koenig and Tovey (AAAI 2010): random grids with independently blocked
    cells, random reachable start and goal corners; the optimum is
    :func:`ppbook.planning.visibility_graph_path`.

    Parameters
    ----------
    shapes : sequence of (rows, cols)
        Grid sizes.
    fractions : sequence of float
        Blocked fractions.
    n_trials : int
        Random grids per size and fraction.
    seed : int
        Seed of the random generator.

    Returns
    -------
    pandas.DataFrame
        One row per (grid, algorithm): rows, cols, blocked_fraction, trial, algorithm, length,
        optimal, ratio (= length / optimal), expansions, los_checks.
    """
    import pandas as pd

    from ..planning import ALGORITHMS, plan_grid

    rng = np.random.default_rng(seed)
    records = []
    for shape in shapes:
        for fraction in fractions:
            for trial in range(int(n_trials)):
                grid, s, g, optimal = _reachable_query(shape, fraction, rng)
                for algorithm in ALGORITHMS:
                    result = plan_grid(grid, s, g, algorithm)
                    records.append(dict(rows=shape[0], cols=shape[1], blocked_fraction=fraction,
                                        trial=trial, algorithm=algorithm, length=result.length,
                                        optimal=optimal, ratio=result.length / optimal,
                                        expansions=result.expansions, los_checks=result.los_checks))
    return pd.DataFrame.from_records(records)


@lru_cache(maxsize=2)
def grid_family():
    """:func:`path_length_study` on :data:`GRID_FAMILY` (computed once per session; the verdicts'
    data, the same in fast and full mode)."""
    return path_length_study(**GRID_FAMILY)


def inflation_gain(inflation, *, weight=COST_AWARE_WEIGHT, low=None, high=SEED_INFLATION_RADIUS,
                   scaling=SEED_COST_SCALING_FACTOR):
    """How much closer to safe the seed's inflation radius makes the cost-aware plan, and the
    clearances of every planner behind it.

    Parameters
    ----------
    inflation : pandas.DataFrame
        From :func:`inflation_study`.
    weight : float
        The cost weight of the planner measured (> 0: one that reads the inflated costs).
    low, high : float
        Inflation radii compared [m] (``low`` default: the smallest in the study).
    scaling : float
        cost_scaling_factor [1/m].

    Returns
    -------
    (float, str)
        The gain in closest approach to a wall [m] of the ``weight`` planner from ``low`` to
        ``high``, and each planner's clearances.
    """
    rows = inflation[np.isclose(inflation.cost_scaling_factor, scaling)]
    low = float(rows.inflation_radius.min()) if low is None else float(low)
    require(np.isclose(rows.inflation_radius, high).any() and np.isclose(rows.inflation_radius, low).any(),
            f"the inflation study must include inflation radii {low} and {high} m at "
            f"cost_scaling_factor {scaling}")
    require(np.isclose(rows.cost_weight, weight).any(),
            f"the inflation study must include cost_weight {weight}")
    gains, parts = {}, []
    for w, g in rows.groupby("cost_weight"):
        g = g.set_index("inflation_radius").min_clearance_m
        before, after = float(g.loc[low]), float(g.loc[high])
        gains[float(w)] = after - before
        parts.append(f"cost_weight {w:g}: {before:.3f} m -> {after:.3f} m")
    return gains[float(weight)], "; ".join(parts)


def waypoint_table(plan_result):
    """The global waypoints of a plan as a small table: x, y [m], segment to the next [m] and
    the heading change there [deg].

    Parameters
    ----------
    plan_result : Plan
    """
    import pandas as pd

    w = np.asarray(plan_result.waypoints, float)
    d = np.diff(w, axis=0)
    seg = np.hypot(*d.T)
    heading = np.arctan2(d[:, 1], d[:, 0])
    turn = np.degrees(np.abs((np.diff(heading) + np.pi) % (2 * np.pi) - np.pi))
    return pd.DataFrame({"x [m]": w[:, 0], "y [m]": w[:, 1],
                         "to next [m]": np.append(seg, np.nan),
                         "turn here [deg]": np.concatenate([[np.nan], turn, [np.nan]])},
                        index=pd.RangeIndex(len(w), name="waypoint")).round(3)


def _turns_everywhere(waypoints) -> bool:
    d = np.diff(np.asarray(waypoints, float), axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs((np.diff(h) + np.pi) % (2 * np.pi) - np.pi)
    return bool(np.all(turn > 1e-6))


# ------------------------------------------------------------------------------ findings


def findings(costmap=None, planners=None, inflation=None, footprints=None, weights=None,
             study=None):
    """Notebook 01's findings: :data:`CLAIMS` decided on the studies above.

    Parameters
    ----------
    costmap : Costmap, optional
        The seed's costmap of the default map.
    planners : pandas.DataFrame, optional
        :func:`ppbook.planning.compare_planners` on :data:`QUERY`.
    inflation : pandas.DataFrame, optional
        :func:`inflation_study` on :data:`QUERY` (cost_scaling_factor 1.2 included).
    footprints : pandas.DataFrame, optional
        :func:`footprint_study`.
    weights : pandas.DataFrame, optional
        :func:`cost_weight_study` on :data:`QUERY` (weights 0 and 5 included).
    study : pandas.DataFrame, optional
        :func:`grid_family` (the random family behind the verdicts).

    Returns
    -------
    FindingsTable
    """
    from ..costmap import seed_costmap
    from ..maps import load_map
    from ..planning import compare_planners, path_clearance, plan

    if costmap is None:
        costmap = seed_costmap(load_map("default"))
    gridmap = costmap.gridmap
    planners = compare_planners(costmap, *QUERY, repeats=1) if planners is None else planners
    inflation = inflation_study(gridmap, *QUERY) if inflation is None else inflation
    footprints = footprint_study(gridmap) if footprints is None else footprints
    weights = (cost_weight_study(costmap, *QUERY, weights=(0.0, COST_AWARE_WEIGHT))
               if weights is None else weights)
    study = grid_family() if study is None else study
    c = _BY_KEY
    out = []

    # footprint size
    pad = 0.05
    side = 1.0 + 2 * pad
    ratio = side / max(BURGER_SIZE)
    out.append(c["footprint_twice"].test(
        ratio, f"the vertices ±0.5 m make a 1.0 m square, {side:.2f} m with the padding "
               f"(the text's 0.5 m side would be {0.5 / max(BURGER_SIZE):.1f}x); inscribed radius "
               f"{costmap.inscribed_radius:.3f} m", fmt="{:.1f}"))

    # footprint against the Burger's own
    names = list(dict.fromkeys(footprints.footprint))
    fp = footprints.set_index(["footprint", "query"])["closest to a wall [m]"]
    gain = fp.loc[names[0]] - fp.loc[names[1]]
    out.append(c["footprint_safer"].test(
        float(gain.min()),
        "; ".join(f"{q}: {fp.loc[(names[0], q)]:.3f} m against {fp.loc[(names[1], q)]:.3f} m"
                  for q in gain.index)))

    # inflation radius, both planners
    gain, detail = inflation_gain(inflation)
    out.append(c["inflation_safer"].test(gain, detail))

    # centre clearance
    clear = min(float(path_clearance(plan(costmap, *q), costmap).min()) for q in (QUERY, SEED_QUERY))
    out.append(c["centre_clearance"].test(
        clear - costmap.inscribed_radius,
        f"closest approach {clear:.3f} m, inscribed radius {costmap.inscribed_radius:.3f} m"))

    # cost weight
    w = weights.set_index("cost_weight")
    w0, w5 = w.loc[0.0], w.loc[COST_AWARE_WEIGHT]
    out.append(c["cost_weight_trade"].test(
        float(w5.min_clearance_m - w0.min_clearance_m),
        f"closest approach {w0.min_clearance_m:.3f} -> {w5.min_clearance_m:.3f} m, length "
        f"{w0.length_m:.2f} -> {w5.length_m:.2f} m (+{100 * (w5.length_m / w0.length_m - 1):.1f} %)"))

    # waypoints only at heading changes
    plans = [plan(costmap, *q) for q in (QUERY, SEED_QUERY)]
    gaps = np.concatenate([np.diff(p.waypoints, axis=0) for p in plans])
    longest = float(np.hypot(*gaps.T).max())
    out.append(c["waypoints_at_heading_changes"].test(
        all(_turns_everywhere(p.waypoints) for p in plans),
        f"{sum(len(p.waypoints) for p in plans)} waypoints on two plans; longest gap between two "
        f"{longest:.2f} m = {longest / 0.2:.0f} lookaheads of 0.2 m"))

    # Lazy Theta* against Theta*
    per = study.pivot_table(index=["rows", "blocked_fraction", "trial"], columns="algorithm",
                            values=["los_checks", "length", "ratio"])
    fewer = per["los_checks"]["lazy_theta_star"] < per["los_checks"]["theta_star"]
    t = planners.set_index("algorithm")
    on_map = bool(t.loc["lazy_theta_star", "los_checks"] < t.loc["theta_star", "los_checks"])
    k, n = int(fewer.sum()) + int(on_map), len(fewer) + 1
    out.append(c["lazy_fewer_checks"].test(
        Proportion(k, n),
        f"map crossing: {t.loc['lazy_theta_star', 'los_checks']} against "
        f"{t.loc['theta_star', 'los_checks']} checks; median over the grids "
        f"{per['los_checks']['lazy_theta_star'].median():.0f} against "
        f"{per['los_checks']['theta_star'].median():.0f}"))
    lr = per["length"]["lazy_theta_star"] / per["length"]["theta_star"]
    out.append(c["lazy_as_short"].test(
        float(lr.mean()), f"range {lr.min():.4f}-{lr.max():.4f}; map crossing "
                          f"{t.loc['lazy_theta_star', 'length_m']:.3f} / "
                          f"{t.loc['theta_star', 'length_m']:.3f} m", fmt="{:.4f}"))
    worst = study.groupby("algorithm")["ratio"].max()
    out.append(c["astar_bound"].test(float(worst["astar"]), f"over {len(per)} grids", fmt="{:.4f}"))
    above = {a: float(worst[a]) for a in ("theta_star", "lazy_theta_star")}
    out.append(c["any_angle_not_optimal"].test(
        min(above.values()) > 1 + 1e-9,
        f"worst ratios: Theta* {above['theta_star']:.4f}, Lazy Theta* {above['lazy_theta_star']:.4f}"))
    return findings_table(out)
