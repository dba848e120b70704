"""Notebook 07's lesson module: pure pursuit against the go-to-goal PID (seed 5.11), the goal-heading
alternatives, equal top speed, and the findings' verdicts (by key, equal in fast and full mode)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

import ppbook as pp
from ppbook import ParameterError, controllers, lessons
from ppbook.lessons import n07_pp_vs_pid as n07

EXPECTED = {
    "faster": "partly",
    "pp_one_parameter": "does not hold",
    "pid_three_parameters": "holds",
    "tolerances": "holds",
    "zero_error_reason": "holds",
    "ten_times": "partly",
}


@pytest.fixture(scope="module")
def studies():
    """Every study behind the verdicts, computed once in full mode."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("PPBOOK_FAST", "0")
        where = n07.paths()
        return {"comparisons": n07.compare_on_paths(where),
                "equal": n07.compare_on_paths(where, pid_max_speed=0.22),
                "lagged": n07.compare_on_paths(where, pid_max_speed=0.22, actuator_tau=n07.LAG_TAU),
                "sensitivities": n07.sensitivities_on_paths(where),
                "headings": n07.heading_table(), "tolerances": n07.tolerances_on_paths(where)}


@pytest.fixture(scope="module")
def full(studies):
    return n07.findings(**studies)


def test_verdicts_by_key(full):
    assert full.verdicts == EXPECTED


def test_fast_and_full_mode_give_the_same_verdicts(full, monkeypatch):
    monkeypatch.setenv("PPBOOK_FAST", "1")
    assert n07.findings().verdicts == full.verdicts


def test_claims_name_their_source_and_the_heading_departure(full):
    assert n07.claim("ten_times").source == "ppbook"
    assert all(c.source == "seed" and c.section == "5.11" for c in n07.CLAIMS if c.key != "ten_times")
    assert "pid_goal_heading" in n07.claim("ten_times").departures
    assert "pid_goal_heading" in lessons.departures_table("07").index
    html = full._repr_html_()
    assert all(f.verdict in html for f in full)


def test_comparison_is_deterministic_and_shows_stop_and_turn(studies):
    a = studies["comparisons"]["L path"]
    b = n07.compare_controllers()
    pd.testing.assert_frame_equal(a.table, b.table)
    t = a.table
    pid, pp_ = t.loc[n07.PID], t.loc[n07.PP_TEXTBOOK]
    assert pid["stopped [s]"] > 0.5 and pp_["stopped [s]"] == 0
    assert pid["min speed near corners [m/s]"] < 0.05 < pp_["min speed near corners [m/s]"]
    # on the L path the PID's polyline and pure pursuit's path are the same two legs
    assert (t["RMS [mm]"] == t["RMS vs local path [mm]"]).all()
    assert list(a.summary.columns)[:3] == ["reached goal", "time to goal [s]", "RMS [mm]"]


def test_map_path_scores_the_pid_against_its_own_polyline(studies):
    t = studies["comparisons"]["map path"].table
    pid = t.loc[n07.PID]
    assert pid["RMS vs local path [mm]"] > 3 * pid["RMS [mm]"]
    pp_ = t.loc[n07.PP_TEXTBOOK]
    assert pp_["RMS [mm]"] == pp_["RMS vs local path [mm]"]


def test_equal_top_speed_shrinks_the_time_gap(studies):
    for name in studies["comparisons"]:
        as_is, equal = studies["comparisons"][name].table, studies["equal"][name].table
        assert equal.loc[n07.PID, "top speed [m/s]"] == equal.loc[n07.PP_TEXTBOOK, "top speed [m/s]"]
        assert equal.loc[n07.PID, "time to goal [s]"] < as_is.loc[n07.PID, "time to goal [s]"]
        # pure pursuit is untouched by the PID's cap
        assert equal.loc[n07.PP_SEED, "time to goal [s]"] == as_is.loc[n07.PP_SEED, "time to goal [s]"]


