"""The robustness study (issue 14 §4): its interval, its exact collision check, its feasibility
test and its families."""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest

import ppbook as pp
from ppbook import robustness as rb

matplotlib.use("Agg")

PATH = pp.interpolate([[0.0, 0.0], [8.0, 0.0]], 60)


def test_wilson_interval():
    lo, hi = rb.wilson_interval(19, 20)
    assert (round(lo, 3), round(hi, 3)) == (0.764, 0.991)
    assert rb.wilson_interval(0, 10)[0] == 0.0 and rb.wilson_interval(10, 10)[1] == pytest.approx(1.0)
    assert all(math.isnan(v) for v in rb.wilson_interval(0, 0))
    with pytest.raises(pp.ParameterError):
        rb.wilson_interval(3, 2)


def test_the_exact_footprint_check_agrees_with_the_simulator():
    graze = [pp.Box((4.0, 0.25), (0.4, 0.4))]
    hit = pp.simulate(PATH, obstacles=graze, replan=True, detection="seed", collision_monitor=False)
    assert hit.metrics["collided"] and rb.footprint_collisions(hit) >= 1
    clean = pp.simulate(PATH, obstacles=graze, replan=True)
    assert not clean.metrics["collided"] and rb.footprint_collisions(clean) == 0
    # a cylinder, and a wall of a map
    cyl = pp.simulate(PATH, obstacles=[pp.Cylinder((4.0, 0.0), 0.2)])
    assert cyl.metrics["collided"] and rb.footprint_collisions(cyl) >= 1
    occ = np.zeros((40, 200), np.int8)
    occ[:, 120:] = 100                                        # a wall across the path at x = 5
    gm = pp.GridMap(occ, 0.05, (-1.0, -1.0, 0.0))
    wall = pp.simulate(PATH, gridmap=gm)
    assert wall.metrics["stop_reason"] == "collision" and rb.footprint_collisions(wall) >= 1


def test_a_route_for_the_disc_exists_unless_the_way_is_closed():
    occ = np.zeros((60, 120), np.int8)
    gm = pp.GridMap(occ, 0.05, (0.0, -1.5, 0.0))
    r = pp.RobotParams().circumscribed_radius
    assert rb.disc_route_exists(gm, [pp.Box((3.0, 0.0), (0.4, 0.4))], (0.5, 0.0), (5.5, 0.0), r)
    assert not rb.disc_route_exists(gm, [pp.Box((3.0, 0.0), (0.4, 3.2))], (0.5, 0.0), (5.5, 0.0), r)
    # a slit narrower than the disc closes the way, one wider opens it
    slit = [pp.Box((3.0, 0.8), (0.4, 1.6 - 0.2)), pp.Box((3.0, -0.8), (0.4, 1.6 - 0.2))]
    assert not rb.disc_route_exists(gm, slit, (0.5, 0.0), (5.5, 0.0), r)
    wide = [pp.Box((3.0, 1.0), (0.4, 1.0)), pp.Box((3.0, -1.0), (0.4, 1.0))]
    assert rb.disc_route_exists(gm, wide, (0.5, 0.0), (5.5, 0.0), r)


@pytest.fixture(scope="module")
def study():
    return rb.robustness_study(1, seed=0, maps=("alt1",),
                               strategies={"modes": {}, "follow_the_gap": {"strategy": "follow_the_gap"}})


def test_families_are_what_they_say(study):
    pls = {f: rb.placements(f, 1, seed=0, maps=("alt1",))[0] for f in rb.FAMILIES}
    again = rb.placements("single", 1, seed=0, maps=("alt1",))[0]
    assert again.obstacles == pls["single"].obstacles              # a fixed seed
    assert len(pls["two_in_a_row"].obstacles) == 2
    goal = pls["near_goal"].mission.path[-1]
    assert math.dist(pls["near_goal"].obstacles[0].center, goal) <= 1.2 + 0.2 + 1e-9
    assert pls["sudden"].obstacles[0].appear_at is not None
    for pl in pls.values():
        for ob in pl.obstacles:
            size = 2 * ob.radius if isinstance(ob, pp.Cylinder) else max(ob.size)
            assert 0.1 <= size <= 0.8
        # on or beside the path: within 0.4 m + its size of a waypoint
        d = min(float(np.hypot(*(pl.mission.path - ob.center).T).min()) for ob in pl.obstacles)
        assert d <= 0.45 + 0.8


def test_the_study_table(study):
    runs = study.runs
    assert len(runs) == 2 * len(rb.FAMILIES)
    s = study.summary()
    assert set(s["strategy"]) == {"modes", "follow_the_gap"} and set(s["family"]) == set(rb.FAMILIES)
    for _, row in s.iterrows():
        if row["feasible"]:
            assert row["95% low %"] <= row["reached %"] <= row["95% high %"]
    assert (s["collisions"] == 0).all() and (runs["exact_collisions"] == 0).all()
    assert set(study.misses().columns) >= {"stop_reason", "detail"}
    ax = study.plot()
    assert len(ax.patches) == len(s) and "feasible" in ax.get_title()


def _open_mission():
    occ = np.zeros((60, 120), np.int8)
    gm = pp.GridMap(occ, 0.05, (0.0, -1.5, 0.0))
    route = pp.plan(pp.seed_costmap(gm), (0.5, 0.0), (5.5, 0.0))
    path = pp.interpolate(route.waypoints, 60)
    return rb.Mission("open", route, path, pp.geometry.polyline_lengths(path), plain=None)


def test_every_feasible_miss_gets_a_reason_of_its_own():
    from ppbook.config import Params

    mission = _open_mission()
    r = pp.RobotParams().circumscribed_radius
    # a 0.35 m slit: the robot's disc fits, the seed's 0.5 m box does not
    slit = (pp.Box((3.0, 1.025), (0.4, 1.7)), pp.Box((3.0, -1.025), (0.4, 1.7)))
    assert rb.route_exists(mission, slit, r) and not rb.route_exists(mission, slit, 0.25)
    narrow = rb.Placement("single", 0, mission, slit, True)
    row = {"stop_reason": "no_opening", "detail": "no_opening: no opening in the front window"}
    assert rb.explain_miss(narrow, row, Params.build()).startswith("narrow: ")
    costmap = rb.explain_miss(narrow, {**row, "stop_reason": "no_path"}, Params.build(strategy="costmap"))
    assert costmap.startswith("narrow: ") and "inscribed" in costmap
    open_box = rb.Placement("single", 1, mission, (pp.Box((3.0, 0.0), (0.3, 0.3)),), True)
    why = rb.explain_miss(open_box, row, Params.build())
    assert why.startswith("not explained: ") and "no opening in the front window" in why
    stop = {"stop_reason": "stopped_obstacle",
            "detail": "stopped_obstacle: first seen 0.66 m away, inside detect_distance"}
    assert rb.explain_miss(open_box, stop, Params.build(variant="seed")) == \
        "rule: first seen 0.66 m away, inside detect_distance"


def test_the_reader_s_table(study):
    t = study.table()
    assert list(t.columns) == ["reached / feasible", "95 % interval", "collisions", "stop reasons",
                               "why", "overhead"]
    assert len(t) == len(study.summary())
    assert (study.runs["explanation"] == "").sum() >= (study.runs["feasible"] & study.runs["reached"]).sum()
