"""Notebook 08's lesson module: the seed's map experiments through Scenario, the random families,
the equalised comparisons, the findings (verdicts by key, fast == full), and bad input end to end."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ppbook as pp
from ppbook.lessons import VERDICTS, n08_map_experiments as n08
from ppbook.sim import OBSTACLE_STOPS

STATED = {*OBSTACLE_STOPS, "goal"}


@pytest.fixture(scope="module")
def comp():
    return n08.comparison()


@pytest.fixture(scope="module")
def fam():
    return n08.families()


@pytest.fixture(scope="module")
def seg():
    return n08.segment_length_study()


@pytest.fixture(scope="module")
def corridor():
    return n08.corridor_clearance()


@pytest.fixture(scope="module")
def table(comp, fam, seg, corridor):
    return n08.findings(comp, fam, seg, corridor)


# --------------------------------------------------------------------------- set-up


def test_experiments_are_registered_scenarios():
    for name in n08.EXPERIMENTS:
        sc = pp.get_scenario(name)
        assert sc.map in pp.list_maps()
        assert sc.replan == bool(sc.obstacles)
    assert len(pp.get_scenario("alt1_test1").obstacles) == 2


def test_strategy_params_are_explicit():
    assert n08.strategy_params("modes") == {"strategy": "modes", "variant": "seed"}
    assert n08.strategy_params("costmap", "ppbook")["variant"] == "ppbook"
    with pytest.raises(pp.ParameterError, match="unknown strategy"):
        n08.strategy_params("bogus")


def test_placements_lie_on_the_planned_path():
    local = n08.local_path("alt1_test2")
    box = n08.place(local, 5.0, 0.4)
    assert pp.metrics.cross_track([box.center], local)[0] < 1e-4
    shifted = n08.place(local, 5.0, 0.4, lateral=0.35)
    assert pp.metrics.cross_track([shifted.center], local)[0] == pytest.approx(0.35, abs=0.02)
    with pytest.raises(pp.ParameterError, match="off the path"):
        n08.place(local, 99.0, 0.4)


def test_moved_changes_only_the_first_obstacle():
    base = pp.get_scenario("default_obstacle")
    v = n08.moved("default_obstacle", s=6.0, size=0.3, lateral=0.1)
    assert v.obstacles[0].size == (0.3, 0.3) and v.obstacles[0].center != base.obstacles[0].center
    same = n08.moved("default_obstacle")
    assert np.allclose(same.obstacles[0].center, base.obstacles[0].center, atol=0.02)
    with pytest.raises(pp.ParameterError, match="no obstacle"):
        n08.moved("default_no_obstacle", s=3.0)


def test_families_are_reproducible_feasible_and_on_the_path():
    a, b = n08.family("alt2_test1", 3), n08.family("alt2_test1", 3, n08.FAMILY_SEED)
    assert [s.obstacles for s in a] == [s.obstacles for s in b]
    other = n08.family("alt2_test1", 3, seed=n08.FAMILY_SEED + 1)
    assert [s.obstacles for s in other] != [s.obstacles for s in a]
    local = n08.local_path("alt2_test1")
    for sc in a:
        assert n08._feasible(sc)
        assert pp.metrics.cross_track([sc.obstacles[0].center], local)[0] <= 0.15 + 1e-6
    with pytest.raises(pp.ParameterError, match="no random family"):
        n08.family("default_obstacle")


def test_a_covered_goal_is_not_feasible():
    from dataclasses import replace

    from ppbook.geometry import polyline_lengths

    sc = pp.get_scenario("alt2_test1")
    local = n08.local_path(sc)
    over_goal = n08.place(local, float(polyline_lengths(local)[-1]), 0.8)
    assert not n08._feasible(replace(sc, obstacles=(over_goal,)))
    # a box across the corridor leaves the way through the rooms: feasible
    corridor = pp.get_scenario("alt2_corridor")
    across = n08.place(n08.local_path(corridor), 6.7, (0.4, 2.6))
    assert n08._feasible(replace(corridor, obstacles=(across,)))


# --------------------------------------------------------------------------- studies


def test_modes_reach_the_designed_goals(comp):
    t = comp.table.xs("own", level="schedule")
    for name in ("alt1_test1", "alt1_test2", "alt2_test1", "alt2_test2", "default_obstacle"):
        r = t.loc[(name, "modes")]
        assert r["reached"] and not r["collided"], name
        assert r["min clearance [m]"] > 0.2


def test_one_speed_schedule_removes_most_of_the_gap(comp):
    gap = comp.time_gap()
    own, one = gap.columns[0], gap.columns[1]
    assert "default_no_obstacle" not in gap.index and len(gap) >= 5
    same_way = gap.drop(index="alt2_corridor")            # the corridor's routes differ
    # with each strategy's own speed rule the modes are slower; at one speed the gap shrinks
    assert (same_way[own] > 0).all()
    assert (same_way[one].abs() < same_way[own].abs()).all()
    explained = gap["explained by the speed rule [%]"]
    assert np.allclose(explained, 100 * (gap[own] - gap[one]) / gap[own])
    # the modes spend longer at speed_replan than the costmap strategy in every case
    assert (gap["modes slow [s]"] > gap["costmap slow [s]"]).all()


def test_one_speed_runs_drive_at_one_speed(comp):
    r = comp.runs[("alt1_test1", "modes", "one speed")]
    assert r.params.pure_pursuit.speed_replan == r.params.pure_pursuit.speed_normal
    assert r.params.replanner.variant == "seed"


def test_no_obstacle_run_is_the_same_for_both(comp):
    t = comp.table
    a = t.loc[("default_no_obstacle", "modes", "own"), "time [s]"]
    b = t.loc[("default_no_obstacle", "costmap", "own"), "time [s]"]
    assert a == b


def test_corridor_clearance(corridor):
    assert corridor.attrs["inscribed"] > corridor.attrs["bubble"]
    as_is, equal, cm = (corridor.loc[k] for k in corridor.index)
    assert as_is["stop"] == "goal"
    assert cm["stop"] == "goal" and cm["driven [m]"] > 1.3 * as_is["driven [m]"]
    runs = corridor.attrs["runs"]
    assert list(runs.values())[1].params.replanner.clearance == corridor.attrs["inscribed"]


def test_timing_table_rejoin_is_the_seeds_70_s():
    t = n08.timing_table()
    assert t.loc["rejoined", "seed [s]"] == 70.0 and math.isnan(t.loc["mode 3", "seed [s]"])
    ours = t["ppbook [s]"].to_numpy()
    assert np.all(np.diff(ours) > 0)                       # mode 1 < 2 < 3 < rejoin


def test_proportionality_measures_the_law():
    plain = n08.run("default_no_obstacle")
    p = n08.proportionality(plain)
    assert p["ticks"] > 50 and p["median w·L²/Δy"] == pytest.approx(2.0, rel=1e-6)
    textbook = n08.run("default_no_obstacle", law="textbook")
    assert n08.proportionality(textbook)["median w·L²/Δy"] != pytest.approx(2.0, rel=1e-3)


def test_peaks_and_turns():
    r = n08.run("default_obstacle")
    pk = n08.peaks_at_transitions(r)
    assert 0 <= pk["at a transition"] <= pk["peaks"] >= 1
    assert math.isfinite(n08.turn_after(r, "mode1"))


def test_segment_length_study(seg):
    assert tuple(seg.index) == n08.SEGMENT_LENGTHS
    assert seg.loc[1.0, "stop"] == "goal"
    assert seg.loc[3.0, "stop"] == "no_return_point"
    assert seg.loc[3.0, "max off the path [m]"] > 3 * seg.loc[1.0, "max off the path [m]"]
    assert (seg["turned in mode 2 [°]"] >= 0).all()


def test_refused_return_is_the_segment_test(seg):
    info = n08.refused_returns(seg.attrs["runs"][3.0], k=1)
    # the crossing waypoint is clear; the segment to it is not (the bubble), from the waypoint
    bubble = info["bubble (clearance) [m]"]
    assert info["waypoint's clearance to the scan [m]"] > bubble
    assert info["segment's clearance, from the mode-2 waypoint [m]"] < bubble
    # the reading that closes it lies outside the lateral window the opening was searched in
    assert not info["point in the window"]
    with pytest.raises(pp.ParameterError, match="mode-2 segments"):
        n08.refused_returns(seg.attrs["runs"][3.0], k=50)


def test_family_summary(fam):
    s = n08.family_summary(fam)
    assert len(s) == len(n08.FAMILIES) * len(n08.STRATEGIES)
    assert set(fam.index.get_level_values("family")) == set(n08.FAMILIES)
    assert all(m in STATED for m in fam["stop"])
    assert not fam["collided"].astype(bool).any()


# --------------------------------------------------------------------------- findings


def test_findings_cover_every_claim(table):
    assert [f.key for f in table] == [c.key for c in n08.CLAIMS]
    assert all(f.verdict in VERDICTS for f in table)
    html = table._repr_html_()
    for c in n08.CLAIMS:
        assert c.statement.replace("'", "&#x27;") in html


def test_verdicts_by_key(table):
    v = table.verdicts
    assert v["ch7_timing"] == "not testable here"
    assert v["ch7_proportional"] == "holds"
    assert v["ch7_gain"] == "does not hold"                 # the gain is 2/L², the seed's code
    assert v["corridor_clearance"] == "holds"
    assert v["segment_long"] == "holds"
    assert v["no_collision"] == "holds"
    # the one-speed saving is smaller than the saving with each strategy's own speed rule
    f = {x.key: x for x in table}
    assert f["costmap_sooner_one_speed"].value < f["costmap_sooner_as_is"].value


def test_fast_and_full_verdicts_are_equal(monkeypatch, table):
    monkeypatch.setenv("PPBOOK_FAST", "1")
    fast = n08.findings().verdicts
    monkeypatch.setenv("PPBOOK_FAST", "0")
    full = n08.findings().verdicts
    assert fast == full == table.verdicts


def test_rules_can_come_out_every_way():
    for c in n08.CLAIMS:
        r = c.rule
        if r.kind == "at_least":
            assert r.decide(r.holds) == "holds" and r.decide(-1.0) == "does not hold"
        elif r.kind == "at_most":
            assert r.decide(r.holds) == "holds" and r.decide(1e9) == "does not hold"
        elif r.kind == "is_true":
            assert r.decide(True) == "holds" and r.decide(False) == "does not hold"


# --------------------------------------------------------------------------- widgets and plots


def test_explorer_callback_and_redraw():
    from ppbook.widgets import experiments as we

    r = we.explore_experiment("default_obstacle", s=6.5, size=0.4, strategy="costmap")
    assert r.params.replanner.strategy == "costmap" and r.params.replanner.variant == "seed"
    box = we.experiment_explorer()
    assert len(box.figures.children) == 1
    for c in box.controls.values():
        assert "[" in c.description or c.description == "strategy"
        assert len(c.description) <= 22
    box.controls["strategy"].value = "costmap"
    box.refresh(raise_errors=True)
    assert box.last_error is None


def test_plots_fit_the_output_area(comp, seg):
    import matplotlib.pyplot as plt

    from ppbook.plots import experiments as px

    for axes in (px.plot_strategies(comp, "alt2_test1"), px.plot_segment_runs(seg),
                 [px.plot_time_gap(comp.time_gap())]):
        fig = axes[0].figure
        assert fig.get_size_inches()[0] <= 9.6 + 1e-9
        labels = [t.get_text() for t in fig.legends[0].get_texts()] if fig.legends else []
        if len(axes) > 1:
            # the shared legend holds every entry any panel has
            every = {lab for ax in axes for lab in ax.get_legend_handles_labels()[1]}
            assert every == set(labels)
            # same axes limits in a comparison
            assert len({ax.get_xlim() for ax in axes}) == 1
        plt.close(fig)


# --------------------------------------------------------------------------- bad input

PATH = pp.interpolate([[0, 0], [8, 0]], 60)


def _ends_safely(run):
    m = run.metrics
    assert m["stop_reason"] in STATED, m["stop_reason"]
    assert not m["collided"]
    return m


def test_obstacle_on_the_start_pose_ends_at_once():
    run = pp.simulate(PATH, obstacles=[pp.Box((0.0, 0.0), (0.4, 0.4))], replan=True)
    assert run.metrics["stop_reason"] == "start_blocked"
    assert run.metrics["path_length_driven"] == 0.0


def test_obstacle_just_ahead_of_the_start_stops():
    m = _ends_safely(pp.simulate(PATH, obstacles=[pp.Box((0.3, 0.0), (0.3, 0.3))], replan=True))
    assert m["stop_reason"] == "stopped_obstacle"


def test_obstacle_on_the_goal_is_goal_blocked():
    run = pp.simulate(PATH, obstacles=[pp.Box((8.0, 0.0), (0.4, 0.4))], replan=True)
    _ends_safely(run)
    assert run.metrics["stop_reason"] == "goal_blocked"


@pytest.mark.parametrize("strategy", n08.STRATEGIES)
def test_obstacle_closing_the_way_stops(strategy):
    wall = pp.Box((4.0, 0.0), (0.3, 12.0))   # beyond the open plane's 4 m canvas
    m = _ends_safely(pp.simulate(PATH, obstacles=[wall], replan=True, strategy=strategy))
    assert not m["reached_goal"]


def test_obstacle_closing_the_corridor():
    from dataclasses import replace

    sc = pp.get_scenario("alt2_corridor")
    block = n08.place(n08.local_path(sc), 6.7, (0.4, 2.4))
    closed = replace(sc, obstacles=(block,))
    assert _ends_safely(n08.run(closed, "modes"))["stop_reason"] == "no_opening"
    # the costmap strategy finds the way round through the rooms (alt2's doors)
    assert _ends_safely(n08.run(closed, "costmap"))["reached_goal"]


def test_opening_narrower_than_the_robot_stops():
    gap = [pp.Box((4.0, 0.7), (0.4, 1.2)), pp.Box((4.0, -0.7), (0.4, 1.2))]
    m = _ends_safely(pp.simulate(PATH, obstacles=gap, replan=True))
    assert not m["reached_goal"]


@pytest.mark.parametrize("appear_at", [14.0, 16.5])
def test_obstacle_appearing_inside_the_stop_distance(appear_at):
    """The seed stops for an obstacle first seen inside d (/parada); ppbook's rules go round it
    where the seed's condition still holds at that range, and stop safely otherwise."""
    box = pp.Box((4.0, 0.0), (0.4, 0.4), appear_at=appear_at)
    seed = _ends_safely(pp.simulate(PATH, obstacles=[box], replan=True, variant="seed"))
    assert seed["stop_reason"] in ("stopped_obstacle", "safety_stop")
    assert seed["min_clearance"] > 0.1
    ours = _ends_safely(pp.simulate(PATH, obstacles=[box], replan=True))
    assert ours["reached_goal"] or ours["stop_reason"] in ("stopped_obstacle", "safety_stop")
    assert ours["min_clearance"] > 0.1
