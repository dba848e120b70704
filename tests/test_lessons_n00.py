"""Notebook 00's lesson module: the mission, its metrics, the lookahead view and the findings."""

from __future__ import annotations

import numpy as np
import pytest

from ppbook.lessons import departures_table
from ppbook.lessons import n00_overview as n00


@pytest.fixture(scope="module")
def default():
    return n00.default_runs()


def test_verdicts_by_key(default):
    assert n00.findings().verdicts == {
        "reaches_goal": "holds", "body_clear": "holds", "larger_L_larger_rms": "holds",
        "larger_L_larger_rms_family": "partly"}


def test_fast_and_full_mode_give_the_same_verdicts(monkeypatch):
    verdicts = {}
    for flag in ("1", "0"):
        monkeypatch.setenv("PPBOOK_FAST", flag)
        n00._default_runs.cache_clear()          # recompute the verdicts' data in each mode
        n00._default_family.cache_clear()
        verdicts[flag] = n00.findings().verdicts
    assert verdicts["1"] == verdicts["0"]


def test_claims_are_declared_with_unique_keys_and_seed_quotes():
    keys = [c.key for c in n00.CLAIMS]
    assert len(keys) == len(set(keys))
    for c in n00.CLAIMS:
        assert (c.source == "seed") == bool(c.quote)


def test_body_clearance_lies_between_the_centre_and_the_circumscribed_circle(default):
    plan, gridmap, runs = default
    run = runs[0.2]
    body = n00.body_clearance(run)
    from ppbook.world import static_map

    centre = static_map(gridmap).distances(run.log[["x", "y"]].to_numpy())
    radius = run.params.robot.circumscribed_radius
    assert np.all(body <= centre + 1e-9)                  # the centre is inside the body
    assert np.all(body >= centre - radius - 1e-9)         # every body point is within r of it
    assert float(centre.min()) == pytest.approx(run.metrics["min_clearance"])


def test_metrics_table_has_units_and_the_run_s_numbers(default):
    run = default[2][0.2]
    t = n00.metrics_table(run)
    assert list(t.columns) == ["value", "unit"] and len(t) <= 12
    assert float(t.loc["RMS cross-track error", "value"]) == pytest.approx(
        1000 * run.metrics["rms_cross_track"], abs=0.05)


def test_sweep_reuses_given_runs_and_has_units(default):
    plan, gridmap, runs = default
    sweep = n00.lookahead_sweep(plan, gridmap, runs=runs)
    assert list(sweep.index) == list(n00.LOOKAHEADS)
    assert all("[" in c for c in sweep.columns if c not in ("reached goal", "ω sign reversals"))
    assert sweep.loc[0.5, "RMS cross-track [mm]"] == pytest.approx(1000 * runs[0.5].metrics["rms_cross_track"])


def test_lookahead_view_error_is_the_run_s_cross_track(default):
    plan, gridmap, runs = default
    cache = {(L, 0.22): r for L, r in runs.items()}
    view = n00.lookahead_view(plan, gridmap, 1.0, cache=cache)
    assert list(view.runs) == [0.2, 1.0]
    for L, r in view.runs.items():
        rms = float(np.sqrt(np.mean(view.error[L] ** 2)))
        assert rms == pytest.approx(r.metrics["rms_cross_track"], rel=1e-9)
        assert view.along[L].min() >= 0 and view.along[L].max() <= plan.length + 1.0
    axes = view.plot()
    assert axes[0].figure.get_size_inches()[0] <= 9.6


def test_lookahead_explorer_changes_when_its_slider_moves(default):
    from ppbook.widgets.overview import lookahead_explorer

    plan, gridmap, runs = default
    cache = {(L, 0.22): r for L, r in runs.items()}
    box = lookahead_explorer(plan, gridmap, lookahead=0.5, cache=cache)
    before = box.figures.children[0].value
    box.controls["lookahead"].value = 1.0
    assert box.last_error is None
    assert box.figures.children[0].value != before


def test_departures_render_whole_with_a_sentence_per_row():
    table = n00.departures()
    html = table._repr_html_()
    records = departures_table()
    assert len(table.frame) == len(records)
    for key, row in table.frame.iterrows():
        assert row["what it means"] and row["what it means"] in html.replace("&#x27;", "'")
    assert "planner_cost_weight" in records.index and "points_per_m" in records.index


def test_family_outcomes_count_a_failed_large_L_run_as_larger():
    import pandas as pd

    fam = pd.DataFrame({"stop at L = 0.2 m": ["goal", "goal", "goal", "collision"],
                        "RMS at L = 0.2 m [mm]": [2.0, 2.0, 2.0, 2.0],
                        "stop at L = 1 m": ["goal", "goal", "collision", "goal"],
                        "RMS at L = 1 m [mm]": [3.0, 2.2, 1.0, 9.0]})
    assert n00.family_outcomes(fam).tolist() == [True, False, True, False]
