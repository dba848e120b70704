"""The seed's map experiments (chapters 6 and 7) and bad input end to end with pp.simulate."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ppbook as pp
from ppbook import experiments as ex
from ppbook.findings import VERDICTS
from ppbook.replanner import REPLANNER_STOPS

STATED = set(REPLANNER_STOPS) | {"safety_stop", "goal"}


def test_named_experiments_are_frozen_and_listed():
    names = pp.list_experiments()
    assert {"alt1_test1", "alt1_test2", "alt2_test1", "alt2_test2", "default_no_obstacle",
            "default_obstacle"} <= set(names)
    e = pp.get_experiment("alt1_test1")
    assert e is pp.get_experiment("alt1_test1")              # planned once
    with pytest.raises(AttributeError):
        e.start = (0, 0)
    assert e.map in pp.list_maps() and len(e.obstacles) == 2
    with pytest.raises(pp.ParameterError, match="unknown experiment"):
        pp.get_experiment("alt9")


def test_placements_lie_on_the_planned_path():
    e = pp.get_experiment("alt1_test2")
    local = pp.interpolate(e.plan.waypoints)
    d = pp.metrics.cross_track([ob.center for ob in e.obstacles], local)
    assert np.all(d < 1e-4)
    e2 = pp.get_experiment("alt2_test2")
    shifted = e2.obstacles[1]
    assert pp.metrics.cross_track([shifted.center], pp.interpolate(e2.plan.waypoints))[0] == pytest.approx(0.35, abs=0.02)


@pytest.fixture(scope="module")
def table():
    return ex.experiment_table()


@pytest.mark.parametrize("name, n_rejoins", [("alt1_test1", 2), ("alt1_test2", 1),
                                             ("alt2_test1", 1), ("alt2_test2", 1),
                                             ("default_obstacle", 1), ("alt2_corridor", 1)])
def test_modes_reach_the_goal_and_avoid(table, name, n_rejoins):
    r = table.table.loc[name]
    assert bool(r[("modes", "reached_goal")]) and not bool(r[("modes", "collided")])
    # a row of boxes and the consecutive pair are each gone round in one avoidance
    assert int(r[("modes", "obstacles_avoided")]) == n_rejoins
    assert r[("modes", "min_clearance")] > 0.2               # robot centre to walls and boxes


def test_costmap_strategy_reaches_every_goal(table):
    t = table.table
    assert t[("costmap", "reached_goal")].astype(bool).all()
    assert not t[("costmap", "collided")].astype(bool).any()
    # in the corridor the seed's inflation closes the gap beside the box: the re-plan detours
    r = t.loc["alt2_corridor"]
    assert r[("costmap", "path_length_driven")] > 1.3 * r[("modes", "path_length_driven")]


def test_no_obstacle_run_is_the_same_for_both(table):
    r = table.table.loc["default_no_obstacle"]
    assert r[("modes", "time_to_goal")] == r[("costmap", "time_to_goal")]
    assert int(r[("modes", "obstacles_avoided")]) == 0


def test_timing_against_figure_7_2_2(table):
    timing = ex.timing_table(table.runs[("default_obstacle", "modes")])
    ours = timing["ppbook [s]"]
    assert abs(ours["mode 1"] - 25.0) < 2.0                  # placed for it
    assert ours["mode 1"] < ours["mode 2"] < ours["return"]
    axes = pp.plots.replanner.plot_modes_response(table.runs[("default_obstacle", "modes")])
    assert len(axes) == 2


def test_segment_length_study_shows_both_failures():
    seg = ex.segment_length_study(lengths=(0.25, 0.5, 1.0, 3.0))
    ok = seg["reached_goal"].astype(bool).to_dict()
    # 0.25 m curls in front of the boxes until the lateral scan is closed; 0.5 and 1 m get
    # round; 3 m strays far from the path and never finds it again (the seed's figure 4.17)
    assert ok == {0.25: False, 0.5: True, 1.0: True, 3.0: False}
    assert seg.loc[0.25, "stop_reason"] == "no_opening"
    assert seg.loc[3.0, "stop_reason"] == "no_return_point"
    assert seg.loc[3.0, "max_deviation_original"] > 3 * seg.loc[1.0, "max_deviation_original"]
    assert not seg["collided"].astype(bool).any()
    assert len(ex.plot_segment_runs(seg)) == 4


def test_findings_08_verdicts(table):
    timing = ex.timing_table(table.runs[("default_obstacle", "modes")])
    seg = ex.segment_length_study(lengths=(0.25, 0.5, 1.0, 3.0))
    found = ex.findings_08(table, timing, seg)
    assert all(f.verdict in VERDICTS for f in found)
    # re-planning is sooner everywhere but in the corridor, where it detours through the rooms
    assert [f.verdict for f in found] == ["holds"] * 5 + ["partly", "holds", "partly", "holds"]


def test_table_plot(table):
    axes = table.plot("alt1_test1")
    assert len(axes) == 2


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


def test_obstacle_on_the_goal_ends_with_a_stated_reason():
    m = _ends_safely(pp.simulate(PATH, obstacles=[pp.Box((8.0, 0.0), (0.4, 0.4))], replan=True))
    assert not m["reached_goal"] and m["stop_reason"] != "goal"


def test_obstacle_on_the_goal_is_goal_blocked():
    run = pp.simulate(PATH, obstacles=[pp.Box((8.0, 0.0), (0.4, 0.4))], replan=True)
    assert run.metrics["stop_reason"] == "goal_blocked"


@pytest.mark.parametrize("strategy", ["modes", "costmap"])
def test_obstacle_closing_the_way_stops(strategy):
    wall = pp.Box((4.0, 0.0), (0.3, 12.0))   # beyond the open plane's 4 m canvas
    m = _ends_safely(pp.simulate(PATH, obstacles=[wall], replan=True, strategy=strategy))
    assert not m["reached_goal"]


def test_obstacle_closing_the_corridor():
    e = pp.get_experiment("alt2_corridor")
    block = ex.Placement(6.7, (0.4, 2.4)).resolve(pp.interpolate(e.plan.waypoints))
    modes = _ends_safely(pp.simulate(e.plan, gridmap=e.gridmap, obstacles=[block], replan=True))
    assert modes["stop_reason"] == "no_opening"
    # the costmap strategy finds the way round through the rooms (alt2's doors)
    cm = _ends_safely(pp.simulate(e.plan, gridmap=e.gridmap, obstacles=[block], replan=True,
                                  strategy="costmap"))
    assert cm["reached_goal"]


def test_opening_narrower_than_the_robot_stops():
    # two boxes leave a 0.2 m gap on the path; the Burger is 0.178 m wide, its box 0.5 m
    gap = [pp.Box((4.0, 0.7), (0.4, 1.2)), pp.Box((4.0, -0.7), (0.4, 1.2))]
    m = _ends_safely(pp.simulate(PATH, obstacles=gap, replan=True))
    assert not m["reached_goal"]


@pytest.mark.parametrize("appear_at", [14.0, 16.5])
def test_obstacle_appearing_inside_the_stop_distance(appear_at):
    # at 0.22 m/s the robot is about 0.9 m (14 s) or 0.35 m (16.5 s) from the box's face
    run = pp.simulate(PATH, obstacles=[pp.Box((4.0, 0.0), (0.4, 0.4), appear_at=appear_at)],
                      replan=True)
    m = _ends_safely(run)
    assert m["stop_reason"] in ("stopped_obstacle", "safety_stop")
    assert m["min_clearance"] > 0.1


@pytest.mark.parametrize("strategy", ["modes", "costmap"])
def test_scenario_is_the_same_mission(table, strategy):
    sc = pp.get_experiment("default_obstacle").scenario(strategy)
    run = sc.simulate()
    mine = table.runs[("default_obstacle", strategy)]
    assert run.metrics["time_to_goal"] == mine.metrics["time_to_goal"]
    assert np.array_equal(run.log[["x", "y"]].to_numpy(), mine.log[["x", "y"]].to_numpy())


def test_variant_moves_the_first_obstacle():
    v = ex.variant("default_obstacle", s=6.0, size=0.3, lateral=0.1)
    base = pp.get_experiment("default_obstacle")
    assert v.obstacles[0].size == (0.3, 0.3) and v.obstacles[0].center != base.obstacles[0].center
    assert base.placements[0].s == 7.0                        # the named one is unchanged
    with pytest.raises(pp.ParameterError, match="no obstacle"):
        ex.variant("default_no_obstacle", s=3.0)


def test_explorer_redraws():
    from ppbook.widgets import experiments as we

    box = we.experiment_explorer()
    assert len(box.figures.children) == 1
    box.controls["strategy"].value = "costmap"
    box.refresh(raise_errors=True)
    assert box.last_error is None


def test_lessons_findings_08_is_the_notebooks():
    from ppbook import lessons

    assert [f.verdict for f in lessons.findings_08()] == ["holds"] * 5 + ["partly", "holds",
                                                                          "partly", "holds"]
