"""Notebook 05 (``05_pure_pursuit_derivation.ipynb``): the law, its linear model, and the seed's
claims of sections 5.2-5.8.

The declared claims come first (:data:`CLAIMS`, decided by rules fixed before any measurement),
then the studies the notebook runs, then :func:`findings`. No study reads the fast mode: the data
behind every verdict is the same in fast and in full mode.

>>> [c.key for c in CLAIMS][:3]
['curvature', 'p_controller', 'settles_shorter']
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import analysis as an
from ..errors import require
from ..robot import RobotParams
from . import Claim, at_least, at_most, findings_table, is_true, l_path, straight_path
from ..sweeps import cached_study

#: the Burger's top speed, ppbook's ``speed_normal`` [m/s] (the seed gives no number)
BURGER_SPEED = RobotParams.max_speed
#: the lagged robot of every "which is better" comparison: first-order actuator lag [s]
LAG_TAU = 0.1
#: a run oscillates when its ω changes sign more often than this per metre driven [1/m]
MAX_REVERSALS_PER_M = 2.0
#: the lookaheads of the law x supply comparison [m]
LAW_SUPPLY_LOOKAHEADS = (0.14, 0.2, 0.35)
#: the lookaheads of the supply studies (section 5.8) [m]
SUPPLY_LOOKAHEADS = (0.2, 0.35, 0.5, 1.0)
#: the start offset of the sequential design's straight-line test (section 5.8) [m]
SEQUENTIAL_OFFSET = 0.1

_P = "L path (2 m, 90° left, 2 m), start on the path, 0.22 m/s"

CLAIMS = (
    Claim("curvature", "The curvature of the arc to the target point is 1/r = (2/L²)·Δx "
          "(Δx: the target's lateral offset).", is_true(), source="seed", section="5.2",
          quote="1/r = (2/L^2) Δx", scenarios="targets at 13 bearings from -150° to 150°, L = 0.2 m",
          measure="the arc leaves tangent to the heading and ends on the target (within 1e-9 m)"),
    Claim("p_controller", "Pure pursuit resembles a P controller with gain Kp = 2/L² on the "
          "target's lateral offset.", at_most(1e-9, unit="rad/s"), source="seed", section="5.2",
          quote="se asemeja a un controlador tipo P ... la ganancia (Kp) es 2/L^2",
          scenarios="L path, start 0.1 m beside it, L = 0.2 m, the seed's supply",
          measure="max |Δω| between the seed's law and a lateral P controller with Kp = 2/L²"),
    Claim("settles_shorter", "The seed's law (ω = 2y/L², no v) is overdamped at 0.22 m/s, yet it "
          "settles after an offset in a shorter distance than the textbook law, at every L.",
          is_true(), scenarios="straight line, 2 cm offset, L = 0.14-1.0 m",
          measure="settling distance (2 %) of both laws, simulated"),
    Claim("sampled_model", "The linear model sampled at 20 Hz predicts the simulated undershoot.",
          at_most(0.05, unit="percentage points"), scenarios="straight line, 2 cm offset, "
          "textbook law, L = 0.2 m", measure="|undershoot simulated - predicted|"),
    Claim("law_depends_on_supply", "Which law tracks better depends on the waypoint supply: the "
          "seed's law with the seed's supply, the textbook law with the continuous lookahead point.",
          at_least(1.0, partly=0.75), scenarios=f"{_P}; L = 0.14, 0.2, 0.35 m; the nominal robot and one with a "
          f"{LAG_TAU:g} s actuator lag",
          measure=f"share of the 12 (supply, L, robot) cases whose better law is the stated one; better: "
                  f"lower RMS among runs that finish and reverse ω at most {MAX_REVERSALS_PER_M:g} "
                  f"times per metre and never loop (else a failure)"),
    Claim("shorter_lookahead_explains", "The seed's supply tracks better because holding each "
          "target shortens the effective lookahead (an explanation this notebook gave earlier).",
          at_most(1.25, partly=1.5, unit="x"), scenarios=f"{_P}; the seed's law; L = 0.2-1.0 m",
          measure="worst RMS ratio: continuous point at L = the seed supply's mean target "
                  "distance / the seed's supply at L"),
    Claim("on_path_at_switch", "With the seed's supply the robot is back on the path whenever it "
          "takes a new target.", at_most(0.34, partly=0.5, unit="x"),
          scenarios=f"{_P}; the seed's law; L = 0.2-1.0 m",
          measure="worst ratio: mean cross-track error at the target switches / the run's RMS"),
    Claim("sequential_more_faithful", "The sequential design (5.8) tracks the whole path more "
          "faithfully: true pure pursuit has the larger RMS error.", at_least(1.0, partly=0.5),
          source="seed", section="5.8",
          quote="el pure pursuit verdadero ... causando mayor error cuadrático medio",
          scenarios=f"{_P}; the seed's law; L = 0.2-1.0 m",
          measure="share of L at which the 5.3 supply's RMS exceeds the sequential design's"),
    Claim("sequential_no_effect", "With the sequential design, varying L (considerably) had no "
          "visible effect on the tracking; only in the curves did a large L show.",
          at_most(1.2, partly=2.0, unit="x"), source="seed", section="5.8",
          quote="Al variarlo, y considerablemente, no notamos sus efectos ... Solo pudimos observar "
                "el efecto de una L grande en las curvas",
          scenarios=f"a straight line (no curve), start {SEQUENTIAL_OFFSET:g} m beside it, the seed's "
                    "law, sequential supply, L = 0.2 and 1.0 m (the L path, corner included, in the detail)",
          measure="distance driven until the error stays within 10 % of the offset, at L = 1.0 m / "
                  "at L = 0.2 m, on the straight line"),
    Claim("saturation_small_L", "Saturation of the yaw rate limits small L.", is_true(),
          source="seed", section="5.6",
          quote="encontramos una limitación para L pequeñas",
          scenarios="L path, start 0.05 m beside it, continuous point, L = 0.1-1.0 m",
          measure="the seed's law (its node) saturates at the smallest L and never at L >= 0.7 m"),
    Claim("saturation_bound", "L >= 2g/ω_max (g = v textbook, 1 m/s seed law) guarantees no "
          "saturation while the target is within L.", is_true(),
          scenarios="L path, start 0.05 m beside it, continuous point, L = 0.1-1.0 m",
          measure="no saturated tick in any run above the bound whose target stayed within L"),
    Claim("delay_textbook", "A command delay below the textbook law's sampled margin leaves its "
          "run unchanged (RMS and ω reversals within 5 %).", at_most(0.05, partly=0.5, unit="%"),
          scenarios="L path, L = 0.14 m, the seed's supply, delay 0 and 0.2 s",
          measure="the larger rise with the delay, of the RMS and of the ω reversals (a run that "
                  "does not finish: infinite)"),
    Claim("delay_seed_chatters", "With 0.1 s of command delay at L = 0.14 m the seed's law chatters.",
          at_least(5.0, partly=2.0, unit="x"),
          scenarios="L path, L = 0.14 m, the seed's supply, delay 0 and 0.1 s",
          measure="ω sign reversals with the delay / without (the latter counted as at least 1)"),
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
    raise KeyError(f"notebook 05 declares no claim {key!r}; it has {[c.key for c in CLAIMS]}")


# ------------------------------------------------------------------------------ helpers


def _simulate(path, **params):
    from ..sim import simulate

    return simulate(path, **params)


def _good(m) -> bool:
    """A run counts when it finishes, does not oscillate (``MAX_REVERSALS_PER_M``) and does not
    circle (no full loop: the seed's figure 5.10)."""
    return (bool(m["reached_goal"]) and float(m["w_reversals_per_m"]) <= MAX_REVERSALS_PER_M
            and int(m["loops"]) == 0)


def _target_distance(log):
    live = ~log["stop"].to_numpy()
    d = np.hypot(log["target_x"] - log["x"], log["target_y"] - log["y"]).to_numpy()
    return d[live], live


def _measured_response(run, offset, speed, end_x):
    """The lateral error of a straight-line run as an ErrorResponse (cut before the path end)."""
    log = run.log
    keep = log["x"].to_numpy() < end_x
    return an.ErrorResponse(t=log["t"].to_numpy()[keep], e=log["y"].to_numpy()[keep],
                            psi=log["yaw"].to_numpy()[keep], w=log["w"].to_numpy()[keep],
                            v=speed, offset=offset, label="simulation (nonlinear)")


def _zeta_from_undershoot(u):
    """Damping ratio of the second-order loop whose overshoot is ``u`` (NaN when u = 0)."""
    if not u > 1e-6:
        return float("nan")
    lu = math.log(u)
    return -lu / math.sqrt(math.pi**2 + lu**2)


# ------------------------------------------------------------------------------ §5.2: the law


def curvature_check(lookahead=0.2, bearings_deg=tuple(range(-150, 151, 25))):
    """Figure 5.3 checked: for each bearing, the arc of κ = 2y/L² leaves tangent to the heading
    and ends on the target. Returns a DataFrame (bearing [deg], κ [1/m], end gap [m], tangent).

    Parameters
    ----------
    lookahead : float
        L [m].
    bearings_deg : sequence of float
        Target bearings from the heading [deg], |b| < 180.
    """
    import pandas as pd

    rows = []
    for b in bearings_deg:
        g = an.pursuit_geometry(math.radians(b), lookahead)
        arc = g.arc(400)
        start = arc[1] - arc[0]
        rows.append({"bearing [deg]": float(b), "curvature 2y/L² [1/m]": g.curvature,
                     "gap arc end - target [m]": float(np.hypot(*(arc[-1] - g.target))),
                     "leaves along the heading": bool(abs(start[1]) <= 1e-2 * abs(start[0]) + 1e-12)})
    return pd.DataFrame(rows)


def lateral_pid_identity(lookahead=0.2, *, target="seed", path=None):
    """Coulter's P-controller analogy made exact (seed section 5.2): ``lateral_pid`` with
    ``lateral_kp = 2/L²`` against pure pursuit with the seed's law, tick by tick.

    Returns a one-row DataFrame: max |Δw| [rad/s], max position gap [m], both RMS [mm].

    Parameters
    ----------
    lookahead : float
        Lookahead distance L [m].
    target : {"seed", "sequential", "continuous"}
        Waypoint supply (seed 5.3, seed 5.8, Coulter's lookahead point).
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path (:func:`~ppbook.lessons.l_path`).
    """
    import pandas as pd

    path = l_path() if path is None else path
    pp_run = _simulate(path, start_pose=(0.0, 0.1, 0.0), lookahead=lookahead, law="seed",
                       target=target)
    pid_run = _simulate(path, start_pose=(0.0, 0.1, 0.0), controller="lateral_pid",
                        lookahead=lookahead, lateral_kp=2.0 / lookahead**2, target=target)
    a, b = pp_run.log, pid_run.log
    n = min(len(a), len(b))
    return pd.DataFrame([{
        "L [m]": lookahead, "lateral_kp = (1 m/s)·2/L² [1/(m·s)]": 2.0 / lookahead**2,
        "ticks": n, "same length": len(a) == len(b),
        "max |Δw| [rad/s]": float(np.max(np.abs(a["w"].to_numpy()[:n] - b["w"].to_numpy()[:n]))),
        "max position gap [m]": float(np.max(np.hypot(a["x"].to_numpy()[:n] - b["x"].to_numpy()[:n],
                                                       a["y"].to_numpy()[:n] - b["y"].to_numpy()[:n]))),
        "RMS pure pursuit [mm]": 1000 * pp_run.metrics["rms_cross_track"],
        "RMS lateral P [mm]": 1000 * pid_run.metrics["rms_cross_track"],
    }])


# ------------------------------------------------------------------------------ the linear model


@dataclass(frozen=True, eq=False)
class ResponseComparison:
    """Linear predictions against the nonlinear simulation on a straight line.

    Attributes
    ----------
    model : LinearModel
    linear, sampled, measured : ErrorResponse
        The continuous model, the loop sampled every ``dt`` (zero-order hold), the simulation.
    run : Run
    """

    model: an.LinearModel
    linear: an.ErrorResponse
    sampled: an.ErrorResponse
    measured: an.ErrorResponse
    run: object = field(repr=False)

    @property
    def table(self):
        """Quantities (rows) for the linear, sampled and simulated responses (columns)."""
        import pandas as pd

        cols = {"linear, continuous": self.linear, "linear, sampled": self.sampled,
                "simulation": self.measured}
        rows = {}
        for name, r in cols.items():
            f = r.features()
            rows[name] = {
                "undershoot [%]": 100.0 * f["undershoot"],
                "zeta from undershoot": _zeta_from_undershoot(f["undershoot"]),
                "distance to the undershoot peak [m]": r.v * f["peak_time"],
                "damped frequency [rad/s]": f["damped_frequency"],
                "settling distance (2 %) [m]": f["settling_distance"],
            }
        table = pd.DataFrame(rows)
        table.loc["model zeta"] = [self.model.zeta, np.nan, np.nan]
        table.loc["model wn [rad/s]"] = [self.model.wn, np.nan, np.nan]
        return table

    def plot(self, ax=None):
        """The three responses overlaid (:func:`ppbook.plots.analysis.plot_error_responses`).

        Parameters
        ----------
        ax : matplotlib Axes, optional
        """
        from ..plots.analysis import plot_error_responses

        return plot_error_responses([self.linear, self.sampled, self.measured], ax=ax)


@cached_study
def offset_response(lookahead=0.2, law="textbook", *, speed=BURGER_SPEED, offset=0.02,
                    target="continuous", dt=0.05, duration=None, actuator_tau=0.0) -> ResponseComparison:
    """Start ``offset`` [m] beside a straight line, parallel to it, and compare with the model.

    Seed sections 5.2 (the law) and 5.4 (20 Hz). The path is long enough for 10 time constants
    of the slowest pole; the measured response is cut 3·L before its end.

    Parameters
    ----------
    lookahead : float
        L [m].
    law : {"textbook", "seed"}
    speed : float
        ``speed_normal`` [m/s].
    offset : float
        Initial lateral offset [m]; keep it small against L for the linearisation.
    target : str
        Waypoint supply; ``"continuous"`` is the one the linear model assumes.
    dt : float
        Control period [s].
    duration : float, optional
        Time compared [s]; default 10 time constants of the slowest pole.
    actuator_tau : float
        First-order actuator lag of the simulated robot [s].
    """
    model = an.pure_pursuit_linear_model(speed, lookahead, law)
    if duration is None:
        duration = 10.0 / float(np.min(np.abs(model.poles.real)))
    length = speed * duration + 3.0 * lookahead
    run = _simulate(straight_path(length), start_pose=(0.0, offset, 0.0), lookahead=lookahead,
                    law=law, target=target, speed_normal=speed, dt=dt, actuator_tau=actuator_tau)
    return ResponseComparison(
        model=model, linear=model.response(offset, duration),
        sampled=an.discretise(model, dt).response(offset, duration),
        measured=_measured_response(run, offset, speed, length - 3.0 * lookahead), run=run)


@cached_study
def law_table(lookaheads=(0.14, 0.2, 0.35, 0.7, 1.0), *, speed=BURGER_SPEED,
              target="continuous", offset=0.02):
    """Both laws over L: linear ζ, ωn, predicted vs simulated undershoot and settling, and the
    L-path tracking (RMS / max cross-track [mm], time to goal [s], saturated share).

    Seed sections 5.4 (the seed's law has no v) and 5.5 (the effect of L).

    Parameters
    ----------
    lookaheads : sequence of float
        Lookahead distances L [m].
    speed : float
        ``speed_normal`` [m/s].
    target : {"seed", "sequential", "continuous"}
        Waypoint supply of the L-path runs (seed 5.3, seed 5.8, Coulter's lookahead point).
    offset : float
        Initial offset of the straight-line response [m].
    """
    import pandas as pd

    path = l_path()
    rows = []
    for law in an.LAWS:
        for lookahead in lookaheads:
            c = offset_response(lookahead, law, speed=speed, offset=offset)
            pred, meas = c.sampled.features(), c.measured.features()
            m = _simulate(path, lookahead=lookahead, law=law, target=target,
                          speed_normal=speed).metrics
            rows.append({
                "law": law, "L [m]": lookahead, "zeta": c.model.zeta, "wn [rad/s]": c.model.wn,
                "heading gain k_psi [1/s]": c.model.gains[1],
                "undershoot predicted [%]": 100 * pred["undershoot"],
                "undershoot simulated [%]": 100 * meas["undershoot"],
                "settling predicted [m]": pred["settling_distance"],
                "settling simulated [m]": meas["settling_distance"],
                "L path RMS [mm]": 1000 * m["rms_cross_track"],
                "L path max [mm]": 1000 * m["max_cross_track"],
                "time to goal [s]": m["time_to_goal"],
                "saturated [%]": 100 * m["saturated_fraction"],
            })
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ laws x supplies


@cached_study
def law_supply_table(lookaheads=LAW_SUPPLY_LOOKAHEADS, *, taus=(0.0, LAG_TAU), speed=BURGER_SPEED):
    """Both laws x both supplies (the seed's 5.3, the continuous point) on the L path, same start,
    speed and path, on the nominal robot and on a lagged one.

    A run scores as a failure (``counts`` False) when it does not finish, reverses ω more
    than :data:`MAX_REVERSALS_PER_M` times per metre, or loops round a held target.

    Parameters
    ----------
    lookaheads : sequence of float
        L [m].
    taus : sequence of float
        Actuator lags of the robots compared [s] (0: the nominal robot).
    speed : float
        ``speed_normal`` [m/s].

    Returns
    -------
    pandas.DataFrame
        One row per (supply, L, lag, law): RMS / max [mm], time [s], ω reversals per metre [1/m],
        loops (full turns), finished, counts.
    """
    import pandas as pd

    path = l_path()
    rows = []
    for target in ("seed", "continuous"):
        for lookahead in lookaheads:
            for tau in taus:
                for law in an.LAWS:
                    m = _simulate(path, lookahead=lookahead, law=law, target=target,
                                  speed_normal=speed, actuator_tau=tau).metrics
                    rows.append({"supply": target, "L [m]": lookahead, "lag [s]": tau, "law": law,
                                 "RMS [mm]": 1000 * m["rms_cross_track"],
                                 "max [mm]": 1000 * m["max_cross_track"],
                                 "time [s]": m["time_to_goal"],
                                 "ω reversals [1/m]": m["w_reversals_per_m"], "loops": m["loops"],
                                 "finished": bool(m["reached_goal"]), "counts": _good(m)})
    return pd.DataFrame(rows)


def law_winners(table):
    """The better law per (supply, L, lag) of :func:`law_supply_table`: lower RMS among runs that
    count; "none" when neither counts.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`law_supply_table`.
    """
    def best(g):
        ok = g[g["counts"]]
        return "none" if ok.empty else str(ok.loc[ok["RMS [mm]"].idxmin(), "law"])

    return (table.groupby(["supply", "L [m]", "lag [s]"])[["law", "RMS [mm]", "counts"]]
            .apply(best).rename("better law").reset_index())


# ------------------------------------------------------------------------------ §5.3, §5.8: supplies


@cached_study
def supply_table(lookaheads=SUPPLY_LOOKAHEADS, *, law="seed", path=None):
    """The seed's 5.8: the "erroneous" sequential supply against its 5.3 supply and the continuous
    lookahead point, over L: RMS / max [mm], time [s], distinct targets, the mean robot -> target
    distance [m] and the mean cross-track error at the target switches [mm].

    Parameters
    ----------
    lookaheads : sequence of float
        Lookahead distances L [m].
    law : {"textbook", "seed"}
        The control law.
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path.
    """
    import pandas as pd

    from ..metrics import cross_track

    path = l_path() if path is None else np.asarray(path, float)
    rows = []
    for lookahead in lookaheads:
        for target in ("sequential", "seed", "continuous"):
            run = _simulate(path, lookahead=lookahead, law=law, target=target)
            log, m = run.log, run.metrics
            reach, live = _target_distance(log)
            index = log["target_index"].to_numpy()[live]
            switches = np.flatnonzero(np.diff(index) != 0) + 1
            err = cross_track(log[["x", "y"]].to_numpy()[live], path)
            rows.append({"L [m]": lookahead, "target supply": target,
                         "reached goal": m["reached_goal"], "time to goal [s]": m["time_to_goal"],
                         "RMS [mm]": 1000 * m["rms_cross_track"],
                         "max [mm]": 1000 * m["max_cross_track"],
                         "distinct targets": int(len(np.unique(index))),
                         "mean target distance [m]": float(reach.mean()),
                         "error at switches [mm]": (1000 * float(err[switches].mean())
                                                    if len(switches) else float("nan"))})
    return pd.DataFrame(rows)


@cached_study
def sequential_straight_table(lookaheads=(0.2, 1.0), *, offset=SEQUENTIAL_OFFSET, law="seed",
                              length=8.0):
    """The seed's 5.8 remark tested where it applies: the sequential design on a straight line
    (no curve), starting ``offset`` [m] beside it. Per L: the distance driven until the error
    stays within 10 % of the offset [m] (independent of the line's length), RMS / max [mm].

    Parameters
    ----------
    lookaheads : sequence of float
        Lookahead distances L [m].
    offset : float
        Initial lateral offset from the line [m].
    law : {"textbook", "seed"}
        The control law.
    length : float
        Length of the line [m].
    """
    import pandas as pd

    path = straight_path(length)
    rows = []
    for lookahead in lookaheads:
        run = _simulate(path, start_pose=(0.0, offset, 0.0), lookahead=lookahead, law=law,
                        target="sequential")
        m, x, e = run.metrics, run.log["x"].to_numpy(), np.abs(run.log["y"].to_numpy())
        out = np.flatnonzero(e >= 0.1 * abs(offset))
        settled = float(x[min(out[-1] + 1, len(x) - 1)]) if len(out) else 0.0
        rows.append({"L [m]": lookahead, "reached goal": m["reached_goal"],
                     "settling distance (10 %) [m]": settled,
                     "RMS [mm]": 1000 * m["rms_cross_track"], "max [mm]": 1000 * m["max_cross_track"]})
    return pd.DataFrame(rows)


def equal_distance_table(supply, *, law="seed", path=None):
    """The "shorter effective lookahead" explanation tested: the continuous point run at L equal
    to the seed supply's mean target distance, against the seed's supply at L.

    Parameters
    ----------
    supply : pandas.DataFrame
        :func:`supply_table` (its ``seed`` rows are used).
    law : {"textbook", "seed"}
        The control law (the one ``supply`` was run with).
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path.

    Returns
    -------
    pandas.DataFrame
        One row per L: the seed supply's mean target distance [m] and RMS [mm], the continuous
        point's RMS at that distance [mm], their ratio.
    """
    import pandas as pd

    path = l_path() if path is None else path
    rows = []
    for _, r in supply[supply["target supply"] == "seed"].iterrows():
        d = round(float(r["mean target distance [m]"]), 3)
        m = _simulate(path, lookahead=d, law=law, target="continuous").metrics
        rms = 1000 * m["rms_cross_track"]
        rows.append({"L [m]": r["L [m]"], "seed supply: mean target distance [m]": d,
                     "seed supply RMS [mm]": r["RMS [mm]"],
                     "continuous at that distance: RMS [mm]": rms,
                     "ratio continuous / seed supply": rms / r["RMS [mm]"]})
    return pd.DataFrame(rows)


@cached_study
def end_of_path_table(lookaheads=(0.2, 0.5, 1.0, 1.5), *, law="seed", target="seed", path=None):
    """The seed's 5.9: with large L the robot may stop short of the goal; the adaptive end
    lookahead (``adaptive_end_lookahead``) lets it finish. Reached / final distance [m] / time.

    Parameters
    ----------
    lookaheads : sequence of float
        Lookahead distances L [m].
    law : {"textbook", "seed"}
        ω = v·2y/L² (Coulter) or ω = 2y/L² (the seed's node).
    target : {"seed", "sequential", "continuous"}
        Waypoint supply (seed 5.3, seed 5.8, Coulter's lookahead point).
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path.
    """
    import pandas as pd

    path = l_path() if path is None else path
    rows = []
    for lookahead in lookaheads:
        for adaptive in (False, True):
            m = _simulate(path, lookahead=lookahead, law=law, target=target,
                          adaptive_end_lookahead=adaptive).metrics
            rows.append({"L [m]": lookahead, "adaptive end L": adaptive,
                         "reached goal": m["reached_goal"], "stop reason": m["stop_reason"],
                         "final distance to goal [m]": m["final_goal_distance"],
                         "time [s]": m["duration"]})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ §5.6: speed, saturation


@cached_study
def speed_table(speeds=(0.05, 0.1, 0.22), lookahead=0.2, *, target="continuous", path=None):
    """The seed's 5.6, the speed's influence: both laws at several speeds on the L path.

    The textbook law's closed loop depends on L only in space (ζ = 1/√2, ωn/v = √2/L), so its
    drawn path barely changes with speed; the seed law's damping 1/√(2v) does.

    Parameters
    ----------
    speeds : sequence of float
        ``speed_normal`` values [m/s].
    lookahead : float
        Lookahead distance L [m].
    target : {"seed", "sequential", "continuous"}
        Waypoint supply.
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path.
    """
    import pandas as pd

    path = l_path() if path is None else path
    rows = []
    for law in an.LAWS:
        for speed in speeds:
            model = an.pure_pursuit_linear_model(speed, lookahead, law)
            m = _simulate(path, lookahead=lookahead, law=law, target=target,
                          speed_normal=speed).metrics
            rows.append({"law": law, "speed [m/s]": speed, "zeta": model.zeta,
                         "wn / v [1/m]": model.wn / speed,
                         "L path RMS [mm]": 1000 * m["rms_cross_track"],
                         "L path max [mm]": 1000 * m["max_cross_track"],
                         "saturated [%]": 100 * m["saturated_fraction"]})
    return pd.DataFrame(rows)


@dataclass(frozen=True, eq=False)
class SaturationStudy:
    """The saturation table and the runs behind it (seed section 5.6).

    Attributes
    ----------
    table : pandas.DataFrame
        One row per (law, L): the bound, saturated share [%], RMS [mm], farthest target / L.
    runs : dict
        (law, L) -> Run.
    w_max : float
        The Burger's yaw-rate limit [rad/s].
    speed : float
        ``speed_normal`` [m/s].
    """

    table: object
    runs: dict = field(repr=False)
    w_max: float
    speed: float

    def plot(self, axes=None):
        """ω against distance at the smallest L with ±ω_max marked, and the saturated share
        over L with each law's bound marked (:func:`ppbook.plots.analysis.plot_saturation`).

        Parameters
        ----------
        axes : pair of matplotlib Axes, optional
        """
        from ..plots.analysis import plot_saturation

        return plot_saturation(self, axes=axes)


@cached_study
def saturation_study(lookaheads=(0.1, 0.14, 0.155, 0.2, 0.35, 0.7, 1.0), *, speed=BURGER_SPEED,
                     start_offset=0.05, target="continuous", path=None) -> SaturationStudy:
    """The seed's 5.6: share of ticks whose ω was clipped at 2.84 rad/s, both laws, against the
    bound L ≥ 2g/ω_max that guarantees no saturation (g = v textbook, 1 m/s seed law).

    The robot starts ``start_offset`` [m] beside the L path's first leg. The bound assumes the
    target is at most L away, which fails when the robot is farther than L from the path (the
    column ``farthest target / L``).

    Parameters
    ----------
    lookaheads : sequence of float
        Lookahead distances L [m].
    speed : float
        ``speed_normal`` [m/s].
    start_offset : float
        Start beside the first leg [m].
    target : {"seed", "sequential", "continuous"}
        Waypoint supply.
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path.
    """
    import pandas as pd

    from ..robot import RobotParams

    w_max = RobotParams().max_yaw_rate
    path = l_path() if path is None else path
    rows, runs = [], {}
    for law in an.LAWS:
        bound = an.minimum_lookahead_for_saturation(speed, w_max, law)
        for lookahead in lookaheads:
            run = _simulate(path, start_pose=(0.0, start_offset, 0.0), lookahead=lookahead,
                            law=law, target=target, speed_normal=speed)
            runs[(law, lookahead)] = run
            reach, _ = _target_distance(run.log)
            m = run.metrics
            rows.append({"law": law, "L [m]": lookahead, "bound 2g/w_max [m]": bound,
                         "never saturates (predicted)": lookahead >= bound,
                         "saturated [%]": 100 * m["saturated_fraction"],
                         "RMS [mm]": 1000 * m["rms_cross_track"],
                         "farthest target / L": float(reach.max()) / lookahead})
    return SaturationStudy(pd.DataFrame(rows), runs, w_max, speed)


# ------------------------------------------------------------------------------ delay and lag


@cached_study
def delay_table(lookahead=0.14, delays=(0.0, 0.05, 0.1, 0.15, 0.2, 0.3), *, speed=BURGER_SPEED,
                target="seed", path=None, dt=0.05):
    """Command delay: the margins python-control predicts against the chatter simulated.

    Predicted: continuous delay margin, the sampled loop's margin (whole ticks, includes the
    hold) and whether the sampled loop with that delay is stable. Measured on the L path:
    ω sign reversals (per run and per metre), saturated share, RMS. Seed section 5.6.

    Parameters
    ----------
    lookahead : float
        Lookahead distance L [m].
    delays : sequence of float
        Command delays [s].
    speed : float
        ``speed_normal`` [m/s].
    target : {"seed", "sequential", "continuous"}
        Waypoint supply.
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path.
    dt : float
        Control period [s] (the seed's 20 Hz: 0.05).
    """
    import pandas as pd

    path = l_path() if path is None else path
    rows = []
    for law in an.LAWS:
        model = an.pure_pursuit_linear_model(speed, lookahead, law)
        margin, sampled = an.delay_margin(model), an.sampled_delay_margin(model, dt)
        for delay in delays:
            m = _simulate(path, lookahead=lookahead, law=law, target=target, speed_normal=speed,
                          command_delay=delay, dt=dt).metrics
            rows.append({"law": law, "L [m]": lookahead, "delay [s]": delay,
                         "delay margin [s]": margin, "sampled margin [s]": sampled,
                         "stable (predicted)": an.discretise(model, dt, delay).stable,
                         "w sign reversals": m["w_sign_reversals"],
                         "ω reversals [1/m]": m["w_reversals_per_m"],
                         "saturated [%]": 100 * m["saturated_fraction"],
                         "RMS [mm]": 1000 * m["rms_cross_track"],
                         "reached goal": m["reached_goal"]})
    return pd.DataFrame(rows)


@cached_study
def lag_table(lookahead=0.2, fractions=(0.25, 0.5, 0.9, 0.95, 1.05, 1.2), *, speed=BURGER_SPEED,
              law="textbook", target="continuous", offset=0.02, dt=0.05):
    """First-order actuator lag τ = fraction·L/v: the predicted stability boundary against the
    simulated straight-line response.

    Measured over 60·L of travel: the envelope growth max|e| (last third) / max|e| (middle third)
    and the late max|e| / e0; the run counts as stable when both are below 1.

    Parameters
    ----------
    lookahead : float
        Lookahead distance L [m].
    fractions : sequence of float
        τ as fractions of the stability limit L/v.
    speed : float
        ``speed_normal`` [m/s].
    law : {"textbook", "seed"}
        The control law.
    target : {"seed", "sequential", "continuous"}
        Waypoint supply.
    offset : float
        Initial lateral offset from the line [m].
    dt : float
        Control period [s].
    """
    import pandas as pd

    base = an.pure_pursuit_linear_model(speed, lookahead, law)
    limit = an.lag_stability_limit(base)
    duration = 60.0 * lookahead / speed
    rows = []
    for fraction in fractions:
        tau = fraction * limit
        model = an.with_actuator_lag(base, tau)
        sampled = an.discretise(model, dt)
        c = offset_response(lookahead, law, speed=speed, offset=offset, target=target,
                            actuator_tau=tau, duration=duration, dt=dt)
        e = np.abs(c.measured.e)
        n = len(e)
        growth = float(e[2 * n // 3:].max() / e[n // 3:2 * n // 3].max())
        late = float(e[2 * n // 3:].max() / abs(offset))
        rows.append({"tau [s]": tau, "tau / (L/v)": fraction,
                     "stable (continuous)": model.stable, "stable (sampled)": sampled.stable,
                     "envelope growth (simulated)": growth, "late max|e| / e0 (simulated)": late,
                     "stable (simulated)": growth < 1.0 and late < 1.0,
                     "undershoot sampled [%]": (100 * sampled.response(offset, duration).undershoot
                                                if sampled.stable else np.nan),
                     "undershoot simulated [%]": 100 * c.measured.undershoot})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ findings


def findings(*, law=None, laws=None, supply=None, equal=None, saturation=None, delay=None,
             identity=None, comparison=None, curvature=None, straight=None):
    """Notebook 05's findings table, decided by :data:`CLAIMS` (each study computed when None).

    Parameters
    ----------
    law : pandas.DataFrame, optional
        :func:`law_table` (at least two L).
    laws : pandas.DataFrame, optional
        :func:`law_supply_table`.
    supply : pandas.DataFrame, optional
        :func:`supply_table` over :data:`SUPPLY_LOOKAHEADS`.
    equal : pandas.DataFrame, optional
        :func:`equal_distance_table` of ``supply``.
    saturation : SaturationStudy, optional
        :func:`saturation_study`.
    delay : pandas.DataFrame, optional
        :func:`delay_table` at L = 0.14 m with delays 0, 0.1 and 0.2 s.
    identity : pandas.DataFrame, optional
        :func:`lateral_pid_identity`.
    comparison : ResponseComparison, optional
        :func:`offset_response` of the textbook law at L = 0.2 m.
    curvature : pandas.DataFrame, optional
        :func:`curvature_check`.
    straight : pandas.DataFrame, optional
        :func:`sequential_straight_table` at L = 0.2 and 1.0 m.
    """
    law = law_table((0.14, 0.2, 0.35, 0.7, 1.0)) if law is None else law
    laws = law_supply_table() if laws is None else laws
    supply = supply_table() if supply is None else supply
    equal = equal_distance_table(supply) if equal is None else equal
    saturation = saturation_study() if saturation is None else saturation
    delay = delay_table(0.14, (0.0, 0.1, 0.2)) if delay is None else delay
    identity = lateral_pid_identity(0.2) if identity is None else identity
    comparison = offset_response(0.2, "textbook") if comparison is None else comparison
    curvature = curvature_check() if curvature is None else curvature
    straight = sequential_straight_table() if straight is None else straight
    require({0.0, 0.1, 0.2} <= set(delay["delay [s]"]), "findings needs the delays 0, 0.1 and 0.2 s")
    out = []

    gap = float(curvature["gap arc end - target [m]"].max())
    tangent = bool(curvature["leaves along the heading"].all())
    out.append(claim("curvature").test(gap <= 1e-9 and tangent,
                                       f"largest gap {gap:.1e} m; tangent at every bearing: {tangent}"))

    dw = float(identity["max |Δw| [rad/s]"].iat[0])
    out.append(claim("p_controller").test(dw, f"position gap {identity['max position gap [m]'].iat[0]:.1e} m",
                                          fmt="{:.1e}"))

    tb, sd = (law[law.law == k].set_index("L [m]") for k in ("textbook", "seed"))
    shorter = sd["settling simulated [m]"] < tb["settling simulated [m]"]
    over = bool((sd["zeta"] > 1).all() and (sd["undershoot simulated [%]"] < 1e-6).all())
    out.append(claim("settles_shorter").test(
        bool(shorter.all()) and over,
        f"overdamped, no undershoot: {over}; settling seed / textbook: " + ", ".join(
            f"L = {L:g} m {sd.loc[L, 'settling simulated [m]']:.2f} / {tb.loc[L, 'settling simulated [m]']:.2f} m"
            for L in sd.index)))

    row = comparison.table.loc["undershoot [%]"]
    out.append(claim("sampled_model").test(
        abs(row["simulation"] - row["linear, sampled"]),
        f"{row['simulation']:.3f} % simulated, {row['linear, sampled']:.3f} % predicted"))

    win = law_winners(laws)
    expected = win["supply"].map({"seed": "seed", "continuous": "textbook"})
    agree = win["better law"] == expected
    parts = []
    for supply_name, g in win.groupby("supply"):
        parts.append(f"{supply_name} supply: " + ", ".join(
            f"L {r['L [m]']:g}{' lag' if r['lag [s]'] else ''} {r['better law']}" for _, r in g.iterrows()))
    out.append(claim("law_depends_on_supply").test(float(agree.mean()),
                                                   f"{int(agree.sum())}/{len(agree)} cases as stated; "
                                                   + "; ".join(parts), fmt="{:.2f}"))

    ratio = equal["ratio continuous / seed supply"]
    out.append(claim("shorter_lookahead_explains").test(
        float(ratio.max()), ", ".join(
            f"L = {r['L [m]']:g} m: seed {r['seed supply RMS [mm]']:.1f} mm (mean distance "
            f"{r['seed supply: mean target distance [m]']:.2f} m), continuous at that distance "
            f"{r['continuous at that distance: RMS [mm]']:.1f} mm" for _, r in equal.iterrows()), fmt="{:.2f}"))

    seed_rows = supply[supply["target supply"] == "seed"]
    at_switch = seed_rows["error at switches [mm]"] / seed_rows["RMS [mm]"]
    out.append(claim("on_path_at_switch").test(
        float(at_switch.max()), ", ".join(
            f"L = {r['L [m]']:g} m: {r['error at switches [mm]']:.1f} mm at switches, RMS {r['RMS [mm]']:.1f} mm"
            for _, r in seed_rows.iterrows()), fmt="{:.2f}"))

    s = supply.pivot(index="L [m]", columns="target supply", values="RMS [mm]")
    worse = s["seed"] > s["sequential"]
    out.append(claim("sequential_more_faithful").test(
        float(worse.mean()), ", ".join(f"L = {L:g} m: sequential {r['sequential']:.1f} mm, 5.3 supply "
                                       f"{r['seed']:.1f} mm" for L, r in s.iterrows()), fmt="{:.2f}"))
    require(0.2 in s.index and 1.0 in s.index, "findings needs the supply table at L = 0.2 and 1.0 m")
    line = straight.set_index("L [m]")
    require(0.2 in line.index and 1.0 in line.index,
            "findings needs the straight-line sequential table at L = 0.2 and 1.0 m")
    settle = line["settling distance (10 %) [m]"]
    growth = float(settle.loc[1.0] / settle.loc[0.2])
    out.append(claim("sequential_no_effect").test(
        growth, f"straight line: settles in {settle.loc[0.2]:.2f} m -> {settle.loc[1.0]:.2f} m; "
                f"L path, corner included: {s.loc[0.2, 'sequential']:.1f} mm -> {s.loc[1.0, 'sequential']:.1f} mm "
                f"(x{s.loc[1.0, 'sequential'] / s.loc[0.2, 'sequential']:.1f})", fmt="{:.1f}"))

    t = saturation.table
    smallest, large = t["L [m]"].min(), t[t["L [m]"] >= 0.7]
    small_sat = {law_name: float(g.loc[g["L [m]"] == smallest, "saturated [%]"].iat[0])
                 for law_name, g in t.groupby("law")}
    big = large[large.law == "seed"]["saturated [%]"]
    ok = small_sat["seed"] > 0 and bool((big == 0).all())
    out.append(claim("saturation_small_L").test(
        ok, f"saturated at L = {smallest:g} m: " + ", ".join(f"{k} {v:.1f} %" for k, v in small_sat.items())
        + f"; seed's law at L >= 0.7 m: max {big.max():.1f} %"))
    covered = t[t["never saturates (predicted)"] & (t["farthest target / L"] <= 1 + 1e-6)]
    out.append(claim("saturation_bound").test(
        bool(len(covered)) and bool((covered["saturated [%]"] == 0).all()),
        f"{len(covered)} runs above the bound with the target within L, the most saturated "
        f"{covered['saturated [%]'].max() if len(covered) else float('nan'):.1f} %; bounds "
        + ", ".join(f"{k} {g['bound 2g/w_max [m]'].iat[0]:.3f} m" for k, g in t.groupby("law"))))

    d = {k: g.set_index("delay [s]") for k, g in delay.groupby("law")}
    t0, t2 = d["textbook"].loc[0.0], d["textbook"].loc[0.2]
    rise = t2["RMS [mm]"] / t0["RMS [mm]"] - 1
    more = t2["w sign reversals"] / max(t0["w sign reversals"], 1) - 1
    value = max(rise, more) if bool(t2["reached goal"]) else math.inf
    out.append(claim("delay_textbook").test(
        value, f"RMS {t0['RMS [mm]']:.1f} -> {t2['RMS [mm]']:.1f} mm ({100 * rise:+.0f} %), ω reversals "
               f"{t0['w sign reversals']} -> {t2['w sign reversals']} ({100 * more:+.0f} %); stable "
               f"(predicted): {bool(t2['stable (predicted)'])}; sampled margin "
               f"{t0['sampled margin [s]']:.2f} s"))
    s0, s1 = d["seed"].loc[0.0], d["seed"].loc[0.1]
    chatter = float(s1["w sign reversals"] / max(s0["w sign reversals"], 1))
    out.append(claim("delay_seed_chatters").test(
        chatter, f"ω reversals {s0['w sign reversals']} -> {s1['w sign reversals']} per run "
                 f"({s0['ω reversals [1/m]']:.2f} -> {s1['ω reversals [1/m]']:.2f} per m); sampled loop "
                 f"stable: {bool(s1['stable (predicted)'])}", fmt="{:.1f}"))
    return findings_table(out)
