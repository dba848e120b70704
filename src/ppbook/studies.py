"""Simulation studies of pure pursuit behind notebooks 05 and 07 (seed sections 5.2–5.11).

Each function runs :func:`ppbook.simulate` on small deterministic scenarios and returns a
table (pandas DataFrame) or a result object with ``.table`` and ``.plot(ax=None)``, so no
logic lives in notebook cells. Predictions come from :mod:`ppbook.analysis` and sit next to
the measurements they predict.

>>> row = offset_response(0.2, "textbook").table.loc["undershoot [%]"]
>>> bool(abs(row["simulation"] - row["linear, sampled"]) < 0.05)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import analysis as an
from .errors import require
from .geometry import polyline_length

def fast_mode() -> bool:
    """True when the environment variable ``PPBOOK_FAST`` is ``"1"`` or ``"true"`` (any case).

    CI sets it to shrink the notebooks' sweeps (fewer lookaheads, fewer trials); it never
    changes a code path. Anything else, ``"0"``, ``"false"`` or unset included, is False.

    >>> isinstance(fast_mode(), bool)
    True
    """
    import os

    return os.environ.get("PPBOOK_FAST", "").strip().lower() in ("1", "true")


L_PATH_WAYPOINTS = ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0))
"""The L-shaped test path: 2 m along x, a 90° left turn, 2 m along y [m]."""

BURGER_SPEED = 0.22
"""The seed's ``velocidad_normal``: the Burger's top speed [m/s]."""


def straight_path(length=5.0, points_per_m=60.0) -> np.ndarray:
    """Local waypoints (M, 2) [m] of a straight line from the origin along +x.

    Parameters
    ----------
    length : float
        Line length [m].
    points_per_m : float
        Local waypoints per metre [1/m] (seed ``escala_npoints``).
    """
    require(np.isfinite(length) and length > 0, f"length must be positive [m], got {length!r}")
    n = max(2, int(math.ceil(length * points_per_m)) + 1)
    return np.column_stack([np.linspace(0.0, length, n), np.zeros(n)])


def l_path(points_per_m=60.0) -> np.ndarray:
    """Local waypoints (M, 2) [m] of the L-shaped path, linearly interpolated (seed ``escala_npoints``).

    Parameters
    ----------
    points_per_m : float
        Local waypoints per metre [1/m] (seed ``escala_npoints``).
    """
    from .interpolation import interpolate

    return np.asarray(interpolate(np.array(L_PATH_WAYPOINTS), points_per_m=points_per_m,
                                  method="linear"), dtype=float)


def _simulate(path, **params):
    from .sim import simulate

    return simulate(path, **params)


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


@dataclass(frozen=True, eq=False)
class ResponseComparison:
    """Linear predictions against the nonlinear simulation on a straight line.

    ``linear``: continuous python-control model; ``sampled``: the same loop sampled every
    ``dt`` (the simulator's zero-order hold); ``measured``: the simulated run's lateral error.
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
        """The three responses overlaid (:func:`ppbook.plots.analysis.plot_error_responses`)."""
        from .plots.analysis import plot_error_responses

        return plot_error_responses([self.linear, self.sampled, self.measured], ax=ax)


def offset_response(lookahead=0.2, law="textbook", *, speed=BURGER_SPEED, offset=0.02,
                    target="continuous", dt=0.05, duration=None, **params) -> ResponseComparison:
    """Start ``offset`` [m] beside a straight line, parallel to it, and compare with the model.

    Seed section 5.2 (the law) and 5.4 (20 Hz). The path is long enough for 10 time constants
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
    **params
        Further :func:`ppbook.simulate` parameters.
    """
    model = an.pure_pursuit_linear_model(speed, lookahead, law)
    if duration is None:
        duration = 10.0 / float(np.min(np.abs(model.poles.real)))
    length = speed * duration + 3.0 * lookahead
    run = _simulate(straight_path(length), start_pose=(0.0, offset, 0.0), lookahead=lookahead,
                    law=law, target=target, speed_normal=speed, dt=dt, **params)
    return ResponseComparison(
        model=model, linear=model.response(offset, duration),
        sampled=an.discretise(model, dt).response(offset, duration),
        measured=_measured_response(run, offset, speed, length - 3.0 * lookahead), run=run)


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
        Waypoint supply (seed 5.3, seed 5.8, Coulter's lookahead point).
    offset : float
        Initial offset of the straight-line response [m].
    """
    import pandas as pd

    path = l_path()
    rows = []
    for law in an.LAWS:
        for lookahead in lookaheads:
            c = offset_response(lookahead, law, speed=speed, offset=offset, target=target)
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
        Waypoint supply (seed 5.3, seed 5.8, Coulter's lookahead point).
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path (:func:`l_path`).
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
        Local waypoints [m]; default the L-shaped test path (:func:`l_path`).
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


def supply_table(lookaheads=(0.2, 0.5, 1.0), *, law="seed", path=None):
    """The seed's 5.8: the "erroneous" sequential supply against its 5.3 supply and the
    continuous lookahead point, over L: RMS / max error [mm], time, distinct targets, and the
    mean distance robot -> target (the lookahead actually used) [m].

    Parameters
    ----------
    lookaheads : sequence of float
        Lookahead distances L [m].
    law : {"textbook", "seed"}
        The control law.
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path (:func:`l_path`).
    """
    import pandas as pd

    path = l_path() if path is None else path
    rows = []
    for lookahead in lookaheads:
        for target in ("sequential", "seed", "continuous"):
            run = _simulate(path, lookahead=lookahead, law=law, target=target)
            log, m = run.log, run.metrics
            live = ~log["stop"].to_numpy()
            reach = np.hypot(log["target_x"] - log["x"], log["target_y"] - log["y"]).to_numpy()[live]
            rows.append({"L [m]": lookahead, "target supply": target,
                         "reached goal": m["reached_goal"], "time to goal [s]": m["time_to_goal"],
                         "RMS [mm]": 1000 * m["rms_cross_track"],
                         "max [mm]": 1000 * m["max_cross_track"],
                         "distinct targets": int(log["target_index"][live].nunique()),
                         "mean target distance [m]": float(reach.mean())})
    return pd.DataFrame(rows)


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
        Local waypoints [m]; default the L-shaped test path (:func:`l_path`).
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


def saturation_table(lookaheads=(0.1, 0.14, 0.155, 0.2, 0.35, 0.7, 1.0), *, speed=BURGER_SPEED,
                     start_offset=0.05, target="continuous", path=None):
    """The seed's 5.6: share of ticks whose w was clipped at 2.84 rad/s, both laws, against
    the bound L ≥ 2g/w_max that guarantees no saturation (g = v textbook, 1 seed law).

    The robot starts ``start_offset`` [m] beside the L path's first leg. The bound assumes
    the target is at most L away, which fails when the robot is farther than L from the path
    (the table's last column shows the farthest target).

    Parameters
    ----------
    lookaheads : sequence of float
        Lookahead distances L [m].
    speed : float
        ``speed_normal`` [m/s].
    start_offset : float
        Start beside the first leg [m].
    target : {"seed", "sequential", "continuous"}
        Waypoint supply (seed 5.3, seed 5.8, Coulter's lookahead point).
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path (:func:`l_path`).
    """
    import pandas as pd

    from .robot import RobotParams

    w_max = RobotParams().max_yaw_rate
    path = l_path() if path is None else path
    rows = []
    for law in an.LAWS:
        bound = an.minimum_lookahead_for_saturation(speed, w_max, law)
        for lookahead in lookaheads:
            run = _simulate(path, start_pose=(0.0, start_offset, 0.0), lookahead=lookahead,
                            law=law, target=target, speed_normal=speed)
            log, m = run.log, run.metrics
            reach = np.hypot(log["target_x"] - log["x"], log["target_y"] - log["y"])[~log["stop"]]
            rows.append({"law": law, "L [m]": lookahead, "bound 2g/w_max [m]": bound,
                         "never saturates (predicted)": lookahead >= bound,
                         "saturated [%]": 100 * m["saturated_fraction"],
                         "RMS [mm]": 1000 * m["rms_cross_track"],
                         "farthest target / L": float(reach.max()) / lookahead})
    return pd.DataFrame(rows)


def delay_table(lookahead=0.14, delays=(0.0, 0.05, 0.1, 0.15, 0.2, 0.3), *, speed=BURGER_SPEED,
                target="seed", path=None, dt=0.05):
    """Command delay: the margins python-control predicts against the chatter simulated.

    Predicted: continuous delay margin, the sampled loop's margin (whole ticks, includes the
    hold) and whether the sampled loop with that delay is stable. Measured on the L path:
    ω sign reversals, saturated share, RMS. Seed section 5.6 (the Burger's limits).

    Parameters
    ----------
    lookahead : float
        Lookahead distance L [m].
    delays : sequence of float
        Command delays [s].
    speed : float
        ``speed_normal`` [m/s].
    target : {"seed", "sequential", "continuous"}
        Waypoint supply (seed 5.3, seed 5.8, Coulter's lookahead point).
    path : array_like (N, 2), optional
        Local waypoints [m]; default the L-shaped test path (:func:`l_path`).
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
                         "saturated [%]": 100 * m["saturated_fraction"],
                         "RMS [mm]": 1000 * m["rms_cross_track"],
                         "reached goal": m["reached_goal"]})
    return pd.DataFrame(rows)


def lag_table(lookahead=0.2, fractions=(0.25, 0.5, 0.9, 0.95, 1.05, 1.2), *, speed=BURGER_SPEED,
              law="textbook", target="continuous", offset=0.02, dt=0.05):
    """First-order actuator lag τ = fraction·L/v: the predicted stability boundary against the
    simulated straight-line response.

    Predicted: continuous (τ < L/v, Routh–Hurwitz) and sampled (the loop sampled every ``dt``,
    whose hold lowers the boundary a little). Measured over 60·L of travel: the envelope growth
    max|e| (last third) / max|e| (middle third) and the late max|e| / e0; the run counts as
    stable when both are below 1 (saturation turns a divergence into a limit cycle, whose
    growth is about 1 but whose amplitude exceeds the initial offset).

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
        Waypoint supply (seed 5.3, seed 5.8, Coulter's lookahead point).
    offset : float
        Initial lateral offset from the line [m].
    dt : float
        Control period [s] (the seed's 20 Hz: 0.05).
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


# ------------------------------------------------------------------ section 5.11: PP vs PID

PID_TUNABLES = ("kp", "ka", "kb", "pid_max_speed", "pid_max_yaw_rate", "pid_linear_tolerance")
PP_TUNABLES = ("lookahead", "waypoint_tolerance", "speed_normal", "goal_tolerance")
#: top speeds: time to goal scales as 1/v for any controller, so they count only through the error
SPEED_PARAMETERS = ("speed_normal", "pid_max_speed")

PP_TEXTBOOK = "pure pursuit, textbook law"
PP_SEED = "pure pursuit, seed's node"
PID = "go-to-goal PID (diff_drive)"


@dataclass(frozen=True, eq=False)
class ControllerComparison:
    """Pure pursuit (textbook law and the seed's configuration) against diff_drive's go-to-goal.

    ``runs``: label -> Run; ``table``: one row per controller (see :func:`compare_controllers`);
    ``reference``: the local path pure pursuit follows; ``given``: label -> the path each
    controller was given (pure pursuit: the local path; the PID: the polyline through its goals),
    which its "own path" errors are measured against.
    """

    runs: dict
    table: object
    reference: np.ndarray
    waypoints: np.ndarray
    given: dict = field(default_factory=dict, repr=False)

    def plot(self, ax=None):
        """All trajectories on one map (:func:`ppbook.plots.analysis.plot_controller_comparison`)."""
        from .plots.analysis import plot_controller_comparison

        return plot_controller_comparison(self, ax=ax)

    def plot_signals(self, axes=None):
        """v and w against time (:func:`ppbook.plots.analysis.plot_controller_signals`)."""
        from .plots.analysis import plot_controller_signals

        return plot_controller_signals(self, axes=axes)


def _errors(xy, path):
    from .metrics import cross_track

    err = cross_track(xy, path)
    return 1000 * float(np.sqrt(np.mean(err**2))), 1000 * float(err.max())


def _behaviour(run, given, reference, waypoints, speed_cap):
    """Time, error (against the path the controller was given and against the local path),
    effort and the behaviour near the interior waypoints of one run."""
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
        "reached goal": m["reached_goal"], "time to goal [s]": m["time_to_goal"],
        "RMS [mm]": rms_own, "max [mm]": max_own, "RMS vs local path [mm]": rms_local,
        "control effort ∫w²dt [rad²/s]": m["control_effort"],
        "w sign reversals": m["w_sign_reversals"],
        "stopped [s]": dt * int(np.count_nonzero(live & (np.abs(va) < 0.01))),
        "below half speed [s]": dt * int(np.count_nonzero(live & (np.abs(va) < 0.5 * speed_cap))),
        "min speed near corners [m/s]": near_speed,
    }


def _linear(waypoints):
    from .interpolation import interpolate

    return np.asarray(interpolate(np.asarray(waypoints, float), points_per_m=60.0, method="linear"))


def compare_controllers(waypoints=L_PATH_WAYPOINTS, *, lookahead=0.2, kp=3.0, ka=8.0, kb=-1.5,
                        local=None, gridmap=None):
    """The seed's section 5.11 on one path: pure pursuit against the "pseudo PID".

    Pure pursuit follows the local path (``local``, default: ``waypoints`` interpolated
    linearly at 60 points/m); the go-to-goal PID gets the global ``waypoints`` as pose goals,
    as diff_drive takes goals. Each controller is scored against the path it was given
    ("RMS [mm]", "max [mm]": the local path for pure pursuit, the straight polyline through
    its goals for the PID), and all against the local path ("RMS vs local path [mm]").

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m].
    lookahead : float
        Pure pursuit's L [m].
    kp, ka, kb : float
        The go-to-goal gains (diff_drive's defaults).
    local : array_like (M, 2), optional
        The local path pure pursuit follows [m].
    gridmap : GridMap, optional
        The map the runs are drawn over (and checked against).

    Returns
    -------
    ControllerComparison
        Table columns: parameters (seed), time to goal [s], RMS / max [mm] (own path), RMS vs
        local path [mm], control effort, w sign reversals, stopped [s], below half speed [s],
        min speed near corners [m/s].
    """
    import pandas as pd

    waypoints = np.asarray(waypoints, dtype=float)
    polyline = _linear(waypoints)
    reference = polyline if local is None else np.asarray(local, dtype=float)
    runs = {
        PP_TEXTBOOK: _simulate(reference, lookahead=lookahead, law="textbook", target="continuous",
                               gridmap=gridmap),
        PP_SEED: _simulate(reference, lookahead=lookahead, law="seed", target="seed", gridmap=gridmap),
        PID: _simulate(waypoints, controller="pid", kp=kp, ka=ka, kb=kb, gridmap=gridmap),
    }
    from .config import Params

    p = Params.build()
    caps = {PP_TEXTBOOK: p.pure_pursuit.speed_normal, PP_SEED: p.pure_pursuit.speed_normal,
            PID: p.go_to_goal.pid_max_speed}
    nominal = {PP_TEXTBOOK: "1 (L)", PP_SEED: "1 (L)", PID: "3 (kP, kA, kB)"}
    given = {PP_TEXTBOOK: reference, PP_SEED: reference, PID: polyline}
    rows = [{"controller": k, "parameters (seed)": nominal[k],
             **_behaviour(r, given[k], reference, waypoints, caps[k])} for k, r in runs.items()]
    return ControllerComparison(runs=runs, table=pd.DataFrame(rows).set_index("controller"),
                                reference=reference, waypoints=waypoints, given=given)


def parameter_sensitivity(waypoints=L_PATH_WAYPOINTS, *, change=0.2, threshold=0.01, floor_mm=0.1,
                          local=None):
    """Which parameters change the result: each is scaled by 1 ± ``change``; it counts
    ("matters") when the RMS error against the controller's own path moves by more than
    ``threshold`` (relative) and ``floor_mm``, or (except for a top speed) the time to goal
    moves by more than ``threshold``.

    A top speed (``speed_normal``, ``pid_max_speed``) changes the time to goal of every
    controller as 1/v, so it counts only when it changes the error (the drawn path); it is only
    scaled down, since the Burger cannot exceed 0.22 m/s (a faster command is clipped, and the
    textbook law's ω = v·κ would then use a speed the robot does not drive). Three
    controllers: pure pursuit with the textbook law and a continuous target, pure pursuit in
    the seed's configuration (law and target "seed"), and the go-to-goal PID.

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m] (the PID's goals).
    change : float
        Relative change applied down and up.
    threshold : float
        Relative change of time or RMS above which a parameter counts.
    floor_mm : float
        Smallest RMS change that counts [mm] (a 1 % change of a 2 mm error is not a change of
        the drawn path).
    local : array_like (M, 2), optional
        The local path pure pursuit follows (default: ``waypoints`` linearly interpolated).

    Returns
    -------
    pandas.DataFrame
        One row per (controller, parameter): default, max change of time [%], max change of
        RMS [%], speed parameter, matters.
    """
    import pandas as pd

    from .config import Params

    waypoints = np.asarray(waypoints, dtype=float)
    polyline = _linear(waypoints)
    reference = polyline if local is None else np.asarray(local, dtype=float)
    base = Params.build().flat()
    cases = [(PP_TEXTBOOK, reference, {"law": "textbook", "target": "continuous"}, PP_TUNABLES),
             (PP_SEED, reference, {"law": "seed", "target": "seed"}, PP_TUNABLES),
             (PID, waypoints, {"controller": "pid"}, PID_TUNABLES)]
    rows = []
    for label, path, fixed, names in cases:
        own = polyline if label == PID else reference

        def score(**extra):
            run = _simulate(path, **fixed, **extra)
            live = ~run.log["stop"].to_numpy()
            return run.metrics, _errors(run.log[["x", "y"]].to_numpy()[live], own)[0]

        ref_m, ref_rms = score()
        for name in names:
            dt_rel = drms_rel = drms_mm = 0.0
            speed = name in SPEED_PARAMETERS
            for factor in (1 - change,) if speed else (1 - change, 1 + change):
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


def compare_on_both_paths(lookahead=0.2):
    """Notebook 07's two comparisons: the L path, and the seed's example query planned on the
    default map (Lazy Theta* on the seed costmap, the seed interpolator for pure pursuit).

    Parameters
    ----------
    lookahead : float
        Pure pursuit's L [m].

    Returns
    -------
    (dict, dict)
        Path name -> :class:`ControllerComparison`, and path name -> :func:`parameter_sensitivity`.
    """
    from .costmap import seed_costmap
    from .interpolation import interpolate
    from .maps import load_map
    from .planning import plan

    world = load_map("default")
    planned = plan(seed_costmap(world), (0.0, 0.0), (1.0, 3.0))
    local = interpolate(planned.waypoints)
    comparisons = {"L path": compare_controllers(L_PATH_WAYPOINTS, lookahead=lookahead),
                   "map path": compare_controllers(planned.waypoints, lookahead=lookahead, local=local,
                                                   gridmap=world)}
    sensitivities = {"L path": parameter_sensitivity(L_PATH_WAYPOINTS),
                     "map path": parameter_sensitivity(planned.waypoints, local=local)}
    return comparisons, sensitivities


def _counted(sensitivity):
    s = sensitivity
    return {c: list(s[(s.controller == c) & s.matters].parameter) for c in s.controller.unique()}


def findings_07(comparisons, sensitivities):
    """The seed's four conclusions of section 5.11 as :class:`~ppbook.findings.Finding` rows,
    decided on every path compared.

    Parameters
    ----------
    comparisons : dict
        Path name -> :class:`ControllerComparison`.
    sensitivities : dict
        Path name -> :func:`parameter_sensitivity` table (same keys).

    Returns
    -------
    list of Finding
    """
    from .config import Params
    from .findings import Finding, verdict

    p = Params.build()
    f = []
    times, ratios = [], []
    for name, c in comparisons.items():
        t = c.table
        r = t.loc[PID, "time to goal [s]"] / t.loc[[PP_TEXTBOOK, PP_SEED], "time to goal [s]"].max()
        ratios.append(r)
        times.append(f"{name}: PID {t.loc[PID, 'time to goal [s]']:.1f} s, PP "
                     f"{t.loc[PP_TEXTBOOK, 'time to goal [s]']:.1f} / {t.loc[PP_SEED, 'time to goal [s]']:.1f} s "
                     f"(x{r:.2f})")
    f.append(Finding("5.11", "Pure pursuit reaches the goal in less time than the PID.",
                     "; ".join(times), verdict(min(ratios) > 1.1, min(ratios) > 1.0)))
    counts, one_three = [], []
    for name, s in sensitivities.items():
        k = _counted(s)
        one_three.append(len(k.get(PP_TEXTBOOK, [])) == 1 and len(k.get(PP_SEED, [])) == 1
                         and len(k.get(PID, [])) == 3)
        counts.append(f"{name}: " + ", ".join(f"{c.split(',')[0] if c == PID else c.split(', ')[1]} "
                                              f"{len(v)} ({', '.join(v) or '-'})" for c, v in k.items()))
    textbook_one = all(_counted(s).get(PP_TEXTBOOK, []) == ["lookahead"] for s in sensitivities.values())
    seed_more = all(len(_counted(s).get(PP_SEED, [])) > 1 for s in sensitivities.values())
    f.append(Finding("5.11", "Pure pursuit has one parameter (L); the PID has three (kP, kA, kB).",
                     "parameters that move the error (or, except a top speed, the time) by >1 % under "
                     "±20 % (top speeds only lowered, and counted only through the error): "
                     + "; ".join(counts), verdict(all(one_three), textbook_one or not seed_more)))
    def _tolerance(controller, name):
        rows = [s[(s.controller == controller) & (s.parameter == name)].iloc[0] for s in sensitivities.values()]
        change = max(max(r["max change of RMS [%]"], r["max change of time [%]"]) for r in rows)
        return all(bool(r.matters) for r in rows), any(bool(r.matters) for r in rows), change

    tol_pp, _, change_pp = _tolerance(PP_SEED, "waypoint_tolerance")
    _, tol_pid, change_pid = _tolerance(PID, "pid_linear_tolerance")
    f.append(Finding("5.11", "The tolerances can be changed in both controllers, and change the run.",
                     f"±20 % moves the seed node's run by up to {change_pp:.1f} % (waypoint_tolerance) and "
                     f"the PID's by up to {change_pid:.1f} % (pid_linear_tolerance)",
                     verdict(tol_pp and tol_pid, tol_pp or tol_pid)))
    parts, holds = [], []
    for name, c in comparisons.items():
        t = c.table
        length = polyline_length(c.reference)
        cap = length / p.go_to_goal.pid_max_speed - length / p.pure_pursuit.speed_normal
        gap = t.loc[PID, "time to goal [s]"] - t.loc[PP_TEXTBOOK, "time to goal [s]"]
        slow = t.loc[PID, "below half speed [s]"]
        holds.append(0 < slow < gap)
        parts.append(f"{name}: gap {gap:.1f} s, of which the PID's lower top speed explains "
                     f"{cap:.1f} s; it spends {slow:.1f} s below half speed")
    f.append(Finding("5.11", "Pure pursuit does not seek zero error at each waypoint; that is why "
                     "the PID takes longer.", "; ".join(parts), verdict(False, any(holds))))
    err = []
    larger = []
    for name, c in comparisons.items():
        t = c.table
        ratio = t.loc[PID, "RMS [mm]"] / t.loc[PP_TEXTBOOK, "RMS [mm]"]
        larger.append(ratio)
        err.append(f"{name}: PID {t.loc[PID, 'RMS [mm]']:.0f} mm vs PP {t.loc[PP_TEXTBOOK, 'RMS [mm]']:.0f} mm "
                   f"(x{ratio:.1f}), each against the path it was given")
    f.append(Finding("ppbook", "The PID's tracking error is ten times pure pursuit's.", "; ".join(err),
                     verdict(min(larger) >= 10, min(larger) > 1)))
    return f


def seed_claims_5_11(comparison: ControllerComparison, sensitivity):
    """The seed's conclusions of section 5.11 on one path, as a table (section, claim, measured,
    verdict); see :func:`findings_07`.

    Parameters
    ----------
    comparison : ControllerComparison
    sensitivity : pandas.DataFrame
        :func:`parameter_sensitivity` on the same path.
    """
    from .findings import findings_table

    return findings_table(findings_07({"this path": comparison}, {"this path": sensitivity}))
