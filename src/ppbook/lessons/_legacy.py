"""The findings each notebook ends with, computed: one function per notebook.

``findings_00()`` ... ``findings_08()`` each return a list of :class:`ppbook.findings.Finding`
(claim, measured value, verdict) decided from numbers computed by ppbook; a notebook shows
``pp.findings_table(findings_XX(...))`` as its last table, passing the results it already
computed, and ``tests/test_findings.py`` calls the same functions and asserts each verdict, so a
change of the code that changes a conclusion fails CI. Called with no arguments, a function
computes everything it needs (the small sizes of the notebooks' fast mode).
"""

from __future__ import annotations

import numpy as np

from ..findings import Finding, verdict

#: the mission of notebook 00 (default map, seed costmap)
MISSION = ((-5.5, -4.5), (-5.5, 6.2))
#: the query of notebook 01's planner comparison
QUERY_01 = ((-5.5, -4.5), (6.5, 7.0))
#: the seed's example query (figure 3.4), used by notebooks 01, 02 and 07
SEED_QUERY = ((0.0, 0.0), (1.0, 3.0))
#: the demonstration path of notebook 02, section 3 (a run of monotone points)
BEST_TRIPLES_DEMO = ((0.0, 0.0), (1.0, 1.6), (2.0, 1.9), (3.0, 2.0), (3.5, 3.0))
#: the Burger's half-width [m] (0.178 m wide)
BURGER_HALF_WIDTH = 0.089


def _seed_costmap():
    from ..costmap import seed_costmap
    from ..maps import load_map

    return seed_costmap(load_map("default"))


# ------------------------------------------------------------------------------------ 00


def lookahead_sweep(plan, gridmap, lookaheads=(0.2, 0.5, 1.0)):
    """Run metrics of the default pure pursuit at several L on one plan (notebook 00's table).

    Parameters
    ----------
    plan : Plan
    gridmap : GridMap
    lookaheads : sequence of float
        L [m].

    Returns
    -------
    pandas.DataFrame
        One row per L: time_to_goal, rms_cross_track, max_cross_track, min_clearance,
        w_sign_reversals, reached_goal.
    """
    import pandas as pd

    from ..sim import simulate

    keys = ["reached_goal", "time_to_goal", "rms_cross_track", "max_cross_track", "min_clearance",
            "w_sign_reversals"]
    rows = {L: {k: simulate(plan, gridmap=gridmap, lookahead=L).metrics[k] for k in keys}
            for L in lookaheads}
    return pd.DataFrame(rows).T.rename_axis("L [m]")


def findings_00(run=None, sweep=None):
    """Notebook 00: the default mission, and what L does to it.

    Parameters
    ----------
    run : Run, optional
        The default run on the mission (computed when None).
    sweep : pandas.DataFrame, optional
        :func:`lookahead_sweep` of the mission (computed when None).
    """
    from ..costmap import seed_costmap
    from ..maps import load_map
    from ..planning import plan
    from ..sim import simulate

    if run is None or sweep is None:
        gridmap = load_map("default")
        mission = plan(seed_costmap(gridmap), *MISSION)
        run = simulate(mission, gridmap=gridmap) if run is None else run
        sweep = lookahead_sweep(mission, gridmap) if sweep is None else sweep
    m = run.metrics
    rms = sweep["rms_cross_track"].astype(float)
    return [
        Finding("5", "Pure pursuit with the seed's settings reaches the goal of the default mission.",
                f"reached: {m['reached_goal']}, {m['time_to_goal']:.1f} s, stop reason {m['stop_reason']}",
                verdict(bool(m["reached_goal"]))),
        Finding("3.1", "The robot never touches a wall on the planned path.",
                f"closest approach of the footprint to a wall {m['min_clearance']:.3f} m",
                verdict(m["min_clearance"] > 0)),
        Finding("5.5", "A larger L raises the tracking error.",
                ", ".join(f"RMS {1000 * v:.1f} mm at L = {L:g} m" for L, v in rms.items()),
                verdict(bool(np.all(np.diff(rms.to_numpy()) > 0)))),
    ]


# ------------------------------------------------------------------------------------ 01


