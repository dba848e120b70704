"""Notebook 06's studies: the curvature-adaptive L, the tuner, the cell explorer and the
findings' verdicts (computed in fast mode, asserted here)."""

from __future__ import annotations

import numpy as np
import pytest

import ppbook as pp
from ppbook import lookahead_studies as ls
from ppbook import studies as st


def test_curvature_of_a_circle_and_the_lookahead_schedule():
    a = np.linspace(0, np.pi, 200)
    circle = np.column_stack([2 * np.cos(a), 2 * np.sin(a)])
    assert ls.path_curvature(circle)[1:-1] == pytest.approx(0.5, rel=1e-3)
    L = ls.curvature_lookahead(circle, 0.5, 0.1, 2.0)
    assert L[5] == pytest.approx(0.5 / (1 + 2.0 * 0.5 * 0.5), rel=1e-3)
    straight = np.column_stack([np.linspace(0, 3, 50), np.zeros(50)])
    assert np.all(ls.curvature_lookahead(straight, 0.4, 0.1, 5.0) == 0.4)
    with pytest.raises(pp.ParameterError):
        ls.curvature_lookahead(straight, 0.1, 0.4)


def test_a_constant_schedule_is_plain_pure_pursuit():
    s = pp.get_scenario("curvy")
    fixed = s.simulate(lookahead=0.3, law="seed", target="seed")
    scheduled = ls.simulate_scheduled(s, l_max=0.3, gain=0.0, law="seed", target="seed")
    assert scheduled.metrics == pytest.approx(fixed.metrics, nan_ok=True)


def test_the_adaptive_lookahead_shrinks_in_bends():
    run = ls.simulate_scheduled(pp.get_scenario("l_path"), l_max=0.35, l_min=0.1, gain=2.0)
    log = run.log[~run.log["stop"]]
    x, y = log["x"].to_numpy(), log["y"].to_numpy()
    straight = log["lookahead"][x < 1.0]                        # first leg, far from the corner
    corner = log["lookahead"][(x > 1.5) & (y < 0.5)]
    assert straight.min() == pytest.approx(0.35) and corner.min() <= 0.1 + 1e-9
    assert run.metrics["reached_goal"]


def test_sampled_stability_limit_brackets_the_model():
    limit = ls.sampled_stability_limit(0.22, "seed")
    d = pp.analysis.discretise
    m = pp.analysis.pure_pursuit_linear_model
    assert d(m(0.22, limit * 1.01, "seed"), 0.05).stable
    assert not d(m(0.22, limit * 0.99, "seed"), 0.05).stable


def test_cost_penalises_failures():
    good = {"reached_goal": True, "loops": 0, "stagnated": False, "rms_cross_track": 0.004}
    assert ls.cost(good) == 0.004
    assert ls.cost({**good, "loops": 2}) == pytest.approx(1.004)


def test_cell_explorer_callback_and_its_compute_function():
    widgets = pytest.importorskip("ipywidgets")  # noqa: F841
    from ppbook.widgets.studies import cell_explorer

    df = pp.sweep({"lookahead": [0.2, 0.5], "waypoint_tolerance": [0.05], "law": ["textbook"],
                   "target": ["seed"]}, ["curvy"], progress=False)
    box = cell_explorer(df)
    assert box.last_error is None and len(box.figures.children) == 1
    first = bytes(box.figures.children[0].value)
    box.controls["lookahead"].value = 0.2
    assert box.last_error is None and bytes(box.figures.children[0].value) != first
    run = ls.cell_run("curvy", law="textbook", target="seed", lookahead=0.5,
                      waypoint_tolerance=0.05)
    assert run.metrics["loops"] == df.iloc[1]["loops"]


@pytest.fixture(scope="module")
def fast_findings():
    studies = ls.run_studies(fast=True, progress=False)
    figures = ls.seed_figures()
    comparison, _ = ls.held_out_comparison(fast=True)
    found = ls.findings(studies, figures, ls.oscillation_table(), ls.loop_explanation(),
                        st.end_of_path_table(), ls.stopping_table(), comparison)
    return {(f.section, f.claim[:40]): f.verdict for f in found}


def test_findings_verdicts(fast_findings):
    """The verdicts notebook 06 shows (fast grids); a change of the code that changes a
    conclusion fails here."""
    expected = {
        "5.5, 5.12-5.14": "holds",            # a large L raises the error
        "5.10, 5.15-5.17": "holds",           # curvy path: smaller L, smaller RMS
        "5.5, 5.14": "partly",                # small L oscillates: below the model's limit, or with lag
        "5.5, fig 5.10": "partly",            # tight tolerance + large L loops: textbook law only
        "ppbook (5.10)": "holds",             # textbook law + seed supply loops at L = 0.2
        "5.5, fig 5.11": "holds",             # points per L: >= 10 per L within 2 mm in >= 90 %
        "5.6": "partly",                      # faster robot, larger tolerance: seed law only
        "4.1": "partly",                      # splines track better (most cases)
        "5.10, 5.18-5.21": "holds",           # fig 5.20's pair is the best of the four
    }
    got = {}
    for (section, claim), v in fast_findings.items():
        got.setdefault(section, []).append(v)
    for section, verdict in expected.items():
        assert got[section] == [verdict], (section, got[section])
    assert got["5.9"] == ["partly", "holds"]          # misses the end / rolls past the stop
    # adaptive L vs fixed (both with the margin), plain tuning transfers, tuning with a margin
    assert got["ppbook (5.10 idea)"] == ["holds", "does not hold", "holds"]
