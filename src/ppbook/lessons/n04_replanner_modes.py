"""Notebook 04 (``04_replanner_modes.ipynb``): the replanner's modes (seed 4.2.9-4.2.13, 5.7).

The claims come first (declared before any measurement), then the studies that measure them,
then :func:`findings`. Every study names the replanner's rules explicitly: :data:`SEED_RULES`
(the seed's literal rules: ``variant="seed"``, its detection rule, its held target, no
collision monitor) or :data:`PPBOOK_RULES` (ppbook's defaults), so a claim about the seed's
modes is measured on the seed's rules and ppbook's default is shown beside it. Where a claim
is general, a random family of cases (fixed seed) stands beside the designed case. Nothing here
reads :func:`ppbook.lessons.fast_mode`: the data behind a verdict is the same in both modes.
"""

from __future__ import annotations

import math
import warnings
from functools import lru_cache

import numpy as np

from . import (Claim, Proportion, at_least, at_most, findings_table, is_true, straight_path)
from ..errors import require
from ..interpolation import InterpolationParams
from ..sweeps import cached_study

#: the seed's literal replanner rules (for claims about the seed's modes); the Follow-the-Gap
#: bubble and the mode-2 cap stay ppbook's (the segment study lifts the cap: :data:`UNCAPPED`)
SEED_RULES = {"variant": "seed", "detection": "seed", "release_passed_target": "never",
              "collision_monitor": False}
#: ppbook's defaults, named
PPBOOK_RULES = {"variant": "ppbook", "detection": "footprint", "release_passed_target": "replan",
                "collision_monitor": True}
RULES = {"seed": SEED_RULES, "ppbook": PPBOOK_RULES}
#: the seed has no cap on mode-2 segments (ppbook's departure ``mode2_cap``): a count that
#: only a circling run reaches, so that circles can show before the time limit ends them
UNCAPPED = 1000
#: the random families' generator seed and sizes (the same in fast and full mode)
FAMILY_SEED = 4
FAMILY_SIZE = 20
#: the long box of the segment-length study [m]: centre x, length along the path, width across
LONG_BOX = ((4.0, 0.0), (1.5, 0.5))
#: a time limit [s] for the segment sweep: every finishing run takes under 100 s; a circling one
#: is stopped there
SEGMENT_TIME_LIMIT = 150.0
#: path lengths [m]: the walkthrough (``lessons.straight_path``'s default), and one long enough
#: for a 3 m segment's waypoint and for two boxes
PATH_LENGTH = 8.0
LONG_PATH_LENGTH = 12.0

# ------------------------------------------------------------------------------ claims