def findings_01(costmap=None, planners=None, inflation=None, study=None):
    """Notebook 01: the seed's costmap, the three planners and the inflation settings.

    Parameters
    ----------
    costmap : Costmap, optional
        The seed's costmap of the default map.
    planners : pandas.DataFrame, optional
        :func:`ppbook.planning.compare_planners` on :data:`QUERY_01`.
    inflation : pandas.DataFrame, optional
        :func:`ppbook.planning.inflation_study` on :data:`QUERY_01`.
    study : pandas.DataFrame, optional
        :func:`ppbook.planning.path_length_study` (3 trials per size and fraction when None).
    """
    from ..planning import (path_clearance, compare_planners, inflation_study, path_length_study,
                           plan)

    costmap = _seed_costmap() if costmap is None else costmap
    if planners is None:
        planners = compare_planners(costmap, *QUERY_01, repeats=1)
    if inflation is None:
        inflation = inflation_study(costmap.gridmap, *QUERY_01)
    if study is None:
        study = path_length_study(shapes=((20, 20), (30, 30)), n_trials=3, seed=0)
    ratio = costmap.inscribed_radius / BURGER_HALF_WIDTH
    clearance = min(float(path_clearance(plan(costmap, *q), costmap).min()) for q in (QUERY_01, SEED_QUERY))
    t = planners.set_index("algorithm")
    plain = inflation[inflation.cost_weight == 0]
    aware = inflation[inflation.cost_weight > 0]
    distinct_plain = plain.round(9).length_m.nunique()
    bound = float(np.sqrt(4 - 2 * np.sqrt(2)))
    worst = study.groupby("algorithm")["ratio"].max()
    return [
        Finding("3.1", "The seed's footprint is about twice the robot.",
                f"inscribed radius {costmap.inscribed_radius:.3f} m = {ratio:.1f}x the Burger's "
                f"half-width {BURGER_HALF_WIDTH} m (the vertices ±0.5 m make a 1.0 m square)",
                verdict(1.5 <= ratio <= 2.5)),
        Finding("3.1", "The planned path keeps the robot's centre at least the inscribed radius from walls.",
                f"closest approach of two plans to a wall cell {clearance:.3f} m, inscribed radius "
                f"{costmap.inscribed_radius:.3f} m", verdict(clearance >= costmap.inscribed_radius)),
        Finding("3.1", "The inflation settings make the planned paths safer.",
                f"shortest path (weight 0): {distinct_plain} distinct length(s) over {len(plain)} settings; "
                f"cost-aware (weight {aware.cost_weight.max():g}): min clearance "
                f"{aware.min_clearance_m.min():.3f}-{aware.min_clearance_m.max():.3f} m against "
                f"{plain.min_clearance_m.min():.3f} m, length {aware.length_m.min():.2f}-"
                f"{aware.length_m.max():.2f} m against {plain.length_m.min():.2f} m",
                verdict(False, distinct_plain == 1 and aware.min_clearance_m.min() > plain.min_clearance_m.max())),
        Finding("3", "Lazy Theta* finds a path as short as Theta*'s with fewer line-of-sight checks.",
                f"lengths {t.loc['lazy_theta_star', 'length_m']:.3f} / {t.loc['theta_star', 'length_m']:.3f} m, "
                f"checks {t.loc['lazy_theta_star', 'los_checks']} / {t.loc['theta_star', 'los_checks']}",
                verdict(t.loc["lazy_theta_star", "length_m"] <= t.loc["theta_star", "length_m"] + 1e-9
                        and t.loc["lazy_theta_star", "los_checks"] < t.loc["theta_star", "los_checks"])),
        Finding("3", "8-neighbour A* paths are at most sqrt(4 - 2 sqrt 2) longer than the shortest path.",
                f"worst A* ratio {worst['astar']:.4f}, bound {bound:.4f}", verdict(worst["astar"] <= bound + 1e-12)),
        Finding("3", "Theta* and Lazy Theta* are not optimal.",
                f"worst ratios to the exact optimum: Theta* {worst['theta_star']:.4f}, "
                f"Lazy Theta* {worst['lazy_theta_star']:.4f}",
                verdict(min(worst["theta_star"], worst["lazy_theta_star"]) > 1 + 1e-9)),
    ]


# ------------------------------------------------------------------------------------ 02


