"""Notebook 07 (``07_pp_vs_pid.ipynb``): pure pursuit against diff_drive's go-to-goal "pseudo PID"
(seed section 5.11).

The declared claims come first (:data:`CLAIMS`), then the studies, then :func:`findings`. No
study reads the fast mode. The go-to-goal controller needs a heading for every pose goal; the
seed does not say which it sent. ppbook's default (the next segment's heading, departure
``pid_goal_heading``) is compared here with two alternatives, through the ``goal_heading`` parameter of the go-to-goal controller.

>>> [c.key for c in CLAIMS][:2]
['faster', 'pp_one_parameter']
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..controllers import GoToGoalParams as _GAINS
from ..errors import ParameterError, require
from ..interpolation import InterpolationParams
from . import (Claim, L_PATH_WAYPOINTS, SEED_QUERY, at_least, at_most, findings_table, l_path)
from ..sweeps import cached_study

PID_TUNABLES = ("kp", "ka", "kb", "pid_max_speed", "pid_max_yaw_rate", "pid_linear_tolerance")
PP_TUNABLES = ("lookahead", "waypoint_tolerance", "speed_normal", "goal_tolerance")
#: top speeds: time to goal scales as 1/v for any controller, so they count only through the error
SPEED_PARAMETERS = ("speed_normal", "pid_max_speed")

PP_TEXTBOOK = "pure pursuit, textbook law"
PP_SEED = "pure pursuit, seed's node"
PID = "go-to-goal PID (diff_drive)"

#: the goal-heading rules compared: ppbook's default and two alternatives
HEADINGS = {
    "next": "along the next segment (ppbook's default)",
    "incoming": "from the previous waypoint towards the goal",
    "bisector": "the bisector of the incoming and the next segment",
}
#: the kB values of the gain sensitivity (diff_drive's default -1.5; stable for kB < 0) [1/s]
KB_VALUES = (-3.0, -1.5, -1.0, -0.5, -0.25)
#: the lagged robot of every comparison: first-order actuator lag [s]
LAG_TAU = 0.1
#: the tolerance test: each tolerance halved and doubled (a ±20 % change of diff_drive's 5 cm is
#: 1 cm, and its effect on the time sits within one 0.05 s tick of the 1 % threshold)
TOLERANCE_FACTORS = (0.5, 2.0)
TOLERANCES = {PP_SEED: ("waypoint_tolerance",), PID: ("pid_linear_tolerance",)}

_PATHS = "the L path and the seed's query planned on the default map"

CLAIMS = (
    Claim("faster", "Because pure pursuit keeps a constant linear speed, it needs much less time "
          "than the PID to reach the goal.", at_least(1.25, partly=1.05, unit="x"), source="seed",
          section="5.11", quote="el tiempo que necesita el robot para alcanzar el punto objetivo "
                                "sea mucho menor",
          scenarios=f"{_PATHS}; nominal and lagged robot; both at 0.22 m/s top speed",
          measure="smallest time ratio PID / pure pursuit (a run that does not finish: a failure)",
          departures=("speeds", "pid_goal_heading")),
    Claim("pp_one_parameter", "Pure pursuit has only the lookahead L as parameter.",
          at_most(1, partly=2), source="seed", section="5.11",
          quote="el Pure Pursuit tan solo tiene el parámetro “look-ahead” (L)", scenarios=_PATHS,
          measure="parameters of the seed's node whose ±20 % change moves its RMS error (> 1 % and "
                  "0.1 mm) or, except a top speed, its time (> 1 %), on either path"),
    Claim("pid_three_parameters", "The PID has three parameters (Kp, Ka, Kb).", at_least(3),
          source="seed", section="5.11", quote="el controlador PID tiene tres (Kp, Ka, Kb)",
          scenarios=_PATHS, measure="parameters of the PID that matter (same test), on either path"),
    Claim("tolerances", "The tolerances can be modified in both controllers to see how the robot's "
          "behaviour varies.", at_least(2, partly=1), source="seed", section="5.11",
          quote="podemos ... modificar las tolerancias ... el “diff_drive” también ofrece esta "
                "posibilidad", scenarios=_PATHS,
          measure="controllers whose tolerance (waypoint_tolerance, pid_linear_tolerance), halved "
                  "and doubled, changes the run (RMS > 1 % and 0.1 mm, or time > 1 %) on every path"),
    Claim("zero_error_reason", "Pure pursuit does not seek zero error at the target waypoint; this "
          "is a fundamental reason why the PID takes longer.", at_least(0.5, partly=0.25),
          source="seed", section="5.11",
          quote="no busca error 0 con respecto al waypoint objetivo, este es un motivo fundamental",
          scenarios=f"{_PATHS}; both at 0.22 m/s top speed",
          measure="smallest share of the PID's extra time that is time lost below its top speed "
                  "(T - distance/v_max: slowing onto, stopping and turning at its goals; the rest is "
                  "the length of its path)", departures=("pid_goal_heading",)),
    Claim("ten_times", "The PID's tracking error is ten times pure pursuit's (an earlier statement "
          "of this notebook), whatever goal heading and kB.", at_least(10.0, partly=1.0, unit="x"),
          scenarios="L path; three goal-heading rules x kB = -3 ... -0.25 1/s; nominal and lagged robot",
          measure="smallest RMS ratio PID / pure pursuit (textbook law), each against the path it "
                  "was given (a PID run that does not finish is left out and listed)",
          departures=("pid_goal_heading",)),
)


def claim(key: str) -> Claim:
    """The declared claim ``key`` of :data:`CLAIMS`.

    Parameters
    ----------
    key : str
    """
    for c in CLAIMS:
        if c.key == key:
            return c
    raise KeyError(f"notebook 07 declares no claim {key!r}; it has {[c.key for c in CLAIMS]}")


# ------------------------------------------------------------------------------ the comparison


def _simulate(path, **params):
    from ..sim import simulate

    return simulate(path, **params)


@dataclass(frozen=True, eq=False)
class ControllerComparison:
    """Pure pursuit (textbook law and the seed's configuration) against diff_drive's go-to-goal.

    Attributes
    ----------
    runs : dict
        Label -> Run.
    table : pandas.DataFrame
        One row per controller (see :func:`compare_controllers`).
    reference : ndarray (M, 2)
        The local path pure pursuit follows [m].
    waypoints : ndarray (N, 2)
        The global waypoints, the PID's goals [m].
    given : dict
        Label -> the path each controller was given, which its "own path" errors are measured
        against (pure pursuit: the local path; the PID: the polyline through its goals).
    """

    runs: dict
    table: object
    reference: np.ndarray
    waypoints: np.ndarray
    given: dict = field(default_factory=dict, repr=False)

    @property
    def summary(self):
        """The columns a student needs, with units (the whole table is :attr:`table`)."""
        cols = ["reached goal", "time to goal [s]", "RMS [mm]", "max [mm]", "ω reversals [1/m]",
                "stopped [s]", "min speed near corners [m/s]"]
        return self.table[cols]

    def plot(self, ax=None):
        """All trajectories on one map (:func:`ppbook.plots.analysis.plot_controller_comparison`).

        Parameters
        ----------
        ax : matplotlib Axes, optional
        """
        from ..plots.analysis import plot_controller_comparison

        return plot_controller_comparison(self, ax=ax)

    def plot_errors(self, axes=None):
        """The trajectories beside each controller's error against the distance driven
        (:func:`ppbook.plots.analysis.plot_controller_errors`).

        Parameters
        ----------
        axes : pair of matplotlib Axes, optional
        """
        from ..plots.analysis import plot_controller_errors

        return plot_controller_errors(self, axes=axes)

    def plot_signals(self, axes=None):
        """v and w against time (:func:`ppbook.plots.analysis.plot_controller_signals`).

        Parameters
        ----------
        axes : pair of matplotlib Axes, optional
        """
        from ..plots.analysis import plot_controller_signals

        return plot_controller_signals(self, axes=axes)


def _errors(xy, path):
    from ..metrics import cross_track

    err = cross_track(xy, path)
    return 1000 * float(np.sqrt(np.mean(err**2))), 1000 * float(err.max())


def _behaviour(run, given, reference, waypoints, speed_cap):
    """Time, error (against the path the controller was given and against the local path),
    effort, oscillation and the behaviour near the interior waypoints of one run."""
    log, m = run.log, run.metrics
    live = ~log["stop"].to_numpy()
    xy = log[["x", "y"]].to_numpy()
    va = log["v_actual"].to_numpy()
    dt = float(log["t"].iat[1] - log["t"].iat[0])
    rms_own, max_own = _errors(xy[live], given)
    rms_local, _ = _errors(xy[live], reference)
    inner = np.asarray(waypoints)[1:-1]
    if len(inner):
        near = np.min(np.hypot(xy[:, None, 0] - inner[None, :, 0],
                               xy[:, None, 1] - inner[None, :, 1]), axis=1) < 0.15
        near_speed = float(va[near & live].min()) if np.any(near & live) else float("nan")
    else:
        near_speed = float("nan")
    return {
        "reached goal": m["reached_goal"],
        "time to goal [s]": m["time_to_goal"] if m["reached_goal"] else math.inf,
        "RMS [mm]": rms_own, "max [mm]": max_own, "RMS vs local path [mm]": rms_local,
        "control effort ∫w²dt [rad²/s]": m["control_effort"],
        "w sign reversals": m["w_sign_reversals"], "ω reversals [1/m]": m["w_reversals_per_m"],
        "stopped [s]": dt * int(np.count_nonzero(live & (np.abs(va) < 0.01))),
        "below half speed [s]": dt * int(np.count_nonzero(live & (np.abs(va) < 0.5 * speed_cap))),
        "distance driven [m]": dt * float(np.sum(np.abs(va[live]))),
        "time lost below top speed [s]": (m["time_to_goal"] - dt * float(np.sum(np.abs(va[live])))
                                          / speed_cap if m["reached_goal"] else math.inf),
        "min speed near corners [m/s]": near_speed,
    }


def _linear(waypoints):
    from ..interpolation import interpolate

    return np.asarray(interpolate(np.asarray(waypoints, float), points_per_m=InterpolationParams.points_per_m,
                                  method="linear"))


def compare_controllers(waypoints=L_PATH_WAYPOINTS, *, lookahead=0.2, kp=_GAINS.kp, ka=_GAINS.ka, kb=_GAINS.kb,
                        local=None, gridmap=None, actuator_tau=0.0, pid_max_speed=None,
                        heading="next"):
    """The seed's section 5.11 on one path: pure pursuit against the "pseudo PID".

    Pure pursuit follows the local path (``local``, default: ``waypoints`` interpolated
    linearly at 60 points/m); the go-to-goal PID gets the global ``waypoints`` as pose goals,
    as diff_drive takes goals. Each controller is scored against the path it was given
    ("RMS [mm]", "max [mm]"), and all against the local path ("RMS vs local path [mm]").

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m].
    lookahead : float
        Pure pursuit's L [m].
    kp, ka, kb : float
        The go-to-goal gains [1/s] (diff_drive's defaults).
    local : array_like (M, 2), optional
        The local path pure pursuit follows [m].
    gridmap : GridMap, optional
        The map the runs are drawn over (and checked against).
    actuator_tau : float
        First-order actuator lag of the robot, the same for all three [s].
    pid_max_speed : float, optional
        The PID's top speed [m/s]; default diff_drive's 0.2 (pure pursuit's is 0.22).
    heading : {"next", "incoming", "bisector"}
        The PID's goal-heading rule (:data:`HEADINGS`).

    Returns
    -------
    ControllerComparison
    """
    import pandas as pd

    from ..config import Params

    waypoints = np.asarray(waypoints, dtype=float)
    polyline = _linear(waypoints)
    reference = polyline if local is None else np.asarray(local, dtype=float)
    p = Params.build()
    pid_speed = p.go_to_goal.pid_max_speed if pid_max_speed is None else float(pid_max_speed)
    common = {"gridmap": gridmap, "actuator_tau": actuator_tau}
    runs = {
        PP_TEXTBOOK: _simulate(reference, lookahead=lookahead, law="textbook",
                               target="continuous", **common),
        PP_SEED: _simulate(reference, lookahead=lookahead, law="seed", target="seed", **common),
        PID: _simulate(waypoints, controller="pid", kp=kp, ka=ka, kb=kb,
                       pid_max_speed=pid_speed, goal_heading=heading, **common),
    }
    caps = {PP_TEXTBOOK: p.pure_pursuit.speed_normal, PP_SEED: p.pure_pursuit.speed_normal,
            PID: pid_speed}
    nominal = {PP_TEXTBOOK: "1 (L)", PP_SEED: "1 (L)", PID: "3 (kP, kA, kB)"}
    given = {PP_TEXTBOOK: reference, PP_SEED: reference, PID: polyline}
    rows = [{"controller": k, "parameters (seed)": nominal[k], "top speed [m/s]": caps[k],
             **_behaviour(r, given[k], reference, waypoints, caps[k])} for k, r in runs.items()]
    return ControllerComparison(runs=runs, table=pd.DataFrame(rows).set_index("controller"),
                                reference=reference, waypoints=waypoints, given=given)


def parameter_sensitivity(waypoints=L_PATH_WAYPOINTS, *, change=0.2, threshold=0.01, floor_mm=0.1,
                          local=None, factors=None, names=None):
    """Which parameters change the result: each is scaled by 1 ± ``change``; it counts
    ("matters") when the RMS error against the controller's own path moves by more than
    ``threshold`` (relative) and ``floor_mm``, or (except for a top speed) the time to goal
    moves by more than ``threshold``. A top speed is only lowered (the Burger's limit is
    0.22 m/s) and counts only through the error (any controller's time scales as 1/v).

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m] (the PID's goals).
    change : float
        Relative change applied down and up.
    threshold : float
        Relative change of time or RMS above which a parameter counts.
    floor_mm : float
        Smallest RMS change that counts [mm].
    local : array_like (M, 2), optional
        The local path pure pursuit follows (default: ``waypoints`` linearly interpolated).
    factors : sequence of float, optional
        The scale factors applied instead of 1 ± ``change``.
    names : dict, optional
        Controller label -> the parameters tested (default: every tunable of the three).

    Returns
    -------
    pandas.DataFrame
        One row per (controller, parameter): default, max change of time [%], max change of
        RMS [%] and [mm], speed parameter, matters.
    """
    import pandas as pd

    from ..config import Params

    waypoints = np.asarray(waypoints, dtype=float)
    polyline = _linear(waypoints)
    reference = polyline if local is None else np.asarray(local, dtype=float)
    base = Params.build().flat()
    cases = [(PP_TEXTBOOK, reference, {"law": "textbook", "target": "continuous"}, PP_TUNABLES),
             (PP_SEED, reference, {"law": "seed", "target": "seed"}, PP_TUNABLES),
             (PID, waypoints, {"controller": "pid"}, PID_TUNABLES)]
    if names is not None:
        cases = [(label, path, fixed, tuple(names[label])) for label, path, fixed, _ in cases
                 if label in names]
    rows = []
    for label, path, fixed, tested in cases:
        own = polyline if label == PID else reference

        def score(**extra):
            run = _simulate(path, **fixed, **extra)
            live = ~run.log["stop"].to_numpy()
            return run.metrics, _errors(run.log[["x", "y"]].to_numpy()[live], own)[0]

        ref_m, ref_rms = score()
        for name in tested:
            dt_rel = drms_rel = drms_mm = 0.0
            speed = name in SPEED_PARAMETERS
            scale = tuple(factors) if factors is not None else (1 - change, 1 + change)
            for factor in tuple(f for f in scale if f < 1) if speed else scale:
                m, rms = score(**{name: base[name] * factor})
                dt_rel = max(dt_rel, abs(m["time_to_goal"] / ref_m["time_to_goal"] - 1)
                             if m["reached_goal"] else math.inf)
                drms_rel = max(drms_rel, abs(rms / ref_rms - 1))
                drms_mm = max(drms_mm, abs(rms - ref_rms))
            rows.append({"controller": label, "parameter": name, "default": base[name],
                         "max change of time [%]": 100 * dt_rel,
                         "max change of RMS [%]": 100 * drms_rel, "max change of RMS [mm]": drms_mm,
                         "speed parameter": speed,
                         "matters": (drms_rel > threshold and drms_mm > floor_mm)
                         or (not speed and dt_rel > threshold)})
    return pd.DataFrame(rows)


def counted(sensitivity):
    """Controller -> the parameters that matter in one :func:`parameter_sensitivity` table.

    Parameters
    ----------
    sensitivity : pandas.DataFrame
    """
    s = sensitivity
    return {c: list(s[(s.controller == c) & s.matters].parameter) for c in s.controller.unique()}


def counted_table(sensitivities):
    """The parameters that matter per path and controller, as a small table.

    Parameters
    ----------
    sensitivities : dict
        Path name -> :func:`parameter_sensitivity`.
    """
    import pandas as pd

    rows = []
    for path, s in sensitivities.items():
        for c, names in counted(s).items():
            rows.append({"path": path, "controller": c, "parameters that matter": len(names),
                         "which": ", ".join(names) or "-"})
    return pd.DataFrame(rows).set_index(["path", "controller"])


@dataclass(frozen=True, eq=False)
class Paths:
    """The two paths of notebook 07.

    Attributes
    ----------
    waypoints : dict
        Path name -> global waypoints (N, 2) [m] (the PID's goals).
    local : dict
        Path name -> the local path pure pursuit follows (M, 2) [m] (None: the polyline).
    gridmap : dict
        Path name -> GridMap or None.
    """

    waypoints: dict
    local: dict
    gridmap: dict


@cached_study
def paths() -> Paths:
    """The L path and the seed's query (figure 3.4) planned by Lazy Theta* on the default map with
    the seed's costmap, interpolated with the seed's interpolator for pure pursuit."""
    from ..costmap import seed_costmap
    from ..interpolation import interpolate
    from ..maps import load_map
    from ..planning import plan

    world = load_map("default")
    planned = plan(seed_costmap(world), *SEED_QUERY)
    return Paths(waypoints={"L path": np.asarray(L_PATH_WAYPOINTS, float), "map path": planned.waypoints},
                 local={"L path": None, "map path": np.asarray(interpolate(planned.waypoints))},
                 gridmap={"L path": None, "map path": world})


@cached_study
def compare_on_paths(where=None, *, lookahead=0.2, kb=_GAINS.kb, actuator_tau=0.0, pid_max_speed=None,
                     heading="next"):
    """:func:`compare_controllers` on each of notebook 07's paths.

    Parameters
    ----------
    where : Paths, optional
        Default :func:`paths`.
    lookahead : float
        Pure pursuit's L [m].
    kb : float
        The PID's kB [1/s].
    actuator_tau : float
        Actuator lag of the robot [s].
    pid_max_speed : float, optional
        The PID's top speed [m/s] (default diff_drive's 0.2).
    heading : {"next", "incoming", "bisector"}
        The PID's goal-heading rule.
    """
    where = paths() if where is None else where
    return {name: compare_controllers(w, lookahead=lookahead, local=where.local[name],
                                      gridmap=where.gridmap[name], kb=kb, actuator_tau=actuator_tau,
                                      pid_max_speed=pid_max_speed, heading=heading)
            for name, w in where.waypoints.items()}


@cached_study
def sensitivities_on_paths(where=None):
    """:func:`parameter_sensitivity` on each of notebook 07's paths.

    Parameters
    ----------
    where : Paths, optional
        Default :func:`paths`.
    """
    where = paths() if where is None else where
    return {name: parameter_sensitivity(w, local=where.local[name])
            for name, w in where.waypoints.items()}


@cached_study
def tolerances_on_paths(where=None, *, factors=TOLERANCE_FACTORS):
    """Each controller's tolerance halved and doubled (:data:`TOLERANCES`), on each of notebook
    07's paths (:func:`parameter_sensitivity` with ``factors``).

    Parameters
    ----------
    where : Paths, optional
        Default :func:`paths`.
    factors : sequence of float
        Scale factors of the tolerances.
    """
    where = paths() if where is None else where
    return {name: parameter_sensitivity(w, local=where.local[name], factors=factors, names=TOLERANCES)
            for name, w in where.waypoints.items()}


@cached_study
def heading_table(waypoints=L_PATH_WAYPOINTS, *, kbs=KB_VALUES, taus=(0.0, LAG_TAU), lookahead=0.2):
    """The PID's error against pure pursuit's for each goal-heading rule and kB, on the nominal
    and the lagged robot (same path, start and robot for both controllers).

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m].
    kbs : sequence of float
        kB values [1/s].
    taus : sequence of float
        Actuator lags [s].
    lookahead : float
        Pure pursuit's L [m] (textbook law, continuous point).

    Returns
    -------
    pandas.DataFrame
        One row per (heading, kB, lag): PID RMS / max [mm], pure pursuit RMS [mm], ratio, PID
        time [s], ω reversals per metre, finished.
    """
    import pandas as pd

    waypoints = np.asarray(waypoints, float)
    polyline = _linear(waypoints)
    pp_rms = {}
    for tau in taus:
        run = _simulate(polyline, lookahead=lookahead, law="textbook", target="continuous",
                        actuator_tau=tau)
        pp_rms[tau] = _errors(run.log[["x", "y"]].to_numpy()[~run.log["stop"].to_numpy()], polyline)[0]
    rows = []
    for rule in HEADINGS:
        for kb in kbs:
            for tau in taus:
                run = _simulate(waypoints, controller="pid", kb=kb, actuator_tau=tau,
                                goal_heading=rule)
                m, live = run.metrics, ~run.log["stop"].to_numpy()
                rms, mx = _errors(run.log[["x", "y"]].to_numpy()[live], polyline)
                ok = bool(m["reached_goal"])
                rows.append({"goal heading": rule, "kB [1/s]": kb, "lag [s]": tau,
                             "PID RMS [mm]": rms, "PID max [mm]": mx,
                             "pure pursuit RMS [mm]": pp_rms[tau],
                             "ratio PID / PP": rms / pp_rms[tau] if ok else math.nan,
                             "PID time [s]": m["time_to_goal"] if ok else math.inf,
                             "ω reversals [1/m]": m["w_reversals_per_m"], "finished": ok})
    return pd.DataFrame(rows)


def free_heading_run(waypoints=L_PATH_WAYPOINTS):
    """kB = 0, the law without a goal heading: the turn in place at a goal (ω = kB·θ) is then
    zero, so the run finishes only if the robot arrives within the angular tolerance.
    Returns a one-row DataFrame (finished, stop reason, time driven [s]).

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m].
    """
    import pandas as pd

    m = _simulate(np.asarray(waypoints, float), controller="pid", kb=0.0).metrics
    return pd.DataFrame([{"kB [1/s]": 0.0, "finished": bool(m["reached_goal"]),
                          "stop reason": m["stop_reason"], "time driven [s]": m["duration"]}])


# ------------------------------------------------------------------------------ findings


def _time_ratio(c):
    t = c.table
    pp_ = t.loc[[PP_TEXTBOOK, PP_SEED], "time to goal [s]"].max()
    return float(t.loc[PID, "time to goal [s]"] / pp_)


def findings(comparisons=None, equal=None, lagged=None, sensitivities=None, headings=None,
             tolerances=None):
    """Notebook 07's findings table, decided by :data:`CLAIMS` (each study computed when None).

    Parameters
    ----------
    comparisons : dict, optional
        Path name -> :class:`ControllerComparison` as the methods are (:func:`compare_on_paths`).
    equal : dict, optional
        The same at equal top speed (``pid_max_speed=0.22``).
    lagged : dict, optional
        The same at equal top speed on the lagged robot (``actuator_tau=LAG_TAU``).
    sensitivities : dict, optional
        Path name -> :func:`parameter_sensitivity`.
    headings : pandas.DataFrame, optional
        :func:`heading_table`.
    tolerances : dict, optional
        Path name -> the tolerance test (:func:`tolerances_on_paths`).
    """
    from ..config import Params

    where = None
    if (comparisons is None or equal is None or lagged is None or sensitivities is None
            or tolerances is None):
        where = paths()
    speed = Params.build().pure_pursuit.speed_normal
    comparisons = compare_on_paths(where) if comparisons is None else comparisons
    equal = compare_on_paths(where, pid_max_speed=speed) if equal is None else equal
    lagged = (compare_on_paths(where, pid_max_speed=speed, actuator_tau=LAG_TAU)
              if lagged is None else lagged)
    sensitivities = sensitivities_on_paths(where) if sensitivities is None else sensitivities
    headings = heading_table() if headings is None else headings
    tolerances = tolerances_on_paths(where) if tolerances is None else tolerances
    require(set(comparisons) == set(equal) == set(lagged) == set(sensitivities) == set(tolerances),
            "findings needs the same paths in every study")
    out = []

    fair = {f"{n}{' lagged' if lag else ''}": _time_ratio(c)
            for lag, group in ((False, equal), (True, lagged)) for n, c in group.items()}
    as_is = {n: _time_ratio(c) for n, c in comparisons.items()}
    out.append(claim("faster").test(
        min(fair.values()), "equal top speed: " + ", ".join(f"{k} x{v:.2f}" for k, v in fair.items())
        + "; as the methods are (PID 0.2 m/s): " + ", ".join(f"{k} x{v:.2f}" for k, v in as_is.items()),
        fmt="{:.2f}"))

    counts = {n: counted(s) for n, s in sensitivities.items()}
    node = max(len(k.get(PP_SEED, [])) for k in counts.values())
    out.append(claim("pp_one_parameter").test(node, "; ".join(
        f"{n}: seed's node {', '.join(k.get(PP_SEED, [])) or '-'}; textbook law "
        f"{', '.join(k.get(PP_TEXTBOOK, [])) or '-'}" for n, k in counts.items()), fmt="{:.0f}"))
    pid_n = min(len(k.get(PID, [])) for k in counts.values())
    out.append(claim("pid_three_parameters").test(pid_n, "; ".join(
        f"{n}: {', '.join(k.get(PID, [])) or '-'}" for n, k in counts.items()), fmt="{:.0f}"))

    def tolerance(controller, name):
        rows = [s[(s.controller == controller) & (s.parameter == name)].iloc[0] for s in tolerances.values()]
        change = max(max(r["max change of RMS [%]"], r["max change of time [%]"]) for r in rows)
        return all(bool(r.matters) for r in rows), change

    tol_pp, change_pp = tolerance(PP_SEED, "waypoint_tolerance")
    tol_pid, change_pid = tolerance(PID, "pid_linear_tolerance")
    out.append(claim("tolerances").test(
        int(tol_pp) + int(tol_pid), f"halving or doubling moves the seed node's run by up to "
        f"{change_pp:.1f} % (waypoint_tolerance), the PID's by up to {change_pid:.1f} % "
        f"(pid_linear_tolerance)",
        fmt="{:.0f}"))

    shares, parts = [], []
    for n, c in equal.items():
        t = c.table
        gap = t.loc[PID, "time to goal [s]"] - t.loc[PP_TEXTBOOK, "time to goal [s]"]
        lost = t.loc[PID, "time lost below top speed [s]"] - t.loc[PP_TEXTBOOK, "time lost below top speed [s]"]
        share = min(1.0, lost / gap) if gap > 0 else 0.0
        shares.append(share)
        parts.append(f"{n}: gap {gap:.1f} s at equal top speed, {lost:.1f} s of it lost below top "
                     f"speed, {gap - lost:+.1f} s from the length of its path")
    out.append(claim("zero_error_reason").test(min(shares), "; ".join(parts), fmt="{:.2f}"))

    done = headings[headings["finished"]]
    failed = headings[~headings["finished"]]
    ratio = done["ratio PID / PP"]
    detail = []
    default = done[(done["goal heading"] == "next") & (done["kB [1/s]"] == -1.5) & (done["lag [s]"] == 0)]
    if len(default):
        detail.append(f"ppbook's default (next segment, kB -1.5) x{default['ratio PID / PP'].iat[0]:.1f}")
    if len(done):
        lo, hi = done.loc[ratio.idxmin()], done.loc[ratio.idxmax()]
        detail.append(f"smallest x{lo['ratio PID / PP']:.1f} ({lo['goal heading']}, kB {lo['kB [1/s]']:g}"
                      f"{', lagged' if lo['lag [s]'] else ''}), largest x{hi['ratio PID / PP']:.1f} "
                      f"({hi['goal heading']}, kB {hi['kB [1/s]']:g})")
    if "map path" in comparisons:
        t = comparisons["map path"].table
        detail.append(f"map path (default) x{t.loc[PID, 'RMS [mm]'] / t.loc[PP_TEXTBOOK, 'RMS [mm]']:.1f}")
    detail.append(f"{len(failed)} PID runs did not finish")
    out.append(claim("ten_times").test(float(ratio.min()) if len(done) else math.nan,
                                       "; ".join(detail), fmt="{:.1f}"))
    return findings_table(out)
