"""Notebook 08: the seed's map experiments (chapters 6 and 7), each designed case beside a random
family of placements, and the strategies compared on equal terms.

The seed's experiments are the registered scenarios of :data:`EXPERIMENTS`
(:func:`ppbook.get_scenario`); every run here goes through :meth:`ppbook.Scenario.simulate`
with the replanner's rules explicit (:func:`strategy_params`): the seed's modes with
``variant="seed"`` (the seed's literal rules) and every strategy of :data:`STRATEGIES` with the
same rules, so the comparison differs only in the strategy. Where a strategy's own rule differs
(when it returns to cruise speed, how far it keeps from obstacles) the comparison is made both as
the methods are and with that rule equalised (:data:`SCHEDULES`, :func:`corridor_clearance`).

The claims (:data:`CLAIMS`) are declared first; :func:`findings` measures them.

>>> sorted(STRATEGIES)
['costmap', 'modes']
>>> strategy_params("modes")["variant"]
'seed'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from ..errors import ParameterError, require
from . import (Claim, Proportion, at_least, at_most, findings_table, is_true, not_testable)
from ..sweeps import cached_study

# ------------------------------------------------------------------------------ the claims

_TIMING_REASON = (
    "the seed gives no speeds, no obstacle size and no obstacle position, so its 25/45/70 s "
    "follow from choices it does not state; ppbook's times follow from its own (speed_replan, "
    "the box's placement), and agreeing or not would say nothing about the seed. The timing "
    "table shows both, the seed's 70 s beside ppbook's rejoin")

#: notebook 08's claims, declared before any measurement
CLAIMS = (
    Claim("alt1_two_obstacles",
          "on alternative map 1 the algorithms work on a path on which two obstacles interfere",
          at_least(0.75, partly=0.5, unit="%"), source="seed", section="6.1.1",
          quote="se colocan dos obstáculos que interferirán",
          scenarios="alt1_test1 and a random family of two boxes on its path",
          measure="random placements reaching the goal without collision"),
    Claim("alt1_row",
          "the robot gets round a series of obstacles one behind another and then rejoins the "
          "original path", at_least(0.75, partly=0.5, unit="%"), source="seed", section="6.1.2",
          quote="comprobar si sorteará todos con éxito y posteriormente se reinsertará",
          scenarios="alt1_test2 and a random family of rows of three boxes",
          measure="random rows got round (rejoined, goal reached, no collision)"),
    Claim("alt2_one_obstacle",
          "on alternative map 2 (an office) the algorithms work with an obstacle on the path",
          at_least(0.75, partly=0.5, unit="%"), source="seed", section="6.2.1",
          quote="para comprobar la funcionalidad de los algoritmos desarrollados",
          scenarios="alt2_test1 and a random family of one box on its path",
          measure="random placements reaching the goal without collision"),
    Claim("alt2_consecutive",
          "on alternative map 2 the robot copes with consecutive obstacles interfering with the path",
          at_least(0.75, partly=0.5, unit="%"), source="seed", section="6.2.2",
          quote="una serie de obstáculos consecutivos que interferirán con la trayectoria",
          scenarios="alt2_test2 and a random family of a box and a second one beside and behind it",
          measure="random placements reaching the goal without collision"),
    Claim("ch7_proportional",
          "without obstacle, yaw and Δy are directly proportional, with the same sign",
          at_most(0.01, partly=0.05), source="seed", section="7.1",
          quote="yaw y Δy son directamente proporcionales, con signo igual",
          scenarios="default_no_obstacle, the seed's law",
          measure="spread of w·L²/Δy (max−min over median, ticks with |Δy| > 0.1 mm)"),
    Claim("ch7_gain",
          "the gain between them is Kp = 1/L²", at_most(0.05, partly=0.2), source="seed",
          section="7.1", quote="Δy es igual al yaw escalado a una Kp = 1/L²",
          scenarios="default_no_obstacle, the seed's law",
          measure="|median w·L²/Δy − 1|"),
    Claim("ch7_peaks",
          "the peaks in the control signal correspond to the transitions from one mode to another",
          at_least(0.8, partly=0.5, unit="%"), source="seed", section="7.2",
          quote="los picos se corresponden con la transición de un modo a otro",
          scenarios="default_obstacle, the seed's modes",
          measure="peaks of |w| (above half its largest value) within 2 s after a transition"),
    Claim("ch7_timing",
          "the obstacle is detected at 25 s (mode 1), mode 2 starts at 45 s and the robot takes "
          "up the path again at 70 s", not_testable(_TIMING_REASON), source="seed",
          section="7.2", quote="a los 70 segundos retoma la trayectoria",
          scenarios="default_obstacle"),
    Claim("segment_long",
          "too long a mode-2 segment can take the robot too far from the obstacle and/or the path, "
          "so that it loses the original path", is_true(), source="seed", section="4.2.13",
          quote="el peligro de irse demasiado lejos del obstáculo o/y la trayectoria",
          scenarios="alt1_segment_length with several mode2_segment_length values",
          measure="a length of at least 2 m ends without rejoining while 1 m reaches the goal"),
    Claim("segment_short",
          "too short a mode-2 segment can cause circular movements", is_true(), source="seed",
          section="4.2.13", quote="en el extremo puede causar movimientos circulares",
          scenarios="alt1_segment_length with several mode2_segment_length values",
          measure="the shortest segment's run turns through a full circle (360°) in mode 2"),
    Claim("costmap_reaches",
          "re-planning on a marked costmap reaches the goal wherever the seed's modes do",
          at_least(0.95, partly=0.8, unit="%"),
          scenarios="the designed cases and the four random families",
          measure="missions where the modes reach the goal and re-planning does too"),
    Claim("costmap_sooner_as_is",
          "re-planning reaches the goal sooner than the seed's modes, each with its own speed rule",
          at_least(0.05, partly=0.02, unit="%"),
          scenarios="the designed cases with obstacles that both strategies finish",
          measure="median time saved by re-planning", departures=("costmap_cruise", "speeds")),
    Claim("costmap_sooner_one_speed",
          "re-planning reaches the goal sooner than the seed's modes at one speed schedule",
          at_least(0.05, partly=0.02, unit="%"),
          scenarios="the same cases, both strategies at 0.22 m/s throughout",
          measure="median time saved by re-planning", departures=("costmap_cruise", "speeds")),
    Claim("no_collision",
          "with ppbook's collision monitor on (it stops the robot before contact; the seed has "
          "none), neither strategy drives into an obstacle or a wall", at_least(0.95, unit="%"),
          scenarios="every run of this notebook", measure="runs without collision",
          departures=("collision_monitor",)),
    Claim("corridor_clearance",
          "in the 2 m corridor the modes pass beside the box where re-planning detours; held to "
          "the costmap's clearance the modes do not pass beside it either", is_true(),
          scenarios="alt2_corridor",
          measure="re-planning detours (> 1.3x the modes' driven length) and the modes with "
                  "clearance = the costmap's inscribed radius do not reach the goal",
          departures=("gap_bubble",)),
)

# ------------------------------------------------------------------------------ set-up

#: the seed's experiments (registered scenarios) -> the seed section each reproduces
EXPERIMENTS = {
    "alt1_test1": "6.1.1", "alt1_test2": "6.1.2", "alt2_test1": "6.2.1", "alt2_test2": "6.2.2",
    "alt2_corridor": "ppbook", "default_no_obstacle": "7.1", "default_obstacle": "7.2",
}
#: the replanning strategies compared (a tuple of :data:`ppbook.replanner.STRATEGIES` names)
STRATEGIES = ("modes", "costmap")
#: the replanner's rules every run of this notebook uses ("seed": the seed's literal rules)
VARIANT = "seed"
#: speed schedules: each strategy's own rule, and one speed throughout (speed_replan = speed_normal)
def _one_speed() -> dict:
    from ..controllers import PurePursuitParams

    return {"speed_replan": PurePursuitParams().speed_normal}


SCHEDULES = {"own": {}, "one speed": _one_speed()}
#: the seed's figure 7.2.2 transitions [s]: detection (mode 1), mode 2, back on the path
SEED_TIMES_7_2 = {"mode 1": 25.0, "mode 2": 45.0, "rejoined": 70.0}
#: mode-2 segment lengths [m] of the 4.2.13 study (the verdict's data in fast and full mode)
SEGMENT_LENGTHS = (0.25, 0.5, 1.0, 1.5, 2.0, 3.0)
#: placements per random family, and the family seed
FAMILY_SIZE = 12
FAMILY_SEED = 8


def strategy_params(strategy: str, variant: str = VARIANT) -> dict:
    """The replanner parameters of one strategy's runs (explicit: strategy and rules variant).

    Parameters
    ----------
    strategy : str
        A :data:`ppbook.replanner.STRATEGIES` name.
    variant : {"seed", "ppbook"}
        The replanner's rules (:class:`ppbook.replanner.ReplannerParams`).
    """
    from ..replanner import STRATEGIES as KNOWN

    require(strategy in KNOWN, f"unknown strategy {strategy!r}; choose one of {KNOWN}")
    return {"strategy": strategy, "variant": variant}


def obstacle_count(name) -> int:
    """Number of obstacles of a registered scenario (or a Scenario).

    Parameters
    ----------
    name : str or Scenario
    """
    from ..scenario import get_scenario

    return len(get_scenario(name).obstacles)


def _key(params: dict) -> tuple:
    return tuple(sorted(params.items()))


def _simulate(scenario, strategy, variant, extra):
    """One run (a worker's task of :func:`prefetch`)."""
    return scenario.simulate(**strategy_params(strategy, variant), **dict(extra))


#: the runs of this process: (scenario, strategy, variant, extra) -> Run
_RUNS: dict = {}


def prefetch(calls) -> None:
    """Simulate the runs of :func:`run` that ``calls`` name and this process has not run yet, in
    parallel on the shared process pool (:func:`ppbook.sweeps.compute`); :func:`run` then finds
    them.

    Parameters
    ----------
    calls : iterable of tuple
        ``(scenario, strategy, variant, params)``: what :func:`run` is called with (a dict of
        further parameters).
    """
    from ..scenario import get_scenario
    from ..sweeps import compute

    keys = [(get_scenario(sc), strategy, variant, _key(params))
            for sc, strategy, variant, params in calls]
    todo = [k for k in dict.fromkeys(keys) if k not in _RUNS]
    if todo:
        results, _ = compute(_simulate, [(k, "", {}) for k in todo])
        _RUNS.update(zip(todo, results))


def run(scenario, strategy: str = "modes", *, variant: str = VARIANT, **params):
    """One run of a scenario with a strategy (cached per process: the same call runs once).

    Parameters
    ----------
    scenario : str or Scenario
        A registered name (:data:`EXPERIMENTS`) or a Scenario.
    strategy : str
        The replanning strategy.
    variant : {"seed", "ppbook"}
        The replanner's rules.
    **params
        Further :func:`ppbook.simulate` parameters by name.
    """
    from ..scenario import get_scenario

    key = (get_scenario(scenario), strategy, variant, _key(params))
    if key not in _RUNS:
        _RUNS[key] = _simulate(*key)
    return _RUNS[key]


# ------------------------------------------------------------------------------ placements


def local_path(scenario) -> np.ndarray:
    """The scenario's planned path interpolated as a run does (the seed's interpolator) (M, 2) [m].

    Parameters
    ----------
    scenario : str or Scenario
    """
    from ..interpolation import interpolate
    from ..scenario import get_scenario

    return np.asarray(interpolate(get_scenario(scenario).global_waypoints), dtype=float)


def place(local, s: float, size, lateral: float = 0.0, yaw: float = 0.0):
    """A Box on the path: centre at arc length ``s`` [m], shifted ``lateral`` [m] to the left,
    turned to the path's heading plus ``yaw`` [rad]; ``size`` (along, across) [m] or one side.

    Parameters
    ----------
    local : array (M, 2)
        The local path [m].
    s, lateral, yaw : float
    size : float or (float, float)
    """
    from ..geometry import polyline_lengths
    from ..world import Box

    arc = polyline_lengths(local)
    require(0 <= s <= arc[-1], f"s = {s} m is off the path (0..{arc[-1]:.2f} m)")
    k = int(min(np.searchsorted(arc, s), len(local) - 2))
    p, q = local[k], local[k + 1]
    h = math.atan2(q[1] - p[1], q[0] - p[0])
    frac = (s - arc[k]) / max(arc[k + 1] - arc[k], 1e-12)
    c = p + frac * (q - p) + lateral * np.array([-math.sin(h), math.cos(h)])
    size = (float(size), float(size)) if np.ndim(size) == 0 else tuple(map(float, size))
    return Box((float(c[0]), float(c[1])), size, yaw=h + yaw)


def moved(name: str = "default_obstacle", s: float | None = None, size: float | None = None,
          lateral: float = 0.0):
    """Scenario ``name`` with its first obstacle replaced by a square box at arc length ``s`` [m]
    (None: where it is), of side ``size`` [m] (None: its size), ``lateral`` [m] to the left.

    Parameters
    ----------
    name : str
        A registered scenario with an obstacle.
    s, size, lateral : float
    """
    from ..geometry import polyline_lengths
    from ..scenario import get_scenario

    sc = get_scenario(name)
    require(len(sc.obstacles) >= 1, f"scenario {name!r} has no obstacle to move")
    local = local_path(sc)
    first = sc.obstacles[0]
    if s is None:
        s = float(polyline_lengths(local)[int(np.argmin(np.hypot(*(local - first.center).T)))])
    if size is None:
        size = float(first.size[0])
    return replace(sc, obstacles=(place(local, float(s), float(size), float(lateral)),
                                  *sc.obstacles[1:]))


def _feasible(scenario) -> bool:
    """A route exists for the robot's circumscribed disc on the true world (map + obstacles)."""
    from ..costmap import inflate
    from ..errors import PlanningError
    from ..maps import GridMap
    from ..planning import plan

    g = scenario.gridmap
    rows, cols = np.indices(g.occupancy.shape)
    xs = g.origin[0] + (cols + 0.5) * g.resolution
    ys = g.origin[1] + (rows + 0.5) * g.resolution
    occ = g.occupancy.copy()
    pts = np.column_stack([xs.ravel(), ys.ravel()])
    for ob in scenario.obstacles:
        near = np.hypot(pts[:, 0] - ob.center[0], pts[:, 1] - ob.center[1]) <= ob.bounding_radius + g.resolution
        idx = np.flatnonzero(near)
        inside = idx[ob.distance(pts[idx]) <= 0.5 * g.resolution]
        occ.ravel()[inside] = 100
    r = 0.5 * math.hypot(scenario.parameters().robot.footprint_length,
                         scenario.parameters().robot.footprint_width)
    try:
        plan(inflate(GridMap(occ, g.resolution, g.origin), r + g.resolution, 1.0, robot_radius=r),
             scenario.start, scenario.goal)
    except PlanningError:
        return False
    return True


#: the random families: designed case -> (what is drawn, number of boxes)
FAMILIES = {
    "alt1_test1": "two boxes 3.5-5.5 m apart, sides 0.25-0.5 m, within ±0.15 m of the path",
    "alt1_test2": "a row of three boxes 0.5-0.8 m apart, sides 0.3-0.45 m",
    "alt2_test1": "one box, side 0.2-0.5 m, within ±0.15 m of the path",
    "alt2_test2": "a box on the path and a second 0.7-1.1 m further, 0.25-0.45 m to one side",
}


def _draw(name, rng, length):
    """One random placement (list of (s, size, lateral, yaw)) of family ``name``."""
    u = rng.uniform
    yaw = lambda: math.radians(u(-45, 45))  # noqa: E731
    if name == "alt1_test1":
        s1 = u(2.5, length - 8.0)
        s2 = s1 + u(3.5, 5.5)
        return [(s, u(0.25, 0.5), u(-0.15, 0.15), yaw()) for s in (s1, s2)]
    if name == "alt1_test2":
        s0 = u(2.5, length - 5.0)
        gaps = np.cumsum([0.0, u(0.5, 0.8), u(0.5, 0.8)])
        return [(s0 + g, u(0.3, 0.45), u(-0.1, 0.1), 0.0) for g in gaps]
    if name == "alt2_test1":
        return [(u(2.0, length - 2.5), u(0.2, 0.5), u(-0.15, 0.15), yaw())]
    s0 = u(2.5, length - 4.0)
    side = 1.0 if rng.random() < 0.5 else -1.0
    return [(s0, u(0.3, 0.45), 0.0, 0.0),
            (s0 + u(0.7, 1.1), u(0.3, 0.45), side * u(0.25, 0.45), 0.0)]


@lru_cache(maxsize=None)
def family(name: str, n: int = FAMILY_SIZE, seed: int = FAMILY_SEED) -> tuple:
    """``n`` random placements of the family beside designed case ``name`` (:data:`FAMILIES`) on
    its map, path, start and goal; each feasible (a route exists for the robot). Returns Scenarios.

    Parameters
    ----------
    name : str
        A designed case with a family (:data:`FAMILIES`).
    n : int
        Placements.
    seed : int
        The random generator's seed (fixed: the family is reproducible).
    """
    from ..geometry import polyline_lengths
    from ..scenario import get_scenario

    if name not in FAMILIES:
        raise ParameterError(f"no random family for {name!r}; choose one of {list(FAMILIES)}")
    base = get_scenario(name)
    local = local_path(base)
    length = float(polyline_lengths(local)[-1])
    rng = np.random.default_rng([seed, list(FAMILIES).index(name)])
    out = []
    for k in range(50 * n):
        obstacles = tuple(place(local, s, size, lat, yaw) for s, size, lat, yaw in _draw(name, rng, length))
        sc = replace(base, name=f"{name}_random_{len(out)}", obstacles=obstacles,
                     description=f"random family of {name}: {FAMILIES[name]}")
        if _feasible(sc):
            out.append(sc)
        if len(out) == n:
            return tuple(out)
    raise ParameterError(f"only {len(out)} feasible placements of family {name!r} in {50 * n} draws")


# ------------------------------------------------------------------------------ studies


def _outcome(r) -> dict:
    m = r.metrics
    return {"reached": bool(m["reached_goal"]), "collided": bool(m["collided"]),
            "stop": m["stop_reason"], "time [s]": float(m["time_to_goal"]),
            "driven [m]": float(m["path_length_driven"]), "min clearance [m]": float(m["min_clearance"]),
            "rejoins": int(m["obstacles_avoided"]),
            "slow [s]": float(r.log["replan"].sum() * r.params.sim.dt)}


@dataclass(frozen=True, eq=False)
class Comparison:
    """Every designed case with every strategy and speed schedule (:func:`comparison`).

    Attributes
    ----------
    table : pandas.DataFrame
        One row per (experiment, strategy, schedule): reached, collided, stop, time [s], driven
        [m], min clearance [m] (robot centre to the nearest wall or obstacle), rejoins and
        slow [s] (time at ``speed_replan``).
    runs : dict
        (experiment, strategy, schedule) -> Run.
    strategies : tuple of str
    """

    table: object
    runs: dict
    strategies: tuple

    def summary(self):
        """The table a student reads: per experiment and strategy, with each strategy's own speed
        rule, and the time at one speed."""
        t = self.table
        own = t.xs("own", level="schedule")[["stop", "time [s]", "driven [m]", "min clearance [m]",
                                             "slow [s]"]]
        one = t.xs("one speed", level="schedule")["time [s]"].rename("time, one speed [s]")
        return own.join(one)

    def time_gap(self, slow: str = "modes", fast: str = "costmap"):
        """How much of the time gap between two strategies the speed rule explains, per
        experiment with obstacles both finish: gap with each own speed rule [s], at one speed
        [s], the share of the gap that disappears at one speed [%] (negative: equalising the
        speed widens it), and each strategy's time at ``speed_replan`` [s].

        Parameters
        ----------
        slow, fast : str
            The two strategies (the gap is ``slow`` − ``fast``).
        """
        import pandas as pd

        t = self.table
        rows = {}
        for name in dict.fromkeys(t.index.get_level_values("experiment")):
            if not obstacle_count(name):
                continue
            try:
                a = {s: t.loc[(name, slow, s)] for s in SCHEDULES}
                b = {s: t.loc[(name, fast, s)] for s in SCHEDULES}
            except KeyError:
                continue
            if not all(x["reached"] for x in (*a.values(), *b.values())):
                continue
            own = a["own"]["time [s]"] - b["own"]["time [s]"]
            one = a["one speed"]["time [s]"] - b["one speed"]["time [s]"]
            rows[name] = {f"{slow} − {fast}, own rules [s]": own,
                          f"{slow} − {fast}, one speed [s]": one,
                          "explained by the speed rule [%]": 100 * (own - one) / own if own else math.nan,
                          f"{slow} slow [s]": a["own"]["slow [s]"],
                          f"{fast} slow [s]": b["own"]["slow [s]"]}
        return pd.DataFrame(rows).T.rename_axis("experiment")


@cached_study
def comparison(names=None, strategies=STRATEGIES, *, variant: str = VARIANT) -> Comparison:
    """Run the designed cases with each strategy under each speed schedule (:data:`SCHEDULES`).

    Parameters
    ----------
    names : sequence of str, optional
        Registered experiments; default every one of :data:`EXPERIMENTS`.
    strategies : tuple of str
        The strategies compared (default :data:`STRATEGIES`).
    variant : {"seed", "ppbook"}
        The replanner's rules, the same for every strategy.
    """
    import pandas as pd

    names = list(EXPERIMENTS) if names is None else list(names)
    prefetch((name, strategy, variant, extra) for name in names for strategy in strategies
             for extra in SCHEDULES.values())
    runs, rows = {}, {}
    for name in names:
        for strategy in strategies:
            for sched, extra in SCHEDULES.items():
                r = run(name, strategy, variant=variant, **extra)
                runs[(name, strategy, sched)] = r
                rows[(name, strategy, sched)] = _outcome(r)
    table = pd.DataFrame(rows).T
    table.index.names = ["experiment", "strategy", "schedule"]
    return Comparison(table, runs, tuple(strategies))


@cached_study
def families(strategies=STRATEGIES, *, n: int = FAMILY_SIZE, seed: int = FAMILY_SEED,
             variant: str = VARIANT):
    """Every random family (:data:`FAMILIES`) run with every strategy (own speed rules).

    Returns a DataFrame indexed by (family, case, strategy) with the outcome columns of
    :class:`Comparison` and ``ok`` (goal reached, no collision; for the row family also rejoined).

    Parameters
    ----------
    strategies : tuple of str
    n, seed : int
        As :func:`family`.
    variant : {"seed", "ppbook"}
    """
    import pandas as pd

    prefetch((sc, strategy, variant, {}) for name in FAMILIES for sc in family(name, n, seed)
             for strategy in strategies)
    rows = {}
    for name in FAMILIES:
        for k, sc in enumerate(family(name, n, seed)):
            for strategy in strategies:
                o = _outcome(run(sc, strategy, variant=variant))
                o["ok"] = o["reached"] and not o["collided"] and (
                    name != "alt1_test2" or strategy != "modes" or o["rejoins"] >= 1)
                rows[(name, k, strategy)] = o
    out = pd.DataFrame(rows).T
    out.index.names = ["family", "case", "strategy"]
    return out


def family_summary(fam):
    """Per family and strategy: placements that succeeded with the Wilson 95 % interval, and the
    stop reasons of the others (a DataFrame).

    Parameters
    ----------
    fam : pandas.DataFrame
        :func:`families`.
    """
    import pandas as pd

    rows = {}
    for (name, strategy), g in fam.groupby(level=["family", "strategy"], sort=False):
        p = Proportion(int(g["ok"].sum()), len(g))
        lo, hi = p.interval
        others = g.loc[~g["ok"].astype(bool), "stop"].value_counts()
        rows[(name, strategy)] = {"succeeded": f"{p.successes}/{p.trials}",
                                  "95 % interval [%]": f"{100 * lo:.0f}-{100 * hi:.0f}",
                                  "failures (stop reason)": ", ".join(f"{k} {v}" for k, v in others.items()) or "-"}
    out = pd.DataFrame(rows).T
    out.index.names = ["family", "strategy"]
    return out


@cached_study
def robustness_study(n: int = 1, *, seed: int = 0):
    """:func:`ppbook.robustness.robustness_study` with ``n`` placements per family, computed once
    (the notebook's figure: 1 in fast mode, 5 in full; no verdict rests on it).

    Parameters
    ----------
    n : int
        Placements per family.
    seed : int
        Random seed of the missions and placements.

    Returns
    -------
    ppbook.robustness.RobustnessStudy
    """
    from ..robustness import robustness_study as study

    return study(n, seed=seed)


@cached_study
def corridor_clearance(variant: str = VARIANT):
    """The corridor case with the clearance each method keeps, and the modes held to the
    costmap's (its inscribed radius). Returns a DataFrame; runs in ``.attrs["runs"]``.

    Parameters
    ----------
    variant : {"seed", "ppbook"}
    """
    import pandas as pd

    from ..costmap import seed_costmap
    from ..replanner import ReplannerParams
    from ..scenario import get_scenario

    sc = get_scenario("alt2_corridor")
    inscribed = round(float(seed_costmap(sc.gridmap).inscribed_radius), 3)
    bubble = ReplannerParams().clearance
    cases = {f"modes, bubble {bubble:g} m (as is)": ("modes", {}),
             f"modes, bubble {inscribed:g} m (= costmap)": ("modes", {"clearance": inscribed}),
             f"costmap, inscribed {inscribed:g} m (as is)": ("costmap", {})}
    runs, rows = {}, {}
    for label, (strategy, extra) in cases.items():
        r = run(sc, strategy, variant=variant, **extra)
        runs[label] = r
        o = _outcome(r)
        rows[label] = {k: o[k] for k in ("stop", "time [s]", "driven [m]", "min clearance [m]")}
    out = pd.DataFrame(rows).T.rename_axis("strategy, clearance kept")
    out.attrs["runs"] = runs
    out.attrs["inscribed"] = inscribed
    out.attrs["bubble"] = bubble
    return out


def mode_times(r) -> dict:
    """Times [s] of the first mode 1, mode 2, mode 3 and rejoin of a modes run (NaN if absent).

    Parameters
    ----------
    r : Run
    """
    ev = r.events
    out = {}
    for key, kind in (("mode 1", "mode1"), ("mode 2", "mode2"), ("mode 3", "mode3"),
                      ("rejoined", "rejoined")):
        sel = ev[ev["event"] == kind] if len(ev) else ev
        out[key] = float(sel["t"].iloc[0]) if len(sel) else math.nan
    return out


@cached_study
def timing_table(variant: str = VARIANT):
    """The seed's figure 7.2.2 transitions beside ppbook's (the seed's 70 s is the rejoin), with
    the passed held target let go while replanning (default) and never (the seed's rule).

    Parameters
    ----------
    variant : {"seed", "ppbook"}
    """
    import pandas as pd

    ours = mode_times(run("default_obstacle", "modes", variant=variant))
    held = mode_times(run("default_obstacle", "modes", variant=variant, release_passed_target="never"))
    return pd.DataFrame({"seed [s]": {**SEED_TIMES_7_2, "mode 3": math.nan},
                         "ppbook [s]": ours, "ppbook, target held [s]": held}).loc[
        ["mode 1", "mode 2", "mode 3", "rejoined"]].rename_axis("transition")


def proportionality(r) -> dict:
    """w·L²/Δy over the ticks of ``r`` with |Δy| > 0.1 mm and unsaturated command: median,
    spread (max−min over median) and ticks (the seed's 7.1 reading of figure 7.1.2).

    Parameters
    ----------
    r : Run
    """
    log = r.log
    ok = (log["dy"].abs() > 1e-4) & ~log["saturated"].astype(bool)
    k = (log["w"] * log["lookahead"] ** 2 / log["dy"])[ok].to_numpy()
    med = float(np.median(k))
    return {"median w·L²/Δy": med, "spread": float((k.max() - k.min()) / abs(med)), "ticks": int(ok.sum())}


def peaks_at_transitions(r, window: float = 2.0) -> dict:
    """Peaks of |w| (local maxima above half the run's largest |w|, at least 1 s apart) and how
    many fall within ``window`` [s] after a replanner transition (mode 1/2/3, rejoin).

    Parameters
    ----------
    r : Run
    window : float
        [s].
    """
    t = r.log["t"].to_numpy()
    w = np.abs(r.log["w"].to_numpy())
    dt = r.params.sim.dt
    idx = find_peaks(w, height=0.5 * w.max(), distance=max(1, int(round(1.0 / dt))))
    ev = r.events
    times = ev.loc[ev["event"].isin(["mode1", "mode2", "mode3", "rejoined"]), "t"].to_numpy()
    near = [bool(np.any((t[i] - times >= -dt) & (t[i] - times <= window))) for i in idx]
    return {"peaks": len(idx), "at a transition": int(sum(near)), "peak times [s]": t[idx].round(1).tolist(),
            "transition times [s]": times.round(1).tolist()}


def find_peaks(x, *, height: float, distance: int) -> np.ndarray:
    """Indices of the peaks of ``x`` that ``scipy.signal.find_peaks(x, height=height,
    distance=distance)`` returns (without importing scipy.signal, a second of a kernel's start):
    local maxima (a plateau's middle, rounded down; not the ends), at least ``height``, then
    the highest first, dropping the peaks fewer than ``distance`` samples from a kept one.

    Parameters
    ----------
    x : array_like
        The signal (1-D).
    height : float
        The least height of a peak.
    distance : int
        The least distance between peaks [samples], at least 1.
    """
    x = np.asarray(x, dtype=float)
    if len(x) < 3:
        return np.zeros(0, dtype=np.intp)
    rising = np.flatnonzero(np.diff(x)) + 1      # where a new value (plateau) starts
    starts = np.concatenate(([0], rising))
    ends = np.concatenate((rising, [len(x)])) - 1
    values = x[starts]
    inner = (starts > 0) & (ends < len(x) - 1)
    up = np.concatenate(([False], values[1:] > values[:-1]))
    down = np.concatenate((values[:-1] > values[1:], [False]))
    top = inner & up & down
    peaks = (starts[top] + ends[top]) // 2
    peaks = peaks[x[peaks] >= height]
    keep = np.ones(len(peaks), dtype=bool)
    for j in np.argsort(x[peaks])[::-1]:
        if keep[j]:
            near = np.abs(peaks - peaks[j]) < math.ceil(distance)
            near[j] = False
            keep[near] = False
    return peaks[keep]


def turn_after(r, event: str, seconds: float = 3.0) -> float:
    """Mean commanded w [rad/s] over ``seconds`` after the first ``event`` (> 0: left, < 0: right).

    Parameters
    ----------
    r : Run
    event : str
    seconds : float
    """
    ev = r.events
    t0 = float(ev.loc[ev["event"] == event, "t"].iloc[0])
    log = r.log
    sel = (log["t"] >= t0) & (log["t"] <= t0 + seconds)
    return float(log.loc[sel, "w"].mean())


@cached_study
def segment_length_study(lengths=SEGMENT_LENGTHS, *, variant: str = VARIANT):
    """alt1_segment_length (seed 4.2.13, figure 4.17) with each ``mode2_segment_length`` [m].
    Returns a DataFrame indexed by the length; runs in ``.attrs["runs"]``.

    Parameters
    ----------
    lengths : sequence of float
        Segment lengths [m].
    variant : {"seed", "ppbook"}
    """
    import pandas as pd

    rows, runs = {}, {}
    prefetch(("alt1_segment_length", "modes", variant, {"mode2_segment_length": float(length)})
             for length in lengths)
    for length in lengths:
        r = run("alt1_segment_length", "modes", variant=variant, mode2_segment_length=float(length))
        runs[float(length)] = r
        m = r.metrics
        yaw = np.unwrap(r.log["yaw"].to_numpy())
        in2 = r.log["mode"].to_numpy()[1:] == 2
        turn = float(np.degrees(np.abs(np.diff(yaw)[in2].sum())))
        rows[float(length)] = {"stop": m["stop_reason"], "time [s]": float(m["time_to_goal"]),
                               "max off the path [m]": float(m["max_deviation_original"]),
                               "mode-2 segments": int((r.events["event"] == "mode2").sum()),
                               "turned in mode 2 [°]": turn,
                               "min clearance [m]": float(m["min_clearance"])}
    out = pd.DataFrame(rows).T.rename_axis("segment [m]")
    out.attrs["runs"] = runs
    return out


def refused_returns(r, k: int = 1):
    """Why the ``k``-th mode-2 segment (0: the first) of a modes run crosses the original path
    past the obstruction and yet gives no return point, from the run's own scan and events.

    For the first crossing: the waypoint's clearance to the scan, the clearance of the segment
    to it (from the mode-2 waypoint, as the return test measures it) against the bubble, the
    nearest scan point, its bearing and whether it lies in the lateral window the opening (and
    its bubble) was searched in. Returns a dict.

    Parameters
    ----------
    r : Run
        A modes run with scans (``replan=True``).
    k : int
        Which mode-2 segment.
    """
    from scipy.spatial import cKDTree

    from ..lidar import beam_angles
    from ..replanner import _segment_clearance

    ev = r.events[r.events["event"].isin(["mode1", "mode2"])].reset_index(drop=True)
    require(len(ev) > k + 1, f"the run has {len(ev) - 1} mode-2 segments; pick k < {len(ev) - 1}")
    start, end = ev.loc[k, ["x", "y"]].to_numpy(float), ev.loc[k + 1, ["x", "y"]].to_numpy(float)
    decision = ev.loc[k + 1]
    tick = int(round(float(decision["t"]) / r.params.sim.dt))
    row = r.log.iloc[tick]
    x, y, yaw = float(row["odom_x"]), float(row["odom_y"]), float(row["odom_yaw"])
    ranges = r.scans[tick].astype(float)
    a = beam_angles(len(ranges))
    ok = np.isfinite(ranges)
    pts = np.column_stack([x + ranges[ok] * np.cos(yaw + a[ok]), y + ranges[ok] * np.sin(yaw + a[ok])])
    path = np.asarray(r.path)
    u = (end - start) / np.hypot(*(end - start))
    rel = path - start
    along, across = rel @ u, rel[:, 0] * u[1] - rel[:, 1] * u[0]
    cross = np.flatnonzero((np.diff(np.sign(across)) != 0) & (along[1:] > 0)
                           & (along[1:] <= np.hypot(*(end - start))))
    require(len(cross) > 0, f"mode-2 segment {k} does not cross the original path")
    j = int(cross[0] + 1)
    robot = np.array([x, y])
    ray = robot + (path[j] - start)
    seg = np.vstack([start, path[j]])
    ab = seg[1] - seg[0]
    lam = np.clip(((pts - seg[0]) @ ab) / float(ab @ ab), 0.0, 1.0)
    near = int(np.argmin(np.hypot(*(seg[0] + lam[:, None] * ab - pts).T)))
    bearing = math.degrees(math.atan2(pts[near, 1] - y, pts[near, 0] - x) - yaw)
    bearing = (bearing + 180.0) % 360.0 - 180.0
    centre, half = float(decision["window_center_deg"]), float(decision["window_half_deg"])
    return {"decided at [s]": round(float(decision["t"]), 2),
            "segment from": tuple(map(float, start.round(2))), "to": tuple(map(float, end.round(2))),
            "crosses the path at": tuple(map(float, path[j].round(2))),
            "waypoint's clearance to the scan [m]": round(float(cKDTree(pts).query(path[j])[0]), 3),
            "segment's clearance, from the mode-2 waypoint [m]": round(_segment_clearance(start, path[j], pts), 3),
            "same line's clearance, from the robot [m]": round(_segment_clearance(robot, ray, pts), 3),
            "bubble (clearance) [m]": float(r.params.replanner.clearance),
            "nearest scan point": tuple(map(float, pts[near].round(2))),
            "its range from the robot [m]": round(float(np.hypot(*(pts[near] - robot))), 3),
            "its bearing [°, robot frame]": round(bearing, 1),
            "lateral window searched [°]": f"{centre - half:g} to {centre + half:g}",
            "point in the window": bool(abs((bearing - centre + 180) % 360 - 180) <= half)}


# ------------------------------------------------------------------------------ findings


def _claim(key):
    return next(c for c in CLAIMS if c.key == key)


def findings(comp=None, fam=None, segments=None, corridor=None):
    """Notebook 08's findings table (every claim of :data:`CLAIMS`).

    Parameters
    ----------
    comp : Comparison, optional
        :func:`comparison` (computed when None).
    fam : pandas.DataFrame, optional
        :func:`families` (computed when None).
    segments : pandas.DataFrame, optional
        :func:`segment_length_study` (computed when None).
    corridor : pandas.DataFrame, optional
        :func:`corridor_clearance` (computed when None).
    """
    comp = comparison() if comp is None else comp
    fam = families(comp.strategies) if fam is None else fam
    segments = segment_length_study() if segments is None else segments
    corridor = corridor_clearance() if corridor is None else corridor
    t = comp.table
    out = []
    for key, name in (("alt1_two_obstacles", "alt1_test1"), ("alt1_row", "alt1_test2"),
                      ("alt2_one_obstacle", "alt2_test1"), ("alt2_consecutive", "alt2_test2")):
        g = fam.xs((name, "modes"), level=["family", "strategy"])
        designed = t.loc[(name, "modes", "own")]
        ok = designed["reached"] and not designed["collided"]
        out.append(_claim(key).test(
            Proportion(int(g["ok"].sum()), len(g)),
            f"designed case {name}: {designed['stop']}, {designed['rejoins']} rejoin(s)"
            f"{'' if ok else ' (failed)'}"))
    plain = proportionality(comp.runs[("default_no_obstacle", "modes", "own")])
    out.append(_claim("ch7_proportional").test(
        plain["spread"], f"median w·L²/Δy = {plain['median w·L²/Δy']:.3f} over {plain['ticks']} ticks",
        fmt="{:.2g}"))
    out.append(_claim("ch7_gain").test(
        abs(plain["median w·L²/Δy"] - 1.0),
        f"w = {plain['median w·L²/Δy']:.2f}·Δy/L² (the seed's code in 5.4: yaw = 2·dy/L²)"))
    obstacle = comp.runs[("default_obstacle", "modes", "own")]
    pk = peaks_at_transitions(obstacle)
    right, left = turn_after(obstacle, "mode1"), turn_after(obstacle, "mode2")
    out.append(_claim("ch7_peaks").test(
        pk["at a transition"] / max(pk["peaks"], 1),
        f"{pk['at a transition']} of {pk['peaks']} peaks; mean w in the 3 s after mode 1 "
        f"{right:+.2f} rad/s ({'right' if right < 0 else 'left'}), after mode 2 {left:+.2f} rad/s "
        f"({'right' if left < 0 else 'left'})"))
    times = mode_times(obstacle)
    out.append(_claim("ch7_timing").test(
        None, "ppbook: " + ", ".join(f"{k} {v:.1f} s" for k, v in times.items())))
    lost = [L for L in segments.index if L >= 2.0 and segments.loc[L, "stop"] == "no_return_point"]
    good = segments.loc[1.0, "stop"] == "goal" if 1.0 in segments.index else False
    out.append(_claim("segment_long").test(
        bool(lost) and bool(good),
        f"lost (no_return_point) with {', '.join(f'{L:g}' for L in lost) or 'no length'} m, up to "
        f"{segments['max off the path [m]'].max():.1f} m off the path; 1 m: {segments.loc[1.0, 'stop']}"))
    shortest = segments.index.min()
    turned = float(segments.loc[shortest, "turned in mode 2 [°]"])
    out.append(_claim("segment_short").test(
        turned >= 360.0, f"{shortest:g} m: turned {turned:.0f}° in mode 2, then "
                         f"{segments.loc[shortest, 'stop']}"))
    # the strategies against each other: designed cases with obstacles and the families
    other = [s for s in comp.strategies if s != "modes"][0] if len(comp.strategies) > 1 else None
    obst = [n for n in dict.fromkeys(t.index.get_level_values("experiment")) if n != "default_no_obstacle"]
    pairs = [(t.loc[(n, "modes", "own")], t.loc[(n, other, "own")]) for n in obst]
    pairs += [(fam.loc[(f, c, "modes")], fam.loc[(f, c, other)])
              for f, c in dict.fromkeys((f, c) for f, c, _ in fam.index)]
    both_ok = sum(1 for a, b in pairs if not a["reached"] or b["reached"])
    worse = sum(1 for a, b in pairs if a["reached"] and not b["reached"])
    better = sum(1 for a, b in pairs if b["reached"] and not a["reached"])
    out.append(_claim("costmap_reaches").test(
        Proportion(both_ok, len(pairs)),
        f"{other} fails where the modes reach the goal in {worse}, reaches it where they fail in "
        f"{better}, of {len(pairs)} missions"))
    gap = comp.time_gap("modes", other)
    for key, sched in (("costmap_sooner_as_is", "own"), ("costmap_sooner_one_speed", "one speed")):
        saved = [1 - t.loc[(n, other, sched), "time [s]"] / t.loc[(n, "modes", sched), "time [s]"]
                 for n in gap.index]
        col = [c for c in gap.columns if (sched == "own") == c.endswith("own rules [s]")][0]
        detail = (f"{len(saved)} cases; gap modes − {other} {gap[col].min():.1f}..{gap[col].max():.1f} s")
        if sched == "one speed":
            same = [n for n in gap.index if abs(t.loc[(n, "modes", "own"), "driven [m]"]
                                                / t.loc[(n, other, "own"), "driven [m]"] - 1) < 0.1]
            share = gap.loc[same, "explained by the speed rule [%]"]
            if len(share):
                detail += (f"; where both drive the same way round ({len(same)} cases) the speed "
                           f"rule explains {share.min():.0f}-{share.max():.0f} % of the gap")
        out.append(_claim(key).test(float(np.median(saved)) if saved else math.nan, detail))
    n_runs = len(t) + len(fam) + len(corridor) + len(segments)
    hits = (int(t["collided"].astype(bool).sum()) + int(fam["collided"].astype(bool).sum())
            + sum(bool(r.metrics["collided"]) for r in corridor.attrs["runs"].values())
            + sum(bool(r.metrics["collided"]) for r in segments.attrs["runs"].values()))
    out.append(_claim("no_collision").test(Proportion(n_runs - hits, n_runs), f"{hits} collisions"))
    rows = list(corridor.index)
    modes_as_is, modes_eq, cm = (corridor.loc[r] for r in rows)
    detour = cm["driven [m]"] > 1.3 * modes_as_is["driven [m]"]
    out.append(_claim("corridor_clearance").test(
        bool(detour and modes_as_is["stop"] == "goal" and modes_eq["stop"] != "goal"),
        f"driven: modes {modes_as_is['driven [m]']:.1f} m ({modes_as_is['stop']}), {other} "
        f"{cm['driven [m]']:.1f} m ({cm['stop']}); modes at {corridor.attrs['inscribed']:g} m: "
        f"{modes_eq['stop']} after {modes_eq['driven [m]']:.1f} m"))
    return findings_table(out)


__all__ = ["CLAIMS", "EXPERIMENTS", "FAMILIES", "STRATEGIES", "SCHEDULES", "SEED_TIMES_7_2",
           "SEGMENT_LENGTHS", "Comparison", "comparison", "corridor_clearance", "families",
           "family", "family_summary", "findings", "local_path", "mode_times", "moved", "obstacle_count",
           "peaks_at_transitions", "find_peaks", "place", "prefetch", "proportionality", "refused_returns",
           "robustness_study", "run",
           "segment_length_study", "strategy_params", "timing_table", "turn_after"]