def test_sensitivity_counts(studies):
    sens = studies["sensitivities"]["L path"]
    assert set(sens.controller) == {n07.PP_TEXTBOOK, n07.PP_SEED, n07.PID}
    assert sens[sens.parameter == "lookahead"].matters.all()
    assert set(sens[sens["speed parameter"]].parameter) == {"speed_normal", "pid_max_speed"}
    assert n07.counted(sens)[n07.PP_TEXTBOOK] == ["lookahead"]
    table = n07.counted_table(studies["sensitivities"])
    assert table.loc[("L path", n07.PP_TEXTBOOK), "parameters that matter"] == 1


def test_the_goal_heading_rules_give_their_headings():
    px, py = [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]
    headings = {rule: controllers._pose_goals(px, py, 0, 2, rule)[0][2] for rule in n07.HEADINGS}
    assert headings["next"] == pytest.approx(math.pi / 2)
    assert headings["incoming"] == pytest.approx(0.0)
    assert headings["bisector"] == pytest.approx(math.pi / 4)
    assert set(n07.HEADINGS) == set(controllers.GOAL_HEADINGS)
    with pytest.raises(ParameterError, match="goal_heading"):
        pp.simulate([[0, 0], [1, 0]], controller="pid", goal_heading="sideways")


def test_tolerance_test_and_the_time_lost_below_top_speed(studies):
    for name, t in studies["tolerances"].items():
        assert set(zip(t.controller, t.parameter)) == {(n07.PP_SEED, "waypoint_tolerance"),
                                                     (n07.PID, "pid_linear_tolerance")}, name
    for name, c in studies["equal"].items():
        t = c.table
        # pure pursuit never drops below its top speed while driving; the PID does at its goals
        assert abs(t.loc[n07.PP_TEXTBOOK, "time lost below top speed [s]"]) < 0.1
        assert t.loc[n07.PID, "time lost below top speed [s]"] > 1.0, name


def test_heading_table_the_ratio_depends_on_heading_and_kb(studies):
    t = studies["headings"]
    assert len(t) == len(n07.HEADINGS) * len(n07.KB_VALUES) * 2 and t["finished"].all()
    nominal = t[(t["goal heading"] == "next") & (t["lag [s]"] == 0)].set_index("kB [1/s]")
    assert nominal.loc[-1.5, "ratio PID / PP"] == pytest.approx(10.0, abs=1.0)
    assert nominal.loc[-0.5, "ratio PID / PP"] == pytest.approx(3.4, abs=0.3)
    # a softer kB swings out less and drives slower
    assert np.all(np.diff(nominal["PID RMS [mm]"].to_numpy()) < 0)
    assert np.all(np.diff(nominal["PID time [s]"].to_numpy()) > 0)
    assert t["ratio PID / PP"].max() > 3 * t["ratio PID / PP"].min()


def test_the_law_without_a_goal_heading_does_not_finish():
    row = n07.free_heading_run().iloc[0]
    assert not row["finished"] and row["stop reason"] != "goal"


def test_explorers_refresh_and_show_the_error():
    from ppbook.widgets import control

    boxes = [control.geometry_explorer(), control.law_explorer(lessons.l_path()),
             control.gains_explorer(lessons.L_PATH_WAYPOINTS)]
    for box in boxes:
        box.refresh()
        first = next(iter(box.controls.values()))
        before = bytes(box.figures.children[0].value)
        first.value = first.value * 0.9 if first.value else 0.1  # triggers a redraw
        assert box.last_error is None and box.figures.children
        assert bytes(box.figures.children[0].value) != before


def test_controller_error_figure():
    axes = n07.compare_controllers(kb=-0.5).plot_errors()
    ax_map, ax_err = axes
    assert len(ax_err.lines) == 3 and ax_err.get_legend() is not None
    assert ax_map.figure.get_size_inches()[0] <= 9.6