def findings_02(costmap=None, queries=None, demo=None):
    """Notebook 02: the seed's interpolator, its suggested fix and the smooth method.

    Parameters
    ----------
    costmap : Costmap, optional
        The seed's costmap of the default map.
    queries : pandas.DataFrame, optional
        :func:`ppbook.interpolation.compare_on_queries` (both costmaps, three goals).
    demo : pandas.DataFrame, optional
        :func:`ppbook.interpolation.compare_methods` on :data:`BEST_TRIPLES_DEMO`.
    """
    from ..costmap import inflate
    from ..interpolation import compare_methods, compare_on_queries, lookahead_density
    from ..planning import plan

    costmap = _seed_costmap() if costmap is None else costmap
    if queries is None:
        round_costmap = inflate(costmap.gridmap, 3.0, 1.2, robot_radius=0.2)
        queries = compare_on_queries({"footprint ±0.5 m": costmap, "robot_radius 0.2 m": round_costmap},
                                     (0.0, 0.0), [(1.0, 3.0), (5.0, 4.0), (-5.0, 4.0)])
    if demo is None:
        demo = compare_methods(BEST_TRIPLES_DEMO, ("linear", "seed", "best_triples", "smooth"))
    d = demo
    wins = int((queries["smooth max_heading_jump_deg"] < queries["seed max_heading_jump_deg"]).sum())
    n = len(queries)
    segment = float(queries.loc[queries.costmap == queries.costmap.iloc[0], "shortest segment [m]"].min())
    density = lookahead_density(plan(costmap, *SEED_QUERY).waypoints, 60, 0.2).points_per_lookahead
    return [
        Finding("4.1", "Choosing the triples (the seed's suggested fix) gives a better path.",
                f"demonstration: max heading change {d.loc['best_triples', 'max_heading_jump_deg']:.1f}° against "
                f"{d.loc['seed', 'max_heading_jump_deg']:.1f}° (seed), but deviation from the waypoints' polyline "
                f"{d.loc['best_triples', 'max_deviation_m']:.2f} m against {d.loc['seed', 'max_deviation_m']:.2f} m "
                f"and length {d.loc['best_triples', 'length_m']:.2f} m against {d.loc['linear', 'length_m']:.2f} m",
                verdict(False, d.loc["best_triples", "max_heading_jump_deg"] < d.loc["seed", "max_heading_jump_deg"])),
        Finding("ppbook", "Rounding corners (smooth) lowers the largest heading change on every planned path.",
                f"lower than the seed's on {wins} of {n} paths", verdict(wins == n, wins > n / 2)),
        Finding("ppbook", "The smooth path never comes closer to lethal cells than the planner's path "
                          "(or the inscribed radius).",
                f"kept on {int(queries['smooth keeps clearance'].sum())} of {n} paths",
                verdict(bool(queries["smooth keeps clearance"].all()))),
        Finding("4.1", "The planner splits a corner into waypoints a few centimetres apart.",
                f"shortest segment of the seed costmap's plans {segment:.3f} m",
                verdict(segment < 0.05, segment < 0.15)),
        Finding("5.5", "About 60 points/m gives more than ten points per L at L = 0.2 m.",
                f"{density} points within the next L", verdict(density > 10)),
    ]


# ------------------------------------------------------------------------------------ 05