CLAIMS = (
    Claim("mode1_general",
          "The mode-1 criterion works in every case within the operating range: it moves far "
          "enough from the obstacle to go round it without losing the initial path.",
          at_least(0.8, partly=0.5, unit="%"), source="seed", section="4.2.9",
          quote="funciona en todos los casos dentro del rango de funcionamiento",
          scenarios="20 random boxes across an 8 m straight path, b ≤ 0.5 m on either side (the "
                    "nearer side's b, which the robot goes round, is in the measure: the range's "
                    "edge is not reached); seed's rules",
          measure="share of runs whose mode-1 waypoint is reached without contact and leads to "
                  "mode 2 or 3", departures=("replanner_variant", "detection_rule")),
    Claim("go_round_and_return",
          "Mode 2 keeps going round the obstacle until the robot can return to the initial path "
          "(mode 3).", at_least(0.8, partly=0.5, unit="%"), source="seed", section="4.2.10",
          quote="seguirá rodeando al obstáculo hasta que pueda volver a la trayectoria inicial",
          scenarios="the same random family; seed's rules",
          measure="share of runs that rejoin the path past the box and reach the goal without "
                  "contact", departures=("replanner_variant", "mode2_cap")),
    Claim("two_obstacles",
          "The robot follows its path after avoiding two obstacles that stand in it.",
          at_least(0.8, partly=0.5, unit="%"), source="seed", section="4.2.10, fig. 4.16",
          quote="tras haber evitado dos obstáculos que se interponen en ella",
          scenarios="20 random box pairs on a 12 m path, the second 1.5-5 m after the first; "
                    "seed's rules",
          measure="share of runs that reach the goal without contact and without breaking the "
                  "seed's stop rule (a second box first seen closer than d = 1.3 m at the rejoin "
                  "stops the seed's robot: such a pair counts as a stop, whatever the run did)",
          departures=("replanner_variant",)),
    Claim("short_curvier",
          "A shorter mode-2 segment makes the new trajectory more curvilinear.",
          at_least(0.8, partly=0.5, unit="%"), source="seed", section="4.2.13",
          quote="si está longitud es menor la trayectoria nueva será más curvilínea",
          scenarios="1.5 m × 0.5 m box, 12 m path, segments 0.1-3 m; seed's rules, no segment cap",
          measure="share of neighbouring lengths, among those whose run reaches the goal (a run "
                  "that stops early has no whole new trajectory to compare), where the shorter one "
                  "turns more per metre driven while replanning",
          departures=("mode2_segment_length",)),
    Claim("short_circles",
          "At the short extreme a mode-2 segment can cause circular movements.",
          is_true(), source="seed", section="4.2.13",
          quote="en el extremo puede causar movimientos circulares",
          scenarios="the same sweep", measure="a full turn (≥ 360° of heading one way) while "
                                              "replanning at any length",
          departures=("mode2_cap",)),
    Claim("long_lost",
          "At the long extreme there is the danger of going too far from the obstacle and/or the "
          "path and so losing the initial path.",
          is_true(), source="seed", section="4.2.13",
          quote="en el extremo se encuentra el peligro de irse demasiado lejos del obstáculo o/y "
                "la trayectoria",
          scenarios="the same sweep: one designed box, the path long enough for the longest "
                    "segment's return point (one case: 'does not hold' says the danger did not "
                    "materialise here, not that there is none)",
          measure="the longest segment fails to rejoin the path (no goal)",
          departures=("mode2_segment_length",)),
    Claim("adaptive_L",
          "A larger L in mode 1 makes the turn more robust; a small L would make the robot go back "
          "to the first replanned waypoint, with oscillations or even circles.",
          is_true(), source="seed", section="5.7",
          quote="Una L pequeña provocaría volver atrás hasta el primer waypoint replanificado",
          scenarios="one box on the 8 m path; both laws; seed's held target; adaptive L "
                    "(0.5/0.25/0.5 m) against a constant 0.2 m",
          measure="the adaptive L does better than the constant one for some law (goal where the "
                  "constant fails, or fewer ω reversals per metre, by more than 0.05 /m) and "
                  "worse for none",
          departures=("mode_lookaheads", "release_passed_target")),
    Claim("seed_law_ignores_L",
          "With the seed's law the replanner's L changes nothing: at 0.1 m/s its gain turns the "
          "robot onto each new segment within centimetres whatever L.",
          at_most(20.0, partly=50.0, unit="mm"),
          scenarios="one box on the 8 m path; seed's law and rules; adaptive against constant L",
          measure="largest distance between the two runs' robots at equal times",
          departures=("mode_lookaheads",)),
    Claim("held_target_circles",
          "With the textbook law the seed's held target makes the robot circle the first mode-1 "
          "waypoint; releasing a passed target removes the circling.", is_true(),
          scenarios="one box on the 8 m path; textbook law, adaptive L; target held / released",
          measure="held: no goal; released: goal", departures=("release_passed_target",)),
    Claim("line_rule_misses_grazing",
          "The seed's detection rule, which looks only at the path line, misses a box whose edge "
          "lies beyond its tolerance from the line but inside the robot's half-width.",
          at_least(0.8, partly=0.5, unit="%"),
          scenarios="20 random boxes whose edge lies 5.5-8.4 cm beside the path line (tolerance "
                    "5 cm, the Burger's half-width 8.9 cm); collision monitor off",
          measure="share the seed's rule never sees (no replanning) and hits",
          departures=("detection_rule",)),
    Claim("footprint_rule_avoids_grazing",
          "ppbook's footprint rule sees and avoids those boxes.",
          at_least(0.8, partly=0.5, unit="%"), scenarios="the same family; collision monitor off",
          measure="share reaching the goal without contact", departures=("detection_rule",)),
    Claim("thin_poles_seen",
          "The seed's rule sees a thin pole (2-5 cm, a chair leg) on the path in time, first "
          "farther away than d, at the seed's 60 points/m and a 5 cm tolerance.",
          at_least(0.8, partly=0.5, unit="%"),
          scenarios="20 random poles on the 8 m path (centre within 1 cm of the line); "
                    "seed's rules",
          measure="share first seen farther than d = 1.3 m and passed without contact",
          departures=("detection_rule",)),
)
_CLAIMS = {c.key: c for c in CLAIMS}

