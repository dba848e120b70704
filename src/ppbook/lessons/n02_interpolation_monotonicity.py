"""Notebook 02 (interpolation and monotonicity, seed section 4.1): its studies and its findings.

The studies, in the notebook's order: every monotonicity case on three points
(:func:`triple_presets`, :func:`compare_triple`), the methods on one planned path
(:func:`compare_methods`, :func:`methods_table`), the first-triple limitation on the designed
demonstration, the six planned paths and a random held-out family of planned paths
(:func:`planned_family`, :func:`compare_on_plans`), and points per lookahead
(:func:`lookahead_density`). :data:`CLAIMS` are declared before any of them runs;
:func:`findings` decides them.

**The measure of smoothness.** ``max_turn_per_step_deg`` is the largest heading change between
two consecutive local segments, anywhere on the path (its old name, ``max_heading_jump_deg``, is
kept by :func:`ppbook.interpolation.interpolation_metrics` for scripts): at a kink it is the
kink's angle; on a smooth arc it is the curvature x the point spacing.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..costmap import SEED_COST_SCALING_FACTOR, SEED_INFLATION_RADIUS
from ..errors import NoPathError, require
from ..geometry import polyline_lengths
from ..interpolation import InterpolationParams, interpolate_pieces, monotonicity_case
from . import SEED_QUERY, Claim, Proportion, at_least, at_most, findings_table, is_true
from ..sweeps import cached_study

_DEFAULTS = InterpolationParams()
#: the methods compared, in the notebook's order
METHODS = ("linear", "seed", "best_triples", "smooth")
#: the designed demonstration of section 3 (a run of monotone points)
BEST_TRIPLES_DEMO = ((0.0, 0.0), (1.0, 1.6), (2.0, 1.9), (3.0, 2.0), (3.5, 3.0))
#: goals of the six planned paths (from the seed's start (0, 0), on two costmaps) [m]
GOALS = ((1.0, 3.0), (5.0, 4.0), (-5.0, 4.0))
#: the held-out family: random queries on the default map (fixed seed; the same in fast and full)
FAMILY = dict(n=24, seed=7, min_distance=3.0, min_waypoints=3)
#: "better" tolerates this much more deviation from the planner's polyline [m]
DEVIATION_TOLERANCE = 0.01

#: the columns a student needs (name in interpolation_metrics -> header with unit)
COLUMNS = {
    "max_turn_per_step_deg": "max turn/step [deg]",
    "mean_heading_jump_deg": "mean joint turn [deg]",
    "max_deviation_m": "off polyline [m]",
    "length_m": "length [m]",
    "min_clearance_m": "to wall [m]",
}

# ------------------------------------------------------------------------------ claims

CLAIMS = (
    Claim("few_triples",
          "The interpolator uses three points in few cases (the seed puts this down to how its "
          "planner places the waypoints; only the frequency is measured here).",
          at_most(0.25, partly=0.5, unit="%"), source="seed", section="4.1",
          quote="debido a los pocos casos en los que interpola con tres puntos",
          scenarios="the six planned paths and the held-out family of random planned paths",
          measure="share of the seed method's pieces that are three-point splines"),
    Claim("corner_clusters",
          "The global waypoints are very concentrated at corners; on straights only the two "
          "ends are given.",
          at_most(0.05, partly=0.15, unit="m"), source="seed", section="4.1",
          quote="Estos waypoints globales están muy concentrados en lugares donde hay esquinas",
          scenarios="the three planned paths on the seed's footprint costmap",
          measure="shortest segment between two global waypoints (the longest in the detail)"),
    Claim("splines_soften",
          "Joining by three-point splines makes the change of slope at the joints smaller than "
          "joining straight lines, where it can be much larger.",
          at_least(0.9, partly=0.5, unit="%"), source="seed", section="4.1",
          quote="El cambio de pendiente en dos rectas a trozos puede ser mucho mayor",
          scenarios="the planned paths (six and held-out family) on which the seed method uses "
                    "at least one spline",
          measure="share where the seed method's max turn per step is below the lines'"),
    Claim("triples_better",
          "In a run of monotone points the first three are always taken, although the second, "
          "third and fourth could be better.",
          at_least(0.5, partly=0.2, unit="%"), source="seed", section="4.1",
          quote="siempre se hará con los primeros tres que cumpla la condición, aunque podría "
                "ser mejor el segundo, tercero y cuarto",
          scenarios="the six planned paths and the held-out family ('best_triples' chooses the "
                    "triples, and the axis of each fit, by dynamic programming); the designed "
                    "demonstration is shown in the detail, not counted",
          measure="among the planned paths where choosing changes the path, the share where it is "
                  "better (lower max turn per step, at most 0.01 m more deviation from the "
                  "planner's polyline)"),
    Claim("smooth_lowers_turn",
          "Rounding corners ('smooth') lowers the largest turn per step below the seed method's "
          "on at least 90 % of planned paths.",
          at_least(0.9, partly=0.5, unit="%"),
          scenarios="the six planned paths and the held-out family",
          measure="share of paths with a lower max turn per step"),
    Claim("smooth_keeps_clearance",
          "The smooth path never comes closer to lethal cells than min(inscribed radius, the "
          "planner's polyline clearance).",
          is_true(),
          scenarios="the six planned paths and the held-out family",
          measure="kept on every path"),
    Claim("ten_points_per_L",
          "At about 60 points/m (read from the seed's figure 4.3) there are more than ten local "
          "points within L = 0.2 m.",
          at_least(11, unit="points"),
          scenarios="the seed's query (0, 0) -> (1, 3), halfway along",
          measure="local points within the next L of arc length"),
)
_BY_KEY = {c.key: c for c in CLAIMS}


# ------------------------------------------------------------------------------ three points


def triple_presets() -> dict:
    """Three-point examples of every monotonicity case the seed distinguishes (section 4.1)."""
    return {
        "increasing x": ((0.0, 0.0), (1.0, 1.0), (2.0, 0.5)),
        "decreasing x": ((2.0, 0.0), (1.0, 1.0), (0.0, 0.5)),
        "y-monotone only": ((0.0, 0.0), (1.0, 1.0), (0.2, 2.0)),
        "neither": ((0.0, 0.0), (1.5, 1.0), (0.5, 0.4)),
        "vertical segment": ((0.0, 0.0), (0.0, 1.0), (1.0, 2.0)),
        "horizontal segment": ((0.0, 0.0), (1.0, 0.0), (0.5, 1.0)),
        "repeated point": ((0.0, 0.0), (0.0, 0.0), (1.0, 1.0)),
    }


def preset_of(points, presets=None) -> str | None:
    """The name of the preset whose three points are ``points`` (1e-9 m), or None.

    Parameters
    ----------
    points : array_like (3, 2)
        Three points [m].
    presets : dict, optional
        Name -> points; default :func:`triple_presets`.
    """
    p = np.asarray(points, dtype=float)
    for name, q in (triple_presets() if presets is None else presets).items():
        if np.allclose(p, np.asarray(q, float), atol=1e-9, rtol=0.0):
            return name
    return None


@dataclass(frozen=True, eq=False)
class TripleComparison:
    """Three global waypoints, the seed's case for them and two interpolations of them.

    Attributes
    ----------
    waypoints : np.ndarray (3, 2)
        As given [m] (before removing repeats).
    case : str
        :func:`ppbook.interpolation.monotonicity_case` of the three points.
    seed, smooth : Interpolation
        ``method="seed"`` and ``method="smooth"``.
    """

    waypoints: np.ndarray
    case: str
    seed: object
    smooth: object

    def plot(self, ax=None, *, name=None):
        """The seed's pieces by case and the smooth path dashed (:func:`ppbook.plots.interpolation.plot_triple`);
        ``name`` (e.g. the preset's) goes in the title when it differs from the case."""
        from ..plots.interpolation import plot_triple

        return plot_triple(self, ax=ax, name=name)


def compare_triple(p0, p1, p2, points_per_m=_DEFAULTS.points_per_m,
                   max_deviation=_DEFAULTS.max_deviation) -> TripleComparison:
    """Which case the seed applies to three points, and what its spline and ``"smooth"`` do.

    Parameters
    ----------
    p0, p1, p2 : (x, y)
        Three consecutive global waypoints [m].
    points_per_m : float
        Local waypoints per metre [1/m].
    max_deviation : float, optional
        For ``"smooth"``: largest corner cut [m] (default 0.10).

    >>> compare_triple((0, 0), (1, 1), (2, 0)).case
    'x-monotone'
    """
    w = np.asarray([p0, p1, p2], dtype=float)
    case = monotonicity_case(*w)
    seed = interpolate_pieces(w, points_per_m, "seed")
    smooth = interpolate_pieces(w, points_per_m, "smooth", max_deviation=max_deviation)
    return TripleComparison(w, case, seed, smooth)


def case_grid(presets=None):
    """Every preset's :class:`TripleComparison` on one figure sized for the output area
    (:func:`ppbook.plots.interpolation.plot_case_grid`). Returns the Figure.

    Parameters
    ----------
    presets : dict, optional
        Name -> three points; default :func:`triple_presets`.
    """
    from ..plots.interpolation import plot_case_grid

    presets = triple_presets() if presets is None else presets
    return plot_case_grid({name: compare_triple(*points) for name, points in presets.items()})


def pieces_table(interpolation):
    """The pieces of an interpolation as a small table: case, the global waypoints it joins,
    its local points and its length [m].

    Parameters
    ----------
    interpolation : Interpolation
        From :func:`ppbook.interpolation.interpolate_pieces`.
    """
    import pandas as pd

    p = interpolation.points
    return pd.DataFrame(
        [{"case": piece.case, "global waypoints": ", ".join(map(str, piece.waypoints)),
          "local points": piece.end - piece.start + 1,
          "length [m]": round(float(np.hypot(*np.diff(p[piece.start:piece.end + 1], axis=0).T).sum()), 3)}
         for piece in interpolation.pieces], index=pd.RangeIndex(len(interpolation.pieces), name="piece"))


# ------------------------------------------------------------------------------ methods


def compare_methods(waypoints, methods=METHODS, *, points_per_m=_DEFAULTS.points_per_m,
                    costmap=None, max_deviation=None):
    """One row of :func:`ppbook.interpolation.interpolation_metrics` per method (scalars only).

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m].
    methods : sequence of str
        Interpolation methods to compare.
    points_per_m : float
        Local waypoints per metre [1/m] (seed ``escala_npoints``).
    costmap : Costmap, optional
        Costmap whose lethal cells the clearance is measured from (and, for ``"smooth"``, kept).
    max_deviation : float, optional
        For ``"smooth"``: largest corner cut [m] (default 0.10).

    Returns
    -------
    pandas.DataFrame
        Indexed by method; the metrics' names (``max_turn_per_step_deg``, ...), plus
        ``points``, ``spline_pieces`` / ``pieces`` (three-point splines among the pieces) and
        ``partition`` (each piece's case and global waypoints).
    """
    import pandas as pd

    rows = []
    for method in methods:
        r = interpolate_pieces(waypoints, points_per_m, method, costmap=costmap,
                               max_deviation=max_deviation)
        m = r.metrics()
        rows.append({"method": method, "points": len(r.points), "pieces": len(r.pieces),
                     "spline_pieces": sum(p.case in ("x-monotone", "y-monotone") for p in r.pieces),
                     "partition": tuple((p.case, p.waypoints) for p in r.pieces),
                     **{k: v for k, v in m.items() if np.ndim(v) == 0 and k != "max_heading_jump_deg"}})
    return pd.DataFrame(rows).set_index("method")


def methods_table(table):
    """The columns a student needs of :func:`compare_methods`, units in the headers: the largest
    turn per step, the mean turn at the joints between pieces, the largest distance from the
    planner's polyline, the length and (with a costmap) the closest approach to a wall cell.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`compare_methods`.
    """
    cols = [c for c in COLUMNS if c in table.columns]
    return table[cols].rename(columns=COLUMNS).round(3)


def turn_table(table, methods=METHODS):
    """Max turn per step [deg] of each method on each planned path (a small table).

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`compare_on_plans`.
    methods : sequence of str
    """
    t = table.set_index(["costmap", "goal"])
    out = t[[f"{m} max_turn_per_step_deg" for m in methods]].copy()
    out.columns = [f"{m} [deg]" for m in methods]
    out.insert(0, "plan length [m]", t["plan length [m]"])
    return out.round(2)


def planned_family(costmaps: dict, *, n=FAMILY["n"], seed=FAMILY["seed"],
                   min_distance=FAMILY["min_distance"], min_waypoints=FAMILY["min_waypoints"]):
    """Random queries on the costmaps' map, planned by Lazy Theta*: the held-out family.

    Start and goal are drawn uniformly among the cells free on every costmap (cost < 253), at
    least ``min_distance`` apart; a query with no path, or whose path has fewer than
    ``min_waypoints`` global waypoints (a straight line: no corner to interpolate), is drawn
    again. The costmaps take turns.

    Parameters
    ----------
    costmaps : dict
        Name -> Costmap (of the same map).
    n : int
        Number of planned paths.
    seed : int
        Seed of ``numpy.random.default_rng``.
    min_distance : float
        Smallest start-goal distance [m].
    min_waypoints : int
        Fewest global waypoints of a path kept (3: at least one corner).

    Returns
    -------
    list of (costmap name, start, goal, Plan)
    """
    from ..planning import plan

    cms = list(costmaps.items())
    free = np.logical_and.reduce([cm.cost < 253 for _, cm in cms])
    rows, cols = np.nonzero(free)
    require(len(rows) > 1, "the costmaps share no free cell")
    gm = cms[0][1].gridmap
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        name, cm = cms[len(out) % len(cms)]
        i, j = rng.integers(len(rows), size=2)
        a = tuple(float(v) for v in gm.cell_to_world(rows[i], cols[i]))
        b = tuple(float(v) for v in gm.cell_to_world(rows[j], cols[j]))
        if np.hypot(a[0] - b[0], a[1] - b[1]) < min_distance:
            continue
        try:
            p = plan(cm, a, b)
        except NoPathError:
            continue
        if len(p.waypoints) >= min_waypoints:
            out.append((name, a, b, p))
    return out


def compare_on_plans(cases, costmaps: dict, methods=METHODS):
    """:func:`compare_methods` on planned paths: one row per path.

    Parameters
    ----------
    cases : sequence of (costmap name, start, goal, Plan)
        E.g. :func:`planned_family`.
    costmaps : dict
        Name -> Costmap (clearance is measured, and the smooth arcs kept, on the path's own).
    methods : sequence of str

    Returns
    -------
    pandas.DataFrame
        Columns costmap, start, goal, plan length [m], shortest / longest segment [m], then
        ``"<method> <metric>"`` for the max turn per step, the deviation, the length and the
        spline pieces, ``best_triples differs`` (its partition is not the seed's) and ``smooth
        keeps clearance`` (at least min(inscribed radius, the polyline's clearance)).
    """
    import pandas as pd

    rows = []
    for name, start, goal, p in cases:
        cm = costmaps[name]
        t = compare_methods(p.waypoints, methods, costmap=cm)
        seg = np.diff(polyline_lengths(p.waypoints))
        row = {"costmap": name, "start": tuple(np.round(start, 2)), "goal": tuple(np.round(goal, 2)),
               "plan length [m]": p.length, "shortest segment [m]": float(seg.min()),
               "longest segment [m]": float(seg.max()), "pieces": int(t.loc["seed", "pieces"])}
        for m in methods:
            for q in ("max_turn_per_step_deg", "max_deviation_m", "length_m", "spline_pieces"):
                row[f"{m} {q}"] = t.loc[m, q]
        if "best_triples" in methods:
            row["best_triples differs"] = t.loc["best_triples", "partition"] != t.loc["seed", "partition"]
        if "smooth" in methods:
            keep = min(cm.inscribed_radius, t.loc["smooth", "polyline_min_clearance_m"])
            row["smooth keeps clearance"] = bool(t.loc["smooth", "min_clearance_m"] >= keep - 1e-9)
        rows.append(row)
    return pd.DataFrame(rows)


def study_costmaps(gridmap):
    """The two costmaps of the notebook: the seed's footprint and the Burger's robot_radius 0.2 m.

    Parameters
    ----------
    gridmap : GridMap
    """
    from ..costmap import inflate, seed_costmap

    return {"footprint ±0.5 m": seed_costmap(gridmap),
            "robot_radius 0.2 m": inflate(gridmap, SEED_INFLATION_RADIUS, SEED_COST_SCALING_FACTOR, robot_radius=0.2)}


def six_plans(costmaps: dict, start=SEED_QUERY[0], goals=GOALS):
    """The six planned paths: each costmap, from the seed's start to each goal.

    Parameters
    ----------
    costmaps : dict
        Name -> Costmap.
    start : (x, y) [m]
    goals : sequence of (x, y) [m]
    """
    from ..planning import plan

    return [(name, tuple(start), tuple(g), plan(cm, start, g))
            for name, cm in costmaps.items() for g in goals]


@lru_cache(maxsize=1)
@cached_study
def _default_studies():
    from ..maps import load_map

    cms = study_costmaps(load_map("default"))
    six = compare_on_plans(six_plans(cms), cms)
    family = compare_on_plans(planned_family(cms), cms)
    return cms, six, family


def default_studies():
    """The costmaps, the six planned paths' table and the held-out family's table (computed
    once per session: the verdicts' data, the same in fast and full mode)."""
    return _default_studies()


def triples_outcomes(table, tolerance=DEVIATION_TOLERANCE):
    """Per path: does choosing the triples change the path, and is the result better?

    Better: a lower max turn per step (by more than 1e-6 deg) with at most ``tolerance`` more
    deviation from the planner's polyline than the seed method's.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`compare_on_plans` (or one row per path with the same columns).
    tolerance : float
        [m].

    Returns
    -------
    pandas.DataFrame
        Columns differs, lower turn, deviation within tolerance, better.
    """
    import pandas as pd

    lower = table["best_triples max_turn_per_step_deg"] < table["seed max_turn_per_step_deg"] - 1e-6
    close = table["best_triples max_deviation_m"] <= table["seed max_deviation_m"] + tolerance
    differs = table["best_triples differs"].astype(bool)
    return pd.DataFrame({"differs": differs, "lower turn": lower & differs,
                         "deviation within tolerance": close, "better": lower & close & differs})


def demo_row(demo=None):
    """:func:`compare_methods` of :data:`BEST_TRIPLES_DEMO` as one row of :func:`compare_on_plans`.

    Parameters
    ----------
    demo : pandas.DataFrame, optional
        :func:`compare_methods` of the demonstration (computed when None).
    """
    import pandas as pd

    d = compare_methods(BEST_TRIPLES_DEMO) if demo is None else demo
    row = {f"{m} {q}": d.loc[m, q] for m in ("seed", "best_triples")
           for q in ("max_turn_per_step_deg", "max_deviation_m", "length_m")}
    row["best_triples differs"] = d.loc["best_triples", "partition"] != d.loc["seed", "partition"]
    return pd.DataFrame([row])


def triples_summary(six, family, demo=None):
    """Choosing the triples against the first triple on the three sets of paths (a small table).

    Parameters
    ----------
    six, family : pandas.DataFrame
        :func:`compare_on_plans` of the six planned paths and of the held-out family.
    demo : pandas.DataFrame, optional
        :func:`compare_methods` of the demonstration.
    """
    import pandas as pd

    rows = {}
    for name, t in (("designed demonstration", demo_row(demo)), ("six planned paths", six),
                    ("held-out family", family)):
        o = triples_outcomes(t)
        rows[name] = {"paths": len(t), "choice changes path": int(o.differs.sum()),
                      "lower max turn": int(o["lower turn"].sum()),
                      "better": int(o.better.sum())}
    return pd.DataFrame(rows).T


# ------------------------------------------------------------------------------ density


@dataclass(frozen=True, eq=False)
class DensityCheck:
    """Local waypoint density against the lookahead L at one place on a path (seed section 5.5).

    Attributes
    ----------
    interpolation : Interpolation
    lookahead : float
        L [m].
    position_index : int
        Local point where the robot is taken to be.
    target_index : int
        First local point ahead at least L away (the pure pursuit goal point).
    points_per_lookahead : int
        Local points within the next L of arc length (the seed's rule of thumb: more than
        ten changes nothing; measured in a later notebook).
    max_spacing : float
        Largest distance between consecutive local points [m].
    """

    interpolation: object
    lookahead: float
    position_index: int
    target_index: int
    points_per_lookahead: int
    max_spacing: float

    def plot(self, ax=None):
        """The path, the lookahead circle and the local points inside it."""
        from ..plots.interpolation import plot_density

        return plot_density(self, ax=ax)


def lookahead_density(waypoints, points_per_m=_DEFAULTS.points_per_m, lookahead=0.2, *,
                      method=_DEFAULTS.method, at=0.5) -> DensityCheck:
    """Count local points per lookahead L at fraction ``at`` of the path length.

    Parameters
    ----------
    waypoints : array (N, 2)
        Global waypoints [m].
    points_per_m : float
        [1/m].
    lookahead : float
        L [m], > 0 (the seed's best value is 0.2 m).
    method : str
        Interpolation method.
    at : float
        Where on the path, as a fraction of its length in [0, 1].

    >>> lookahead_density([[0, 0], [2, 0]], 60, 0.2).points_per_lookahead
    12
    """
    L = float(lookahead)
    require(np.isfinite(L) and L > 0, f"lookahead must be a positive distance [m], got {lookahead!r}")
    require(0.0 <= float(at) <= 1.0, f"at must be a fraction of the path length in [0, 1], got {at!r}")
    r = interpolate_pieces(waypoints, points_per_m, method)
    s = polyline_lengths(r.points)
    i = int(np.searchsorted(s, at * s[-1], side="right") - 1)
    i = min(max(i, 0), len(s) - 1)
    dist = np.hypot(*(r.points - r.points[i]).T)
    ahead = np.flatnonzero((np.arange(len(s)) > i) & (dist >= L))
    target = int(ahead[0]) if len(ahead) else len(s) - 1
    count = int(np.count_nonzero((s > s[i]) & (s <= s[i] + L + 1e-12)))
    spacing = float(np.hypot(*np.diff(r.points, axis=0).T).max())
    return DensityCheck(r, L, i, target, count, spacing)


# ------------------------------------------------------------------------------ findings


def findings(six=None, family=None, demo=None, density=None):
    """Notebook 02's findings: :data:`CLAIMS` decided on the studies above.

    Parameters
    ----------
    six : pandas.DataFrame, optional
        :func:`compare_on_plans` of the six planned paths.
    family : pandas.DataFrame, optional
        :func:`compare_on_plans` of the held-out family (:func:`planned_family`).
    demo : pandas.DataFrame, optional
        :func:`compare_methods` of :data:`BEST_TRIPLES_DEMO`.
    density : DensityCheck, optional
        :func:`lookahead_density` of the seed's query at 60 points/m, L = 0.2 m.

    Returns
    -------
    FindingsTable
    """
    from ..planning import plan

    if six is None or family is None:
        cms, six_default, family_default = default_studies()
        six = six_default if six is None else six
        family = family_default if family is None else family
    else:
        cms = None
    demo = compare_methods(BEST_TRIPLES_DEMO) if demo is None else demo
    if density is None:
        if cms is None:
            cms = default_studies()[0]
        first = next(iter(cms.values()))
        density = lookahead_density(plan(first, *SEED_QUERY).waypoints, 60, 0.2)
    import pandas as pd

    both = pd.concat([six, family], ignore_index=True)
    c = _BY_KEY
    out = []

    splines, pieces = int(both["seed spline_pieces"].sum()), int(both["pieces"].sum())
    with_spline = int((both["seed spline_pieces"] > 0).sum())
    out.append(c["few_triples"].test(
        Proportion(splines, pieces),
        f"{with_spline} of {len(both)} paths have a spline at all"))

    fp = six[six.costmap == six.costmap.iloc[0]]
    out.append(c["corner_clusters"].test(
        float(fp["shortest segment [m]"].min()),
        f"longest segment {fp['longest segment [m]'].max():.2f} m", fmt="{:.3f}"))

    used = both[both["seed spline_pieces"] > 0]
    softer = int((used["seed max_turn_per_step_deg"] < used["linear max_turn_per_step_deg"] - 1e-6).sum())
    out.append(c["splines_soften"].test(
        Proportion(softer, len(used)),
        f"median reduction of the max turn per step "
        f"{(used['linear max_turn_per_step_deg'] - used['seed max_turn_per_step_deg']).median():.1f}°"))

    o_demo, o_six, o_fam = (triples_outcomes(t) for t in (demo_row(demo), six, family))
    differ = int(o_six.differs.sum() + o_fam.differs.sum())      # planned paths only: the
    better = int(o_six.better.sum() + o_fam.better.sum())        # designed case is not evidence
    d = demo
    detail = (f"demonstration: turn {d.loc['best_triples', 'max_turn_per_step_deg']:.1f}° against "
              f"{d.loc['seed', 'max_turn_per_step_deg']:.1f}°, deviation "
              f"{d.loc['best_triples', 'max_deviation_m']:.2f} against {d.loc['seed', 'max_deviation_m']:.2f} m "
              f"(better: {'yes' if o_demo.better.iat[0] else 'no'}); six planned paths: better on "
              f"{int(o_six.better.sum())} of {int(o_six.differs.sum())} that change "
              f"(of {len(six)}); held-out family: better on {int(o_fam.better.sum())} of "
              f"{int(o_fam.differs.sum())} that change (of {len(family)})")
    out.append(c["triples_better"].test(Proportion(better, differ), detail))

    lower = int((both["smooth max_turn_per_step_deg"] < both["seed max_turn_per_step_deg"] - 1e-6).sum())
    ties = int((np.abs(both["smooth max_turn_per_step_deg"] - both["seed max_turn_per_step_deg"]) <= 1e-6).sum())
    out.append(c["smooth_lowers_turn"].test(
        Proportion(lower, len(both)),
        f"six planned paths: {int((six['smooth max_turn_per_step_deg'] < six['seed max_turn_per_step_deg'] - 1e-6).sum())} "
        f"of {len(six)}; ties {ties}"))
    kept = int(both["smooth keeps clearance"].sum())
    out.append(c["smooth_keeps_clearance"].test(kept == len(both), f"kept on {kept} of {len(both)} paths"))
    out.append(c["ten_points_per_L"].test(
        density.points_per_lookahead, f"largest spacing {1000 * density.max_spacing:.1f} mm",
        fmt="{:.0f}"))
    return findings_table(out)