def findings_05(law=None, supply=None, delay=None, identity=None, comparison=None):
    """Notebook 05: the laws, the linear model and the seed's claims of sections 5.5-5.8.

    Parameters
    ----------
    law : pandas.DataFrame, optional
        :func:`ppbook.studies.law_table` (at least two L).
    supply : pandas.DataFrame, optional
        :func:`ppbook.studies.supply_table` (at least two L).
    delay : pandas.DataFrame, optional
        :func:`ppbook.studies.delay_table` with delays 0 and 0.2 s at L = 0.14 m.
    identity : pandas.DataFrame, optional
        :func:`ppbook.studies.lateral_pid_identity`.
    comparison : ResponseComparison, optional
        :func:`ppbook.studies.offset_response` of the textbook law at L = 0.2 m.
    """
    from .. import studies as st

    law = st.law_table((0.2, 1.0)) if law is None else law
    supply = st.supply_table((0.2, 1.0)) if supply is None else supply
    delay = st.delay_table(0.14, (0.0, 0.1, 0.2)) if delay is None else delay
    identity = st.lateral_pid_identity(0.2) if identity is None else identity
    comparison = st.offset_response(0.2, "textbook", offset=0.02) if comparison is None else comparison

    tb, sd = (law[law.law == k].set_index("L [m]") for k in ("textbook", "seed"))
    shorter = bool((sd["settling simulated [m]"] < tb["settling simulated [m]"]).all())
    cuts_more = bool((sd["L path max [mm]"] > tb["L path max [mm]"]).all())
    no_overshoot = bool((sd["undershoot simulated [%]"] < 1e-6).all())
    L0 = float(tb.index.min())
    row = comparison.table.loc["undershoot [%]"]
    gap = abs(row["simulation"] - row["linear, sampled"])
    s = supply.pivot(index="L [m]", columns="target supply", values="RMS [mm]")
    growth = float(s["sequential"].iloc[-1] / s["sequential"].iloc[0])
    d = {k: g.set_index("delay [s]") for k, g in delay.groupby("law")}
    t0, t2 = d["textbook"].loc[0.0], d["textbook"].loc[0.2]   # below its margin
    rms_rise = 100 * (t2["RMS [mm]"] / t0["RMS [mm]"] - 1)
    s0, s1 = d["seed"].loc[0.0], d["seed"].loc[0.1]
    return [
        Finding("5.2", "The seed's law is overdamped, so it converges more slowly after each corner.",
                f"settling distance seed / textbook at L = {L0:g} m: {sd.loc[L0, 'settling simulated [m]']:.3f} / "
                f"{tb.loc[L0, 'settling simulated [m]']:.3f} m (shorter at every L: {shorter}); L-path max error "
                f"{sd.loc[L0, 'L path max [mm]']:.0f} / {tb.loc[L0, 'L path max [mm]']:.0f} mm (larger at every L: "
                f"{cuts_more}), no undershoot: {no_overshoot}",
                verdict(not shorter)),
        Finding("5.2", "The seed's law is a P controller on dy with Kp = 2/L².",
                f"max |Δw| between the two runs {identity['max |Δw| [rad/s]'].iat[0]:.1e} rad/s",
                verdict(float(identity["max |Δw| [rad/s]"].iat[0]) < 1e-9)),
        Finding("ppbook", "The sampled linear model predicts the simulated undershoot.",
                f"undershoot {row['simulation']:.3f} % simulated, {row['linear, sampled']:.3f} % predicted",
                verdict(gap < 0.05)),
        Finding("5.8", "The sequential design tracks more faithfully than the seed's own 5.3 supply.",
                ", ".join(f"L = {L:g} m: sequential {r['sequential']:.1f} mm, 5.3 supply {r['seed']:.1f} mm"
                          for L, r in s.iterrows()),
                verdict(bool((s["sequential"] < s["seed"]).all()), bool((s["sequential"] < s["seed"]).any()))),
        Finding("5.8", "With the sequential design L had no visible effect.",
                f"sequential RMS grows {growth:.1f}x from L = {s.index.min():g} to {s.index.max():g} m",
                verdict(growth < 1.2)),
        Finding("5.6", "The textbook law is unaffected by a command delay below its margin.",
                f"delay {t2.name:g} s (margin {t0['delay margin [s]']:.2f} s): ω sign reversals "
                f"{t0['w sign reversals']} -> {t2['w sign reversals']}, RMS +{rms_rise:.0f} %",
                verdict(t2["w sign reversals"] <= t0["w sign reversals"] and rms_rise < 5,
                        bool(t2["stable (predicted)"]) and t2["reached goal"])),
        Finding("5.6", "With 0.1 s of delay at L = 0.14 m the seed's law chatters.",
                f"ω sign reversals {s0['w sign reversals']} -> {s1['w sign reversals']}; sampled loop "
                f"stable: {bool(s1['stable (predicted)'])}",
                verdict(s1["w sign reversals"] >= 5 * max(s0["w sign reversals"], 1))),
    ]


# ------------------------------------------------------------------------------------ 07


def findings_07(comparisons=None, sensitivities=None):
    """Notebook 07: the seed's conclusions of section 5.11 on the L path and the map path.

    See :func:`ppbook.studies.findings_07`; computed on both paths when None.

    Parameters
    ----------
    comparisons : dict, optional
        Path name -> :class:`~ppbook.studies.ControllerComparison`.
    sensitivities : dict, optional
        Path name -> :func:`~ppbook.studies.parameter_sensitivity` table.
    """
    from .. import studies as st

    if comparisons is None or sensitivities is None:
        comparisons, sensitivities = st.compare_on_both_paths()
    return st.findings_07(comparisons, sensitivities)