#: metrics every table here reports
COLUMNS = ("stop_reason", "reached_goal", "collided", "obstacles_avoided", "time_to_goal",
           "path_length_driven", "max_deviation_original", "min_clearance", "w_sign_reversals")


# ------------------------------------------------------------------------------ set-ups


def one_box(size: float = 0.6, x: float = 4.0, offset: float = 0.0, yaw: float = 0.0):
    """A square box of side ``size`` [m] across the straight path at ``x`` [m], ``offset`` [m] to
    the left of it.

    Parameters
    ----------
    size : float
        Side [m].
    x : float
        Centre's distance [m] along the path.
    offset : float
        Centre's distance [m] to the left of the path (negative: to the right).
    yaw : float
        Rotation [rad] of the box about its centre.
    """
    from ..world import Box

    return Box((x, offset), (size, size), yaw=yaw)


def two_boxes(gap: float = 4.0, size: float = 0.4, first: float = 3.0):
    """Two boxes on the straight path, ``gap`` [m] apart centre to centre (figure 4.16).

    Parameters
    ----------
    gap : float
        Centre-to-centre distance [m].
    size : float
        Side [m] of each square box.
    first : float
        The first box's centre along the path [m].
    """
    return (one_box(size, first), one_box(size, first + gap))


def avoid(obstacles, path=None, rules: str = "ppbook", **params):
    """One replanning run on ``path`` (default the 8 m straight path) with ``obstacles``.

    Parameters
    ----------
    obstacles : iterable of ppbook.world.Box or ppbook.world.Cylinder
        The obstacles unknown to the planner.
    path : array_like (N, 2) or Plan, optional
        Local path [m]; default ``lessons.straight_path(8.0)`` (:data:`PATH_LENGTH`).
    rules : {"ppbook", "seed"}
        :data:`PPBOOK_RULES` or :data:`SEED_RULES` (explicit parameters override them).
    **params
        Passed to :func:`ppbook.simulate` (any parameter name, e.g. ``mode2_segment_length``).
    """
    from ..errors import require
    from ..sim import simulate

    require(rules in RULES, f"rules must be one of {tuple(RULES)}, got {rules!r}")
    path = straight_path(PATH_LENGTH) if path is None else path
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # the seed rule's tolerance warning (measured here)
        return simulate(path, obstacles=tuple(obstacles), replan=True, **{**RULES[rules], **params})


def events_at(run, event: str):
    """The rows of ``run.events`` of one kind (``"mode1"``, ``"mode2"``, ``"mode3"``, ...).

    Parameters
    ----------
    run : ppbook.sim.Run
        A replanning run.
    event : str
        The event kind (:attr:`ppbook.sim.Run.events`).
    """
    return run.events[run.events["event"] == event]


def random_boxes(n: int = FAMILY_SIZE, seed: int = FAMILY_SEED):
    """A random family of boxes across the straight path within the seed's operating range
    (section 4.2.8: b, the distance from the path to the box's edge, at most 0.5 m).

    Centre 3-4.5 m along the path and up to 0.15 m off it, 0.2-0.7 m across, 0.2-0.8 m deep,
    turned up to ±0.3 rad.

    Parameters
    ----------
    n : int
        Number of boxes.
    seed : int
        Seed of the generator (fixed: the family is held out, not tuned).
    """
    from ..world import Box

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        across, deep = rng.uniform(0.2, 0.7), rng.uniform(0.2, 0.8)
        out.append(Box((rng.uniform(3.0, 4.5), rng.uniform(-0.15, 0.15)), (deep, across),
                       yaw=rng.uniform(-0.3, 0.3)))
    return tuple(out)


def grazing_boxes(n: int = FAMILY_SIZE, seed: int = FAMILY_SEED + 1):
    """A random family of axis-aligned boxes beside the path whose near edge is 5.5-8.4 cm from
    the path line: beyond the seed rule's 5 cm tolerance, inside the Burger's 8.9 cm half-width
    (the line is free, the robot's body is not).

    Parameters
    ----------
    n : int
        Number of boxes.
    seed : int
        Seed of the generator.
    """
    from ..world import Box

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        side = rng.choice((-1.0, 1.0))
        edge, across, deep = rng.uniform(0.055, 0.084), rng.uniform(0.2, 0.6), rng.uniform(0.2, 0.6)
        out.append(Box((rng.uniform(3.0, 4.5), side * (edge + across / 2)), (deep, across)))
    return tuple(out)


