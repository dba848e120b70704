"""Notebook 06's studies: L, waypoint tolerance, points per metre and speed, measured by sweeps.

The seed tuned L, ``tolerancia_wp_replan`` and ``escala_npoints`` by eye on videos (sections
5.5, 5.6, 5.9, 5.10, figures 5.12–5.21). Every function here turns one of its qualitative
claims into a measurement on :func:`ppbook.sweep` tables, and :func:`findings` states each
claim with its measured value and a computed verdict. Beyond the seed (its closing idea in
5.10): a curvature-adaptive L (:func:`curvature_lookahead`, :func:`simulate_scheduled`) and
an automatic tuner (:func:`tune`) compared with the best fixed pair on held-out paths.

``PPBOOK_FAST=1`` shrinks the grids (:func:`grids`); the code paths are the same.
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass, field

import numpy as np

from .controllers import curvature_lookahead  # noqa: F401  (re-exported: notebook 06 uses it here)
from .errors import require
from .geometry import path_curvature  # noqa: F401  (re-exported)

#: the seed's node: its control law and its waypoint supply (sections 5.3, 5.4)
SEED_NODE = {"law": "seed", "target": "seed"}

#: the seed's parameter pairs of section 5.10: path -> ((figure, L [m], tolerance [m]), ...)
SEED_PAIRS = {
    "simple": (("5.12", 1.0, 0.15), ("5.13", 0.2, 0.05), ("5.14", 0.14, 0.055)),
    "curvy": (("5.15", 0.14, 0.055), ("5.16", 0.2, 0.05), ("5.17", 0.35, 0.10)),
    "demanding": (("5.18", 0.8, 0.30), ("5.19", 0.7, 0.30), ("5.20", 0.20, 0.10),
                  ("5.21", 0.16, 0.15)),
}
PATHS = tuple(SEED_PAIRS)


def _check_parameter_names(params, where: str) -> None:
    """Raise ParameterError before any run when ``params`` has a name the simulator does not
    know (:func:`ppbook.config.parameter_names` or the seed's :data:`ppbook.config.SEED_NAMES`),
    with the simulator's own message (close matches) prefixed by ``where``."""
    from .config import SEED_NAMES, _unknown, parameter_names
    from .errors import ParameterError

    known = sorted({*parameter_names(), *SEED_NAMES})
    for name in params:
        if name not in known:
            raise ParameterError(f"{where}: {_unknown(name, known)}")


def fast_mode() -> bool:
    """Whether ``PPBOOK_FAST=1`` asks for the small grids (CI)."""
    return os.environ.get("PPBOOK_FAST", "") == "1"


def grids(fast: bool | None = None) -> dict:
    """The sweeps of notebook 06 (name -> (grid, scenarios)); ``fast`` keeps fewer values.

    ``lt``: L × tolerance × law × supply; ``lp``: L × points per metre × law × supply;
    ``speed``: speed × tolerance × law (the seed's supply, L = 0.2 m); ``method``: spline
    ("seed") against polyline ("linear") interpolation of the planner's waypoints.

    Parameters
    ----------
    fast : bool, optional
        Fewer values per parameter (CI); default :func:`fast_mode`.

    Returns
    -------
    dict
        Sweep name -> (grid for :func:`ppbook.sweep`, list of scenario names).
    """
    fast = fast_mode() if fast is None else fast
    if fast:
        L = [0.06, 0.2, 0.5, 1.0]
        tol = [0.02, 0.05, 0.15]
        ppm = [2, 10, 50, 200]
        speeds, stol = [0.05, 0.22], [0.002, 0.01, 0.05]
        lp_L = [0.1, 0.2, 0.35]
    else:
        L = [0.06, 0.1, 0.14, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5]
        tol = [0.0, 0.02, 0.05, 0.1, 0.15, 0.3]
        ppm = [1, 2, 5, 10, 20, 50, 100, 200]
        speeds, stol = [0.05, 0.1, 0.15, 0.22], [0.001, 0.002, 0.005, 0.01, 0.02, 0.05]
        lp_L = [0.1, 0.14, 0.2, 0.35, 0.7]
    both = {"law": ["seed", "textbook"], "target": ["seed", "continuous"]}
    return {
        "lt": ({"lookahead": L, "waypoint_tolerance": tol, **both}, list(PATHS)),
        "lp": ({"lookahead": lp_L, "points_per_m": ppm, **both}, list(PATHS)),
        "speed": ({"speed_normal": speeds, "waypoint_tolerance": stol, "law": both["law"]},
                  ["l_path", "simple", "curvy"]),
        "method": ({"method": ["seed", "linear"], "lookahead": [0.2, 0.35], **both},
                   ["seed_query", "demanding", "simple"]),
    }


@dataclass(frozen=True, eq=False)
class Studies:
    """The sweep tables of notebook 06 (one DataFrame per entry of :func:`grids`)."""

    tables: dict

    def __getitem__(self, name):
        return self.tables[name]

    def heatmaps(self, kind="lt", scenario="simple", value="rms_cross_track"):
        """2 × 2 heat maps (law × waypoint supply) of ``value`` over the sweep ``kind``'s two
        numeric parameters on one path; cells that looped or missed the goal are marked."""
        import matplotlib.pyplot as plt

        from .plots.sweeps import plot_heatmap
        from .sweeps import pivot

        df = self.tables[kind]
        x = "waypoint_tolerance" if kind == "lt" else "points_per_m"
        fig, axes = plt.subplots(2, 2, figsize=(10.5, 7.6), layout="constrained")
        label = {"rms_cross_track": "RMS cross-track [mm]",
                 "max_cross_track": "max cross-track [mm]"}.get(value, value)
        scale = 1000.0 if value.endswith("cross_track") else 1.0
        sel = df[df["scenario"] == scenario]
        top = float(np.nanpercentile(sel[value].to_numpy(dtype=float) * scale, 90))
        for ax, (law, target) in zip(axes.flat, [(a, b) for a in ("seed", "textbook")
                                                 for b in ("seed", "continuous")]):
            where = dict(scenario=scenario, law=law, target=target)
            table = pivot(df, "lookahead", x, value, **where)
            flags = _flags(pivot(df, "lookahead", x, "loops", **where),
                           pivot(df, "lookahead", x, "reached_goal", **where))
            plot_heatmap(table, ax=ax, scale=scale, value_label=label, flags=flags, vmax=top,
                         title=f"{scenario}: {law} law, {target} supply",
                         fmt="{:.0f}" if scale > 1 else "{:.2g}")
        return fig


def _flags(loops, reached):
    out = loops.copy().astype(object)
    for i in range(loops.shape[0]):
        for j in range(loops.shape[1]):
            marks = []
            if loops.iat[i, j] > 0:
                marks.append(f"{int(loops.iat[i, j])} loop")
            if not bool(reached.iat[i, j]):
                marks.append("miss")
            out.iat[i, j] = " ".join(marks)
    return out


def run_studies(fast: bool | None = None, *, executor=None, cache_dir=None,
                progress=True) -> Studies:
    """Run every sweep of :func:`grids` (``lt``, ``lp``, ``speed``, ``method``).

    Parameters
    ----------
    fast : bool, optional
        The small grids (:func:`grids`); default :func:`fast_mode`.
    executor : concurrent.futures.Executor, optional
        Where the runs execute (:func:`ppbook.sweep`); default a process pool.
    cache_dir : path, optional
        :func:`ppbook.sweep`'s on-disk cache folder.
    progress : bool
        Show a progress bar per sweep.

    Returns
    -------
    Studies
        One table per sweep; ``lp`` gains the column ``points_per_L`` (points per metre × L).
    """
    from .sweeps import sweep

    tables = {}
    for name, (grid, scenarios) in grids(fast).items():
        df = sweep(grid, scenarios, executor=executor, cache_dir=cache_dir, progress=progress)
        if "points_per_m" in df.columns:
            df["points_per_L"] = df["points_per_m"] * df["lookahead"]
        tables[name] = df
    return Studies(tables)


def cell_run(scenario, **params):
    """The run behind one cell of a sweep table: ``scenario`` (name or Scenario) simulated
    with ``params`` (what :func:`ppbook.widgets.studies.cell_explorer` draws).

    Parameters
    ----------
    scenario : str or Scenario
        A registered name (:func:`ppbook.list_scenarios`) or a Scenario.
    **params
        The cell's parameters by name (:func:`ppbook.config.parameter_names` or the seed's),
        e.g. ``law="seed", lookahead=0.2, waypoint_tolerance=0.05``; an unknown name raises
        ParameterError before anything is simulated.

    Returns
    -------
    Run
    """
    from .scenario import get_scenario

    _check_parameter_names(params, "cell_run")
    return get_scenario(scenario).simulate(**params)


# ---------------------------------------------------------------------- the seed's figures


@dataclass(frozen=True, eq=False)
class SeedFigures:
    """ppbook's runs of the seed's figures 5.12–5.21 (its paths and parameter pairs)."""

    table: object
    runs: dict = field(repr=False)

    def plot(self, path="simple"):
        """The pairs of one path side by side (the seed's grafica.py figure each)."""
        from .plots.sweeps import plot_runs_side_by_side

        runs = {k[1]: r for k, r in self.runs.items() if k[0] == path}
        return plot_runs_side_by_side(runs, title=f"seed section 5.10, {path} path "
                                                  f"(seed law, seed supply)")


def seed_figures(**params) -> SeedFigures:
    """Simulate each of the seed's (path, L, tolerance) pairs of 5.10 with its node.

    Table columns: path, figure, L [m], tolerance [m], reached, time [s], RMS and max [mm],
    ω reversals per metre, overshoot [mm], loops, saturated [%].

    Parameters
    ----------
    **params
        Further parameters by name for every run (:func:`ppbook.config.parameter_names` or
        the seed's, e.g. ``actuator_tau=0.1``); an unknown name raises ParameterError before
        any run.

    Returns
    -------
    SeedFigures
        The table and the runs, keyed by (path, panel label).
    """
    import pandas as pd

    from .scenario import get_scenario

    _check_parameter_names(params, "seed_figures")
    rows, runs = [], {}
    for path, pairs in SEED_PAIRS.items():
        scenario = get_scenario(path)
        for fig, L, tol in pairs:
            run = scenario.simulate(**SEED_NODE, lookahead=L, waypoint_tolerance=tol, **params)
            m = run.metrics
            label = f"fig {fig}: L = {L:g} m, tol = {tol:g} m, RMS {1e3 * m['rms_cross_track']:.1f} mm"
            runs[(path, label)] = run
            rows.append({"path": path, "figure": fig, "L [m]": L, "tolerance [m]": tol,
                         "reached": m["reached_goal"], "time [s]": m["time_to_goal"],
                         "RMS [mm]": 1e3 * m["rms_cross_track"],
                         "max [mm]": 1e3 * m["max_cross_track"],
                         "w reversals / m": m["w_reversals_per_m"],
                         "overshoot [mm]": 1e3 * m["overshoot"], "loops": m["loops"],
                         "saturated [%]": 100 * m["saturated_fraction"]})
    return SeedFigures(pd.DataFrame(rows), runs)


# ---------------------------------------------------------------------- small-L oscillation


def sampled_stability_limit(v=0.22, law="seed", dt=0.05, *, lo=0.005, hi=1.0) -> float:
    """Smallest L [m] whose sampled (20 Hz) linear loop is stable, by bisection.

    :func:`ppbook.analysis.discretise` of :func:`ppbook.analysis.pure_pursuit_linear_model`;
    below this L the linear model predicts a growing oscillation.

    Parameters
    ----------
    v : float
        Speed [m/s].
    law : {"seed", "textbook"}
        The control law (:func:`ppbook.analysis.pure_pursuit_linear_model`).
    dt : float
        Control period [s] (0.05: the seed's 20 Hz).
    lo, hi : float
        The bracket of L [m] searched; ``hi`` must be stable (``lo`` is returned when it is
        stable too).

    Returns
    -------
    float
        L [m], to about 1e-12 m of the bracket.
    """
    from .analysis import discretise, pure_pursuit_linear_model

    def stable(L):
        return discretise(pure_pursuit_linear_model(v, L, law), dt).stable

    require(stable(hi), f"the sampled loop is unstable even at L = {hi} m")
    if stable(lo):
        return lo
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if stable(mid) else (mid, hi)
    return hi


def oscillation_table(lookaheads=(0.03, 0.05, 0.06, 0.1, 0.14, 0.2), *, speed=0.22,
                      path="simple", lags=(0.0, 0.1)):
    """Small L against the linear model (seed 5.5 and figure 5.14; notebook 05's model).

    For each law, waypoint supply and L: the sampled model's stability and damping, its
    stability limit (:func:`sampled_stability_limit`), the saturation bound L ≥ 2g/w_max
    (:func:`ppbook.analysis.minimum_lookahead_for_saturation`), and the simulated ω reversals
    per metre on ``path`` for each actuator lag τ [s] in ``lags`` (the ideal robot has none;
    Gazebo's has some).

    Parameters
    ----------
    lookaheads : sequence of float
        The L values [m].
    speed : float
        ``speed_normal`` [m/s] of the model and the runs.
    path : str or Scenario
        The path simulated (a registered name or a Scenario).
    lags : sequence of float
        Actuator lags τ [s] (``actuator_tau``) of the simulated runs; one column pair each.

    Returns
    -------
    pandas.DataFrame
        One row per (law, supply, L).
    """
    import pandas as pd

    from .analysis import discretise, minimum_lookahead_for_saturation, pure_pursuit_linear_model
    from .scenario import get_scenario

    scenario = get_scenario(path)
    rows = []
    for law in ("seed", "textbook"):
        limit = sampled_stability_limit(speed, law)
        bound = minimum_lookahead_for_saturation(speed, 2.84, law)
        for target in ("continuous", "seed"):
            for L in lookaheads:
                d = discretise(pure_pursuit_linear_model(speed, L, law), 0.05)
                row = {"law": law, "supply": target, "L [m]": L, "sampled model stable": d.stable,
                       "sampled zeta": d.zeta, "stability limit [m]": limit,
                       "no-saturation bound [m]": bound}
                for tau in lags:
                    m = scenario.simulate(law=law, target=target, lookahead=L,
                                          speed_normal=speed, actuator_tau=tau).metrics
                    row[f"w reversals / m (lag {tau:g} s)"] = m["w_reversals_per_m"]
                    row[f"saturated [%] (lag {tau:g} s)"] = 100 * m["saturated_fraction"]
                rows.append(row)
    return pd.DataFrame(rows)


def stopping_table(taus=(0.0, 0.1, 0.2), *, path="simple", **params):
    """The seed's 5.9: after the stop the robot rolls on ("por la inercia"). Distance driven
    after the stop signal [m] and final position past the goal [m] for actuator lags τ [s],
    against the first-order lag's prediction v·τ (the distance a lag of τ coasts from v).

    Parameters
    ----------
    taus : sequence of float
        Actuator lags τ [s] (``actuator_tau``), one row each.
    path : str or Scenario
        The path simulated (a registered name or a Scenario).
    **params
        Further parameters by name (:func:`ppbook.config.parameter_names` or the seed's),
        overriding the seed's node (:data:`SEED_NODE`); an unknown name raises ParameterError
        before any run.

    Returns
    -------
    pandas.DataFrame
        One row per τ: the speed at the stop [m/s], v·τ [m], the distance driven after the
        stop [m] and the final position past the goal [m].
    """
    import pandas as pd

    from .scenario import get_scenario

    _check_parameter_names(params, "stopping_table")
    scenario = get_scenario(path)
    rows = []
    for tau in taus:
        run = scenario.simulate(**{**SEED_NODE, **params}, actuator_tau=tau)
        log = run.log
        v_stop = float(log["v_actual"].to_numpy()[int(np.argmax(log["stop"].to_numpy()))])
        rows.append({"actuator lag [s]": tau, "speed at the stop [m/s]": v_stop,
                     "predicted v·tau [m]": v_stop * tau,
                     "driven after the stop [m]": run.metrics["stop_travel"],
                     "past the goal [m]": run.metrics["past_goal"]})
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------- why the textbook law loops


def curvature_shortfall(run) -> float:
    """Median ratio of the commanded curvature w/v to the curvature 2·dy/d² of the arc that
    would pass through the held target (d: the robot–target distance), over controlled ticks
    that turn. Below 1 the robot turns too gently to reach the target; the textbook law
    commands 2·dy/L², i.e. a ratio (d/L)², below 1 as soon as the robot is closer than L.

    Parameters
    ----------
    run : Run
        A simulated run (its log's ``x``, ``y``, ``target_x``, ``target_y`` [m], ``dy`` [m],
        ``v`` [m/s], ``w`` [rad/s] and ``stop``).

    Returns
    -------
    float
        The median ratio [-].
    """
    log = run.log[~run.log["stop"]]
    d2 = (log["target_x"] - log["x"]) ** 2 + (log["target_y"] - log["y"]) ** 2
    dy = log["dy"]
    v = log["v"].replace(0.0, np.nan)
    needed = 2.0 * dy / d2
    ok = (needed.abs() > 0.05) & v.notna()
    return float(np.median((log["w"] / v)[ok] / needed[ok]))


def loop_explanation(lookahead=0.2, tolerance=0.05, *, path="l_path"):
    """Figure 5.10 in ppbook: both laws with the seed's supply on ``path``: loops, the
    curvature ratio (:func:`curvature_shortfall`) and the law's gain against the textbook's.

    Parameters
    ----------
    lookahead : float
        L [m].
    tolerance : float
        ``waypoint_tolerance`` [m].
    path : str or Scenario
        The path simulated (a registered name or a Scenario).

    Returns
    -------
    pandas.DataFrame
        One row per law.
    """
    import pandas as pd

    from .scenario import get_scenario

    scenario = get_scenario(path)
    rows = []
    for law in ("seed", "textbook"):
        run = scenario.simulate(law=law, target="seed", lookahead=lookahead,
                                waypoint_tolerance=tolerance)
        v = run.params.pure_pursuit.speed_normal
        rows.append({"law": law, "L [m]": lookahead, "tolerance [m]": tolerance,
                     "gain vs textbook": 1.0 / v if law == "seed" else 1.0,
                     "median curvature commanded / needed": curvature_shortfall(run),
                     "loops": run.metrics["loops"], "reached": run.metrics["reached_goal"],
                     "time [s]": run.metrics["duration"]})
    return pd.DataFrame(rows)


def min_loop_free_tolerance(df, *, by=("law", "scenario", "lookahead")):
    """Smallest tolerance [m] per group whose run reached the goal without a loop (NaN if none).

    Parameters
    ----------
    df : pandas.DataFrame
        A sweep table with the columns ``waypoint_tolerance`` [m], ``reached_goal``, ``loops``,
        ``error`` and those of ``by``.
    by : sequence of str
        The columns that form the groups.

    Returns
    -------
    pandas.Series
        Indexed by ``by``, named "min loop-free tolerance [m]".
    """
    ok = df[(df["error"] == "") & df["reached_goal"].astype(bool) & (df["loops"] == 0)]
    out = ok.groupby(list(by))["waypoint_tolerance"].min()
    full = df.groupby(list(by))["waypoint_tolerance"].min() * np.nan
    return out.combine_first(full).rename("min loop-free tolerance [m]")


# ---------------------------------------------------------------------- curvature-adaptive L


def simulate_scheduled(scenario, *, l_max=0.5, l_min=0.1, gain=1.0, **params):
    """Simulate ``scenario`` with the curvature-adaptive L of
    :func:`ppbook.controllers.curvature_lookahead` (``curvature_gain``; a plain
    :func:`ppbook.simulate` run).

    Parameters
    ----------
    scenario : Scenario
    l_max, l_min : float
        The longest and shortest L [m].
    gain : float
        ``curvature_gain`` [-] (0: a fixed L = ``l_max``).
    **params
        Any other parameter by name (:func:`ppbook.config.parameter_names` or the seed's); an
        unknown name raises ParameterError before the run.

    Returns
    -------
    Run
    """
    _check_parameter_names(params, "simulate_scheduled")
    return scenario.simulate(**params, lookahead=l_max, curvature_gain=gain,
                             curvature_min_lookahead=l_min)


def adaptive_vs_fixed(paths=None, *, l_max=0.35, l_min=0.1, gain=2.0, tolerance=0.05):
    """The curvature-adaptive L against a fixed L = ``l_max`` and L = ``l_min`` on each path
    (the seed's node, tolerance ``tolerance`` [m]): reached, loops, RMS [mm], time [s].

    Parameters
    ----------
    paths : list of str or Scenario, optional
        Default: the seed's three paths (:data:`PATHS`) and :func:`held_out_scenarios`.
    l_max, l_min : float
        The adaptive L's longest and shortest L [m], also the two fixed L compared.
    gain : float
        ``curvature_gain`` [-] of the adaptive L.
    tolerance : float
        ``waypoint_tolerance`` [m] of every run.

    Returns
    -------
    pandas.DataFrame
        Three rows per path (fixed ``l_max``, fixed ``l_min``, adaptive).
    """
    import pandas as pd

    from .scenario import get_scenario

    paths = list(PATHS) + held_out_scenarios() if paths is None else paths
    rows = []
    for s in map(get_scenario, paths):
        kw = {**SEED_NODE, "waypoint_tolerance": tolerance}
        runs = {f"fixed L = {l_max:g} m": s.simulate(lookahead=l_max, **kw),
                f"fixed L = {l_min:g} m": s.simulate(lookahead=l_min, **kw),
                f"adaptive {l_min:g}..{l_max:g} m, gain {gain:g}": simulate_scheduled(
                    s, l_max=l_max, l_min=l_min, gain=gain, **kw)}
        for label, run in runs.items():
            m = run.metrics
            rows.append({"path": s.name, "lookahead": label, "reached": m["reached_goal"],
                         "loops": m["loops"], "RMS [mm]": 1e3 * m["rms_cross_track"],
                         "max [mm]": 1e3 * m["max_cross_track"], "time [s]": m["time_to_goal"],
                         "w reversals / m": m["w_reversals_per_m"]})
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------- the automatic tuner


def cost(metrics) -> float:
    """The tuner's score of a run [m]: RMS cross-track + 1 m if it missed the goal, looped or
    stalled (so a failing run never wins).

    Parameters
    ----------
    metrics : mapping
        A run's metrics (:attr:`ppbook.Run.metrics` or a sweep row): ``rms_cross_track`` [m],
        ``reached_goal``, ``loops`` and ``stagnated``.

    Returns
    -------
    float
        The score [m].
    """
    bad = (not metrics["reached_goal"]) or metrics["loops"] > 0 or metrics["stagnated"]
    return float(metrics["rms_cross_track"]) + (1.0 if bad else 0.0)


def held_out_scenarios():
    """Paths the tuner never sees: the seed's planner query, a zigzag and a hairpin."""
    from .scenario import Scenario, get_scenario

    return [get_scenario("seed_query"),
            Scenario("zigzag", waypoints=((0, 0), (1.2, 0.6), (2.4, 0), (3.6, 0.6), (4.8, 0))),
            Scenario("hairpin", waypoints=((0, 0), (2.5, 0), (3.2, 0.6), (2.5, 1.2), (0, 1.2)))]


@dataclass(frozen=True, eq=False)
class Tuned:
    """A tuned setting: ``kind`` "fixed" (L, tolerance) or "adaptive" (l_max, gain, tolerance)."""

    kind: str
    values: dict
    train_cost: float
    evaluations: int

    def simulate(self, scenario, **params):
        """Run ``scenario`` with this setting (the seed's node unless ``params`` say otherwise)."""
        v = dict(self.values)
        tol = v.pop("waypoint_tolerance")
        kw = {**SEED_NODE, **params, "waypoint_tolerance": tol}
        if self.kind == "fixed":
            return scenario.simulate(lookahead=v["lookahead"], **kw)
        return simulate_scheduled(scenario, l_max=v["l_max"], gain=v["gain"],
                                  l_min=v.get("l_min", 0.1), **kw)


#: the robust tuner's perturbations: (factor on L or l_max, factor on the tolerance)
MARGINS = ((1.0, 1.0), (0.85, 1.0), (1.0, 0.5))


def tune(scenarios, kind="fixed", *, start=None, maxiter=60, executor=None, fast=None,
         robust=False):
    """Pick L and tolerance (``kind="fixed"``) or l_max, gain and tolerance (``"adaptive"``)
    minimising the mean :func:`cost` over ``scenarios`` (the seed's node, 5.10's closing idea).

    A coarse :func:`ppbook.sweep` over L × tolerance finds the starting point (``fixed``; the
    adaptive tuner starts from the fixed optimum with gain 1), then
    ``scipy.optimize.minimize`` (Nelder–Mead, in log L) polishes it with direct runs.
    ``robust=True`` scores each setting by its worst cost under :data:`MARGINS` (L 15 % shorter,
    half the tolerance), so the optimum keeps a margin from the looping region.

    Parameters
    ----------
    scenarios : list of str or Scenario
        The training paths.
    kind : {"fixed", "adaptive"}
        What is tuned: L [m] and ``waypoint_tolerance`` [m], or l_max [m], ``curvature_gain``
        [-] and ``waypoint_tolerance`` [m].
    start : dict, optional
        The starting point (the names of ``kind``); default the coarse sweep's best cell
        (``fixed``) or l_max 0.3 m, gain 1, tolerance 0.05 m (``adaptive``).
    maxiter : int
        Nelder–Mead iterations (a sixth with ``fast``).
    executor : concurrent.futures.Executor, optional
        Where the coarse sweep's runs execute (:func:`ppbook.sweep`).
    fast : bool, optional
        A smaller coarse grid and fewer iterations; default :func:`fast_mode`.
    robust : bool
        Score each setting by its worst cost under :data:`MARGINS`.

    Returns
    -------
    Tuned
    """
    from scipy.optimize import minimize

    from .scenario import get_scenario
    from .sweeps import sweep

    fast = fast_mode() if fast is None else fast
    scenarios = [get_scenario(s) for s in scenarios]
    evaluations = 0
    if kind == "fixed":
        if start is None:
            grid = {"lookahead": [0.1, 0.2, 0.4] if fast else [0.08, 0.12, 0.16, 0.2, 0.3, 0.5],
                    "waypoint_tolerance": [0.02, 0.05] if fast else [0.01, 0.02, 0.05, 0.1],
                    **{k: [v] for k, v in SEED_NODE.items()}}
            df = sweep(grid, scenarios, executor=executor, progress=False)
            evaluations += len(df)
            df["cost"] = [cost(r) if e == "" else 2.0 for r, e in
                          zip(df.to_dict("records"), df["error"])]
            means = df.groupby(["lookahead", "waypoint_tolerance"])["cost"].mean()
            if robust:       # a cell counts as its worst neighbour towards smaller L or tolerance
                table = means.unstack()
                worst = np.maximum(table, np.maximum(table.shift(1, axis=0).fillna(2.0),
                                                     table.shift(1, axis=1).fillna(2.0)))
                means = worst.stack()
            best = means.idxmin()
            start = {"lookahead": best[0], "waypoint_tolerance": best[1]}
        names = ["lookahead", "waypoint_tolerance"]
    else:
        require(kind == "adaptive", f"kind must be 'fixed' or 'adaptive', got {kind!r}")
        start = start or {"l_max": 0.3, "gain": 1.0, "waypoint_tolerance": 0.05}
        names = ["l_max", "gain", "waypoint_tolerance"]

    def unpack(z):
        values = dict(zip(names, z))
        for n in ("lookahead", "l_max"):
            if n in values:
                values[n] = float(np.exp(values[n]))
        values["waypoint_tolerance"] = float(abs(values["waypoint_tolerance"]))
        if "gain" in values:
            values["gain"] = float(abs(values["gain"]))
        return values

    def objective(z):
        nonlocal evaluations
        values = unpack(z)
        if values.get("lookahead", values.get("l_max")) < 0.06:
            return 2.0
        scores = []
        for s in scenarios:
            worst = 0.0
            for f_l, f_tol in (MARGINS if robust else MARGINS[:1]):
                v = dict(values, waypoint_tolerance=values["waypoint_tolerance"] * f_tol)
                for n in ("lookahead", "l_max"):
                    if n in v:
                        v[n] *= f_l
                try:
                    worst = max(worst, cost(Tuned(kind, v, math.nan, 0).simulate(s).metrics))
                except Exception:  # noqa: BLE001 - a refused setting scores as a failure
                    worst = 2.0
                evaluations += 1
            scores.append(worst)
        return float(np.mean(scores))

    z0 = [math.log(start[n]) if n in ("lookahead", "l_max") else start[n] for n in names]
    res = minimize(objective, z0, method="Nelder-Mead",
                   options={"maxiter": maxiter // (6 if fast else 1), "xatol": 1e-3,
                            "fatol": 1e-5})
    return Tuned(kind, unpack(res.x), float(res.fun), evaluations)


def held_out_comparison(train=PATHS, held_out=None, *, fast=None):
    """Tuned on ``train``, scored on ``held_out``: the seed's pair (0.2, 0.05), the best fixed
    pair, the same tuned with a margin (``robust``), the tuned curvature-adaptive L, and (a
    bound) the fixed pair tuned on each held-out path itself. Returns (table, settings).

    Parameters
    ----------
    train : sequence of str or Scenario
        The tuner's training paths; default the seed's three (:data:`PATHS`).
    held_out : list of str or Scenario, optional
        The paths scored; default :func:`held_out_scenarios`.
    fast : bool, optional
        The tuner's fast mode (:func:`tune`); default :func:`fast_mode`.

    Returns
    -------
    table : pandas.DataFrame
        One row per (held-out path, setting): reached, loops, RMS [mm], :func:`cost` [m].
    settings : dict
        ``fixed``, ``robust`` and ``adaptive``: the trained :class:`Tuned` settings.
    """
    import pandas as pd

    held_out = held_out_scenarios() if held_out is None else held_out
    fixed = tune(train, "fixed", fast=fast)
    robust = tune(train, "fixed", fast=fast, robust=True)
    adaptive = tune(train, "adaptive", fast=fast, robust=True,
                    start={"l_max": max(robust.values["lookahead"], 0.15), "gain": 1.0,
                           "waypoint_tolerance": robust.values["waypoint_tolerance"]})
    seed = Tuned("fixed", {"lookahead": 0.2, "waypoint_tolerance": 0.05}, math.nan, 0)
    rows = []
    for s in held_out:
        own = tune([s], "fixed", fast=fast)
        for label, setting in (("seed's pair", seed), ("best fixed (trained)", fixed),
                               ("robust fixed (trained)", robust),
                               ("adaptive L, robust (trained)", adaptive),
                               ("fixed, tuned on this path", own)):
            m = setting.simulate(s).metrics
            rows.append({"held-out path": s.name, "setting": label,
                         "values": ", ".join(f"{k}={v:.3g}" for k, v in setting.values.items()),
                         "reached": m["reached_goal"], "loops": m["loops"],
                         "RMS [mm]": 1e3 * m["rms_cross_track"], "cost": cost(m)})
    return pd.DataFrame(rows), {"fixed": fixed, "robust": robust, "adaptive": adaptive}


# ---------------------------------------------------------------------- findings


def _rel(a, b):
    return abs(a - b) / max(abs(b), 1e-12)


def findings(studies: Studies, figures: SeedFigures, oscillation, loops, end_table,
             stopping=None, comparison=None):
    """The claims of the seed's 4.1, 5.5, 5.6, 5.9 and 5.10, each with its measurement and a
    computed verdict (:class:`ppbook.Finding`), from the tables notebook 06 shows.

    Parameters
    ----------
    studies : Studies
        The sweeps (:func:`run_studies`).
    figures : SeedFigures
        The seed's figures (:func:`seed_figures`).
    oscillation : pandas.DataFrame
        :func:`oscillation_table`.
    loops : pandas.DataFrame
        :func:`loop_explanation`.
    end_table : pandas.DataFrame
        The end-of-path table with the columns ``L [m]``, ``adaptive end L``, ``reached goal``
        and ``time [s]`` (:func:`ppbook.studies.end_of_path_table`).
    stopping : pandas.DataFrame, optional
        :func:`stopping_table`; adds the 5.9 inertia finding.
    comparison : pandas.DataFrame, optional
        The table of :func:`held_out_comparison`; adds the tuner's three findings.

    Returns
    -------
    list of Finding
    """
    from .findings import Finding, verdict

    out = []
    t = figures.table
    simple = t[t["path"] == "simple"].set_index("L [m]")
    big, mid = simple.loc[1.0, "RMS [mm]"], simple.loc[0.2, "RMS [mm]"]
    out.append(Finding("5.5, 5.12-5.14", "A large L raises the RMS error (simple path).",
                       f"RMS {big:.1f} mm at L = 1.0 m against {mid:.1f} mm at L = 0.2 m",
                       verdict(big > 1.5 * mid, big > mid)))

    curvy = t[t["path"] == "curvy"].sort_values("L [m]")["RMS [mm]"].to_numpy()
    out.append(Finding("5.10, 5.15-5.17", "On the curvy path a smaller L gives a smaller RMS "
                       "(L = 0.14 < 0.2 < 0.35).",
                       "RMS " + " / ".join(f"{v:.1f}" for v in curvy) + " mm",
                       verdict(bool(np.all(np.diff(curvy) > 0)), curvy[0] < curvy[-1])))

    osc = oscillation
    lagcols = [c for c in osc.columns if c.startswith("w reversals")]
    ideal, lagged = lagcols[0], lagcols[-1]
    cont = osc[(osc["law"] == "seed") & (osc["supply"] == "continuous")].set_index("L [m]")
    held = osc[(osc["law"] == "seed") & (osc["supply"] == "seed")].set_index("L [m]")
    limit = float(cont["stability limit [m]"].iloc[0])
    wild = cont[cont[ideal] > 5.0].index
    onset = float(max(wild)) if len(wild) else math.nan
    wild_held = held[held[ideal] > 5.0].index
    onset_held = float(max(wild_held)) if len(wild_held) else math.nan
    stable_ls = cont.index[cont.index > onset] if len(wild) else cont.index
    agrees = len(wild) > 0 and onset < limit <= (min(stable_ls) if len(stable_ls) else np.inf)
    at014 = held.loc[0.14]
    lag_s = lagged.split("lag ")[1].rstrip(")")
    out.append(Finding("5.5, 5.14", "A small L oscillates (seed law; L = 0.14 m in fig 5.14).",
                       f"ideal robot, continuous supply: wild oscillation (> 5 reversals/m) for "
                       f"L <= {onset:.2f} m, the sampled linear model is unstable below "
                       f"{limit:.3f} m; seed's supply: up to L = {onset_held:.2f} m; at "
                       f"L = 0.14 m {at014[ideal]:.2f} reversals/m ideal, {at014[lagged]:.1f} "
                       f"with a {lag_s} actuator lag",
                       verdict(False, partly=bool(agrees) and at014[lagged] > 5.0)))

    lt = studies["lt"]
    tb = lt[(lt["law"] == "textbook") & (lt["target"] == "seed")]
    need = min_loop_free_tolerance(tb).reset_index()
    corr = need.dropna().groupby("scenario").apply(
        lambda g: np.corrcoef(g["lookahead"], g["min loop-free tolerance [m]"])[0, 1]
        if g["min loop-free tolerance [m]"].nunique() > 1 else 0.0)
    sd = lt[(lt["law"] == "seed") & (lt["target"] == "seed") & (lt["waypoint_tolerance"] > 0)]
    seed_loops = int((sd["loops"] > 0).sum())
    out.append(Finding("5.5, fig 5.10", "Too tight a tolerance with a large L makes the robot "
                       "loop around a missed waypoint (so a large L needs a larger tolerance).",
                       f"textbook law: correlation of L with the smallest loop-free tolerance "
                       f"{', '.join(f'{k} {v:.2f}' for k, v in corr.items())}; seed law: "
                       f"{seed_loops} looping runs with tolerance > 0",
                       verdict(bool((corr > 0.5).all()) and seed_loops > 0,
                               partly=bool((corr > 0.5).any()))))

    lx = loops.set_index("law")
    out.append(Finding("ppbook (5.10)", "With the seed's supply at L = 0.2 m the textbook law "
                       "loops where the seed law does not, because it turns too gently to "
                       "reach the held waypoint.",
                       f"loops: textbook {int(lx.loc['textbook', 'loops'])}, seed "
                       f"{int(lx.loc['seed', 'loops'])}; commanded / needed curvature "
                       f"{lx.loc['textbook', 'median curvature commanded / needed']:.2f} vs "
                       f"{lx.loc['seed', 'median curvature commanded / needed']:.2f} (the seed "
                       f"law's gain is 1/v = {lx.loc['seed', 'gain vs textbook']:.1f}x)",
                       verdict(lx.loc["textbook", "loops"] > 0 and lx.loc["seed", "loops"] == 0
                               and lx.loc["textbook", "median curvature commanded / needed"] < 1
                               < lx.loc["seed", "median curvature commanded / needed"])))

    lp = studies["lp"]
    dense = lp[lp["points_per_L"] >= 10]
    changes = []
    for _, g in dense.groupby(["scenario", "law", "target", "lookahead"]):
        ref = g.loc[g["points_per_m"].idxmax()]
        if len(g) > 1:
            changes.append(float(np.max(np.abs(g["rms_cross_track"] - ref["rms_cross_track"]))))
    sparse = lp[lp["points_per_L"] < 1]
    rev_sparse = float(sparse["w_reversals_per_m"].median()) if len(sparse) else math.nan
    rev_dense = float(dense["w_reversals_per_m"].median())
    small = float(np.mean(np.array(changes) < 0.002)) if changes else math.nan
    out.append(Finding("5.5, fig 5.11", "Too few points per L oscillates; more than ten points "
                       "per L changes nothing.",
                       f"median reversals/m {rev_sparse:.2f} below 1 point per L vs "
                       f"{rev_dense:.2f} at >= 10; RMS within 2 mm of the densest grid in "
                       f"{100 * small:.0f} % of the (path, law, supply, L) cases with >= 10 "
                       f"points per L",
                       verdict(rev_sparse > rev_dense and small >= 0.9,
                               partly=rev_sparse > rev_dense or small >= 0.6)))

    sp = min_loop_free_tolerance(studies["speed"], by=("law", "scenario", "speed_normal"))
    sp = sp.reset_index()
    trend = {}
    for law, g in sp.groupby("law"):
        per = g.groupby("speed_normal")["min loop-free tolerance [m]"].mean()
        trend[law] = (per.iloc[0], per.iloc[-1])
    s_lo, s_hi = trend["seed"]
    t_lo, t_hi = trend["textbook"]
    out.append(Finding("5.6", "A faster robot needs a larger waypoint tolerance.",
                       f"mean smallest loop-free tolerance, slowest -> fastest speed: seed law "
                       f"{1e3 * s_lo:.1f} -> {1e3 * s_hi:.1f} mm, textbook law "
                       f"{1e3 * t_lo:.1f} -> {1e3 * t_hi:.1f} mm",
                       verdict(s_hi > s_lo and t_hi > t_lo, partly=s_hi > s_lo or t_hi > t_lo)))

    me = studies["method"]
    key = ["scenario", "law", "target", "lookahead"]
    a = me[me["method"] == "seed"].set_index(key)
    b = me[me["method"] == "linear"].set_index(key)
    better_rms = float(np.mean(a["rms_cross_track"] < b.loc[a.index, "rms_cross_track"]))
    better_effort = float(np.mean(a["control_effort"] < b.loc[a.index, "control_effort"]))
    out.append(Finding("4.1", "Smooth (spline) paths track better than the planner's polyline.",
                       f"spline beats polyline in RMS in {100 * better_rms:.0f} % and in control "
                       f"effort in {100 * better_effort:.0f} % of the (path, law, supply, L) cases",
                       verdict(better_rms >= 0.75 and better_effort >= 0.75,
                               partly=max(better_rms, better_effort) > 0.5)))

    e = end_table
    big_l = float(e["L [m]"].max())
    rows = e[e["L [m]"] == big_l].set_index("adaptive end L")
    t_fixed, t_adapt = float(rows.loc[False, "time [s]"]), float(rows.loc[True, "time [s]"])
    missed = e[~e["adaptive end L"] & ~e["reached goal"]]["L [m]"].tolist()
    out.append(Finding("5.9", "With a large L the robot does not reach the end unless L adapts "
                       "at the end of the path.",
                       f"without the end adaptation it misses the goal at L = "
                       f"{', '.join(f'{v:g}' for v in missed) or 'none of the L tried'}; at "
                       f"L = {big_l:g} m it needs {t_fixed:.1f} s against {t_adapt:.1f} s with it",
                       verdict(bool(missed), partly=t_fixed > 1.2 * t_adapt)))

    if stopping is not None:
        st = stopping.set_index("actuator lag [s]")
        lagged_rows = st[st.index > 0]
        ratio = (lagged_rows["driven after the stop [m]"] / lagged_rows["predicted v·tau [m]"])
        out.append(Finding("5.9", "After the stop the robot needs an extra distance to come to "
                           "rest (inertia).",
                           "driven after the stop: " + ", ".join(
                               f"{1e3 * r['driven after the stop [m]']:.1f} mm at lag {k:g} s "
                               f"(v·tau {1e3 * r['predicted v·tau [m]']:.1f} mm)"
                               for k, r in st.iterrows()),
                           verdict(bool(st.loc[0.0, "driven after the stop [m]"] == 0
                                        and (ratio.between(0.5, 1.5)).all()),
                                   partly=bool((lagged_rows["driven after the stop [m]"] > 0).all()))))

    dm = t[t["path"] == "demanding"].set_index("figure")
    best_fig = dm["RMS [mm]"].idxmin()
    out.append(Finding("5.10, 5.18-5.21", "On the demanding path L = 0.20 m, tolerance 0.10 m "
                       "(fig 5.20) is the best of the seed's four pairs.",
                       "RMS " + ", ".join(f"fig {k} {v:.1f} mm" for k, v in dm["RMS [mm]"].items()),
                       verdict(best_fig == "5.20", partly=best_fig in ("5.20", "5.21"))))

    if comparison is not None:
        c = comparison
        mean = c.groupby("setting")["cost"].mean()
        seeds = "seed's pair"
        failed = c[c["cost"] >= 1.0].groupby("setting").size()
        out.append(Finding("ppbook (5.10 idea)", "Tuned on the seed's three paths with the same "
                           "margin, the curvature-adaptive L scores better on held-out paths "
                           "than a fixed pair.",
                           f"mean held-out cost [m]: adaptive "
                           f"{mean['adaptive L, robust (trained)']:.4f}, robust fixed "
                           f"{mean['robust fixed (trained)']:.4f}",
                           verdict(mean["adaptive L, robust (trained)"]
                                   < mean["robust fixed (trained)"])))
        n_fixed = int(failed.get("best fixed (trained)", 0))
        out.append(Finding("ppbook (5.10 idea)", "A pair tuned for the smallest error on some "
                           "paths transfers to paths the tuner did not see at least as well as "
                           "the seed's hand-picked pair (0.2 m, 0.05 m).",
                           f"held-out runs that missed or looped: tuned {n_fixed}, seed's "
                           f"pair {int(failed.get(seeds, 0))} of {c['held-out path'].nunique()}; "
                           f"mean cost {mean['best fixed (trained)']:.4f} vs {mean[seeds]:.4f} m",
                           verdict(mean["best fixed (trained)"] <= mean[seeds],
                                   partly=n_fixed == 0)))
        rob = c[c["setting"] == "robust fixed (trained)"].set_index("held-out path")["cost"]
        ref = c[c["setting"] == seeds].set_index("held-out path")["cost"]
        wins = int((rob < ref).sum())
        out.append(Finding("ppbook (5.10 idea)", "Tuned with a margin (L 15 % shorter and half "
                           "the tolerance must still work), the pair beats the seed's on every "
                           "held-out path.",
                           f"better on {wins} of {len(ref)} held-out paths; mean cost "
                           f"{mean['robust fixed (trained)']:.4f} vs {mean[seeds]:.4f} m "
                           f"(tuned per path: {mean['fixed, tuned on this path']:.4f} m)",
                           verdict(wins == len(ref), partly=wins > len(ref) / 2)))
    return out


__all__ = ["cell_run", "SEED_NODE", "SEED_PAIRS", "PATHS", "grids", "run_studies", "Studies", "seed_figures",
           "SeedFigures", "oscillation_table", "sampled_stability_limit", "loop_explanation",
           "curvature_shortfall", "min_loop_free_tolerance", "path_curvature",
           "curvature_lookahead", "simulate_scheduled", "tune", "Tuned", "cost",
           "held_out_scenarios", "held_out_comparison", "findings", "stopping_table",
           "adaptive_vs_fixed"]
