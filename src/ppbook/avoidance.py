"""The seed's avoidance condition (section 4.2.8, figure 4.6), derived, drawn and tested.

The seed bounds the replanner's working range with one inequality: the free space beside the
obstacle at the detection distance, seen through the edge of the front window,

    e = d·tan(alpha) − b  >  bounding box (0.5 m)

(d: distance from the robot to the obstruction when it is detected, b: distance from that point
to the obstacle's edge, alpha: half the front window). This module

* draws the figure live (:func:`avoidance_geometry`, :class:`AvoidanceGeometry`);
* states a second prediction from what ppbook's mode 1 really computes
  (:func:`window_condition`: a beam of the window must pass the obstacle's corner by the
  clearance "bubble", the Follow-the-Gap rule of :func:`ppbook.replanner.open_beams`, and the
  mode-1 waypoint in the middle of that opening must end beside the obstacle);
* tests both against simulation (:func:`feasibility_study`): a Monte-Carlo sample of obstacle
  half-widths b and detection distances d, each simulated with ``pp.simulate(..., replan=True,
  detect_distance=d)`` on a straight path in an open plane, the outcome compared with each
  prediction (:class:`FeasibilityStudy`, ``.table``, ``.agreement``, ``.plot(ax)``);
* turns the study into notebook 03's findings (:func:`findings_03`).

>>> g = avoidance_geometry(1.3, 0.5, 45.0)
>>> round(g.e, 3), g.feasible, round(g.min_detect_distance, 3)
(0.8, True, 1.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .errors import require

#: the seed's bounding box around the Burger [m] (section 4.2.6): a 0.5 m x 0.5 m square
BOUNDING_BOX = 0.5
#: the seed's front-window half-width [deg] (``ang_ini`` 45°, ``ang_fin`` 315°)
SEED_ALPHA_DEG = 45.0
#: distance [m] from the start to the obstacle's front face in the study's scenario
FACE_X = 4.0
#: free path [m] behind the obstacle's back face before the goal
RUN_OUT = 4.0
#: the outcome classes of a simulated case, in plotting order
OUTCOMES = ("avoided", "stopped", "collided", "other")
#: replanner stop reasons that count as "stopped" (the robot halted before the obstacle)
_STOPPED = ("stopped_obstacle", "safety_stop", "no_opening", "no_return_point", "goal_blocked",
            "no_path")


# --------------------------------------------------------------------------- figure 4.6


def min_detect_distance(b, alpha, bbox=BOUNDING_BOX):
    """Smallest d [m] with d·tan(alpha) − b > bbox: d > (b + bbox) / tan(alpha) (seed 4.2.8).

    Parameters
    ----------
    b : float or array
        Obstruction point to the obstacle's edge [m].
    alpha : float or array
        Front-window half-width [rad].
    bbox : float
        Bounding box [m] (the seed's 0.5).

    >>> round(float(min_detect_distance(0.5, math.pi / 4)), 6)
    1.0
    """
    return (np.asarray(b, dtype=float) + bbox) / np.tan(np.asarray(alpha, dtype=float))


def mode1_opening(d, b, alpha, clearance=0.25):
    """The open bearings (low, high) [rad] of mode 1's front window, and the bearing of their
    middle, for a box whose front face is d [m] ahead and reaches b [m] across the path
    (vectorised; NaN where the window is closed).

    The corner is seen at the bearing atan(b/d) and the range sqrt(d² + b²);
    :func:`ppbook.replanner.open_beams` closes the beams within the angle ``clearance`` [m]
    subtends there (the Follow-the-Gap bubble), so the beams from atan(b/d) + asin(clearance/r)
    up to ``alpha`` are open, and mode 1 heads for their middle.

    Parameters
    ----------
    d, b : float or array
        [m], as :func:`ppbook.avoidance_margin`.
    alpha : float or array
        Front-window half-width [rad].
    clearance : float
        The replanner's clearance bubble [m].
    """
    d = np.asarray(d, dtype=float)
    b = np.asarray(b, dtype=float)
    r = np.hypot(d, b)
    low = np.arctan2(b, d) + np.arcsin(np.minimum(1.0, clearance / np.maximum(r, 1e-9)))
    high = np.broadcast_to(np.asarray(alpha, dtype=float), low.shape)
    closed = low >= high
    low, high = np.where(closed, np.nan, low), np.where(closed, np.nan, high)
    return low, high, 0.5 * (low + high)


def window_condition(d, b, alpha, clearance=0.25):
    """ppbook's prediction of a successful avoidance (vectorised), from what mode 1 computes:

    1. the front window has an opening: atan(b/d) + asin(clearance / sqrt(d² + b²)) < alpha
       (:func:`mode1_opening`), and
    2. the mode-1 waypoint, d along the middle of that opening, ends beside the obstacle, not in
       front of it: d·sin(theta_mid) > b (otherwise mode 2's lateral scan toward the obstacle sees
       only its face and finds no opening).

    The seed's e = d·tan(alpha) − b measures the space at the window's *edge*; the robot goes to
    the opening's *middle*, at lateral d·sin(theta_mid) < d·tan(alpha).

    Parameters
    ----------
    d, b : float or array
        [m], as :func:`ppbook.avoidance_margin`.
    alpha : float or array
        Front-window half-width [rad].
    clearance : float
        The replanner's ``clearance`` [m] (half the seed's bounding box by default).

    >>> bool(window_condition(1.3, 0.5, math.pi / 4)), bool(window_condition(0.9, 0.8, math.pi / 4))
    (True, False)
    """
    _, _, mid = mode1_opening(d, b, alpha, clearance)
    with np.errstate(invalid="ignore"):
        return np.isfinite(mid) & (np.asarray(d, dtype=float) * np.sin(np.nan_to_num(mid))
                                   > np.asarray(b, dtype=float))


@dataclass(frozen=True)
class AvoidanceGeometry:
    """Figure 4.6 for one set of numbers.

    Attributes
    ----------
    d : float
        Detection distance [m].
    b : float
        Obstruction point to the obstacle's edge [m].
    alpha : float
        Front-window half-width [rad].
    bbox : float
        The robot's bounding box [m] (0.5 in the seed).
    clearance : float
        The replanner's clearance bubble [m] (ppbook's mode 1, :func:`mode1_opening`).
    """

    d: float
    b: float
    alpha: float
    bbox: float = BOUNDING_BOX
    clearance: float = 0.25

    @property
    def e(self) -> float:
        """Free space [m] between the obstacle's edge and the window edge at distance d."""
        from .world import avoidance_margin

        return float(avoidance_margin(self.d, self.b, self.alpha))

    @property
    def feasible(self) -> bool:
        """The seed's condition e > bbox."""
        return self.e > self.bbox

    @property
    def min_detect_distance(self) -> float:
        """The smallest d [m] for which the condition holds with this b, alpha and bbox."""
        return float(min_detect_distance(self.b, self.alpha, self.bbox))

    @property
    def opening(self) -> tuple:
        """Open bearings (low, high) [rad] of ppbook's mode-1 window (NaN when closed)."""
        low, high, _ = mode1_opening(self.d, self.b, self.alpha, self.clearance)
        return float(low), float(high)

    @property
    def waypoint(self) -> tuple:
        """Where ppbook's mode 1 sends the robot: d along the middle of the opening (x, y) [m]
        (NaN when the window is closed)."""
        _, _, mid = mode1_opening(self.d, self.b, self.alpha, self.clearance)
        return float(self.d * np.cos(mid)), float(self.d * np.sin(mid))

    @property
    def window_feasible(self) -> bool:
        """ppbook's prediction (:func:`window_condition`)."""
        return bool(window_condition(self.d, self.b, self.alpha, self.clearance))

    def plot(self, ax=None):
        """Draw figure 4.6 (see :func:`ppbook.plots.avoidance.plot_geometry`). Returns the Axes."""
        from .plots.avoidance import plot_geometry

        return plot_geometry(self, ax=ax)