def thin_poles(n: int = FAMILY_SIZE, seed: int = FAMILY_SEED + 2):
    """A random family of thin poles (2-5 cm diameter: a chair leg, a lamp post) on the path, the
    centre within 1 cm of the line.

    Parameters
    ----------
    n : int
        Number of poles.
    seed : int
        Seed of the generator.
    """
    from ..world import Cylinder

    rng = np.random.default_rng(seed)
    return tuple(Cylinder((rng.uniform(3.0, 4.5), rng.uniform(-0.01, 0.01)),
                          rng.uniform(0.01, 0.025)) for _ in range(n))


# ------------------------------------------------------------------------------ measures


def turning(run) -> tuple[float, float]:
    """(heading turned per metre driven [deg/m], largest heading sweep one way [deg]) while
    the replanner is on (modes 1-3).

    Parameters
    ----------
    run : ppbook.sim.Run
        A replanning run.
    """
    log = run.log
    on = (log["mode"] > 0).to_numpy()
    if on.sum() < 2:
        return 0.0, 0.0
    yaw = np.unwrap(log["yaw"].to_numpy()[on])
    xy = log[["x", "y"]].to_numpy()[on]
    dist = float(np.hypot(*np.diff(xy, axis=0).T).sum())
    turned = float(np.degrees(np.abs(np.diff(yaw)).sum()))
    return turned / max(dist, 1e-9), float(np.degrees(yaw.max() - yaw.min()))


def _row(run, **labels) -> dict:
    m = run.metrics
    return {**labels, **{k: m[k] for k in COLUMNS}}


def outcome(run, obstacle_index: int = 0) -> dict:
    """What one box's avoidance did: mode 1 reached (led to mode 2 or 3) without contact, the
    return point past the box, and the goal reached without contact.

    Parameters
    ----------
    run : ppbook.sim.Run
        A replanning run.
    obstacle_index : int
        Which of ``run.obstacles`` (its far side along x decides "past").
    """
    m = run.metrics
    ev = run.events["event"].tolist()
    ob = run.obstacles[obstacle_index]
    far = float(np.max(np.asarray(ob.corners())[:, 0])) if hasattr(ob, "corners") else \
        float(ob.center[0] + ob.radius)
    back = events_at(run, "mode3")
    past = bool(len(back)) and float(back["x"].iloc[0]) > far
    after_mode1 = "mode1" in ev and any(e in ("mode2", "mode3") for e in ev[ev.index("mode1"):])
    # a collision ends the run, so a mode-2/3 decision after mode 1 came before any contact
    return {"mode1_ok": bool(after_mode1),
            "returned_past": past,
            "success": bool(m["reached_goal"] and not m["collided"] and past)}


@lru_cache(maxsize=None)
@cached_study
def family_study(rules: str = "seed") -> "pandas.DataFrame":
    """The replanner on each box of :func:`random_boxes` (8 m path), one row per box, with the
    box's ``b [m]`` (section 4.2.8: the distance from the path line to the box's edge on the
    nearer side, the side the robot can go round).

    Parameters
    ----------
    rules : {"seed", "ppbook"}
        The replanner's rules (:data:`RULES`).
    """
    import pandas as pd

    rows = []
    for k, box in enumerate(random_boxes()):
        run = avoid([box], rules=rules)
        ys = np.asarray(box.corners())[:, 1]
        rows.append({"box": k, "x [m]": box.center[0], "offset [m]": box.center[1],
                     "b [m]": float(min(ys.max(), -ys.min())),
                     "deep [m]": box.size[0], "across [m]": box.size[1],
                     **outcome(run), **_row(run)})
    return pd.DataFrame(rows)


