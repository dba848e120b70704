"""Notebook 06's lesson module: its verdicts by key, equal in fast and full mode, and the
properties its studies rest on (the score, the heat map's failure colours, the adaptive L,
the explorer's callback)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import ppbook as pp
from ppbook.lessons import n06_lookahead_and_tolerance_studies as n06


@pytest.fixture(scope="module")
def both_modes(tmp_path_factory):
    """findings() with PPBOOK_FAST=1 and =0 on one sweep cache (the second reads it back)."""
    mp = pytest.MonkeyPatch()
    import os

    if not os.environ.get("PPBOOK_CACHE"):         # a cache of one's own unless one is given
        mp.setenv("PPBOOK_CACHE", str(tmp_path_factory.mktemp("sweeps")))
    out = {}
    try:
        mp.setenv("PPBOOK_FAST", "1")
        out["1"] = n06.findings()
        mp.setenv("PPBOOK_FAST", "0")              # full mode: the pieces once, for both tables
        studies = n06.run_studies(progress=False)
        pieces = dict(figures=n06.seed_figures(), loops=n06.loop_explanation(),
                      end_table=n06.end_of_path_table(), stopping=n06.stopping_table(),
                      end_osc=n06.end_oscillation_table())
        out["0"] = n06.findings(studies, **pieces)
        out["lag"] = n06.lag_sensitivity(studies, **pieces)
    finally:
        mp.undo()
    return out


def test_fast_and_full_verdicts_are_equal(both_modes):
    assert both_modes["1"].verdicts == both_modes["0"].verdicts
    assert [f.measured for f in both_modes["1"]] == [f.measured for f in both_modes["0"]]


def test_verdicts(both_modes):
    """The verdicts notebook 06 shows; a change of the code that changes a conclusion fails here."""
    assert both_modes["1"].verdicts == EXPECTED


def test_lag_sensitivity_lists_what_the_lagged_robot_decides(both_modes):
    """Scored on the ideal robot alone, these verdicts differ (the lag 0.05 s is ppbook's choice)."""
    lag = both_modes["lag"].set_index("claim")
    full = both_modes["0"].verdicts
    assert (lag[f"+ lag {n06.LAG:g} s: verdict"] == pd.Series(full)[lag.index]).all()
    assert dict(lag["ideal robot: verdict"]) == {k: v for k, v in EXPECTED_IDEAL.items()
                                                 if k in lag.index}
    changed = {k for k in lag.index if lag.loc[k, "ideal robot: verdict"] != full[k]}
    assert changed == {k for k, v in EXPECTED_IDEAL.items() if v != EXPECTED[k]}


def test_every_claim_is_decided_once_and_renders_whole(both_modes):
    table = both_modes["0"]
    assert [f.key for f in table] == [c.key for c in n06.CLAIMS]
    page = table._repr_html_()
    for c in n06.CLAIMS:
        assert c.statement.replace("'", "&#x27;") in page


# ------------------------------------------------------------------------------ the score


def _rows(**cols):
    base = {"scenario": "p", "lookahead": 0.2, "waypoint_tolerance": 0.05, "actuator_tau": 0.0,
            "error": "", "reached_goal": True, "loops": 0, "stagnated": False,
            "rms_cross_track": 0.004, "w_reversals_per_m": 0.3}
    n = max(len(v) if isinstance(v, list) else 1 for v in cols.values())
    return pd.DataFrame({k: cols.get(k, [v] * n) for k, v in base.items()})


def test_score_takes_the_worst_robot_and_fails_loops_misses_and_chatter():
    ok = _rows(actuator_tau=[0.0, 0.1], rms_cross_track=[0.004, 0.006])
    assert n06.score(ok, ["lookahead"]).iloc[0] == pytest.approx(0.006)
    for bad in ({"loops": [0, 46]}, {"reached_goal": [True, False]},
                {"w_reversals_per_m": [0.3, n06.CHATTER + 1]}, {"stagnated": [False, True]},
                {"error": ["", "ValueError: x"]}):
        df = _rows(actuator_tau=[0.0, 0.1], **bad)
        assert n06.score(df, ["lookahead"]).iloc[0] == 1.0, bad


def test_the_robust_margin_counts_a_cell_as_its_worst_smaller_neighbour():
    idx = pd.MultiIndex.from_product([[0.1, 0.2, 0.3], [0.02, 0.05]],
                                     names=["lookahead", "waypoint_tolerance"])
    table = pd.Series([1.0, 1.0, 0.004, 0.003, 0.005, 0.006], index=idx)
    worst = n06._robust(table, ["lookahead", "waypoint_tolerance"])
    assert worst[(0.1, 0.02)] == 1.0                        # no smaller neighbour: a failure
    assert worst[(0.2, 0.05)] == 1.0                        # L one step shorter fails
    assert worst[(0.3, 0.05)] == pytest.approx(0.006)       # both neighbours pass
    assert worst.idxmin() != table.idxmin()


def test_heat_map_never_colours_a_failed_cell():
    import matplotlib.pyplot as plt

    from ppbook.plots.sweeps import plot_heatmap_panels

    values = pd.DataFrame([[0.001, 0.002], [0.003, 0.5]], index=pd.Index([0.1, 0.2], name="lookahead"),
                          columns=pd.Index([0.02, 0.05], name="waypoint_tolerance"))
    marks = pd.DataFrame([["", "loop"], ["chatter", ""]], index=values.index, columns=values.columns)
    fig = plot_heatmap_panels({"a": (values, marks)})
    image = fig.axes[0].images[0].get_array()
    assert image.mask[0, 1] and image.mask[1, 0] and not image.mask[0, 0]
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert "loop" in texts and all(len(t) <= 7 for t in texts)
    assert fig.get_size_inches()[0] <= 9.4
    plt.close(fig)


def test_reversals_in_the_last_metre():
    class Run:
        pass

    run = Run()
    x = np.linspace(0, 3, 301)
    w = np.where(x > 2.0, np.sign(np.sin(40 * x)), 0.1)
    run.log = pd.DataFrame({"x": x, "y": 0 * x, "w": w, "stop": False})
    expected = np.count_nonzero(np.diff(np.sign(w[x >= 2.0 - 1e-9])))
    assert n06._reversals_last_metre(run) == expected > 5


# ------------------------------------------------------------------------------ moved from test_lookahead_studies


def test_curvature_of_a_circle_and_the_lookahead_schedule():
    from ppbook.controllers import curvature_lookahead
    from ppbook.geometry import path_curvature

    a = np.linspace(0, np.pi, 200)
    circle = np.column_stack([2 * np.cos(a), 2 * np.sin(a)])
    assert path_curvature(circle)[1:-1] == pytest.approx(0.5, rel=1e-3)
    L = curvature_lookahead(circle, 0.5, 0.1, 2.0)
    assert L[5] == pytest.approx(0.5 / (1 + 2.0 * 0.5 * 0.5), rel=1e-3)
    straight = np.column_stack([np.linspace(0, 3, 50), np.zeros(50)])
    assert np.all(curvature_lookahead(straight, 0.4, 0.1, 5.0) == 0.4)
    with pytest.raises(pp.ParameterError):
        curvature_lookahead(straight, 0.1, 0.4)


def test_a_constant_schedule_is_plain_pure_pursuit():
    s = pp.get_scenario("curvy")
    fixed = s.simulate(lookahead=0.3, law="seed", target="seed")
    scheduled = n06.simulate_scheduled(s, l_max=0.3, gain=0.0, law="seed", target="seed")
    assert scheduled.metrics == pytest.approx(fixed.metrics, nan_ok=True)


def test_the_adaptive_lookahead_shrinks_in_bends():
    run = n06.simulate_scheduled(pp.get_scenario("l_path"), l_max=0.35, l_min=0.1, gain=2.0)
    log = run.log[~run.log["stop"]]
    x, y = log["x"].to_numpy(), log["y"].to_numpy()
    assert log["lookahead"][x < 1.0].min() == pytest.approx(0.35)
    assert log["lookahead"][(x > 1.5) & (y < 0.5)].min() <= 0.1 + 1e-9
    assert run.metrics["reached_goal"]


def test_sampled_stability_limit_brackets_the_model():
    limit = n06.sampled_stability_limit(0.22, "seed")
    d, m = pp.analysis.discretise, pp.analysis.pure_pursuit_linear_model
    assert d(m(0.22, limit * 1.01, "seed"), 0.05).stable
    assert not d(m(0.22, limit * 0.99, "seed"), 0.05).stable


def test_unknown_parameter_names_are_refused_before_any_run():
    for call in (lambda: n06.cell_run("l_path", bogus_name=1),
                 lambda: n06.seed_figures(bogus_name=1),
                 lambda: n06.stopping_table((0.0,), bogus_name=1),
                 lambda: n06.simulate_scheduled(pp.get_scenario("l_path"), bogus_name=1)):
        with pytest.raises(pp.ParameterError, match="bogus_name"):
            call()


def test_cell_explorer_callback_and_its_compute_function():
    pytest.importorskip("ipywidgets")
    from ppbook.widgets.studies import cell_explorer

    df = pp.sweep({"lookahead": [0.2, 0.5], "waypoint_tolerance": [0.05], "law": ["textbook"],
                   "target": ["seed"], "actuator_tau": [0.0]}, ["curvy"], progress=False)
    box = cell_explorer(df)
    assert box.last_error is None and len(box.figures.children) == 1
    first = bytes(box.figures.children[0].value)
    box.controls["lookahead"].value = 0.5
    assert box.last_error is None and bytes(box.figures.children[0].value) != first
    widths = {w.style.description_width for w in box.controls.values()}
    assert len(widths) == 1                                  # one label width: aligned controls
    run = n06.cell_run("curvy", law="textbook", target="seed", lookahead=0.5,
                       waypoint_tolerance=0.05, actuator_tau=0.0)
    assert run.metrics["loops"] == df.iloc[1]["loops"]


EXPECTED = {
    "large_L_error": "holds",                 # L = 1 m: RMS many times that of 0.2 m
    "curvy_small_L": "holds",                 # 0.14 and 0.2 m below 0.35 m on the curvy path
    "small_L_oscillates": "partly",           # L = 0.06 m chatters; on the lagged robot 0.2 m too
    "large_L_needs_tolerance": "does not hold",  # the seed's node loops only at tolerance 0
    "textbook_loops": "holds",                # (d/L)^2 under-steer: the textbook law loops
    "ten_points_per_L": "holds",              # 10 and 20 points per L within 2 mm of 40
    "sparse_oscillates": "holds",             # the seed's node chatters below 1 point per L
    "end_oscillation": "holds",               # and in the last metre (fig 5.11); no overshoot
    "speed_tolerance": "holds",               # the seed's node needs more tolerance when faster
    "splines_track_better": "partly",         # splines win the RMS in two cases of three
    "large_L_stalls": "not testable here",    # SeedTarget holds the last waypoint
    "stop_inertia": "partly",                 # the lagged robot rolls on, less than the declared 10 mm
    "seed_pair_good": "does not hold",        # the seed's pair chatters on the lagged robot
    "demanding_fig_5_20": "does not hold",    # fig 5.20's pair chatters on the lagged robot
    "adaptive_beats_fixed": "does not hold",  # its L_min lies in the chattering region
    "tuned_transfers": "holds",
    "robust_beats_seed": "holds",
}

#: the verdicts scored on the ideal robot alone (lag_sensitivity): the lag decides these four
EXPECTED_IDEAL = {**EXPECTED,
                  "small_L_oscillates": "holds",      # no chatter at 0.2 m without the lag
                  "stop_inertia": "does not hold",    # the ideal robot stops dead
                  "demanding_fig_5_20": "holds",      # fig 5.20 is the best of the four
                  "robust_beats_seed": "does not hold"}  # the seed's pair no longer fails