def avoidance_geometry(d=1.3, b=0.5, alpha_deg=SEED_ALPHA_DEG, bbox=BOUNDING_BOX,
                       clearance=0.25) -> AvoidanceGeometry:
    """Figure 4.6's quantities (seed section 4.2.8) as an :class:`AvoidanceGeometry`.

    Parameters
    ----------
    d : float
        Detection distance [m], > 0.
    b : float
        Obstruction point to the obstacle's edge [m], >= 0.
    alpha_deg : float
        Front-window half-width [deg], strictly between 0 and 90.
    bbox : float
        Bounding box [m] (the seed's 0.5).
    clearance : float
        ppbook's clearance bubble [m] for the mode-1 opening and waypoint.
    """
    for name, value in (("d", d), ("b", b), ("bbox", bbox), ("clearance", clearance)):
        require(isinstance(value, (int, float)) and math.isfinite(value) and value >= 0,
                f"{name} must be a finite number >= 0 [m], got {value!r}")
    require(d > 0, f"d must be positive [m], got {d!r}")
    require(isinstance(alpha_deg, (int, float)) and 0 < alpha_deg < 90,
            f"alpha_deg must be strictly between 0 and 90 [deg], got {alpha_deg!r}")
    return AvoidanceGeometry(float(d), float(b), math.radians(alpha_deg), float(bbox), float(clearance))


