"""Notebook 04's lesson module: its claims, studies, findings (verdicts by key, fast == full),
the decision figures and the explorer."""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from ppbook import lessons  # noqa: E402
from ppbook import robot as pp_robot  # noqa: E402
from ppbook.errors import ParameterError  # noqa: E402
from ppbook.lessons import n04_replanner_modes as n04  # noqa: E402

#: the verdicts the notebook's findings table must show (the lead re-runs them after issue 14's
#: replanner variant lands). Review rev04: "two_obstacles" holds -> partly (7 of 20 pairs have the
#: second box ahead and closer than d at the rejoin, where the seed's stop rule stops the robot:
#: they count as stops now, not as goals); "short_curvier" holds -> partly (only lengths whose run
#: reaches the goal are compared: a run stopped early has no whole trajectory, and among the
#: finishing ones 0.5 m turns less per metre than 1 m)
EXPECTED = {
    "mode1_general": "holds",
    "go_round_and_return": "holds",
    "two_obstacles": "partly",
    "short_curvier": "partly",
    "short_circles": "holds",
    "long_lost": "does not hold",
    "adaptive_L": "does not hold",
    "seed_law_ignores_L": "holds",
    "held_target_circles": "holds",
    "line_rule_misses_grazing": "holds",
    "footprint_rule_avoids_grazing": "holds",
    "thin_poles_seen": "holds",
}


@pytest.fixture(scope="module")
def fast_table():
    mp = pytest.MonkeyPatch()
    mp.setenv("PPBOOK_FAST", "1")
    n04.clear_cache()
    try:
        yield n04.findings()
    finally:
        mp.undo()


def test_claims_are_declared_once_with_their_rules():
    keys = [c.key for c in n04.CLAIMS]
    assert len(keys) == len(set(keys)) == len(EXPECTED)
    assert set(keys) == set(EXPECTED)
    for c in n04.CLAIMS:
        assert c.rule.kind in ("at_least", "at_most", "is_true")
        if c.source == "seed":
            assert c.section and c.quote


def test_verdicts_by_key(fast_table):
    assert fast_table.verdicts == EXPECTED


def test_fast_and_full_verdicts_are_equal(fast_table, monkeypatch):
    monkeypatch.setenv("PPBOOK_FAST", "0")
    n04.clear_cache()
    assert n04.findings().verdicts == fast_table.verdicts


def test_findings_render_whole(fast_table):
    html = fast_table._repr_html_()
    for c in n04.CLAIMS:
        assert c.statement.replace("'", "&#x27;") in html
    assert "..." not in html


def test_random_families_are_fixed_and_inside_their_ranges():
    a, b = n04.random_boxes(), n04.random_boxes()
    assert [x.center for x in a] == [x.center for x in b] and len(a) == n04.FAMILY_SIZE
    half = 0.5 * pp_robot.RobotParams.footprint_width
    for box in n04.grazing_boxes():
        edge = abs(box.center[1]) - box.size[1] / 2
        assert 0.05 < edge < half                      # beyond the tolerance, inside the body
    for pole in n04.thin_poles():
        assert 0.01 <= pole.radius <= 0.025 and abs(pole.center[1]) <= 0.01


def test_the_family_runs_on_the_seeds_rules_and_ours():
    seed, ours = n04.family_study("seed"), n04.family_study("ppbook")
    assert len(seed) == len(ours) == n04.FAMILY_SIZE
    # success implies a return point past the box and no contact
    assert not (seed["success"] & ~seed["returned_past"]).any()
    assert not (seed["success"] & seed["collided"]).any()


def test_segment_extremes_measured_on_a_path_long_enough():
    t = n04.segment_length_study().set_index("segment [m]")
    # the shortest segment sweeps full circles (the seed's "movimientos circulares")
    assert t.loc[0.1, "sweep [deg]"] >= 360 and not t.loc[0.1, "reached_goal"]
    # a little longer ends with no opening, not with circles
    assert t.loc[0.25, "stop_reason"] == "no_opening" and t.loc[0.25, "sweep [deg]"] < 360
    # on the 12 m path the 3 m segment reaches the goal, farther from the path than 1 m segments
    assert t.loc[3.0, "reached_goal"]
    assert t.loc[3.0, "max_deviation_original"] > t.loc[1.0, "max_deviation_original"]
    # on the 8 m path it fails only because its return point (on the 12 m path) lies past 8 m
    back = n04.events_at(n04.segment_run(3.0), "mode3")["x"].iloc[0]
    short = n04.segment_run(3.0, "seed", 8.0)
    assert not short.metrics["reached_goal"] and back > short.path[-1, 0]
    assert not len(n04.events_at(short, "mode3"))


def test_adaptive_L_reverses_with_the_textbook_law_and_does_nothing_with_the_seeds():
    t = n04.lookahead_study().set_index(["law", "target", "L"])
    assert not t.loc[("textbook", "held", "adaptive"), "reached_goal"]
    assert t.loc[("textbook", "held", "constant"), "reached_goal"]
    assert t.loc[("textbook", "released", "adaptive"), "reached_goal"]
    gap = n04.trajectory_gap(n04.lookahead_run("seed", True, "seed", "never"),
                             n04.lookahead_run("seed", False, "seed", "never"))
    assert gap < 0.02
    assert t.loc[("seed", "held", "constant"), "at ω limit [%]"] < 50   # not saturation


