"""Notebook 06: L, waypoint tolerance, points per metre and speed (seed 4.1, 5.5-5.10).

The seed tuned L, ``tolerancia_wp_replan`` and ``escala_npoints`` by eye on videos (sections
5.5, 5.6, 5.9, 5.10, figures 5.10-5.21). This module turns each of its claims into a
measurement: the :data:`CLAIMS` are declared first (rules and thresholds as data), then the
studies that measure them, then :func:`findings`.

Every grid behind a verdict is the same in fast and full mode (:func:`ppbook.lessons.fast_mode`
only shrinks figures and explorers); the grids run through :func:`ppbook.sweep` on a pool of
:data:`WORKERS` processes with its on-disk cache (:func:`cache_dir`), so a second run reads
them back.

"Best" and "tuned" here never mean the smallest RMS alone: a setting is scored on the ideal
robot and on one with an actuator lag of :data:`LAG` s, and a run that misses the goal, loops,
stalls or chatters (more than :data:`CHATTER` ω sign reversals per metre) is a failure
(:func:`score`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import Claim, at_least, at_most, findings_table, is_true, l_path, not_testable
from .n05_pure_pursuit_derivation import end_of_path_table  # the seed's 5.9, written once
from ..errors import require
from ..motion_metrics import STAGNATION_S
from ..robot import RobotParams
from ..sweeps import cached_study

# ------------------------------------------------------------------------------ set-up (data)

#: the seed's node: its control law and its waypoint supply (sections 5.3, 5.4)
SEED_NODE = {"law": "seed", "target": "seed"}
#: the seed's parameter pairs of section 5.10: path -> ((figure, L [m], tolerance [m]), ...)
SEED_PAIRS = {
    "simple": (("5.12", 1.0, 0.15), ("5.13", 0.2, 0.05), ("5.14", 0.14, 0.055)),
    "curvy": (("5.15", 0.14, 0.055), ("5.16", 0.2, 0.05), ("5.17", 0.35, 0.10)),
    "demanding": (("5.18", 0.8, 0.30), ("5.19", 0.7, 0.30), ("5.20", 0.20, 0.10),
                  ("5.21", 0.16, 0.15)),
}
#: the seed's three test paths (registered scenarios)
PATHS = tuple(SEED_PAIRS)
#: the seed's own pair of 5.10 ("mejores valores adoptados"): L [m], tolerance [m]
SEED_PAIR = (0.2, 0.05)
#: the actuator lag [s] of the second robot every "best" and every tuned setting is scored on
#: (with 0.1 s even the seed's own pair chatters: :func:`oscillation_table` shows both)
LAG = 0.05
#: the lags [s] of the oscillation study
LAGS = (0.0, LAG, 0.1)
#: ω sign reversals per metre above which a run chatters (the seed's pair: well below 1 /m)
CHATTER = 2.0
#: the grids behind the verdicts (the same in fast and full mode)
L_GRID = (0.06, 0.1, 0.14, 0.2, 0.3, 0.5, 1.0, 1.5)
TOL_GRID = (0.0, 0.02, 0.05, 0.1, 0.3)
#: the points-per-metre grid, run at the fixed L :data:`LP_L` [m] (points per L = ppm × L)
PPM_GRID = (1, 2, 5, 10, 20, 50, 100, 200)
LP_L = 0.2
SPEED_GRID = (0.05, 0.1, 0.22)
SPEED_TOL_GRID = (0.002, 0.005, 0.01, 0.02, 0.05)
#: the speed sweep ends a run once it has stalled this long [s] (stop reason "stagnated"): the
#: stall that makes a run fail (``stagnated``), so no row changes from pass to fail or back,
#: while the runs that would drive on to their time limit (most of its ticks) end early
SPEED_STALL_STOP = STAGNATION_S
#: the adaptive L's grid (l_max [m] × curvature gain [-]; l_min 0.1 m), tolerance from TOL_GRID
ADAPTIVE_GRID = {"lookahead": (0.35, 0.5, 0.7), "curvature_gain": (2.0, 4.0)}
#: worker processes of the study pool
WORKERS = 2

# ------------------------------------------------------------------------------ the claims

_SEED_NODE_TXT = "the seed's node (seed law, seed supply), 0.22 m/s"
CLAIMS = (
    Claim("large_L_error", "With a very large L the mean squared error is larger.",
          at_least(1.5, partly=1.0, unit="x"), source="seed", section="5.5",
          quote="Con un valor de L muy grande, el error cuadrático medio es mayor",
          scenarios=f"simple path, figs 5.12 and 5.13 (L = 1.0 and 0.2 m); {_SEED_NODE_TXT}",
          measure="RMS at L = 1.0 m / RMS at L = 0.2 m"),
    Claim("curvy_small_L", "On the curvilinear path small L (figs 5.15, 5.16) give a smaller "
          "RMS error than the larger L of fig 5.17.",
          is_true(), source="seed", section="5.10",
          quote="obtenemos un menor error cuadrático medio con valores pequeños de L",
          scenarios=f"curvy path, the seed's three pairs; {_SEED_NODE_TXT}",
          measure="RMS at L = 0.14 and 0.2 m both below the RMS at L = 0.35 m"),
    Claim("small_L_oscillates", "The danger of too small an L lies in possible oscillations "
          "(too aggressive a control).",
          at_least(1.0, partly=0.5, unit=""), source="seed", section="5.5",
          quote="El peligro de una L demasiada pequeña reside en las posibles oscilaciones",
          scenarios=f"the three paths, ideal robot and actuator lag {LAG:g} s; {_SEED_NODE_TXT}, "
                    f"tolerance 0.05 m",
          measure=f"share of the (path, robot) cases where the smallest L of the grid "
                  f"({L_GRID[0]:g} m) chatters (> {CHATTER:g} ω reversals/m) and L = 0.2 m does not"),
    Claim("large_L_needs_tolerance", "As a general rule, with a large L a larger tolerance "
          "should be allowed (too tight a one makes the robot circle around the missed waypoint, "
          "figure 5.10), with a small L a smaller one.",
          at_least(1.0, partly=0.5), source="seed", section="5.5",
          quote="si la L es grande conviene permitir una tolerancia mayor",
          scenarios=f"the three paths, ideal robot and lag {LAG:g} s; {_SEED_NODE_TXT}; the "
                    "L x tolerance grid",
          measure="share of the (path, robot) cases where the smallest loop-free tolerance at "
                  "L >= 1 m exceeds the one at L <= 0.2 m"),
    Claim("textbook_loops", "With the seed's supply at L = 0.2 m the textbook law loops where "
          "the seed law does not, because it turns too gently to reach the held waypoint.",
          is_true(), scenarios="L path, L = 0.2 m, tolerance 0.05 m, the seed's supply",
          measure="textbook loops > 0, seed law none, median commanded / needed curvature "
                  "< 1 (textbook) and > 1 (seed law)"),
    Claim("ten_points_per_L", "More than ten points per L are barely noticeable in the "
          "tracking.",
          at_least(0.9, partly=0.6, unit="%"), source="seed", section="5.5",
          quote="más de diez puntos por L, es poco notable en el seguimiento",
          scenarios=f"the three paths at fixed L = {LP_L:g} m, both laws and both supplies, "
                    f"tolerance 0.05 m",
          measure="share of (path, law, supply) cases whose RMS at 10 and 20 points per L is "
                  "within 2 mm of the RMS at 40 points per L"),
    Claim("sparse_oscillates", "Waypoints too far apart for L could result in oscillations, "
          "even in circular movements.",
          at_least(2.0, partly=1.5, unit="x"), source="seed", section="5.5",
          quote="podría resultar en oscilaciones hasta empezar a hacer movimientos circulares",
          scenarios=f"the three paths at fixed L = {LP_L:g} m, {_SEED_NODE_TXT}, ideal robot",
          measure="median ω reversals/m below 1 point per L / median at >= 10 points per L"),
    Claim("end_oscillation", "Figure 5.11 (waypoints too far apart): an oscillating movement "
          "at the end of the path (its overshoot by inertia: the stop_inertia row).",
          at_least(2.0, partly=1.5, unit="x"), source="seed", section="5.5",
          quote="movimiento oscilante al final de la trayectoria",
          scenarios=f"the three paths at fixed L = {LP_L:g} m, {_SEED_NODE_TXT}; the ideal robot "
                    f"(oscillation) and lag {LAG:g} s (inertia)",
          measure="median ω reversals in the last metre below 1 point per L / median at >= 10 "
                  "points per L, ideal robot (+1 each, so zero counts compare)"),
    Claim("speed_tolerance", "If the robot were faster, it would be prudent to enlarge the "
          "tolerance for reaching the waypoint.",
          at_least(1.0, partly=0.5, unit=""), source="seed", section="5.6",
          quote="si esta velocidad lineal fuese más rápida, sería prudente aumentar la tolerancia",
          scenarios=f"L path, simple and curvy, L = 0.2 m, speeds 0.05-0.22 m/s; {_SEED_NODE_TXT} "
                    "(the textbook law in the detail: it needs the grid's largest tolerance at "
                    "every speed, so the grid cannot show it grow)",
          measure="share of the paths where the seed's node's smallest loop-free tolerance at "
                  "the fastest speed exceeds the one at the slowest"),
    Claim("splines_track_better", "Tracking improves when the curve is smooth (the spline "
          "interpolation against straight segments).",
          at_least(0.75, partly=0.5, unit="%"), source="seed", section="4.1",
          quote="el seguimiento de la trayectoria del robot mejora en el caso de que la curva sea suave",
          scenarios="seed query, demanding and simple paths, both laws and supplies, L = 0.2 "
                    "and 0.35 m",
          measure="share of cases where the spline's RMS error is below the polyline's (control "
                  "effort reported beside it)"),
    Claim("large_L_stalls", "With large L the robot does not reach the end point unless L "
          "adapts at the end of the path.",
          not_testable("ppbook's SeedTarget holds the last waypoint (departure "
                       "'seed_target_last_waypoint'), so the stall of 5.9 cannot occur; the "
                       "end-of-path table measures it"),
          source="seed", section="5.9", quote="con L grandes no alcanza el punto final",
          scenarios="L path, L 0.2-1.5 m, with and without the adaptive end L",
          measure="runs that miss the goal", departures=("seed_target_last_waypoint",)),
    Claim("stop_inertia", "On stopping, by the inertia of the movement, the robot needs an "
          "extra distance past the end point to stop completely.",
          at_least(10.0, partly=1.0, unit="mm"), source="seed", section="5.9",
          quote="por la inercia del movimiento, el robot necesita una distancia extra",
          scenarios=f"simple path, {_SEED_NODE_TXT}, the most lagged robot scored (lag {LAG:g} "
                    "s; the ideal robot has no inertia, so the verdict is set by the lag chosen)",
          measure="distance driven after the stop signal"),
    Claim("seed_pair_good", "L = 0.2 m, tolerance 0.05 m are the best values adopted for path "
          "tracking in general.",
          at_most(1.25, partly=2.0, unit="x"), source="seed", section="5.10",
          quote="Mejores valores adoptados para el seguimiento de trayectorias generalmente",
          scenarios=f"the three paths, ideal robot and lag {LAG:g} s; {_SEED_NODE_TXT}; the "
                    "L x tolerance grid",
          measure="mean score (worst robot's RMS, failures and chatter 1 m) of the seed's pair / "
                  "that of the best pair of the grid"),
    Claim("demanding_fig_5_20", "On the demanding path, L = 0.20 m and tolerance 0.10 m "
          "(fig 5.20) are the parameters analysed before as candidates for the best tracking "
          "results.",
          is_true(), source="seed", section="5.10",
          quote="candidatos para obtener los mejores resultados respecto del seguimiento",
          scenarios=f"demanding path, the seed's four pairs, ideal robot and lag {LAG:g} s",
          measure="fig 5.20 has the best score of the four"),
    Claim("adaptive_beats_fixed", "Tuned on the seed's three paths with the same margin, the "
          "curvature-adaptive L (shortest L 0.1 m) scores better on held-out paths than a fixed "
          "pair.",
          is_true(), scenarios="trained on simple, curvy, demanding; scored on the seed query, "
                               "a zigzag and a hairpin, ideal robot and lag",
          measure="mean held-out score, adaptive < robust fixed"),
    Claim("tuned_transfers", "A pair tuned on some paths transfers to paths the tuner did not "
          "see at least as well as the seed's hand-picked pair (0.2 m, 0.05 m).",
          is_true(), scenarios="as above", measure="mean held-out score, tuned <= seed's pair"),
    Claim("robust_beats_seed", "Tuned with a margin (L one grid step shorter and the next "
          "smaller tolerance must still work), the pair beats the seed's on every held-out path.",
          at_least(1.0, partly=0.5, unit="%"), scenarios="as above",
          measure="share of held-out paths where the robust pair's score is below the seed "
                  "pair's (a failure scores 1 m)"),
)
CLAIMS_BY_KEY = {c.key: c for c in CLAIMS}


# ------------------------------------------------------------------------------ running grids


def cache_dir() -> Path | None:
    """The folder of the studies' sweep cache: ``$PPBOOK_CACHE`` or ``~/.cache/ppbook/sweeps``
    (:func:`ppbook.sweeps.default_cache_dir`; None when ``PPBOOK_CACHE=off``).

    Returns
    -------
    pathlib.Path or None
    """
    from ..sweeps import default_cache_dir

    return default_cache_dir()


def _sweep(grid, scenarios, progress):
    """One :func:`ppbook.sweep` on the shared pool of :data:`WORKERS` processes with the cache."""
    from ..sweeps import shared_pool, sweep

    return sweep(grid, list(scenarios), executor=shared_pool(WORKERS), cache_dir=cache_dir(),
                 progress=progress)


def _concat(frames):
    import pandas as pd

    return pd.concat(frames, ignore_index=True)


def grids() -> dict:
    """The sweeps behind notebook 06's verdicts (the same in fast and full mode).

    ``lt``: L × tolerance on the three paths, the seed law on the ideal and the lagged robot
    and the textbook law on the ideal one (all with the seed's supply); ``lp``: points per
    metre at the fixed L :data:`LP_L`, both laws and both supplies; ``speed``: speed ×
    tolerance, both laws, runs ended once stalled :data:`SPEED_STALL_STOP`; ``method``: spline against polyline interpolation; ``adaptive``: the
    curvature-adaptive L on the training paths; ``held_out``: the fixed and adaptive settings
    on the paths the tuner never sees (:func:`held_out_scenarios`).

    Returns
    -------
    dict
        Sweep name -> list of (grid for :func:`ppbook.sweep`, scenarios).
    """
    seed, both, robots = ["seed"], ["seed", "textbook"], [0.0, LAG]
    fixed = {"lookahead": list(L_GRID), "waypoint_tolerance": list(TOL_GRID), "target": seed}
    adaptive = {**{k: list(v) for k, v in ADAPTIVE_GRID.items()}, "curvature_min_lookahead": [0.1],
                "waypoint_tolerance": [0.05, 0.1], **SEED_NODE_GRID, "actuator_tau": robots}
    held = held_out_scenarios()
    return {
        "lt": [({**fixed, "law": seed, "actuator_tau": robots}, PATHS),
               ({**fixed, "law": ["textbook"], "actuator_tau": [0.0]}, PATHS)],
        "lp": [({"lookahead": [LP_L], "points_per_m": list(PPM_GRID), "waypoint_tolerance": [0.05],
                 "law": both, "target": ["seed", "continuous"]}, PATHS)],
        "speed": [({"speed_normal": list(SPEED_GRID), "waypoint_tolerance": list(SPEED_TOL_GRID),
                    "lookahead": [0.2], "law": both, "target": seed,
                    "stagnation_stop": [SPEED_STALL_STOP]},
                   ("l_path", "simple", "curvy"))],
        "method": [({"method": ["seed", "linear"], "lookahead": [0.2, 0.35], "law": both,
                     "target": ["seed", "continuous"]}, ("seed_query", "demanding", "simple"))],
        "oscillation": [({"lookahead": [0.03, 0.05, 0.06, 0.1, 0.14, 0.2], "law": both,
                          "target": ["continuous", "seed"], "waypoint_tolerance": [0.05],
                          "actuator_tau": list(LAGS)}, ("simple",))],
        "adaptive": [(adaptive, PATHS)],
        "held_out": [({**fixed, **SEED_NODE_GRID, "actuator_tau": robots}, held),
                     (adaptive, held)],
    }


SEED_NODE_GRID = {k: [v] for k, v in SEED_NODE.items()}


def run_studies(*, progress=True) -> Studies:
    """Run every sweep of :func:`grids` (cached; a pool of :data:`WORKERS` processes).

    Parameters
    ----------
    progress : bool
        A progress bar per sweep and one line per study (runs, cached, seconds).

    Returns
    -------
    Studies
        One table per entry of :func:`grids`; ``lp`` gains ``points_per_L`` (points per m × L).
    """
    import time

    tables = {}
    for name, parts in grids().items():
        start = time.perf_counter()
        frames = [_sweep(g, sc, progress) for g, sc in parts]
        df = _concat(frames)
        if "points_per_m" in df.columns:
            df["points_per_L"] = df["points_per_m"] * df["lookahead"]
        tables[name] = df
        if progress:
            cached = sum(f.attrs.get("cached", 0) for f in frames)
            print(f"{name}: {len(df)} runs ({cached} from the cache) in "
                  f"{time.perf_counter() - start:.1f} s", flush=True)
    return Studies(tables)


def failed(df):
    """Boolean Series: the sweep rows that count as a failure (error, missed goal, loop, stall).

    Parameters
    ----------
    df : pandas.DataFrame
        A :func:`ppbook.sweep` table.

    Returns
    -------
    pandas.Series
    """
    return ((df["error"] != "") | ~df["reached_goal"].astype(bool) | (df["loops"] > 0)
            | df["stagnated"].astype(bool))


def chatters(df):
    """Boolean Series: the rows whose ω sign reversals per metre exceed :data:`CHATTER`.

    Parameters
    ----------
    df : pandas.DataFrame
        A :func:`ppbook.sweep` table.

    Returns
    -------
    pandas.Series
    """
    return df["w_reversals_per_m"].astype(float) > CHATTER


def score(df, keys):
    """The score [m] of each setting on each path: the worst over the robots (ideal and lagged)
    of the RMS cross-track error, 1 m for a run that fails (:func:`failed`) or chatters
    (:func:`chatters`). Never the RMS alone.

    Parameters
    ----------
    df : pandas.DataFrame
        A sweep table with ``actuator_tau`` and the columns of ``keys``.
    keys : list of str
        The setting's columns (e.g. ``["lookahead", "waypoint_tolerance"]``).

    Returns
    -------
    pandas.Series
        Indexed by ``scenario`` and ``keys``.
    """
    bad = failed(df) | chatters(df)
    per_run = df["rms_cross_track"].astype(float).where(~bad, 1.0)
    return per_run.groupby([df["scenario"], *[df[k] for k in keys]]).max().rename("score [m]")


@dataclass(frozen=True, eq=False)
class Studies:
    """The sweep tables of notebook 06 (one DataFrame per entry of :func:`grids`).

    Parameters
    ----------
    tables : dict
        Sweep name -> DataFrame.
    """

    tables: dict

    def __getitem__(self, name):
        return self.tables[name]

    def with_robots(self, robots):
        """The same tables keeping only the runs on the robots ``robots`` (actuator lags [s]),
        e.g. ``(0.0,)`` to score on the ideal robot alone.

        Parameters
        ----------
        robots : sequence of float
            Actuator lags [s] kept.

        Returns
        -------
        Studies
        """
        keep = [float(r) for r in robots]
        require(keep, "with_robots needs at least one actuator lag, e.g. (0.0,)")
        return Studies({k: df[np.isin(df["actuator_tau"].astype(float), keep)]
                        if "actuator_tau" in df.columns else df for k, df in self.tables.items()})

    def heatmaps(self, scenario="simple"):
        """L × tolerance heat maps of the RMS error [mm] on one path: the seed law on the ideal
        and on the lagged robot, the textbook law on the ideal one (the seed's supply). Failed
        runs (loop, miss, stall) and chattering ones have their own hatched colours.

        Parameters
        ----------
        scenario : str
            One of :data:`PATHS`.

        Returns
        -------
        matplotlib Figure
        """
        from ..plots.sweeps import plot_heatmap_panels
        from ..sweeps import pivot

        df = self.tables["lt"]
        sel = df[df["scenario"] == scenario]
        panels = {}
        for law, tau in (("seed", 0.0), ("seed", LAG), ("textbook", 0.0)):
            where = dict(scenario=scenario, law=law, actuator_tau=tau)
            part = sel[(sel["law"] == law) & (sel["actuator_tau"] == tau)]
            marks = part.assign(mark=_marks(part)).pivot_table(
                index="lookahead", columns="waypoint_tolerance", values="mark", aggfunc="first")
            robot = "ideal robot" if tau == 0 else f"lag {tau:g} s"
            panels[f"{law} law, {robot}"] = (pivot(df, "lookahead", "waypoint_tolerance",
                                                   "rms_cross_track", **where), marks)
        ok = sel[~failed(sel) & ~chatters(sel)]["rms_cross_track"].to_numpy(dtype=float)
        top = float(np.nanmax(ok)) * 1e3 if ok.size else 1.0
        return plot_heatmap_panels(panels, scale=1e3, vmax=top, value_label="RMS [mm]",
                                   title=f"{scenario} path, the seed's supply: RMS cross-track "
                                         f"error [mm]")


def _marks(df):
    """Per row: "loop", "miss", "stall" (failures), "chatter" or "" (what a heat map cell shows)."""
    out = np.where(df["loops"] > 0, "loop",
                   np.where(~df["reached_goal"].astype(bool), "miss",
                            np.where(df["stagnated"].astype(bool), "stall",
                                     np.where(chatters(df), "chatter", ""))))
    return np.where(df["error"] != "", "error", out)


def cell_run(scenario, **params):
    """The run behind one cell of a sweep table: ``scenario`` simulated with ``params`` (what
    :func:`ppbook.widgets.studies.cell_explorer` draws).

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
    from ..scenario import get_scenario

    _check_parameter_names(params, "cell_run")
    return get_scenario(scenario).simulate(**params)


def _check_parameter_names(params, where: str) -> None:
    """ParameterError before any run for a name the simulator does not know."""
    from ..config import SEED_NAMES, _unknown, parameter_names
    from ..errors import ParameterError

    known = sorted({*parameter_names(), *SEED_NAMES})
    for name in params:
        if name not in known:
            raise ParameterError(f"{where}: {_unknown(name, known)}")


# ------------------------------------------------------------------------------ the seed's figures


@dataclass(frozen=True, eq=False)
class SeedFigures:
    """ppbook's runs of the seed's figures 5.12-5.21 (its paths and parameter pairs).

    Parameters
    ----------
    table : pandas.DataFrame
        One row per (path, figure, robot).
    runs : dict
        (path, panel label) -> Run on the ideal robot.
    """

    table: object
    runs: dict = field(repr=False)

    def plot(self, path="simple"):
        """The pairs of one path side by side (the seed's grafica.py figure each), ideal robot.

        Parameters
        ----------
        path : str
            One of :data:`PATHS`.
        """
        from ..plots.sweeps import plot_runs_side_by_side

        runs = {k[1]: r for k, r in self.runs.items() if k[0] == path}
        return plot_runs_side_by_side(runs, ncols=3 if len(runs) <= 3 else 2,
                                      title=f"seed section 5.10, {path} path (seed law, seed "
                                            f"supply, ideal robot)")


@cached_study
def seed_figures(**params) -> SeedFigures:
    """Simulate each of the seed's (path, L, tolerance) pairs of 5.10 with its node, on the
    ideal robot and on one with an actuator lag of :data:`LAG` s.

    Parameters
    ----------
    **params
        Further parameters by name for every run; an unknown name raises ParameterError before
        any run.

    Returns
    -------
    SeedFigures
        The table (path, figure, L [m], tolerance [m], robot, reached, loops, time [s], RMS and
        max [mm], ω reversals / m, saturated [%], score [mm]) and the ideal robot's runs.
    """
    import pandas as pd

    from ..scenario import get_scenario

    _check_parameter_names(params, "seed_figures")
    rows, runs = [], {}
    for path, pairs in SEED_PAIRS.items():
        scenario = get_scenario(path)
        for fig, L, tol in pairs:
            for tau in (0.0, LAG):
                run = scenario.simulate(**{**SEED_NODE, "actuator_tau": tau, **params},
                                        lookahead=L, waypoint_tolerance=tol)
                m = run.metrics
                if tau == 0.0:
                    runs[(path, f"fig {fig}: L = {L:g} m, tol = {tol:g} m")] = run
                rows.append({"path": path, "figure": fig, "L [m]": L, "tolerance [m]": tol,
                             "lag [s]": tau, "reached": m["reached_goal"], "loops": m["loops"],
                             "time [s]": m["time_to_goal"], "RMS [mm]": 1e3 * m["rms_cross_track"],
                             "max [mm]": 1e3 * m["max_cross_track"],
                             "w reversals / m": m["w_reversals_per_m"],
                             "saturated [%]": 100 * m["saturated_fraction"]})
    return SeedFigures(pd.DataFrame(rows), runs)


def _figure_scores(table):
    """Per (path, figure): the worst robot's RMS [mm], 1000 mm for a failed or chattering run."""
    bad = ~table["reached"] | (table["loops"] > 0) | (table["w reversals / m"] > CHATTER)
    return table["RMS [mm]"].where(~bad, 1000.0).groupby(
        [table["path"], table["figure"]]).max().rename("score [mm]")


# ------------------------------------------------------------------------------ small-L oscillation


@cached_study
def sampled_stability_limit(v=RobotParams.max_speed, law="seed", dt=0.05, *, lo=0.005, hi=1.0) -> float:
    """Smallest L [m] whose sampled (20 Hz) linear loop is stable, by bisection (seed 5.5).

    :func:`ppbook.analysis.discretise` of :func:`ppbook.analysis.pure_pursuit_linear_model`;
    below this L the linear model predicts a growing oscillation. Cached (a study): the models
    need python-control, whose import costs a notebook kernel more than the bisection.

    Parameters
    ----------
    v : float
        Speed [m/s].
    law : {"seed", "textbook"}
        The control law.
    dt : float
        Control period [s] (0.05: the seed's 20 Hz).
    lo, hi : float
        The bracket of L [m] searched; ``hi`` must be stable (``lo`` is returned when it is
        stable too).

    Returns
    -------
    float
        L [m].
    """
    from ..analysis import discretise, pure_pursuit_linear_model

    def stable(L):
        return discretise(pure_pursuit_linear_model(v, L, law), dt).stable

    require(stable(hi), f"the sampled loop is unstable even at L = {hi} m")
    if stable(lo):
        return lo
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if stable(mid) else (mid, hi)
    return hi


@cached_study
def sampled_loops_stable(speed, models, dt=0.05) -> list:
    """Whether the sampled linear loop of each ``(law, L [m])`` of ``models`` is stable at
    ``speed`` [m/s] with control period ``dt`` [s] (:func:`ppbook.analysis.discretise` of
    :func:`ppbook.analysis.pure_pursuit_linear_model`). Cached (a study): the models need
    python-control, whose import costs a notebook kernel more than the models.

    Parameters
    ----------
    speed : float
        [m/s].
    models : list of (str, float)
        (law, L [m]) pairs.
    dt : float
        [s].

    Returns
    -------
    list
        One ``stable`` flag per model, in order.
    """
    from ..analysis import discretise, pure_pursuit_linear_model

    return [discretise(pure_pursuit_linear_model(speed, L, law), dt).stable for law, L in models]


def oscillation_table(studies: Studies, *, speed=RobotParams.max_speed):
    """Small L against the linear model (seed 5.5, figure 5.14; notebook 05's model), from the
    ``oscillation`` sweep: per law, supply and L the sampled model's stability (its limit:
    :func:`sampled_stability_limit`) and the simulated ω reversals per metre on the simple path
    for each actuator lag of :data:`LAGS` (0: the ideal robot), with the share of saturated
    commands.

    Parameters
    ----------
    studies : Studies
        :func:`run_studies`.
    speed : float
        Speed of the linear model [m/s] (the runs' ``speed_normal``).

    Returns
    -------
    pandas.DataFrame
        One row per (law, supply, L).
    """
    import pandas as pd

    df = studies["oscillation"]
    groups = list(df.groupby(["law", "target", "lookahead"], sort=False))
    stable = sampled_loops_stable(speed, [(law, L) for (law, _, L), _ in groups])
    rows = []
    for ((law, target, L), g), model_stable in zip(groups, stable):
        by_tau = g.set_index("actuator_tau")
        rows.append({"law": law, "supply": target, "L [m]": L, "model stable": model_stable,
                     **{f"ω rev/m, lag {tau:g} s": by_tau.loc[tau, "w_reversals_per_m"]
                        for tau in LAGS},
                     "saturated [%], ideal": 100 * by_tau.loc[0.0, "saturated_fraction"]})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ loops (fig 5.10)


def curvature_shortfall(run) -> float:
    """Median ratio of the commanded curvature ω/v to the curvature 2·dy/d² of the arc through
    the held target (d: the robot-target distance), over controlled ticks that turn (seed 5.5).

    Parameters
    ----------
    run : Run
        A simulated run.

    Returns
    -------
    float
        The median ratio [-]; below 1 the robot turns too gently to reach the target.
    """
    log = run.log[~run.log["stop"]]
    d2 = (log["target_x"] - log["x"]) ** 2 + (log["target_y"] - log["y"]) ** 2
    v = log["v"].replace(0.0, np.nan)
    needed = 2.0 * log["dy"] / d2
    ok = (needed.abs() > 0.05) & v.notna()
    return float(np.median((log["w"] / v)[ok] / needed[ok]))


@cached_study
def loop_explanation(lookahead=0.2, tolerance=0.05, *, path="l_path"):
    """Figure 5.10 in ppbook: both laws with the seed's supply on ``path``: loops, the curvature
    ratio (:func:`curvature_shortfall`) and the law's gain against the textbook's.

    Parameters
    ----------
    lookahead : float
        L [m].
    tolerance : float
        ``waypoint_tolerance`` [m].
    path : str or Scenario
        The path simulated.

    Returns
    -------
    pandas.DataFrame
        One row per law.
    """
    import pandas as pd

    from ..scenario import get_scenario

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
        A sweep table (``waypoint_tolerance`` [m], ``reached_goal``, ``loops``, ``error`` and
        the columns of ``by``).
    by : sequence of str
        The columns that form the groups.

    Returns
    -------
    pandas.Series
        Indexed by ``by``, named "min loop-free tolerance [m]".
    """
    ok = df[~failed(df)]
    out = ok.groupby(list(by))["waypoint_tolerance"].min()
    full = df.groupby(list(by))["waypoint_tolerance"].min() * np.nan
    return out.combine_first(full).rename("min loop-free tolerance [m]")


def loop_counts(studies: Studies):
    """Looping runs of the ``lt`` sweep per law and robot, overall and in the seed's figure-5.10
    corner (L >= 0.5 m, tolerance <= 0.02 m), and the most loops of one run.

    Parameters
    ----------
    studies : Studies
        :func:`run_studies`.

    Returns
    -------
    pandas.DataFrame
    """
    df = studies["lt"]
    corner = (df["lookahead"] >= 0.5) & (df["waypoint_tolerance"] <= 0.02)
    out = df.assign(looping=df["loops"] > 0, corner_looping=(df["loops"] > 0) & corner,
                    corner=corner)
    g = out.groupby(["law", "actuator_tau"])
    return g.agg(**{"runs": ("looping", "size"), "looping runs": ("looping", "sum"),
                    "runs in the 5.10 corner": ("corner", "sum"),
                    "looping there": ("corner_looping", "sum"),
                    "most loops of one run": ("loops", "max")}).reset_index().rename(
        columns={"actuator_tau": "lag [s]"})


# ------------------------------------------------------------------------------ points per L


def _reversals_last_metre(run) -> int:
    """ω sign reversals over the last metre driven before the stop."""
    log = run.log[~run.log["stop"]]
    x, y, w = (log[c].to_numpy() for c in ("x", "y", "w"))
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    sign = np.sign(w[s >= s[-1] - 1.0])
    sign = sign[sign != 0]
    return int(np.count_nonzero(np.diff(sign)))


@cached_study
def end_oscillation_table(ppm=PPM_GRID, *, lookahead=LP_L, paths=PATHS, taus=(0.0, LAG)):
    """Figure 5.11 measured: at a fixed L, per points per metre and actuator lag, the ω sign
    reversals in the last metre before the stop and the overshoot past the goal [mm] (the seed's
    node).

    Parameters
    ----------
    ppm : sequence of float
        Points per metre [1/m] (``escala_npoints``).
    lookahead : float
        L [m], fixed.
    paths : sequence of str
        The paths simulated.
    taus : sequence of float
        Actuator lags [s] (0: the ideal robot).

    Returns
    -------
    pandas.DataFrame
        One row per (path, lag, points per metre).
    """
    import pandas as pd

    from ..scenario import get_scenario

    rows = []
    for path in paths:
        s = get_scenario(path)
        for tau, n in ((tau, n) for tau in taus for n in ppm):
            run = s.simulate(**SEED_NODE, lookahead=lookahead, points_per_m=n,
                             waypoint_tolerance=0.05, actuator_tau=tau)
            m = run.metrics
            rows.append({"path": path, "lag [s]": tau, "points per m": n,
                         "points per L": n * lookahead,
                         "reached": m["reached_goal"], "loops": m["loops"],
                         "w reversals, last metre": _reversals_last_metre(run),
                         "w reversals / m (whole run)": m["w_reversals_per_m"],
                         "past the goal [mm]": 1e3 * m["past_goal"]})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ the end of the path


@cached_study
def stopping_table(taus=(0.0, LAG, 0.1, 0.2), *, path="simple", **params):
    """The seed's 5.9: after the stop the robot rolls on ("por la inercia"): distance driven
    after the stop signal [m] and position past the goal [m] per actuator lag τ [s], against
    the first-order lag's coasting distance v·τ.

    Parameters
    ----------
    taus : sequence of float
        Actuator lags τ [s], one row each.
    path : str or Scenario
        The path simulated.
    **params
        Further parameters by name, overriding the seed's node; an unknown name raises
        ParameterError before any run.

    Returns
    -------
    pandas.DataFrame
    """
    import pandas as pd

    from ..scenario import get_scenario

    _check_parameter_names(params, "stopping_table")
    scenario = get_scenario(path)
    rows = []
    for tau in taus:
        run = scenario.simulate(**{**SEED_NODE, **params}, actuator_tau=tau)
        log = run.log
        v_stop = float(log["v_actual"].to_numpy()[int(np.argmax(log["stop"].to_numpy()))])
        rows.append({"actuator lag [s]": tau, "speed at the stop [m/s]": v_stop,
                     "predicted v·tau [mm]": 1e3 * v_stop * tau,
                     "driven after the stop [mm]": 1e3 * run.metrics["stop_travel"],
                     "past the goal [mm]": 1e3 * run.metrics["past_goal"]})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ adaptive L, tuner


def simulate_scheduled(scenario, *, l_max=0.5, l_min=0.1, gain=1.0, **params):
    """Simulate ``scenario`` with the curvature-adaptive L of
    :func:`ppbook.controllers.curvature_lookahead` (the idea closing the seed's 5.10).

    Parameters
    ----------
    scenario : Scenario
    l_max, l_min : float
        The longest and shortest L [m].
    gain : float
        ``curvature_gain`` [-] (0: a fixed L = ``l_max``).
    **params
        Any other parameter by name; an unknown name raises ParameterError before the run.

    Returns
    -------
    Run
    """
    _check_parameter_names(params, "simulate_scheduled")
    return scenario.simulate(**params, lookahead=l_max, curvature_gain=gain,
                             curvature_min_lookahead=l_min)


def adaptive_vs_fixed(studies: Studies, *, l_max=0.5, gain=2.0, tolerance=0.05):
    """The curvature-adaptive L (l_min 0.1 m) against a fixed L = ``l_max`` and the fixed
    0.1 m, on the seed's paths and the held-out ones (the seed's node, from the sweeps).

    Parameters
    ----------
    studies : Studies
        :func:`run_studies`.
    l_max : float
        The adaptive L's longest L [m] (a value of :data:`ADAPTIVE_GRID`).
    gain : float
        ``curvature_gain`` [-] (a value of :data:`ADAPTIVE_GRID`).
    tolerance : float
        ``waypoint_tolerance`` [m].

    Returns
    -------
    pandas.DataFrame
        Per path and setting: reached, loops, RMS [mm], ω reversals / m, ideal and lagged robot.
    """
    import pandas as pd

    fixed = _concat([studies["lt"], studies["held_out"]])
    fixed = fixed[(fixed["law"] == "seed") & fixed["curvature_gain"].isna()] \
        if "curvature_gain" in fixed.columns else fixed[fixed["law"] == "seed"]
    adaptive = _concat([studies["adaptive"], studies["held_out"]])
    adaptive = adaptive[adaptive["curvature_gain"] == gain]
    rows = []
    for label, df, L in ((f"fixed L = {l_max:g} m", fixed, l_max), ("fixed L = 0.1 m", fixed, 0.1),
                         (f"adaptive 0.1..{l_max:g} m, gain {gain:g}", adaptive, l_max)):
        sel = df[(df["lookahead"] == L) & (df["waypoint_tolerance"] == tolerance)]
        for _, r in sel.iterrows():
            rows.append({"path": r["scenario"], "L": label, "lag [s]": r["actuator_tau"],
                         "reached": r["reached_goal"], "loops": r["loops"],
                         "RMS [mm]": 1e3 * r["rms_cross_track"],
                         "w reversals / m": r["w_reversals_per_m"],
                         "time [s]": r["time_to_goal"]})
    return pd.DataFrame(rows).sort_values(["path", "lag [s]", "L"], kind="stable",
                                          ignore_index=True)


def held_out_scenarios():
    """Paths the tuner never sees: the seed's planner query, a zigzag and a hairpin.

    Returns
    -------
    list of Scenario
    """
    from ..scenario import Scenario, get_scenario

    return [get_scenario("seed_query"),
            Scenario("zigzag", waypoints=((0, 0), (1.2, 0.6), (2.4, 0), (3.6, 0.6), (4.8, 0))),
            Scenario("hairpin", waypoints=((0, 0), (2.5, 0), (3.2, 0.6), (2.5, 1.2), (0, 1.2)))]


def _robust(table, names):
    """Each cell's score as its worst with the next smaller value of each of ``names``
    (a missing neighbour counts as a failure): the margin of the robust tuner."""
    worst = table.copy()
    for n in names:
        level = table.index.names.index(n)
        values = sorted(table.index.get_level_values(n).unique())
        smaller = {v: values[i - 1] if i else None for i, v in enumerate(values)}
        for key in table.index:
            k = list(key)
            if smaller[k[level]] is None:
                worst[key] = max(worst[key], 1.0)
                continue
            k[level] = smaller[k[level]]
            worst[key] = max(worst[key], table.get(tuple(k), 1.0))
    return worst


def tune(studies: Studies, *, robust=False, kind="fixed"):
    """The setting with the best mean :func:`score` over the seed's three paths (5.10's closing
    idea), chosen on the sweep grids: a fixed (L, tolerance) or the adaptive (l_max, gain,
    tolerance). ``robust`` scores each cell by its worst with the next smaller L (or l_max) and
    the next smaller tolerance of the grid, a margin from the looping region.

    Parameters
    ----------
    studies : Studies
        :func:`run_studies` (``lt`` and ``adaptive``).
    robust : bool
        Keep the margin.
    kind : {"fixed", "adaptive"}
        What is tuned.

    Returns
    -------
    dict
        The setting's values by parameter name, and ``train score [m]``.
    """
    require(kind in ("fixed", "adaptive"), f"kind must be 'fixed' or 'adaptive', got {kind!r}")
    if kind == "fixed":
        df = studies["lt"][studies["lt"]["law"] == "seed"]
        names = ["lookahead", "waypoint_tolerance"]
    else:
        df = studies["adaptive"]
        names = ["lookahead", "curvature_gain", "waypoint_tolerance"]
    per_path = score(df, names)
    mean = per_path.groupby(level=names).mean()
    if robust:
        mean = _robust(mean, ["lookahead", "waypoint_tolerance"])
    best = mean.idxmin()
    return {**dict(zip(names, best)), "train score [m]": float(mean[best])}


def held_out_comparison(studies: Studies):
    """Tuned on the seed's three paths, scored on :func:`held_out_scenarios`: the seed's pair,
    the tuned pair, the same with a margin, the adaptive L with a margin, and (a bound) the pair
    tuned on each held-out path itself. Returns (table, settings).

    Parameters
    ----------
    studies : Studies
        :func:`run_studies`.

    Returns
    -------
    table : pandas.DataFrame
        Per (held-out path, setting): the values, failed runs (one per robot), the worst
        robot's RMS [mm], ω
        reversals / m and the :func:`score` [m].
    settings : dict
        ``tuned``, ``robust``, ``adaptive``: the settings of :func:`tune`.
    """
    import pandas as pd

    ho = studies["held_out"]
    fixed_rows = ho[ho["curvature_gain"].isna()] if "curvature_gain" in ho.columns else ho
    adaptive_rows = ho[ho["curvature_gain"].notna()]
    settings = {"tuned": tune(studies), "robust": tune(studies, robust=True),
                "adaptive": tune(studies, robust=True, kind="adaptive")}
    fixed_names = ["lookahead", "waypoint_tolerance"]
    adaptive_names = ["lookahead", "curvature_gain", "waypoint_tolerance"]
    fixed_score = score(fixed_rows, fixed_names)
    own = fixed_score.groupby(level="scenario").idxmin()
    rows = []
    for s in held_out_scenarios():
        candidates = ((SEED_LABEL, fixed_rows, fixed_names,
                       {"lookahead": SEED_PAIR[0], "waypoint_tolerance": SEED_PAIR[1]}),
                      ("tuned (no margin)", fixed_rows, fixed_names, settings["tuned"]),
                      ("tuned with a margin", fixed_rows, fixed_names, settings["robust"]),
                      ("adaptive L, with a margin", adaptive_rows, adaptive_names,
                       settings["adaptive"]),
                      ("tuned on this path", fixed_rows, fixed_names,
                       dict(zip(fixed_names, own[s.name][1:]))))
        for label, df, names, values in candidates:
            sel = df[df["scenario"] == s.name]
            for n in names:
                sel = sel[np.isclose(sel[n].astype(float), values[n])]
            require(len(sel) >= 1 and sel["actuator_tau"].is_unique,
                    f"held-out grid lacks {label} {values} on {s.name}")
            bad = failed(sel) | chatters(sel)
            rows.append({"held-out path": s.name, "setting": label,
                         "values": ", ".join(f"{_SHORT[n]} {values[n]:g}" for n in names),
                         "failed runs": int(bad.sum()),
                         "loops (most)": int(sel["loops"].max()),
                         "RMS worst [mm]": 1e3 * float(sel["rms_cross_track"].max()),
                         "ω rev/m (max)": float(sel["w_reversals_per_m"].max()),
                         "score [m]": float(np.where(bad, 1.0, sel["rms_cross_track"]).max())})
    return pd.DataFrame(rows), settings


#: the label of the seed's own pair in the held-out table
SEED_LABEL = "seed's pair"
_SHORT = {"lookahead": "L", "waypoint_tolerance": "tol", "curvature_gain": "gain"}


def best_pairs(studies: Studies):
    """The best (L, tolerance) per path for the seed's node by :func:`score` (the ideal and the
    lagged robot), beside the pick of the RMS alone on the ideal robot.

    Parameters
    ----------
    studies : Studies
        :func:`run_studies`.

    Returns
    -------
    pandas.DataFrame
        One row per (path, criterion).
    """
    import pandas as pd

    df = studies["lt"]
    rows = []
    for (path, law), g in df[df["law"] == "seed"].groupby(["scenario", "law"]):
        s = score(g, ["lookahead", "waypoint_tolerance"]).droplevel("scenario")
        ideal = g[g["actuator_tau"] == 0.0]
        clean = ideal[~failed(ideal)]
        rms_only = clean.loc[clean["rms_cross_track"].idxmin()]
        for label, (L, tol) in (("score (failures, chatter, lag)", s.idxmin()),
                                ("RMS alone (ideal robot)",
                                 (rms_only["lookahead"], rms_only["waypoint_tolerance"]))):
            cell = ideal[(ideal["lookahead"] == L) & (ideal["waypoint_tolerance"] == tol)].iloc[0]
            rows.append({"path": path, "criterion": label, "L [m]": L,
                         "tolerance [m]": tol, "RMS ideal [mm]": 1e3 * cell["rms_cross_track"],
                         "w reversals / m (ideal)": cell["w_reversals_per_m"],
                         "score [mm]": 1e3 * s[(L, tol)]})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ findings


def findings(studies: Studies | None = None, *, figures=None, loops=None, end_table=None,
             stopping=None, end_osc=None, comparison=None, robots=(0.0, LAG)):
    """Notebook 06's findings table: each of :data:`CLAIMS` tested on the notebook's results.

    Called with no arguments it computes everything (the sweeps come from the cache after the
    first run); the notebook passes what it has already computed.

    Parameters
    ----------
    studies : Studies, optional
        :func:`run_studies`.
    figures : SeedFigures, optional
        :func:`seed_figures`.
    loops : pandas.DataFrame, optional
        :func:`loop_explanation`.
    end_table : pandas.DataFrame, optional
        :func:`end_of_path_table`.
    stopping : pandas.DataFrame, optional
        :func:`stopping_table`.
    end_osc : pandas.DataFrame, optional
        :func:`end_oscillation_table`.
    comparison : pandas.DataFrame, optional
        The table of :func:`held_out_comparison` (on ``robots``; default computed from
        ``studies``).
    robots : sequence of float
        The actuator lags [s] every score and every lag-dependent measure uses (default the
        ideal robot and :data:`LAG`; ``(0.0,)``: the ideal robot alone, as in
        :func:`lag_sensitivity`). ``stop_inertia`` and the overshoot use the largest.

    Returns
    -------
    FindingsTable
    """
    studies = (run_studies(progress=False) if studies is None else studies).with_robots(robots)
    lag = max(float(r) for r in robots)
    figures = seed_figures() if figures is None else figures
    loops = loop_explanation() if loops is None else loops
    end_table = end_of_path_table() if end_table is None else end_table
    stopping = stopping_table() if stopping is None else stopping
    end_osc = end_oscillation_table() if end_osc is None else end_osc
    comparison = held_out_comparison(studies)[0] if comparison is None else comparison
    c = CLAIMS_BY_KEY
    out = []

    t = figures.table[np.isin(figures.table["lag [s]"], robots)]
    ideal = t[t["lag [s]"] == 0.0]
    simple = ideal[ideal["path"] == "simple"].set_index("L [m]")
    big, mid = simple.loc[1.0, "RMS [mm]"], simple.loc[0.2, "RMS [mm]"]
    lt = studies["lt"]
    eq = lt[(lt["law"] == "seed") & (lt["actuator_tau"] == 0.0) & (lt["scenario"] == "simple")
            & np.isclose(lt["waypoint_tolerance"], SEED_PAIR[1])].set_index("lookahead")
    out.append(c["large_L_error"].test(
        big / mid, f"RMS {big:.1f} mm at L = 1.0 m, {mid:.1f} mm at L = 0.2 m (ideal robot; the "
                   f"figures' tolerances differ); at the same tolerance {SEED_PAIR[1]:g} m "
                   f"{1e3 * eq.loc[1.0, 'rms_cross_track']:.1f} vs "
                   f"{1e3 * eq.loc[0.2, 'rms_cross_track']:.1f} mm"))

    curvy = ideal[ideal["path"] == "curvy"].set_index("L [m]")["RMS [mm]"]
    out.append(c["curvy_small_L"].test(bool(max(curvy[0.14], curvy[0.2]) < curvy[0.35]),
                                       "RMS " + ", ".join(f"L = {k:g} m: {v:.1f} mm"
                                                          for k, v in curvy.items())))

    sd = lt[(lt["law"] == "seed") & np.isclose(lt["waypoint_tolerance"], 0.05)]
    cases, rate = [], {}
    for (path, tau), g in sd.groupby(["scenario", "actuator_tau"]):
        r = g.set_index("lookahead")["w_reversals_per_m"]
        rate[(path, tau)] = (r[L_GRID[0]], r[0.2])
        cases.append(r[L_GRID[0]] > CHATTER >= r[0.2])
    out.append(c["small_L_oscillates"].test(
        float(np.mean(cases)), "ω reversals/m at L = {:g} / 0.2 m: ".format(L_GRID[0]) + "; ".join(
            f"{p} {'lag' if tau else 'ideal'} {a:.1f} / {b:.2f}" for (p, tau), (a, b) in rate.items()),
        fmt="{:.2f}"))

    need = min_loop_free_tolerance(lt, by=("law", "actuator_tau", "scenario", "lookahead"))
    grows = {}
    for (law, tau, path), g in need.groupby(level=["law", "actuator_tau", "scenario"]):
        g = g.droplevel(["law", "actuator_tau", "scenario"]).fillna(np.inf)
        grows[(law, tau, path)] = bool(g[g.index >= 1.0].min() > g[g.index <= 0.2].max())
    seed_cases = [v for k, v in grows.items() if k[0] == "seed"]
    tb_cases = [v for k, v in grows.items() if k[0] == "textbook"]
    sd_loops = lt[(lt["law"] == "seed") & (lt["loops"] > 0)]
    zero = int((sd_loops["waypoint_tolerance"] == 0).sum())
    out.append(c["large_L_needs_tolerance"].test(
        float(np.mean(seed_cases)),
        f"{sum(seed_cases)} of {len(seed_cases)}; the seed's node loops in {len(sd_loops)} runs, "
        f"{zero} of them at tolerance 0 (at every L); the textbook law with the seed's supply: "
        f"{sum(tb_cases)} of {len(tb_cases)} paths", fmt="{:.2f}"))

    lx = loops.set_index("law")
    tb_ratio = lx.loc["textbook", "median curvature commanded / needed"]
    sd_ratio = lx.loc["seed", "median curvature commanded / needed"]
    out.append(c["textbook_loops"].test(
        bool(lx.loc["textbook", "loops"] > 0 and lx.loc["seed", "loops"] == 0
             and tb_ratio < 1 < sd_ratio),
        f"loops: textbook {int(lx.loc['textbook', 'loops'])}, seed {int(lx.loc['seed', 'loops'])};"
        f" commanded / needed curvature {tb_ratio:.2f} vs {sd_ratio:.2f} (the seed law's gain is "
        f"1/v = {lx.loc['seed', 'gain vs textbook']:.1f}x)"))

    lp = studies["lp"]
    changes, sparse_rev, dense_rev = [], [], []
    for (_, law, target), g in lp.groupby(["scenario", "law", "target"]):
        g = g.set_index("points_per_L")
        ref = g["rms_cross_track"].loc[g.index.max()]
        near = g[(g.index >= 10) & (g.index < g.index.max())]["rms_cross_track"]
        changes.append(bool((np.abs(near - ref) <= 0.002).all()))
        if law == "seed" and target == "seed":
            sparse_rev += g[g.index < 1]["w_reversals_per_m"].tolist()
            dense_rev += g[g.index >= 10]["w_reversals_per_m"].tolist()
    others = lp[~((lp["law"] == "seed") & (lp["target"] == "seed")) & (lp["points_per_L"] < 1)]
    out.append(c["ten_points_per_L"].test(
        float(np.mean(changes)), f"{sum(changes)} of {len(changes)} cases (L = {LP_L:g} m)"))
    rs, rd = float(np.median(sparse_rev)), float(np.median(dense_rev))
    out.append(c["sparse_oscillates"].test(
        rs / rd if rd > 0 else math.inf,
        f"median {rs:.2f} reversals/m below 1 point per L, {rd:.2f} at >= 10 points per L "
        f"(L = {LP_L:g} m); the other law and supply pairs below 1 point per L: median "
        f"{float(others['w_reversals_per_m'].median()):.2f}", fmt="{:.2f}"))

    e0, e1 = end_osc[end_osc["lag [s]"] == 0.0], end_osc[end_osc["lag [s]"] == lag]
    es = float(e0[e0["points per L"] < 1]["w reversals, last metre"].median())
    ed = float(e0[e0["points per L"] >= 10]["w reversals, last metre"].median())
    past = e1["past the goal [mm]"]
    out.append(c["end_oscillation"].test(
        (es + 1) / (ed + 1), f"median reversals in the last metre {es:.1f} below 1 point per L, "
                             f"{ed:.1f} at >= 10 (ideal robot); lag {lag:g} s: it comes to rest "
                             f"between {past.min():.0f} and {past.max():.0f} mm past the goal "
                             f"(negative: short of it, within the goal tolerance)",
        fmt="{:.2f}"))

    sp = min_loop_free_tolerance(studies["speed"], by=("law", "scenario", "speed_normal"))
    trend, grows = {}, []
    for (law, path), g in sp.fillna(np.inf).groupby(level=["law", "scenario"]):
        g = g.droplevel(["law", "scenario"]).sort_index()
        trend[(law, path)] = (g.iloc[0], g.iloc[-1])
        if law == "seed":
            grows.append(bool(g.iloc[-1] > g.iloc[0]))
    out.append(c["speed_tolerance"].test(
        float(np.mean(grows)), "smallest loop-free tolerance, slowest -> fastest (inf: none "
        f"within the grid's {1e3 * max(SPEED_TOL_GRID):g} mm): " + ", ".join(
            f"{law} law {path} {1e3 * a:.0f} -> {1e3 * b:.0f} mm"
            for (law, path), (a, b) in trend.items()), fmt="{:.2f}"))

    me = studies["method"]
    key = ["scenario", "law", "target", "lookahead"]
    a = me[me["method"] == "seed"].set_index(key)
    b = me[me["method"] == "linear"].set_index(key).loc[a.index]
    rms_wins = a["rms_cross_track"] < b["rms_cross_track"]
    effort_wins = a["control_effort"] < b["control_effort"]
    out.append(c["splines_track_better"].test(
        float(rms_wins.mean()), f"RMS: {int(rms_wins.sum())} of {len(rms_wins)}; control effort "
                                f"{int(effort_wins.sum())}, both {int((rms_wins & effort_wins).sum())}"))

    missed = end_table[~end_table["adaptive end L"] & ~end_table["reached goal"]]["L [m]"].tolist()
    out.append(c["large_L_stalls"].test(
        None, f"without the end adaptation the goal is missed at L = "
              f"{', '.join(f'{v:g}' for v in missed) or 'none'} of "
              f"{', '.join(f'{v:g}' for v in end_table['L [m]'].unique())} m"))

    st = stopping.set_index("actuator lag [s]")
    out.append(c["stop_inertia"].test(
        float(st.loc[lag, "driven after the stop [mm]"]), f"at lag {lag:g} s; " + "; ".join(
            f"lag {k:g} s: {r['driven after the stop [mm]']:.1f} mm (v·τ {r['predicted v·tau [mm]']:.1f})"
            for k, r in st.iterrows()) + f"; at lag {lag:g} s it comes to rest "
            f"{st.loc[lag, 'past the goal [mm]']:+.0f} mm past the goal point (negative: short of "
            f"it; the stop fires within the goal tolerance)", fmt="{:.1f}"))

    s = score(lt[lt["law"] == "seed"], ["lookahead", "waypoint_tolerance"])
    mean = s.groupby(level=["lookahead", "waypoint_tolerance"]).mean()
    best = mean.idxmin()
    seed_mean = float(mean[SEED_PAIR])
    ideal_lt = lt[(lt["law"] == "seed") & (lt["actuator_tau"] == 0.0)]
    s0 = score(ideal_lt, ["lookahead", "waypoint_tolerance"])
    m0 = s0.groupby(level=["lookahead", "waypoint_tolerance"]).mean()
    pair = sd[np.isclose(sd["lookahead"], SEED_PAIR[0])]
    out.append(c["seed_pair_good"].test(
        seed_mean / float(mean[best]),
        f"seed's pair {1e3 * seed_mean:.1f} mm, best pair L = {best[0]:g} m, tol = {best[1]:g} m "
        f"{1e3 * float(mean[best]):.1f} mm; the seed's pair's ω reversals/m (chatter above "
        f"{CHATTER:g}): " + ", ".join(f"{r['scenario']} lag {r['actuator_tau']:g} s "
                                      f"{r['w_reversals_per_m']:.2f}" for _, r in pair.iterrows())
        + f"; on the ideal robot alone the ratio is {float(m0[SEED_PAIR]) / float(m0.min()):.2f}",
        fmt="{:.2f}"))

    fs = _figure_scores(t).loc["demanding"]
    f0 = _figure_scores(ideal).loc["demanding"]
    out.append(c["demanding_fig_5_20"].test(
        bool(fs.idxmin() == "5.20"),
        "score (worst robot's RMS) " + ", ".join(f"fig {k} {v:.1f} mm" for k, v in fs.items())
        + f" (1000: fails); on the ideal robot alone the best is fig {f0.idxmin()}"))

    cm = comparison.groupby("setting")["score [m]"].mean()
    out.append(c["adaptive_beats_fixed"].test(
        bool(cm["adaptive L, with a margin"] < cm["tuned with a margin"]),
        f"mean held-out score: adaptive {1e3 * cm['adaptive L, with a margin']:.1f} mm, fixed "
        f"with a margin {1e3 * cm['tuned with a margin']:.1f} mm"))
    fails = comparison.groupby("setting")["failed runs"].sum()
    out.append(c["tuned_transfers"].test(
        bool(cm["tuned (no margin)"] <= cm["seed's pair"]),
        f"mean score {1e3 * cm['tuned (no margin)']:.1f} vs {1e3 * cm[SEED_LABEL]:.1f} mm; "
        f"failed runs {int(fails['tuned (no margin)'])} vs {int(fails[SEED_LABEL])}"))
    rob = comparison[comparison["setting"] == "tuned with a margin"].set_index("held-out path")
    ref = comparison[comparison["setting"] == SEED_LABEL].set_index("held-out path")
    better = rob["score [m]"] < ref.loc[rob.index, "score [m]"]
    out.append(c["robust_beats_seed"].test(
        float(better.mean()), "; ".join(
            f"{p}: {1e3 * rob.loc[p, 'score [m]']:.0f} vs {1e3 * ref.loc[p, 'score [m]']:.0f} mm"
            for p in rob.index) + " (1000 mm: a failure)"))
    return findings_table(out)


def lag_sensitivity(studies: Studies, *, figures=None, loops=None, end_table=None,
                    stopping=None, end_osc=None):
    """The verdicts that depend on the lagged robot, scored on the ideal robot alone and on both
    robots (ideal and :data:`LAG` s): how much of each conclusion the chosen lag decides.

    Parameters
    ----------
    studies : Studies
        :func:`run_studies`.
    figures, loops, end_table, stopping, end_osc : optional
        As for :func:`findings` (computed when absent; the held-out comparison is recomputed
        per set of robots from the cached sweeps).

    Returns
    -------
    pandas.DataFrame
        One row per claim whose verdict or measured value differs between the two scorings:
        its measured value (before the detail) and verdict for each.
    """
    import pandas as pd

    done = dict(figures=figures, loops=loops, end_table=end_table, stopping=stopping,
                end_osc=end_osc)
    tables = [findings(studies, robots=r, **done) for r in ((0.0,), (0.0, LAG))]
    rows = []
    for a, b in zip(*tables):
        va, vb = a.measured.split("; ")[0], b.measured.split("; ")[0]
        if (a.verdict, va) != (b.verdict, vb):
            rows.append({"claim": a.key, "ideal robot: measured": va,
                         "ideal robot: verdict": a.verdict, f"+ lag {LAG:g} s: measured": vb,
                         f"+ lag {LAG:g} s: verdict": b.verdict})
    return pd.DataFrame(rows)


__all__ = ["CLAIMS", "SEED_NODE", "SEED_PAIRS", "SEED_PAIR", "PATHS", "LAG", "CHATTER", "grids",
           "cache_dir", "run_studies", "Studies", "failed", "chatters", "score", "cell_run",
           "SeedFigures", "seed_figures", "sampled_stability_limit", "sampled_loops_stable",
           "oscillation_table",
           "curvature_shortfall", "loop_explanation", "min_loop_free_tolerance", "loop_counts",
           "end_oscillation_table", "end_of_path_table", "stopping_table", "simulate_scheduled",
           "adaptive_vs_fixed", "held_out_scenarios", "tune", "held_out_comparison",
           "best_pairs", "findings", "lag_sensitivity"]
