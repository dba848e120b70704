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

L_PATH_WAYPOINTS = ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0))
"""The L-shaped test path: 2 m along x, a 90° left turn, 2 m along y [m]."""

BURGER_SPEED = 0.22
"""The seed's ``velocidad_normal``: the Burger's top speed [m/s]."""


def straight_path(length=5.0, points_per_m=60.0) -> np.ndarray:
    """Local waypoints (M, 2) [m] of a straight line from the origin along +x."""
    require(np.isfinite(length) and length > 0, f"length must be positive [m], got {length!r}")
    n = max(2, int(math.ceil(length * points_per_m)) + 1)
    return np.column_stack([np.linspace(0.0, length, n), np.zeros(n)])


def l_path(points_per_m=60.0) -> np.ndarray:
    """Local waypoints (M, 2) [m] of the L-shaped path, linearly interpolated (seed ``escala_npoints``)."""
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
        "L [m]": lookahead, "lateral_kp = 2/L² [1/(m·s)]": 2.0 / lookahead**2,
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
    mean distance robot -> target (the lookahead actually used) [m]."""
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
    lookahead (``adaptive_end_lookahead``) lets it finish. Reached / final distance [m] / time."""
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
    ω sign reversals, saturated share, RMS. Seed section 5.6 (the Burger's limits) and FACTS.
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


@dataclass(frozen=True, eq=False)
class ControllerComparison:
    """Pure pursuit (textbook law and the seed's configuration) against diff_drive's go-to-goal.

    ``runs``: label -> Run; ``table``: one row per controller (see :func:`compare_controllers`);
    ``reference``: the local path every cross-track error is measured against.
    """

    runs: dict
    table: object
    reference: np.ndarray
    waypoints: np.ndarray

    def plot(self, ax=None):
        """All trajectories on one map (:func:`ppbook.plots.analysis.plot_controller_comparison`)."""
        from .plots.analysis import plot_controller_comparison

        return plot_controller_comparison(self, ax=ax)

    def plot_signals(self, axes=None):
        """v and w against time (:func:`ppbook.plots.analysis.plot_controller_signals`)."""
        from .plots.analysis import plot_controller_signals

        return plot_controller_signals(self, axes=axes)


def _behaviour(run, reference, waypoints, speed_cap):
    """Time, error, effort and the behaviour near the interior waypoints of one run."""
    from .metrics import cross_track

    log, m = run.log, run.metrics
    live = ~log["stop"].to_numpy()
    xy = log[["x", "y"]].to_numpy()
    va = log["v_actual"].to_numpy()
    dt = float(log["t"].iat[1] - log["t"].iat[0])
    err = cross_track(xy[live], reference)
    inner = np.asarray(waypoints)[1:-1]
    if len(inner):
        near = np.min(np.hypot(xy[:, None, 0] - inner[None, :, 0],
                               xy[:, None, 1] - inner[None, :, 1]), axis=1) < 0.15
        near_speed = float(va[near & live].min()) if np.any(near & live) else float("nan")
    else:
        near_speed = float("nan")
    return {
        "reached goal": m["reached_goal"], "time to goal [s]": m["time_to_goal"],
        "RMS [mm]": 1000 * float(np.sqrt(np.mean(err**2))), "max [mm]": 1000 * float(err.max()),
        "control effort ∫w²dt [rad²/s]": m["control_effort"],
        "w sign reversals": m["w_sign_reversals"],
        "stopped [s]": dt * int(np.count_nonzero(live & (np.abs(va) < 0.01))),
        "below half speed [s]": dt * int(np.count_nonzero(live & (np.abs(va) < 0.5 * speed_cap))),
        "min speed near corners [m/s]": near_speed,
    }


def compare_controllers(waypoints=L_PATH_WAYPOINTS, *, lookahead=0.2, kp=3.0, ka=8.0, kb=-1.5,
                        local=None, gridmap=None):
    """The seed's section 5.11 on one path: pure pursuit against the "pseudo PID".

    Pure pursuit follows the local path (``local``, default: ``waypoints`` interpolated
    linearly at 60 points/m); the go-to-goal PID gets the global ``waypoints`` as pose goals,
    as diff_drive takes goals. Every error is measured against the same local path.

    Returns
    -------
    ControllerComparison
        Table columns: parameters (count), time to goal [s], RMS / max [mm], control effort,
        w sign reversals, stopped [s], below half speed [s], min speed near corners [m/s].
    """
    import pandas as pd

    from .interpolation import interpolate

    waypoints = np.asarray(waypoints, dtype=float)
    reference = (np.asarray(interpolate(waypoints, points_per_m=60.0, method="linear"))
                 if local is None else np.asarray(local, dtype=float))
    runs = {
        "pure pursuit, textbook law": _simulate(reference, lookahead=lookahead, law="textbook",
                                                target="continuous", gridmap=gridmap),
        "pure pursuit, seed's node": _simulate(reference, lookahead=lookahead, law="seed",
                                               target="seed", gridmap=gridmap),
        "go-to-goal PID (diff_drive)": _simulate(waypoints, controller="pid", kp=kp, ka=ka, kb=kb,
                                                 gridmap=gridmap),
    }
    from .config import Params

    p = Params.build()
    caps = {"pure pursuit, textbook law": p.pure_pursuit.speed_normal,
            "pure pursuit, seed's node": p.pure_pursuit.speed_normal,
            "go-to-goal PID (diff_drive)": p.go_to_goal.pid_max_speed}
    nominal = {"pure pursuit, textbook law": "1 (L)", "pure pursuit, seed's node": "1 (L)",
               "go-to-goal PID (diff_drive)": "3 (kP, kA, kB)"}
    rows = [{"controller": k, "parameters (seed)": nominal[k],
             **_behaviour(r, reference, waypoints, caps[k])} for k, r in runs.items()]
    return ControllerComparison(runs=runs, table=pd.DataFrame(rows).set_index("controller"),
                                reference=reference, waypoints=waypoints)


def parameter_sensitivity(waypoints=L_PATH_WAYPOINTS, *, change=0.2, threshold=0.01, local=None):
    """Which parameters change the result: each is scaled by 1 ± ``change`` and a parameter
    counts when time to goal or RMS moves by more than ``threshold`` (relative).

    Pure pursuit in the seed's configuration (law and target "seed") against the go-to-goal
    PID. Returns one row per (controller, parameter) with the largest relative changes.
    """
    import pandas as pd

    from .interpolation import interpolate

    waypoints = np.asarray(waypoints, dtype=float)
    reference = (np.asarray(interpolate(waypoints, points_per_m=60.0, method="linear"))
                 if local is None else np.asarray(local, dtype=float))
    from .config import Params

    base = Params.build().flat()
    cases = [("pure pursuit, seed's node", reference, {"law": "seed", "target": "seed"}, PP_TUNABLES),
             ("go-to-goal PID (diff_drive)", waypoints, {"controller": "pid"}, PID_TUNABLES)]
    rows = []
    for label, path, fixed, names in cases:
        kwargs = dict(fixed)
        controller = kwargs.pop("controller", "pure_pursuit")
        ref = _simulate(path, controller=controller, **kwargs).metrics
        for name in names:
            dt_rel = drms_rel = 0.0
            for factor in (1 - change, 1 + change):
                m = _simulate(path, controller=controller, **kwargs,
                              **{name: base[name] * factor}).metrics
                dt_rel = max(dt_rel, abs(m["time_to_goal"] / ref["time_to_goal"] - 1)
                             if m["reached_goal"] else math.inf)
                drms_rel = max(drms_rel, abs(m["rms_cross_track"] / ref["rms_cross_track"] - 1))
            rows.append({"controller": label, "parameter": name, "default": base[name],
                         "max change of time [%]": 100 * dt_rel,
                         "max change of RMS [%]": 100 * drms_rel,
                         "matters": max(dt_rel, drms_rel) > threshold})
    return pd.DataFrame(rows)


def seed_claims_5_11(comparison: ControllerComparison, sensitivity):
    """The seed's four conclusions of section 5.11, each against a measurement.

    Returns a DataFrame with columns "seed says (5.11)", "measured", "agrees?".
    """
    import pandas as pd

    t = comparison.table
    pp_row, seed_row = t.loc["pure pursuit, textbook law"], t.loc["pure pursuit, seed's node"]
    pid = t.loc["go-to-goal PID (diff_drive)"]
    ratio = pid["time to goal [s]"] / pp_row["time to goal [s]"]
    ratio_seed = pid["time to goal [s]"] / seed_row["time to goal [s]"]
    s = sensitivity
    counted = {c: list(s[(s.controller == c) & s.matters].parameter) for c in s.controller.unique()}
    pp_names, pid_names = counted.get("pure pursuit, seed's node", []), counted.get(
        "go-to-goal PID (diff_drive)", [])
    path_len = polyline_length(comparison.reference)
    from .config import Params

    p = Params.build()
    cap_time = path_len / p.go_to_goal.pid_max_speed - path_len / p.pure_pursuit.speed_normal
    gap = pid["time to goal [s]"] - pp_row["time to goal [s]"]
    slow = pid["below half speed [s]"]
    tol_pp = bool(s[(s.parameter == "waypoint_tolerance")].matters.any())
    tol_pid = bool(s[(s.parameter == "pid_linear_tolerance")].matters.any())
    rows = [
        {"seed says (5.11)": "Constant linear speed makes pure pursuit reach the goal in much "
                             "less time than the PID.",
         "measured": f"PID {pid['time to goal [s]']:.1f} s vs PP {pp_row['time to goal [s]']:.1f} s "
                     f"(textbook) / {seed_row['time to goal [s]']:.1f} s (seed's node): "
                     f"PID takes {ratio:.2f}x / {ratio_seed:.2f}x as long",
         "agrees?": "yes" if min(ratio, ratio_seed) > 1.1 else
                    ("only slightly" if min(ratio, ratio_seed) > 1.0 else "no")},
        {"seed says (5.11)": "Pure pursuit has one parameter (L); the PID has three (Kp, Ka, Kb).",
         "measured": f"parameters that change time or RMS by >1 % under ±20 %: PP {len(pp_names)} "
                     f"({', '.join(pp_names)}), PID {len(pid_names)} ({', '.join(pid_names)})",
         "agrees?": "yes" if len(pp_names) == 1 and len(pid_names) == 3 else
                    f"no: {len(pp_names)} against {len(pid_names)} (the seed's own 5.5 adds the "
                    "tolerance and the point density to L)"},
        {"seed says (5.11)": "The tolerances can be changed in both controllers.",
         "measured": f"waypoint_tolerance changes the PP run: {tol_pp}; pid_linear_tolerance "
                     f"changes the PID run: {tol_pid}",
         "agrees?": "yes" if tol_pp and tol_pid else "partly"},
        {"seed says (5.11)": "Pure pursuit does not seek zero error to the target waypoint; "
                             "this is a fundamental reason why the PID takes longer.",
         "measured": f"of the {gap:.1f} s gap, the PID's lower top speed ({p.go_to_goal.pid_max_speed:g} "
                     f"vs {p.pure_pursuit.speed_normal:g} m/s) explains {cap_time:.1f} s; it spends "
                     f"{slow:.1f} s below half speed (slowing onto and turning at each goal)",
         "agrees?": "partly" if 0 < slow < gap else ("yes" if slow >= gap else "no")},
    ]
    return pd.DataFrame(rows)