def test_two_boxes_distance_at_rejoin_names_the_seeds_stop_rule():
    far = n04.avoid(n04.two_boxes(4.0), lessons.straight_path(12.0), rules="seed")
    near = n04.avoid(n04.two_boxes(2.5), lessons.straight_path(12.0), rules="seed")
    assert n04.second_box_distance(far) > 1.3 > n04.second_box_distance(near)
    assert far.metrics["reached_goal"] and far.metrics["obstacles_avoided"] == 2


def test_two_obstacles_scores_the_seeds_stop_rule_as_a_stop(fast_table):
    pairs = n04.pair_family_study("seed").copy()
    # every pair reaching the goal, but the second box 0.5 m ahead at the rejoin: the seed stops
    pairs["reached_goal"], pairs["collided"], pairs["at rejoin [m]"] = True, False, 0.5
    assert n04.findings(pairs=pairs).verdicts["two_obstacles"] == "does not hold"
    pairs["at rejoin [m]"] = 2.0                       # farther than d: the seed goes on
    assert n04.findings(pairs=pairs).verdicts["two_obstacles"] == "holds"
    pairs["at rejoin [m]"] = -1.0                      # passed within the first detour
    assert n04.findings(pairs=pairs).verdicts["two_obstacles"] == "holds"


def test_curvature_is_compared_only_between_finishing_runs(fast_table):
    seg = n04.segment_length_study().copy()
    seg["reached_goal"] = True
    seg["turn [deg/m]"] = np.linspace(100.0, 10.0, len(seg))      # shorter always curvier
    assert n04.findings(segments=seg).verdicts["short_curvier"] == "holds"
    seg.loc[seg.index[1:], "reached_goal"] = False                 # one finishing run: nothing
    assert n04.findings(segments=seg).verdicts["short_curvier"] == "does not hold"


def test_turning_counts_a_full_circle():
    run = n04.segment_run(0.1)
    per_m, sweep = n04.turning(run)
    assert sweep >= 360 and per_m > 0
    plain = n04.avoid([], rules="seed")
    assert n04.turning(plain) == (0.0, 0.0)


def test_avoid_rejects_unknown_rules_and_keywords():
    with pytest.raises(ParameterError, match="rules"):
        n04.avoid([], rules="bogus")
    with pytest.raises(ParameterError, match="bogus_name"):
        n04.avoid([], bogus_name=1)


def test_table_keeps_only_the_chosen_columns_with_units():
    t = n04.table(n04.lookahead_study(), {"law": "law", "time_to_goal": "time [s]"})
    assert list(t.columns) == ["law", "time [s]"]


@pytest.mark.parametrize("event", ["mode1", "mode2", "mode3"])
def test_decision_figure_recomputes_the_replanners_choice(event):
    from ppbook.plots.replanner import decision_scan, plot_decision
    from ppbook.replanner import widest_opening

    run = n04.avoid([n04.one_box()], rules="seed")
    d = decision_scan(run, event)
    # the replanner's own choice is the middle of the widest opening left by the bubble
    k = widest_opening(d["open"])
    assert k is not None and math.isclose(d["bearings_deg"][k], d["chosen_deg"], abs_tol=1e-6)
    assert (d["open"] <= d["open_raw"]).all()              # the bubble only closes beams
    if event == "mode3":
        (sx, sy), (ex, ey) = d["probe"]
        rx, ry = d["return_point"]
        # the return point lies on the probe (within the return radius)
        u = np.array([ex - sx, ey - sy]) / math.hypot(ex - sx, ey - sy)
        rel = np.array([rx - sx, ry - sy])
        assert abs(rel[0] * u[1] - rel[1] * u[0]) < 0.05 and rel @ u > 0
    axes = plot_decision(run, event)
    fig = axes[0].figure
    assert fig.get_size_inches()[0] <= 9.6
    plt.close("all")
    with pytest.raises(ParameterError):
        decision_scan(run, event, k=99)


def test_avoidance_panels_fit_the_output_area():
    from ppbook.plots.replanner import plot_avoidances

    runs = [n04.segment_run(L) for L in (0.1, 1.0, 3.0)]
    axes = plot_avoidances(runs, ["a", "b", "c"])
    fig = axes.ravel()[0].figure
    assert fig.get_size_inches()[0] <= 9.6
    # the shared legend holds every panel's entries (the 0.1 m panel has no return point)
    shown = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {lab for ax in axes.ravel() for lab in ax.get_legend_handles_labels()[1]} <= shown
    plt.close("all")


def test_the_explorers_draw_function_and_its_redraw(capsys):
    from ppbook.widgets.replanner import draw_replanner, replanner_explorer

    run = draw_replanner(offset=0.3)
    assert run.metrics["stop_reason"] in capsys.readouterr().out
    assert plt.gcf().get_size_inches()[0] <= 9.6
    plt.close("all")
    box = replanner_explorer()
    assert box.last_error is None and len(box.figures.children) == 1
    first = box.figures.children[0].value
    box.controls["offset"].value = 0.3
    box.refresh(raise_errors=True)
    assert box.figures.children[0].value != first
    box.controls["rules"].value = "seed"
    box.refresh(raise_errors=True)
    assert box.last_error is None