def condition_table(d=(0.8, 1.0, 1.3, 1.6), b=0.5, alpha_deg=SEED_ALPHA_DEG, bbox=BOUNDING_BOX,
                    clearance=0.25):
    """Both predictions for a few detection distances ``d`` [m] (and ``b`` [m], scalars or arrays
    broadcast together), vectorised: e [m], the seed's verdict, ppbook's mode-1 opening [deg], the
    waypoint's lateral position [m] and ppbook's verdict. Returns a DataFrame.

    Parameters
    ----------
    d, b : float or sequence
        Detection distances and edge distances [m], broadcast together.
    alpha_deg : float
        Front-window half-width [deg].
    bbox : float
        Bounding box [m] of the seed's condition.
    clearance : float
        ppbook's clearance bubble [m].
    """
    import pandas as pd

    from .world import avoidance_margin

    d, b = np.broadcast_arrays(np.asarray(d, dtype=float), np.asarray(b, dtype=float))
    alpha = math.radians(alpha_deg)
    low, high, mid = mode1_opening(d, b, alpha, clearance)
    e = avoidance_margin(d, b, alpha)
    return pd.DataFrame({"d [m]": d, "b [m]": b, "e [m]": e, f"seed: e > {bbox:g} m": e > bbox,
                         "opening from [deg]": np.degrees(low), "opening to [deg]": np.degrees(high),
                         "waypoint y [m]": d * np.sin(mid),
                         "ppbook: window condition": window_condition(d, b, alpha, clearance)})


# --------------------------------------------------------------------------- one simulated case


def case_obstacle(b, *, offset=0.0, depth=None, face_x=FACE_X):
    """The study's obstacle: a box whose front face is ``face_x`` [m] ahead of the start, reaching
    ``b`` [m] across the path on its nearer side.

    The box is centred ``offset`` [m] to the left of the path (negative: right), so its half-width
    is ``b + |offset|``; ``depth`` [m] along the path defaults to its width (a cube, as the seed's
    Gazebo boxes).

    Parameters
    ----------
    b : float
        Distance [m] from the path to the box's nearer edge.
    offset : float
        Lateral shift [m] of the centre, positive to the left.
    depth : float, optional
        Depth [m] along the path; default the width.
    face_x : float
        Distance [m] from the start to the front face.
    """
    half = float(b) + abs(float(offset))
    depth = 2.0 * half if depth is None else float(depth)
    from .world import Box

    return Box((face_x + 0.5 * depth, float(offset)), (depth, 2.0 * half))


def case_path(obstacle, *, run_out=RUN_OUT, points_per_m=60.0):
    """A straight path [m] from the origin along +x to ``run_out`` past ``obstacle``'s back.

    Parameters
    ----------
    obstacle : Box
        The case's box (:func:`case_obstacle`).
    run_out : float
        Free path [m] behind the box.
    points_per_m : float
        Waypoint density (the seed's ``escala_npoints``).
    """
    from .studies import straight_path

    back = obstacle.center[0] + 0.5 * obstacle.size[0]
    return straight_path(back + run_out, points_per_m)


def simulate_case(b, d, *, offset=0.0, depth=None, alpha_deg=SEED_ALPHA_DEG, params=None):
    """Simulate one case of the study: ``pp.simulate(path, obstacles=[box], replan=True,
    detect_distance=d, front_window_deg=alpha_deg, **params)`` on an open plane. Returns the Run.

    Parameters
    ----------
    b : float
        Distance [m] from the path to the box's nearer edge (:func:`case_obstacle`).
    d : float
        Detection distance [m] (``detect_distance``).
    offset : float
        Lateral shift [m] of the box centre, positive to the left.
    depth : float, optional
        Box depth [m] along the path; default a cube.
    alpha_deg : float
        Front-window half-width [deg] (``front_window_deg``).
    params : dict, optional
        Further simulation parameters by name (unknown names are refused by ``simulate``).
    """
    from .sim import simulate

    ob = case_obstacle(b, offset=offset, depth=depth)
    return simulate(case_path(ob), obstacles=[ob], replan=True, detect_distance=float(d),
                    front_window_deg=float(alpha_deg), **dict(params or {}))