@lru_cache(maxsize=None)
@cached_study
def pair_family_study(rules: str = "seed", n: int = FAMILY_SIZE) -> "pandas.DataFrame":
    """Two boxes (0.4 m) on a 12 m path, the second 1.5-5 m after the first (random, fixed seed):
    one row per pair, with the robot's distance to the second box at the first rejoin [m].

    Parameters
    ----------
    rules : {"seed", "ppbook"}
        The replanner's rules.
    n : int
        Number of pairs.
    """
    import pandas as pd

    rng = np.random.default_rng(FAMILY_SEED + 3)
    rows = []
    for gap in rng.uniform(1.5, 5.0, n):
        run = avoid(two_boxes(float(gap), first=3.0), straight_path(LONG_PATH_LENGTH), rules=rules)
        rows.append({"gap [m]": float(gap), "at rejoin [m]": second_box_distance(run),
                     **_row(run)})
    return pd.DataFrame(rows)


def second_box_distance(run) -> float:
    """Distance [m] from the first rejoin point to the second box's near edge along the path
    (NaN without a rejoin): the seed stops when a box is first seen closer than d.

    Parameters
    ----------
    run : ppbook.sim.Run
        A run with two box obstacles.
    """
    back = events_at(run, "rejoined")
    if not len(back) or len(run.obstacles) < 2:
        return math.nan
    near = float(np.min(np.asarray(run.obstacles[1].corners())[:, 0]))
    return near - float(back["x"].iloc[0])


@lru_cache(maxsize=None)
@cached_study
def segment_length_study(lengths=(0.1, 0.15, 0.25, 0.5, 1.0, 2.0, 3.0), rules: str = "seed",
                         path_length: float = LONG_PATH_LENGTH) -> "pandas.DataFrame":
    """Outcome per mode-2 segment length [m] (seed ``longitud_tramos_modo_2``, section 4.2.13) on
    the :data:`LONG_BOX`, with no cap on mode-2 segments (the seed has none). One row per length.

    Parameters
    ----------
    lengths : tuple of float
        Mode-2 segment lengths [m].
    rules : {"seed", "ppbook"}
        The replanner's rules.
    path_length : float
        Straight path length [m] (12 m leaves room for a 3 m segment's waypoint).
    """
    import pandas as pd

    rows = []
    for L in lengths:
        run = segment_run(L, rules, path_length)
        per_m, sweep = turning(run)
        rows.append(_row(run, **{"segment [m]": L}, **{"turn [deg/m]": per_m, "sweep [deg]": sweep,
                                                       "mode-2 segments": len(events_at(run, "mode2"))}))
    return pd.DataFrame(rows)


@lru_cache(maxsize=None)
@cached_study
def segment_run(length: float, rules: str = "seed", path_length: float = LONG_PATH_LENGTH):
    """The run of :func:`segment_length_study` for one segment length [m] (cached).

    Parameters
    ----------
    length : float
        Mode-2 segment length [m].
    rules : {"seed", "ppbook"}
        The replanner's rules.
    path_length : float
        Straight path length [m].
    """
    from ..world import Box

    return avoid([Box(*LONG_BOX)], straight_path(path_length), rules=rules,
                 mode2_segment_length=length, max_mode2_segments=UNCAPPED,
                 time_limit=SEGMENT_TIME_LIMIT)


@lru_cache(maxsize=None)
@cached_study
def lookahead_run(law: str, adaptive: bool, rules: str = "seed",
                  release_passed_target: str | None = None):
    """One box (:func:`one_box`) on the 8 m path with ``law`` and the adaptive L on or off.

    Parameters
    ----------
    law : {"seed", "textbook"}
        Control law.
    adaptive : bool
        The seed's 5.7 adaptive L (modes 1/2/3: 0.5/0.25/0.5 m) or the constant 0.2 m.
    rules : {"seed", "ppbook"}
        The replanner's rules.
    release_passed_target : {"never", "replan", "always"}, optional
        Override of the rules' held-target release.
    """
    extra = {} if release_passed_target is None else {"release_passed_target": release_passed_target}
    return avoid([one_box()], rules=rules, law=law, adaptive_lookahead=adaptive, **extra)


def lookahead_study() -> "pandas.DataFrame":
    """The adaptive L of section 5.7 against a constant L, for both laws, with the seed's held
    target and with ppbook's release of a passed one. One row per (law, target, L)."""
    import pandas as pd

    rows = []
    for law in ("seed", "textbook"):
        for release in ("never", "replan"):
            for adaptive in (True, False):
                run = lookahead_run(law, adaptive, "seed", release)
                log = run.log[run.log["mode"] > 0]
                rows.append(_row(run, law=law, target="held" if release == "never" else "released",
                                 L="adaptive" if adaptive else "constant",
                                 **{"ω reversals /m": run.metrics["w_sign_reversals"]
                                    / max(run.metrics["path_length_driven"], 1e-9),
                                    "at ω limit [%]": 100 * float(log["saturated"].mean())
                                    if len(log) else 0.0}))
    return pd.DataFrame(rows)


