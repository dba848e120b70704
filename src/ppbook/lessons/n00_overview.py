"""Notebook 00 (overview: one mission from map to motion): its studies and its findings.

The studies, in the notebook's order: the default mission and its metrics
(:func:`mission`, :func:`metrics_table`, :func:`body_clearance`), the lookahead explorer's view
(:func:`lookahead_view`) and the sweep of three L (:func:`lookahead_sweep`). :data:`CLAIMS` are
declared before any of them runs; :func:`findings` decides them.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..controllers import PurePursuitParams
from . import Claim, Proportion, at_least, findings_table, is_true
from ..sweeps import cached_study

#: the mission of notebook 00: across the default map, seed costmap [m]
MISSION = ((-5.5, -4.5), (-5.5, 6.2))
#: the lookaheads of the sweep [m] (the seed's best, 0.2 m, first)
LOOKAHEADS = (0.2, 0.5, 1.0)
#: spacing of the points on the footprint's outline where its clearance is measured [m]
OUTLINE_SPACING = 0.005
#: the held-out family of the L claim: random planned paths on the default map, seed costmap
#: (fixed seed; the same in fast and full mode), each turning at least once
L_FAMILY = dict(n=36, seed=11, min_distance=4.0, min_waypoints=3)
#: "larger" RMS: at least this ratio to the RMS at L = 0.2 m (declared with the claims)
RMS_RATIO = 1.2

#: what each departure from the seed means for a student, one sentence per record key
#: (a record without a sentence here is described from its own fields)
MEANINGS = {
    "sighting_grace": "An obstacle seen once stays seen for 1 m of travel even when a scan misses "
                      "it, so an edge that flickers in and out of view does not turn into a "
                      "sudden obstacle the robot must stop for.",
    "goal_return": "With little path left past the obstacle, the last stretch (goal included) "
                   "counts as a return point, so mode 2 does not circle near the goal.",
    "rejoin_lookout": "The robot does not rejoin the path in front of a second obstacle the seed's "
                      "condition cannot clear from there; it keeps going round instead.",
    "sudden_divert": "An obstacle first seen closer than d is gone round at once where the seed's "
                     "condition still holds at that range; otherwise the robot stops, as the seed's.",
    "mode1_clear_corner": "The mode-1 segment is lengthened until its end clears a wide box's "
                          "corner by the bubble, so the lateral scan of mode 2 finds an opening.",
    "follow_the_gap": "A third avoidance strategy, F1TENTH's gap follower adapted to the path, "
                      "compared with the seed's modes on equal terms.",
    "speeds": "Every run drives at 0.22 m/s on the path and 0.1 m/s while avoiding, numbers the "
              "seed never gives: times in seconds depend on this choice.",
    "release_passed_target": "While replanning, a target the robot has already driven past is "
                             "dropped instead of chased, so the robot does not turn back to "
                             "circle it.",
    "replanner_variant": "The replanner keeps a sighting through short scan gaps and may rejoin "
                         "at the goal; variant='seed' restores the seed's literal rules.",
    "mode2_segment_length": "Each mode-2 detour segment is 1 m long: the seed names the parameter "
                            "but gives no number.",
    "detection_rule": "An obstacle blocks the path when the robot's body would touch it, not only "
                      "when a scan point falls on a waypoint, so boxes that graze the path are "
                      "seen.",
    "gap_bubble": "The opening mode 1 steers for is narrowed by a 0.25 m bubble around each "
                  "blocking reading, so the robot does not aim for a gap it cannot fit through.",
    "mode2_cap": "After six mode-2 segments without a return point the mission ends "
                 "(no_return_point) instead of searching for ever.",
    "mode_lookaheads": "L is 0.5 m in modes 1 and 3 and 0.25 m in mode 2: the seed's larger / "
                       "smaller rule with ppbook's numbers.",
    "collision_monitor": "A last safety layer stops the robot before contact in any mode, so a "
                         "badly placed mode waypoint ends a run instead of crashing it.",
    "points_per_m": "The interpolator places 60 local waypoints per metre, by arc length: the "
                    "density read from the seed's figure 4.3.",
    "seed_target_last_waypoint": "At the end of the path the target stays on the last waypoint, "
                                 "so the seed's end-of-path stall (5.9) cannot happen here.",
    "pid_goal_heading": "The PID is sent each waypoint with the heading of the next segment; the "
                        "seed does not say which heading it used, and the PID's times depend "
                        "on it.",
    "repeated_waypoints": "A waypoint repeated twice in a row is merged into one before "
                          "interpolating, so no zero-length piece is built.",
    "planner_cost_weight": "By default the planner is plain, distance-only Lazy Theta*; a cost "
                           "weight above 0 makes it prefer cells far from walls at the price of "
                           "length.",
    "costmap_cruise": "ppbook's costmap strategy returns to cruise speed 0.5 m past the obstacle, "
                      "a rule of its own: its times are not the seed modes' times.",
}


# ------------------------------------------------------------------------------ claims

CLAIMS = (
    Claim("reaches_goal",
          "Pure pursuit with the seed's L = 0.2 m and waypoint tolerance, at ppbook's 0.22 m/s "
          "(the seed gives no speed), reaches the goal of the default mission.",
          is_true(),
          scenarios="the default map, start (-5.5, -4.5), goal (-5.5, 6.2), seed costmap, Lazy "
                    "Theta*, the seed's interpolator",
          measure="the run stops at the goal"),
    Claim("body_clear",
          "The robot's body (the Burger's 0.138 x 0.178 m rectangle) stays at least 1 cm from "
          "every wall on the planned mission.",
          at_least(0.01, unit="m"),
          scenarios="the default mission",
          measure="closest approach of the body's outline (sampled every 5 mm) to a wall cell "
                  "over the run"),
    Claim("larger_L_larger_rms",
          "With a very large L the RMS error is larger.",
          at_least(RMS_RATIO, partly=1.05, unit="x"), source="seed", section="5.5",
          quote="Con un valor de L muy grande, el error cuadrático medio es mayor",
          scenarios="the default mission at L = 0.2, 0.5 and 1.0 m, everything else equal",
          measure="RMS cross-track error at L = 1.0 m / at the seed's L = 0.2 m"),
    Claim("larger_L_larger_rms_family",
          "With a very large L the RMS error is larger.",
          at_least(0.9, partly=0.5, unit="%"), source="seed", section="5.5",
          quote="Con un valor de L muy grande, el error cuadrático medio es mayor",
          scenarios="a held-out family of 36 random planned paths on the default map (start and "
                    "goal free cells at least 4 m apart, each path turning at least once, seed "
                    "11), L = 0.2 and 1.0 m, everything else equal",
          measure="share of paths where the run at L = 1.0 m has at least 1.2 x the RMS "
                  "cross-track error of the run at L = 0.2 m, or does not reach the goal while "
                  "the L = 0.2 m run does"),
)
_BY_KEY = {c.key: c for c in CLAIMS}


# ------------------------------------------------------------------------------ studies


class WholeTable:
    """A DataFrame rendered whole (every cell wrapped, nothing cut) in JupyterLab and HTML exports.

    Parameters
    ----------
    frame : pandas.DataFrame
    """

    def __init__(self, frame):
        self.frame = frame

    def _repr_html_(self) -> str:
        import html

        f = self.frame
        cell = "text-align:left;white-space:normal;vertical-align:top"
        head = "".join(f"<th style='{cell}'>{html.escape(str(c))}</th>"
                       for c in [f.index.name or "", *f.columns])
        body = "".join("<tr>" + "".join(f"<td style='{cell}'>{html.escape(str(v))}</td>"
                                        for v in (k, *row)) + "</tr>"
                       for k, row in zip(f.index, f.itertuples(index=False)))
        return (f"<table style='table-layout:auto;width:100%'><thead><tr>{head}</tr></thead>"
                f"<tbody>{body}</tbody></table>")

    def __repr__(self) -> str:
        return self.frame.to_string()


def departures():
    """ppbook's departures from the seed (:func:`ppbook.lessons.departures_table`), whole, with a
    sentence per row saying what it means (:data:`MEANINGS`, else built from the record)."""
    from . import departures_table

    t = departures_table()
    meaning = [MEANINGS.get(k, f"{r['rule']}: ppbook {r['ppbook']} (the seed: {r['the seed']}).")
               for k, r in t.iterrows()]
    t.insert(0, "what it means", meaning)
    return WholeTable(t)


@cached_study
def mission(gridmap=None):
    """The default mission's plan: :data:`MISSION` on the seed costmap of ``gridmap``.

    Parameters
    ----------
    gridmap : GridMap, optional
        Default: the built-in ``"default"`` map.
    """
    from ..costmap import seed_costmap
    from ..maps import load_map
    from ..planning import plan

    gridmap = load_map("default") if gridmap is None else gridmap
    return plan(seed_costmap(gridmap), *MISSION)


#: run -> {spacing: its body clearance per tick}: a run is immutable, and the notebook asks
#: twice for the same run (its metrics table, then its findings)
_BODY_CLEARANCE = weakref.WeakKeyDictionary()


def body_clearance(run, *, spacing=OUTLINE_SPACING) -> np.ndarray:
    """Distance [m] of the robot's footprint (its rectangle's outline) to the nearest wall cell,
    at every tick of ``run``.

    The rectangle is convex and the walls lie outside it, so its distance to a wall is the
    smallest distance of its outline; the outline is sampled every ``spacing`` metres. Computed
    once per run and spacing (a run does not change).

    Parameters
    ----------
    run : Run
        A run on a map (``run.gridmap``).
    spacing : float
        Largest gap between outline samples [m].
    """
    memo = _BODY_CLEARANCE.setdefault(run, {})
    if spacing not in memo:
        memo[spacing] = _body_clearance(run, spacing)
    return memo[spacing].copy()


def _body_clearance(run, spacing):
    from ..world import static_map

    robot = run.params.robot
    hx, hy = 0.5 * robot.footprint_length, 0.5 * robot.footprint_width
    corners = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy], [hx, hy]])
    outline = []
    for a, b in zip(corners[:-1], corners[1:]):
        k = max(2, int(np.ceil(np.hypot(*(b - a)) / spacing)) + 1)
        outline.append(a + np.linspace(0.0, 1.0, k)[:-1, None] * (b - a))
    outline = np.concatenate(outline)                       # (P, 2) robot frame
    log = run.log
    x, y, yaw = (log[c].to_numpy() for c in ("x", "y", "yaw"))
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    wx = x[:, None] + c * outline[:, 0] - s * outline[:, 1]
    wy = y[:, None] + s * outline[:, 0] + c * outline[:, 1]
    d = static_map(run.gridmap).distances(np.column_stack([wx.ravel(), wy.ravel()]))
    return d.reshape(wx.shape).min(axis=1)


def metrics_table(run):
    """The run's main metrics as a small table with units (instead of the metrics dict).

    Parameters
    ----------
    run : Run
    """
    import pandas as pd

    m = run.metrics
    rows = [
        ("stop reason", m["stop_reason"], ""),
        ("time to goal", f"{m['time_to_goal']:.1f}", "s"),
        ("path length driven", f"{m['path_length_driven']:.2f}", "m"),
        ("RMS cross-track error", f"{1000 * m['rms_cross_track']:.1f}", "mm"),
        ("max cross-track error", f"{1000 * m['max_cross_track']:.1f}", "mm"),
        ("closest approach, robot centre to a wall", f"{m['min_clearance']:.3f}", "m"),
        ("closest approach, robot body to a wall", f"{float(body_clearance(run).min()):.3f}", "m"),
        ("ω sign reversals", f"{m['w_sign_reversals']}", "count"),
        ("ticks with ω saturated", f"{100 * m['saturated_fraction']:.1f}", "%"),
        ("control effort ∫ω² dt", f"{m['control_effort']:.2f}", "rad²/s"),
    ]
    return pd.DataFrame(rows, columns=["metric", "value", "unit"]).set_index("metric")


def lookahead_sweep(plan, gridmap, lookaheads=LOOKAHEADS, *, runs=None):
    """Run metrics of the default pure pursuit at several L on one plan, units in the headers.

    Parameters
    ----------
    plan : Plan
    gridmap : GridMap
    lookaheads : sequence of float
        L [m].
    runs : dict, optional
        L -> Run already simulated (e.g. the default run at 0.2 m); the others are simulated.

    Returns
    -------
    pandas.DataFrame
        One row per L [m]: reached goal, time to goal [s], RMS and max cross-track error [mm],
        closest centre-to-wall [m], ω sign reversals.
    """
    import pandas as pd

    from ..sim import simulate

    runs = dict(runs or {})
    rows = {}
    for L in lookaheads:
        r = runs.get(L) or simulate(plan, gridmap=gridmap, lookahead=L)
        m = r.metrics
        rows[L] = {"reached goal": bool(m["reached_goal"]), "time to goal [s]": m["time_to_goal"],
                   "RMS cross-track [mm]": 1000 * m["rms_cross_track"],
                   "max cross-track [mm]": 1000 * m["max_cross_track"],
                   "closest centre to wall [m]": m["min_clearance"],
                   "ω sign reversals": int(m["w_sign_reversals"])}
    out = pd.DataFrame(rows).T.rename_axis("L [m]")
    return out.astype({c: (bool if c == "reached goal" else int if c == "ω sign reversals" else float)
                       for c in out.columns})


@dataclass(frozen=True, eq=False)
class LookaheadView:
    """Runs of one plan at several L, with each run's cross-track error along the path.

    Attributes
    ----------
    runs : dict
        L [m] -> Run (the first is the reference, the seed's L = 0.2 m).
    along : dict
        L -> arc length [m] along the planned path of the point nearest to the robot, per tick.
    error : dict
        L -> cross-track error [m] per tick (distance to the path).
    """

    runs: dict
    along: dict
    error: dict

    def plot(self, axes=None):
        """The path and the runs (left), the error against distance along the path (right)."""
        from ..plots.tracking import plot_lookahead_view

        return plot_lookahead_view(self, axes=axes)


def _along_and_error(run):
    from scipy.spatial import cKDTree

    from ..geometry import polyline_lengths
    from ..metrics import cross_track

    path = np.asarray(run.path, float)
    s = polyline_lengths(path)
    xy = run.log[["x", "y"]].to_numpy()
    idx = cKDTree(path).query(xy)[1]   # nearest local waypoint per tick (the path is dense: 60 points/m)

    return s[idx], cross_track(xy, path)


def lookahead_view(plan, gridmap, lookahead=0.5, *, speed=PurePursuitParams.speed_normal,
                   reference=0.2, cache=None):
    """The explorer's view: the mission at L = ``lookahead`` beside the seed's L = ``reference``.

    Parameters
    ----------
    plan : Plan
    gridmap : GridMap
    lookahead : float
        L [m] of the run compared.
    speed : float
        ``speed_normal`` [m/s] (both runs).
    reference : float
        L [m] of the reference run.
    cache : dict, optional
        (L, speed) -> Run, to reuse runs between redraws.
    """
    from ..sim import simulate

    cache = {} if cache is None else cache
    runs = {}
    for L in dict.fromkeys((float(reference), float(lookahead))):
        key = (round(L, 6), round(float(speed), 6))
        if key not in cache:
            cache[key] = simulate(plan, gridmap=gridmap, lookahead=L, speed_normal=speed)
        runs[L] = cache[key]
    along, error = {}, {}
    for L, r in runs.items():
        along[L], error[L] = _along_and_error(r)
    return LookaheadView(runs, along, error)


@lru_cache(maxsize=1)
@cached_study
def _default_runs():
    from ..maps import load_map
    from ..sim import simulate

    gridmap = load_map("default")
    p = mission(gridmap)
    runs = {L: simulate(p, gridmap=gridmap, lookahead=L) for L in LOOKAHEADS}
    return p, gridmap, runs


@cached_study
def lookahead_family(*, n=L_FAMILY["n"], seed=L_FAMILY["seed"],
                     min_distance=L_FAMILY["min_distance"], min_waypoints=L_FAMILY["min_waypoints"],
                     lookaheads=(LOOKAHEADS[0], LOOKAHEADS[-1])):
    """The seed's L claim on a held-out family: random planned paths of the default map (seed
    costmap, :func:`ppbook.lessons.n02_interpolation_monotonicity.planned_family`), each run at
    the smallest and the largest L, everything else equal.

    Parameters
    ----------
    n : int
        Number of paths.
    seed : int
        Seed of the random queries.
    min_distance : float
        Smallest start-goal distance [m].
    min_waypoints : int
        Fewest global waypoints of a path (3: it turns at least once).
    lookaheads : (float, float)
        The small and the large L [m].

    Returns
    -------
    pandas.DataFrame
        One row per path: start, goal, plan length [m], and per L the stop reason and the RMS
        cross-track error [mm].
    """
    import pandas as pd

    from ..costmap import seed_costmap
    from ..maps import load_map
    from ..sim import simulate
    from .n02_interpolation_monotonicity import planned_family

    gridmap = load_map("default")
    cases = planned_family({"seed": seed_costmap(gridmap)}, n=n, seed=seed,
                           min_distance=min_distance, min_waypoints=min_waypoints)
    rows = []
    for _, start, goal, p in cases:
        row = {"start": tuple(np.round(start, 2)), "goal": tuple(np.round(goal, 2)),
               "plan length [m]": round(p.length, 2)}
        for L in lookaheads:
            m = simulate(p, gridmap=gridmap, lookahead=L).metrics
            row[f"stop at L = {L:g} m"] = m["stop_reason"]
            row[f"RMS at L = {L:g} m [mm]"] = round(1000 * m["rms_cross_track"], 1)
        rows.append(row)
    return pd.DataFrame(rows)


def family_outcomes(family, lookaheads=(LOOKAHEADS[0], LOOKAHEADS[-1]), ratio=RMS_RATIO):
    """Per path of :func:`lookahead_family`: is the large L's error larger?

    Larger: the large-L run has at least ``ratio`` x the small-L run's RMS error, or it does not
    reach the goal while the small-L run does (a run that does not finish is a failure).

    Parameters
    ----------
    family : pandas.DataFrame
        From :func:`lookahead_family`.
    lookaheads : (float, float)
        The small and the large L [m].
    ratio : float
        Smallest RMS ratio that counts as larger.

    Returns
    -------
    pandas.Series of bool
    """
    small, large = lookaheads
    done_s = family[f"stop at L = {small:g} m"] == "goal"
    done_l = family[f"stop at L = {large:g} m"] == "goal"
    rms_s, rms_l = family[f"RMS at L = {small:g} m [mm]"], family[f"RMS at L = {large:g} m [mm]"]
    return (done_s & ~done_l) | (done_s & done_l & (rms_l >= ratio * rms_s))


@lru_cache(maxsize=1)
def _default_family():
    return lookahead_family()


def default_family():
    """:func:`lookahead_family` with :data:`L_FAMILY` (computed once per session: the verdict's
    data, the same in fast and full mode)."""
    return _default_family()


def default_runs():
    """The mission's plan, map and runs at :data:`LOOKAHEADS` (computed once per session: the
    verdicts' data, the same in fast and full mode)."""
    return _default_runs()