def outcome(run) -> str:
    """One of :data:`OUTCOMES`: ``"avoided"`` (goal reached after rejoining the path, no contact),
    ``"stopped"`` (a replanner or safety stop), ``"collided"``, ``"other"`` (time limit, left map,
    goal without an avoidance).

    Parameters
    ----------
    run : Run
        A simulated case.
    """
    m = run.metrics
    if m["collided"]:
        return "collided"
    if m["reached_goal"] and m["obstacles_avoided"] >= 1:
        return "avoided"
    if m["stop_reason"] in _STOPPED:
        return "stopped"
    return "other"


def _stop_detail(run) -> str:
    """The detail of the run's last stop event ('' when none)."""
    ev = run.events
    stops = ev[ev["event"] == "stop"] if len(ev) else ev
    return str(stops["detail"].iloc[-1]) if len(stops) else ""


def _reason(row) -> str:
    """Why the seed's condition and the simulation disagree on one case (empty when they agree)."""
    if row["predicted"] == row["avoided"]:
        return ""
    if row["avoided"]:
        if row["window_predicted"]:
            return ("conservative: the window's beams clear the corner by the 0.25 m bubble; "
                    "the Burger is 0.178 m wide, not the 0.5 m box")
        return "avoided although no opening was predicted"
    if row["stop_reason"] == "no_opening" and "lateral" in row["stop_detail"]:
        return ("the mode-1 waypoint (d along the opening's middle) ends in front of the "
                "obstacle, not beside it: mode 2's lateral scan sees only its face")
    if row["stop_reason"] == "no_opening":
        return "the clearance bubble closes the front window's last beams"
    if row["stop_reason"] == "no_return_point":
        return "mode-2 geometry: the lateral probes never met the path"
    if row["stop_reason"] == "safety_stop":
        return "the robot's real path passes closer than the window edge (collision monitor)"
    return f"ended with {row['stop_reason']}"


# --------------------------------------------------------------------------- the Monte-Carlo study


@dataclass(frozen=True, eq=False)
class FeasibilityStudy:
    """The seed's condition against simulation (:func:`feasibility_study`).

    Attributes
    ----------
    table : pandas.DataFrame
        One row per sampled case: ``b, d, offset`` [m], ``e`` [m], ``predicted`` (the seed's
        e > bbox), ``window_predicted`` (:func:`window_condition`), ``stop_reason``,
        ``stop_detail`` (the replanner's words), ``outcome``
        (:data:`OUTCOMES`), ``avoided``, ``collided``, ``min_clearance`` [m] (robot centre to the
        obstacle), ``max_deviation`` [m] (from the original path), ``time_to_goal`` [s],
        ``agrees``, ``reason`` (why they disagree).
    alpha : float
        Front-window half-width [rad].
    bbox : float
        Bounding box [m].
    clearance : float
        The replanner's clearance [m] used by :func:`window_condition`.
    params : dict
        The study's simulation parameters, depth and alpha_deg.
    """

    table: object
    alpha: float
    bbox: float
    clearance: float
    params: dict = field(default_factory=dict)

    @property
    def agreement(self) -> float:
        """Share of cases where the seed's condition predicts the simulated outcome (avoided or not)."""
        return float(self.table["agrees"].mean())

    @property
    def window_agreement(self) -> float:
        """Share of cases where :func:`window_condition` predicts the simulated outcome."""
        t = self.table
        return float((t["window_predicted"] == t["avoided"]).mean())

    @property
    def disagreements(self):
        """The cases where the seed's condition is wrong, with the reason."""
        return self.table[~self.table["agrees"]]

    def confusion(self):
        """Counts: rows the seed's prediction (feasible / not), columns the simulated outcome."""
        import pandas as pd

        t = self.table
        pred = np.where(t["predicted"], "e > bbox (feasible)", "e <= bbox (not feasible)")
        return pd.crosstab(pd.Series(pred, name="seed's condition"),
                           pd.Categorical(t["outcome"], categories=OUTCOMES, ordered=True),
                           dropna=False).rename_axis(columns="simulated")

    def reasons(self):
        """Disagreement reasons and how often each occurs (a Series)."""
        return self.disagreements["reason"].value_counts()

    def plot(self, ax=None):
        """The outcomes over the predicted regions (:func:`ppbook.plots.avoidance.plot_feasibility`)."""
        from .plots.avoidance import plot_feasibility

        return plot_feasibility(self, ax=ax)