def trajectory_gap(a, b) -> float:
    """Largest distance [m] between two runs' robots at equal times (the shorter log's span).

    Parameters
    ----------
    a, b : ppbook.sim.Run
        Two runs with the same time step.
    """
    n = min(len(a.log), len(b.log))
    xa, xb = a.log[["x", "y"]].to_numpy()[:n], b.log[["x", "y"]].to_numpy()[:n]
    return float(np.hypot(*(xa - xb).T).max())


def detection_run(box, rule: str):
    """One grazing box run with detection ``rule`` ("seed" or "footprint"), collision monitor off.

    ``variant="seed"`` brings the seed's detection rule with it, so the footprint row runs
    ppbook's variant with the seed's other settings (monitor off, the held target).

    Parameters
    ----------
    box : Box
        From :func:`grazing_boxes`.
    rule : {"seed", "footprint"}
        The detection rule.
    """
    require(rule in ("seed", "footprint"), f"rule must be 'seed' or 'footprint', got {rule!r}")
    return avoid([box], rules="seed", detection=rule, variant="seed" if rule == "seed" else "ppbook")


@lru_cache(maxsize=None)
@cached_study
def detection_study() -> "pandas.DataFrame":
    """The seed's rule and ppbook's footprint rule on each of :func:`grazing_boxes` (collision
    monitor off, so that detection alone decides). One row per (rule, box)."""
    import pandas as pd

    rows = []
    for k, box in enumerate(grazing_boxes()):
        edge = abs(box.center[1]) - box.size[1] / 2
        for rule in ("seed", "footprint"):
            run = detection_run(box, rule)
            rows.append(_row(run, box=k, rule=rule, **{"edge from line [cm]": 100 * edge,
                                                       "replans": run.metrics["replans"]}))
    return pd.DataFrame(rows)


@lru_cache(maxsize=None)
@cached_study
def pole_study(tolerance: float = 0.05,
               points_per_m: float = InterpolationParams.points_per_m) -> "pandas.DataFrame":
    """The seed's rule on each of :func:`thin_poles`: where each is first seen. One row per pole.

    Parameters
    ----------
    tolerance : float
        The seed rule's ``detect_tolerance`` [m] (the seed gives no number; 5 cm is ppbook's).
    points_per_m : float
        Waypoint density [1/m] (seed ``escala_npoints``); a pole can slip between waypoints only
        when ``tolerance`` is below half the spacing.
    """
    import pandas as pd

    rows = []
    for k, pole in enumerate(thin_poles()):
        run = avoid([pole], straight_path(PATH_LENGTH, points_per_m), rules="seed",
                    detect_tolerance=tolerance, points_per_m=points_per_m)
        seen = events_at(run, "sighted")
        first = float(seen["detail"].iloc[0].split()[1]) if len(seen) else math.nan
        rows.append(_row(run, pole=k, **{"diameter [cm]": 200 * pole.radius,
                                         "first seen [m]": first}))
    return pd.DataFrame(rows)


#: the columns a student needs, with units, for :func:`table`
OUTCOME_COLUMNS = {"stop_reason": "outcome", "time_to_goal": "time [s]",
                   "max_deviation_original": "max deviation [m]", "min_clearance": "min clearance [m]"}


def table(frame, columns, digits: int = 2):
    """A copy of ``frame`` with only ``columns`` (old name -> header with its unit), rounded.

    Parameters
    ----------
    frame : pandas.DataFrame
        A study's table.
    columns : dict
        Column -> header to show, in order.
    digits : int
        Decimals.
    """
    return frame[list(columns)].rename(columns=columns).round(digits).reset_index(drop=True)


def summary(frame, by: str, flags: dict):
    """Counts per group: for each value of ``by``, the runs and how many have each flag.

    Parameters
    ----------
    frame : pandas.DataFrame
        A study's table, one row per run.
    by : str
        The grouping column (e.g. ``"rule"``).
    flags : dict
        Header -> boolean column or callable(frame) -> boolean Series.
    """
    import pandas as pd

    rows = []
    for key, g in frame.groupby(by, sort=False):
        row = {by: key, "runs": len(g)}
        for name, flag in flags.items():
            row[name] = int((flag(g) if callable(flag) else g[flag]).sum())
        rows.append(row)
    return pd.DataFrame(rows)