# ------------------------------------------------------------------------------ findings


def findings(run=None, sweep=None, family=None):
    """Notebook 00's findings: :data:`CLAIMS` decided on the mission, the sweep and the family.

    Parameters
    ----------
    run : Run, optional
        The default run of the mission (L = 0.2 m).
    sweep : pandas.DataFrame, optional
        :func:`lookahead_sweep` of the mission at :data:`LOOKAHEADS`.
    family : pandas.DataFrame, optional
        :func:`default_family` (the held-out paths of the L claim).

    Returns
    -------
    FindingsTable
    """
    if run is None or sweep is None:
        p, gridmap, runs = default_runs()
        run = runs[0.2] if run is None else run
        sweep = lookahead_sweep(p, gridmap, runs=runs) if sweep is None else sweep
    m = run.metrics
    c = _BY_KEY
    body = float(body_clearance(run).min())
    rms = sweep["RMS cross-track [mm]"].astype(float)
    L0, L1 = float(rms.index.min()), float(rms.index.max())
    monotone = bool(np.all(np.diff(rms.to_numpy()) > 0))
    family = default_family() if family is None else family
    larger = family_outcomes(family, (L0, L1))
    return findings_table([
        c["reaches_goal"].test(bool(m["reached_goal"]),
                               f"stop reason {m['stop_reason']}, after {m['time_to_goal']:.1f} s"),
        c["body_clear"].test(body, f"the robot's centre comes to {m['min_clearance']:.3f} m",
                             fmt="{:.3f}"),
        c["larger_L_larger_rms"].test(
            float(rms.loc[L1] / rms.loc[L0]),
            ", ".join(f"{v:.1f} mm at L = {L:g} m" for L, v in rms.items())
            + f"; rising at every step: {'yes' if monotone else 'no'}", fmt="{:.1f}"),
        c["larger_L_larger_rms_family"].test(
            Proportion(int(larger.sum()), len(larger)),
            f"median RMS {family[f'RMS at L = {L0:g} m [mm]'].median():.1f} mm at L = {L0:g} m, "
            f"{family[f'RMS at L = {L1:g} m [mm]'].median():.1f} mm at L = {L1:g} m; runs not "
            f"reaching the goal: {int((family[f'stop at L = {L0:g} m'] != 'goal').sum())} at "
            f"L = {L0:g} m, {int((family[f'stop at L = {L1:g} m'] != 'goal').sum())} at L = {L1:g} m"),
    ])