def sample_cases(n, *, b_range=(0.05, 1.3), d_range=(0.5, 2.2), offset_range=(0.0, 0.0), seed=0):
    """``n`` Monte-Carlo cases (b, d, offset) [m], uniform in the ranges (numpy Generator ``seed``).

    A plain uniform sample; the same seed gives the same cases.

    Parameters
    ----------
    n : int
        Number of cases.
    b_range, d_range : (float, float)
        Ranges [m] of b and d, 0 < low <= high.
    offset_range : (float, float)
        Range [m] of the lateral offset's size; its side is random.
    seed : int
        Random seed.
    """
    require(isinstance(n, int) and n >= 1, f"n must be a whole number >= 1, got {n!r}")
    for name, (lo, hi) in (("b_range", b_range), ("d_range", d_range)):
        require(0 < lo <= hi, f"{name} must be (low, high) with 0 < low <= high [m], got {(lo, hi)!r}")
    rng = np.random.default_rng(seed)
    b = rng.uniform(*b_range, n)
    d = rng.uniform(*d_range, n)
    off = rng.uniform(*offset_range, n) * rng.choice([-1.0, 1.0], n)
    return b, d, off


def feasibility_study(n=None, *, b_range=(0.05, 1.3), d_range=(0.5, 2.2), offset_range=(0.0, 0.0),
                      alpha_deg=SEED_ALPHA_DEG, bbox=BOUNDING_BOX, depth=None, seed=0,
                      params=None) -> FeasibilityStudy:
    """Test the seed's avoidance condition by simulation (Monte-Carlo over b and d).

    Each case is :func:`simulate_case` (a box ``b`` across a straight path, its front face 4 m
    ahead, an open plane, ``detect_distance = d``, ``front_window_deg = alpha_deg``); the seed's
    prediction e = d·tan(alpha) − b > ``bbox`` and :func:`window_condition` are evaluated for all
    cases at once and compared with the outcome.

    Parameters
    ----------
    n : int, optional
        Number of cases; default 160, or 24 under ``PPBOOK_FAST=1``.
    b_range, d_range : (float, float)
        Uniform ranges of b [m] (the nearer edge's distance from the path) and d [m].
    offset_range : (float, float)
        Range of |lateral offset| [m] of the box centre (random side); (0, 0): centred boxes.
    alpha_deg : float
        Front-window half-width [deg] (the seed's 45).
    bbox : float
        Bounding box [m] of the seed's condition.
    depth : float, optional
        Box depth along the path [m]; default a cube.
    seed : int
        Random seed of the sample.
    params : dict, optional
        Further simulation parameters by name (e.g. ``clearance``, ``mode2_segment_length``).

    Returns
    -------
    FeasibilityStudy
    """
    import pandas as pd

    from .replanner import ReplannerParams
    from .studies import fast_mode

    if n is None:
        n = 24 if fast_mode() else 160
    b, d, off = sample_cases(n, b_range=b_range, d_range=d_range, offset_range=offset_range,
                             seed=seed)
    alpha = math.radians(alpha_deg)
    params = dict(params or {})
    clearance = float(params.get("clearance", ReplannerParams.clearance))
    from .world import avoidance_margin

    e = avoidance_margin(d, b, alpha)
    rows = []
    for bk, dk, ok in zip(b, d, off):
        run = simulate_case(bk, dk, offset=ok, depth=depth, alpha_deg=alpha_deg, params=params)
        m = run.metrics
        rows.append((m["stop_reason"], _stop_detail(run), outcome(run), m["min_clearance"],
                     m["max_deviation_original"], m["time_to_goal"]))
    sim = pd.DataFrame(rows, columns=["stop_reason", "stop_detail", "outcome", "min_clearance",
                                      "max_deviation", "time_to_goal"])
    table = pd.DataFrame({"b": b, "d": d, "offset": off, "e": e, "predicted": e > bbox,
                          "window_predicted": window_condition(d, b, alpha, clearance)})
    table = pd.concat([table, sim], axis=1)
    table["avoided"] = table["outcome"] == "avoided"
    table["collided"] = table["outcome"] == "collided"
    table["agrees"] = table["predicted"] == table["avoided"]
    table["reason"] = table.apply(_reason, axis=1)
    return FeasibilityStudy(table=table, alpha=alpha, bbox=float(bbox), clearance=clearance,
                            params=dict(params, depth=depth, alpha_deg=alpha_deg))