def clear_cache():
    """Forget the runs and studies memoised in this process (the study cache on disk keeps
    them under keys that hold ppbook's source, :func:`ppbook.sweeps.cached_study`)."""
    for f in (family_study, pair_family_study, segment_length_study, segment_run, lookahead_run,
              detection_study, pole_study):
        f.cache_clear()


# ------------------------------------------------------------------------------ findings


def findings(family=None, family_ppbook=None, pairs=None, segments=None, lookahead=None,
             detection=None, poles=None):
    """Notebook 04's findings table, from the studies above (each computed when not given).

    Parameters
    ----------
    family, family_ppbook : pandas.DataFrame, optional
        :func:`family_study` with the seed's and with ppbook's rules.
    pairs : pandas.DataFrame, optional
        :func:`pair_family_study` (seed's rules).
    segments : pandas.DataFrame, optional
        :func:`segment_length_study`.
    lookahead : pandas.DataFrame, optional
        :func:`lookahead_study`.
    detection : pandas.DataFrame, optional
        :func:`detection_study`.
    poles : pandas.DataFrame, optional
        :func:`pole_study`.
    """
    fam = family_study("seed") if family is None else family
    fam_pp = family_study("ppbook") if family_ppbook is None else family_ppbook
    pairs = pair_family_study("seed") if pairs is None else pairs
    seg = segment_length_study() if segments is None else segments
    lk = lookahead_study() if lookahead is None else lookahead
    det = detection_study() if detection is None else detection
    poles = pole_study() if poles is None else poles
    c, out = _CLAIMS, []

    n = len(fam)
    out.append(c["mode1_general"].test(
        Proportion(int(fam["mode1_ok"].sum()), n),
        f"ppbook's rules: {int(fam_pp['mode1_ok'].sum())}/{n}"
        + (f"; b (nearer side) {fam['b [m]'].min():.2f}-{fam['b [m]'].max():.2f} m"
           if "b [m]" in fam else "")))
    stops = fam.loc[~fam["success"], "stop_reason"].value_counts()
    out.append(c["go_round_and_return"].test(
        Proportion(int(fam["success"].sum()), n),
        f"failures: {', '.join(f'{k} {v}' for k, v in stops.items()) or 'none'}; ppbook's rules: "
        f"{int(fam_pp['success'].sum())}/{n}"))

    from ..replanner import ReplannerParams

    d = float(ReplannerParams.detect_distance)   # the seed's 1.3 m: closer at the rejoin, it stops
    ahead = pairs["at rejoin [m]"]
    halts = (ahead >= 0.0) & (ahead < d)
    both = pairs["reached_goal"] & ~pairs["collided"] & ~halts
    near = int(halts.sum())
    once = int((ahead < 0.0).sum())     # the second box passed within the first detour
    out.append(c["two_obstacles"].test(
        Proportion(int(both.sum()), len(pairs)),
        f"second box ahead and closer than d = {d:g} m at the rejoin in {near}/{len(pairs)} pairs "
        f"(the seed's rule stops there, whatever the cause: counted as stops; the runs reached "
        f"the goal in {int((pairs['reached_goal'] & ~pairs['collided'] & halts).sum())} of them); "
        f"both boxes in one detour in {once}"))

    s = seg.sort_values("segment [m]").reset_index(drop=True)
    done, stopped = s[s["reached_goal"]], s[~s["reached_goal"]]
    turns = done["turn [deg/m]"].to_numpy()
    curvier = float(np.mean(turns[:-1] > turns[1:])) if len(turns) > 1 else math.nan
    out.append(c["short_curvier"].test(
        curvier, ", ".join(f"{r['segment [m]']:g} m: {r['turn [deg/m]']:.0f}°/m"
                           for _, r in done.iterrows())
        + "; not compared (no goal): " + (", ".join(f"{r['segment [m]']:g} m {r['stop_reason']}"
                                                   for _, r in stopped.iterrows()) or "none")))
    loops = s[s["sweep [deg]"] >= 360.0]
    short_stops = ", ".join(f"{r['segment [m]']:g} m {r['stop_reason']}"
                            for _, r in s[s["segment [m]"] < 0.5].iterrows())
    out.append(c["short_circles"].test(
        bool(len(loops)),
        (f"full turns at {', '.join(f'{v:g}' for v in loops['segment [m]'])} m "
         f"({', '.join(f'{v:.0f}°' for v in loops['sweep [deg]'])})" if len(loops)
         else "no full turn") + f"; below 0.5 m: {short_stops}"))
    longest, mid = s.iloc[-1], s[s["segment [m]"] == 1.0]
    dev_mid = float(mid["max_deviation_original"].iloc[0]) if len(mid) else math.nan
    out.append(c["long_lost"].test(
        not bool(longest["reached_goal"]),
        f"{longest['segment [m]']:g} m: {longest['stop_reason']}, deviation "
        f"{longest['max_deviation_original']:.2f} m against {dev_mid:.2f} m at 1 m"))

    t = lk.set_index(["law", "target", "L"])
    better, worse, parts = False, False, []
    for law in ("seed", "textbook"):
        a, k = t.loc[(law, "held", "adaptive")], t.loc[(law, "held", "constant")]
        if a["reached_goal"] != k["reached_goal"]:
            b = bool(a["reached_goal"])
        elif a["reached_goal"] and abs(a["ω reversals /m"] - k["ω reversals /m"]) > 0.05:
            b = bool(a["ω reversals /m"] < k["ω reversals /m"])
        else:
            b = None
        better |= b is True
        worse |= b is False
        parts.append(f"{law} law: adaptive {a['stop_reason']}, constant {k['stop_reason']}")
    ra, rk = t.loc[("textbook", "released", "adaptive")], t.loc[("textbook", "released", "constant")]
    parts.append(f"with the target released (ppbook's rule, not the seed's), textbook law: adaptive "
                 f"{ra['stop_reason']} at {ra['ω reversals /m']:.2f} ω reversals/m, constant "
                 f"{rk['stop_reason']} at {rk['ω reversals /m']:.2f}")
    out.append(c["adaptive_L"].test(better and not worse, "; ".join(parts)))
    gap = trajectory_gap(lookahead_run("seed", True, "seed", "never"),
                         lookahead_run("seed", False, "seed", "never"))
    sat = t.loc[("seed", "held", "constant"), "at ω limit [%]"]
    out.append(c["seed_law_ignores_L"].test(
        1000 * gap, f"constant L at the ω limit in {sat:.1f} % of the replanning ticks",
        fmt="{:.1f}"))
    held, rel = t.loc[("textbook", "held", "adaptive")], t.loc[("textbook", "released", "adaptive")]
    out.append(c["held_target_circles"].test(
        bool(not held["reached_goal"] and rel["reached_goal"]),
        f"held: {held['stop_reason']}; released: {rel['stop_reason']}"))

    seed_rows, ours = det[det["rule"] == "seed"], det[det["rule"] == "footprint"]
    missed = (seed_rows["replans"] == 0) & seed_rows["collided"]
    out.append(c["line_rule_misses_grazing"].test(
        Proportion(int(missed.sum()), len(seed_rows)),
        f"edges {det['edge from line [cm]'].min():.1f}-{det['edge from line [cm]'].max():.1f} cm "
        f"from the line"))
    ok = ours["reached_goal"] & ~ours["collided"]
    out.append(c["footprint_rule_avoids_grazing"].test(Proportion(int(ok.sum()), len(ours))))

    seen = (poles["first seen [m]"] > 1.3) & ~poles["collided"]
    out.append(c["thin_poles_seen"].test(
        Proportion(int(seen.sum()), len(poles)),
        f"first seen at {poles['first seen [m]'].min():.2f}-{poles['first seen [m]'].max():.2f} m; "
        f"a slip between waypoints needs a tolerance below half the spacing "
        f"({1000 * 0.5 / 60:.1f} mm at 60 points/m)"))
    return findings_table(out)


__all__ = ["CLAIMS", "SEED_RULES", "PPBOOK_RULES", "one_box", "two_boxes", "avoid", "events_at",
           "random_boxes", "grazing_boxes", "detection_run", "thin_poles", "turning", "outcome", "family_study",
           "pair_family_study", "second_box_distance", "segment_length_study", "segment_run",
           "lookahead_run", "lookahead_study", "trajectory_gap", "detection_study", "pole_study",
           "clear_cache", "table", "summary", "findings"]