# ------------------------------------------------------------------------------------ 03


def findings_03(study=None, geometry=None, shifted=None):
    """Notebook 03: the seed's avoidance condition (4.2.8) against simulation.

    See :func:`ppbook.avoidance.findings_03`; computed at the fast-mode size when None.

    Parameters
    ----------
    study : FeasibilityStudy, optional
        Centred boxes (:func:`ppbook.avoidance.feasibility_study`).
    geometry : AvoidanceGeometry, optional
        The seed's numbers (default d = 1.3 m, b = 0.5 m, 45°).
    shifted : FeasibilityStudy, optional
        Off-centre boxes.
    """
    from .. import avoidance as av

    if study is None:
        study = av.feasibility_study(n=24, seed=0)
        shifted = av.feasibility_study(n=24, offset_range=(0.0, 0.3), seed=1)
    return av.findings_03(study, geometry, shifted)


# ------------------------------------------------------------------------------------ 04


def findings_04(walk=None, pair=None, segments=None, lookahead=None, detection=None, slip=None):
    """Notebook 04: the replanner's modes (seed 4.2.9-4.2.13, 5.7), from its runs and studies.

    See :func:`ppbook.replan_studies.findings_04`; each study is computed when None.

    Parameters
    ----------
    walk, pair : Run, optional
        The one-obstacle and two-obstacle runs.
    segments, lookahead, detection, slip : pandas.DataFrame, optional
        :func:`~ppbook.replan_studies.segment_length_study`, :func:`~ppbook.replan_studies.lookahead_study`,
        :func:`~ppbook.replan_studies.detection_study`, :func:`~ppbook.replan_studies.tolerance_slip`.
    """
    from ..replan_studies import findings_04 as compute

    return compute(walk, pair, segments, lookahead, detection, slip)


# ------------------------------------------------------------------------------------ 06


def findings_06(studies=None, figures=None, oscillation=None, loops=None, end_table=None,
                stopping=None, comparison=None):
    """Notebook 06: the L and tolerance studies (seed 4.1, 5.5-5.10), from its sweeps and tables.

    See :func:`ppbook.lookahead_studies.findings`; computed at the fast-mode sizes when None.

    Parameters
    ----------
    studies : Studies, optional
        :func:`ppbook.lookahead_studies.run_studies`.
    figures : SeedFigures, optional
        :func:`ppbook.lookahead_studies.seed_figures`.
    oscillation, loops, end_table, stopping : pandas.DataFrame, optional
        :func:`~ppbook.lookahead_studies.oscillation_table`,
        :func:`~ppbook.lookahead_studies.loop_explanation`,
        :func:`ppbook.studies.end_of_path_table`, :func:`~ppbook.lookahead_studies.stopping_table`.
    comparison : pandas.DataFrame, optional
        :func:`ppbook.lookahead_studies.held_out_comparison`'s table.
    """
    from .. import lookahead_studies as ls
    from ..studies import end_of_path_table

    if studies is None:
        studies = ls.run_studies(fast=True, progress=False)
        figures, oscillation, loops = ls.seed_figures(), ls.oscillation_table(), ls.loop_explanation()
        end_table, stopping = end_of_path_table(), ls.stopping_table()
        comparison, _ = ls.held_out_comparison(fast=True)
    return ls.findings(studies, figures, oscillation, loops, end_table, stopping, comparison)


# ------------------------------------------------------------------------------------ 08


def findings_08(table=None, timing=None, segments=None):
    """Notebook 08: the seed's map experiments (chapters 6 and 7), both strategies.

    See :func:`ppbook.experiments.findings_08`; computed (fast-mode sizes) when None.

    Parameters
    ----------
    table : ExperimentTable, optional
        :func:`ppbook.experiments.experiment_table`.
    timing : pandas.DataFrame, optional
        :func:`ppbook.experiments.timing_table` of the chapter-7 run.
    segments : pandas.DataFrame, optional
        :func:`ppbook.experiments.segment_length_study`.
    """
    from .. import experiments as ex

    if table is None:
        table = ex.experiment_table()
        timing = ex.timing_table(table.runs[("default_obstacle", "modes")])
        segments = ex.segment_length_study(lengths=(0.25, 0.5, 1.0, 3.0))
    return ex.findings_08(table, timing, segments)