# --------------------------------------------------------------------------- findings


def findings_03(study: FeasibilityStudy, geometry: AvoidanceGeometry | None = None,
                shifted: FeasibilityStudy | None = None) -> list:
    """Notebook 03's findings from a :class:`FeasibilityStudy` of centred boxes (and the seed's
    numbers, and optionally a study of off-centre boxes, ``shifted``).

    Parameters
    ----------
    study : FeasibilityStudy
        Centred boxes.
    geometry : AvoidanceGeometry, optional
        The seed's numbers; default :func:`avoidance_geometry` ().
    shifted : FeasibilityStudy, optional
        Off-centre boxes (adds one finding).

    Returns a list of :class:`ppbook.Finding`.
    """
    from .findings import Finding, verdict

    g = geometry if geometry is not None else avoidance_geometry()
    t = study.table
    pred, ok = t["predicted"].to_numpy(), t["avoided"].to_numpy()
    n_pred = int(pred.sum())
    sufficient = float(ok[pred].mean()) if n_pred else math.nan
    infeasible = ~pred
    beaten = float(ok[infeasible].mean()) if infeasible.any() else math.nan
    collided = int(t["collided"].sum())
    seed_e = g.e
    return [
        Finding("4.2.8", "with alpha = 45° and b = 0.5 m the condition e > 0.5 m means d > 1 m, "
                "and d = 1.3 m satisfies it",
                f"d_min = {g.min_detect_distance:.3f} m; e(1.3 m) = {seed_e:.3f} m",
                verdict(abs(g.min_detect_distance - 1.0) < 1e-9 and seed_e > g.bbox)),
        Finding("4.2.8", "e > bounding box is sufficient: every case satisfying it is avoided",
                f"{int(ok[pred].sum())} of {n_pred} cases with e > {study.bbox:.2f} m avoided "
                f"({100 * sufficient:.0f} %)",
                verdict(n_pred > 0 and sufficient == 1.0, partly=sufficient >= 0.9)),
        Finding("4.2.8", "e > bounding box is necessary: cases violating it cannot be avoided",
                f"{int(ok[infeasible].sum())} of {int(infeasible.sum())} cases with "
                f"e <= {study.bbox:.2f} m still avoided ({100 * beaten:.0f} %)",
                verdict(beaten == 0.0, partly=beaten <= 0.1)),
        Finding("4.2.8", "the seed's condition predicts the simulated outcome",
                f"agreement {100 * study.agreement:.0f} % over {len(t)} cases",
                verdict(study.agreement >= 0.95, partly=study.agreement >= 0.75)),
        Finding("ppbook", "the window condition (a beam clears the corner by the clearance "
                "bubble and the mode-1 waypoint ends beside the obstacle) predicts the outcome "
                "better than e > bounding box",
                f"agreement {100 * study.window_agreement:.0f} % against "
                f"{100 * study.agreement:.0f} %",
                verdict(study.window_agreement > study.agreement,
                        partly=study.window_agreement == study.agreement)),
        Finding("ppbook", "no case drives into the obstacle (the collision monitor and the "
                "openings' clearance hold)", f"{collided} collisions in {len(t)} cases",
                verdict(collided == 0)),
    ] + ([] if shifted is None else [
        Finding("4.2.8", "off-centre boxes follow the same condition, with b the distance to the "
                "nearer edge", f"agreement {100 * shifted.agreement:.0f} % over {len(shifted.table)} "
                f"off-centre cases, {100 * study.agreement:.0f} % centred",
                verdict(abs(shifted.agreement - study.agreement) <= 0.05,
                        partly=abs(shifted.agreement - study.agreement) <= 0.15)),
    ])


__all__ = ["AvoidanceGeometry", "BOUNDING_BOX", "FeasibilityStudy", "OUTCOMES", "avoidance_geometry",
           "case_obstacle", "case_path", "condition_table", "feasibility_study", "findings_03", "min_detect_distance",
           "mode1_opening", "outcome", "sample_cases", "simulate_case", "window_condition"]
