"""Issue 14 §1: each avoidable failure of the replanner, failing on the old rules and passing on
ppbook's; the seed's literal rules (``variant="seed"`` or the single setting) still show it."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import ppbook as pp
from ppbook.lessons import n03_avoidance_geometry as n03
from ppbook.departures import all_departures
from ppbook.replanner import TURN_SETTLE_TICKS as TURN_SETTLE

PATH = pp.interpolate([[0.0, 0.0], [8.0, 0.0]], 60)
LONG = pp.interpolate([[0.0, 0.0], [10.0, 0.0]], 60)


def _run(obstacles, path=PATH, **kw):
    return pp.simulate(path, obstacles=obstacles, replan=True, **kw)


# A cylinder whose edge lies 1 cm inside the footprint rule's band (0.189 m from the path): its
# sampled edge points fall in and out of the band from tick to tick.
FLICKER = pp.Cylinder((4.0, 0.1 + 0.1836), 0.1)


def test_a_flickering_sighting_is_kept_and_the_obstacle_avoided():
    run = _run([FLICKER])
    assert run.metrics["reached_goal"] and run.metrics["obstacles_avoided"] == 1
    assert not run.metrics["collided"]
    first = run.events[run.events.event == "sighted"]
    assert float(re.search(r"range ([\d.]+)", first["detail"].iloc[0]).group(1)) > 2.5


def test_the_seeds_reset_at_every_miss_stops_for_the_flickering_obstacle():
    run = _run([FLICKER], sighting_grace=0.0, sudden_divert=False)
    sightings = run.events[run.events.event == "sighted"]
    assert len(sightings) > 2                      # the sighting was lost and found again
    assert run.metrics["stop_reason"] == "stopped_obstacle"
    assert not run.metrics["collided"]


@pytest.mark.parametrize("x", [6.9, 7.1, 7.3, 7.4])
def test_a_box_near_the_goal_is_passed_and_the_goal_reached(x):
    """Boxes whose back is 0.2-0.9 m before the goal: the last stretch is a return point."""
    box = pp.Box((x, 0.0), (0.4, 0.4))
    run = _run([box])
    assert run.metrics["reached_goal"] and not run.metrics["collided"], run.metrics["stop_reason"]
    assert (run.events["event"] == "mode3").any()
    seed = _run([box], variant="seed")
    assert seed.metrics["stop_reason"] == "no_return_point" and not seed.metrics["collided"]


def _mode1_ranges(run):
    return [float(re.search(r"seen at ([\d.]+)", d).group(1))
            for d in run.events.loc[run.events.event == "mode1", "detail"]]


def test_no_mode1_starts_inside_the_seeds_condition_after_a_rejoin():
    """Two boxes 1.4 m apart, the second shifted 0.15 m left: its narrower side reaches
    b = 0.05 m across the path, so a mode 1 needs range − b > 0.5 m (seed 4.2.8, α = 45°)."""
    second = pp.Box((4.8, 0.15), (0.4, 0.4))
    obstacles = [pp.Box((3.0, 0.0), (0.4, 0.4)), second]
    b = max(0.0, 0.5 * second.size[1] - second.center[1])
    old = _run(obstacles, path=LONG, rejoin_lookout=False)
    assert min(_mode1_ranges(old)) - b < 0.5           # the old rule: mode 1 at 0.26 m
    run = _run(obstacles, path=LONG)
    assert run.metrics["reached_goal"] and not run.metrics["collided"]
    assert all(r - b > 0.5 for r in _mode1_ranges(run))
    assert run.metrics["min_clearance"] > 0.2


WIDE_CELLS = sorted({(1.15, 1.7), (1.2, 1.75), (1.25, 1.8), (1.25, 1.85), (1.3, 1.85), (1.3, 1.9)})


@pytest.mark.parametrize("b, d", WIDE_CELLS)
def test_wide_boxes_inside_the_condition_are_avoided(b, d):
    """The six wide-box cells inside the condition (tests/test_lessons_n03.py: KNOWN_SEED_FAILURES): the mode-1 waypoint now
    clears the corner, and the box is avoided; the seed's waypoint (and mode 2's seed window)
    still stops no_opening."""
    run = n03.simulate_case(b, d, variant="ppbook")
    m = run.metrics
    assert m["reached_goal"] and m["obstacles_avoided"] == 1 and not m["collided"]
    ret = run.events[run.events.event == "mode3"]
    assert float(ret["x"].iloc[-1]) > run.obstacles[0].center[0] + 0.5 * run.obstacles[0].size[0]
    seed = n03.simulate_case(b, d, variant="ppbook",
                             params={"clear_corner": False, "mode2_widen_deg": 0.0})
    assert seed.metrics["stop_reason"] == "no_opening" and not seed.metrics["collided"]


def test_the_seed_variant_is_the_seeds_rules_and_each_is_a_recorded_departure():
    p = pp.config.Params.build(variant="seed").replanner.rules()
    assert (p.sighting_grace, p.goal_return, p.rejoin_lookout, p.sudden_divert, p.clear_corner,
            p.detection) == (0.0, False, False, False, False, "seed")
    assert pp.config.Params.build().replanner.rules() == pp.config.Params.build().replanner
    records = {d.key: d for d in all_departures()}
    for key, name in (("sighting_grace", "sighting_grace"), ("goal_return", "goal_return"),
                      ("rejoin_lookout", "rejoin_lookout"), ("sudden_divert", "sudden_divert"),
                      ("mode1_clear_corner", "clear_corner")):
        assert records[key].parameter.startswith(f"{name}=")
        assert "variant" in records[key].seed_setting


def _wall_tip_map():
    """A wall block whose corner lies 0.095 m beside the path y = 0 at x = 3 m."""
    occ = np.zeros((80, 160), np.int8)                 # x -1..7 m, y -2.005..1.995 m
    occ[42:62, 80:90] = 100
    return pp.GridMap(occ, 0.05, (-1.0, -2.005, 0.0))


def test_a_wall_tip_the_path_passes_closer_than_the_monitor_margin_is_gone_round():
    """The footprint (half-width 0.089 m) would clear the tip by 6 mm, inside the collision
    monitor's 0.03 m margin: ignoring the map's walls used to end in a safety stop."""
    gm = _wall_tip_map()
    path = pp.interpolate([[0.0, 0.0], [6.0, 0.0]], 60)
    tip = float(pp.World(gm).clearance([[3.0, 0.0]])[0])
    assert tip == pytest.approx(0.095, abs=1e-9)
    run = pp.simulate(path, gridmap=gm, replan=True)
    every = pp.simulate(path, gridmap=gm, replan=True, ignore_map_walls=False)
    assert run.metrics["reached_goal"] and every.metrics["reached_goal"]
    assert not run.metrics["collided"]
    assert run.metrics["obstacles_avoided"] == every.metrics["obstacles_avoided"] == 1
    # walls the path clears by more than the monitor's reach are still skipped
    far = pp.simulate(path + [0.0, -0.2], gridmap=gm, replan=True)
    assert far.metrics["reached_goal"] and far.metrics["replans"] == 0


def test_an_obstacle_appearing_inside_the_detection_distance_with_room_beside_it_is_avoided():
    """0.8 m ahead, a 0.4 m box: e = 0.8·tan 45° − 0.2 = 0.6 m > 2·clearance, so ppbook diverts
    at once; the seed's rule stops; a wide box (e = 0.4 m) stops with ppbook's rule too."""
    x_then = 0.22 * 5.0
    box = pp.Box((x_then + 0.8 + 0.2, 0.0), (0.4, 0.4), appear_at=5.0)
    run = _run([box])
    assert run.metrics["reached_goal"] and not run.metrics["collided"]
    assert run.metrics["obstacles_avoided"] == 1
    assert _run([box], variant="seed").metrics["stop_reason"] == "stopped_obstacle"
    wide = pp.Box((x_then + 0.8 + 0.4, 0.0), (0.8, 0.8), appear_at=5.0)
    stop = _run([wide])
    assert stop.metrics["stop_reason"] == "stopped_obstacle" and not stop.metrics["collided"]
    assert "e = 0.4" in stop.events["detail"].iloc[-1]


# ---------------------------------------------------------------- the recovery re-plan
# issue 14's benchmark, single family, placement 20: a cylinder in alternative map 2's door. The
# mode-1 waypoint lands beside the wall left of the door, where the lateral scan finds no opening
# although the door's 0.8 m gap beside the cylinder holds the seed's 0.5 m box.
DOOR_START, DOOR_GOAL = (-5.775, 4.925), (-8.225, 0.175)
DOOR_CYLINDER = pp.Cylinder((-7.08, 1.275), 0.131)


def _door(**kw):
    gm = pp.load_map("alt2")
    route = pp.plan(pp.seed_costmap(gm), DOOR_START, DOOR_GOAL)
    return pp.simulate(route, gridmap=gm, obstacles=[DOOR_CYLINDER], replan=True, **kw)


def test_without_the_recovery_the_modes_stop_in_the_door():
    run = _door(recovery=False)
    assert run.metrics["stop_reason"] == "no_opening" and not run.metrics["collided"]


def test_the_recovery_replans_through_the_door_and_reaches_the_goal():
    from ppbook.robustness import footprint_collisions

    run = _door()
    assert run.metrics["reached_goal"] and footprint_collisions(run) == 0
    replans = run.events[run.events.event == "replanned"]
    assert len(replans) == 1 and "recovery 1 (no_opening" in replans["detail"].iloc[0]
    # the re-planned path keeps the seed's 0.5 m box off the cylinder
    assert run.metrics["min_clearance"] > 0.25 - 0.05


def test_the_seed_variant_has_no_recovery():
    from ppbook.replanner import ReplannerParams

    assert ReplannerParams(variant="seed").rules().recovery is False
    assert "replanner_recovery" in {d.key for d in all_departures()}


def test_without_a_map_the_recovery_cannot_replan_and_the_modes_stop_as_before():
    wide = [pp.Box((4.0, 0.0), (0.6, 3.0))]       # wider than the front window: no opening
    # (mode 2's widened window goes round it: test_mode2_widens_...; here the modes stop first)
    with_rec = _run(wide, mode2_widen_deg=0.0)
    without = _run(wide, recovery=False, mode2_widen_deg=0.0)
    assert with_rec.metrics["stop_reason"] == without.metrics["stop_reason"] == "no_opening"
    assert with_rec.log.equals(without.log)


def test_an_obstacle_appearing_too_close_is_replanned_round_on_a_map():
    from ppbook.robustness import footprint_collisions

    gm = pp.GridMap(np.zeros((80, 220), np.int8), 0.05, (-1.0, -2.0, 0.0))
    wide = [pp.Box((4.0, 0.0), (0.4, 1.0), appear_at=13.0)]   # e = 0.44 m < 2·clearance at 0.94 m
    stopped = pp.simulate(PATH, gridmap=gm, obstacles=wide, replan=True, recovery=False)
    assert stopped.metrics["stop_reason"] == "stopped_obstacle"
    run = pp.simulate(PATH, gridmap=gm, obstacles=wide, replan=True)
    assert run.metrics["reached_goal"] and footprint_collisions(run) == 0
    assert "recovery 1 (stopped_obstacle" in run.events[run.events.event == "replanned"]["detail"].iloc[0]


# ---------------------------------------------------------------- a new path behind the robot
def _ring():
    """A 6 x 3 m room round a central block: a ring corridor 0.6 m wide; the path runs 3 m along
    its bottom leg, y = 0.35 m."""
    occ = np.zeros((60, 120), np.int8)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = 100
    occ[13:47, 13:107] = 100
    return pp.GridMap(occ, 0.05, (0.0, 0.0, 0.0)), pp.interpolate([[1.5, 0.35], [4.5, 0.35]], 60)


# a box closing the bottom leg 0.5 m ahead of the robot: the recovery re-plans back round the ring
RING_BOX = pp.Box((2.6, 0.35), (0.3, 0.6), appear_at=2.0)


def test_a_recovery_path_behind_the_robot_starts_with_a_turn_in_place():
    """issue 14's 13 unexplained monitor stops: the re-plan's first leg points back; driving
    into it at cruise speed (the seed's law turns at its full rate, radius 0.08 m) brings a wall
    into the monitor's zone. Turning in place first, the robot goes round the ring."""
    from ppbook.robustness import footprint_collisions

    gm, path = _ring()
    old = pp.simulate(path, gridmap=gm, obstacles=[RING_BOX], replan=True, time_limit=200,
                      turn_in_place_deg=180.0)
    assert old.metrics["stop_reason"] == "safety_stop" and not old.metrics["collided"]
    run = pp.simulate(path, gridmap=gm, obstacles=[RING_BOX], replan=True, time_limit=200)
    assert run.metrics["reached_goal"] and footprint_collisions(run) == 0
    ev = run.events
    turn = ev[ev.event == "turn"]
    assert list(ev.event[:3]) == ["sighted", "replanned", "turn"] and len(turn) == 1
    assert abs(float(turn["angle_deg"].iloc[0])) > 150
    # the turn: no forward speed until the heading is within the aligned bearing of the new path
    t0 = float(turn["t"].iloc[0])
    log = run.log[run.log.t >= t0]
    moving = int(np.flatnonzero(log["v"].to_numpy() > 0)[0])
    assert moving >= 5 and (log["w"].iloc[:moving].abs() > 0.5).all()
    assert float(log["yaw"].iloc[moving]) == pytest.approx(math.pi, abs=math.radians(30))


def test_no_turn_in_place_with_something_inside_the_turning_circle_or_under_the_seed_rules():
    from ppbook.replanner import PathWatch, ReplannerParams, Update

    assert ReplannerParams(variant="seed").rules().turn_in_place_deg == 180.0
    rec = {d.key: d for d in all_departures()}["turn_in_place"]
    assert rec.parameter.startswith("turn_in_place_deg=") and "variant" in rec.seed_setting
    with pytest.raises(pp.ParameterError, match="turn_in_place_deg"):
        ReplannerParams(turn_in_place_deg=200.0)
    p = pp.config.Params.build()
    watch = PathWatch(PATH, p.replanner, tolerance=0.05, interpolation=p.interpolation,
                      robot=p.robot, lidar=p.lidar, lookahead=0.2)
    behind = np.array([[0.0, 0.0], [-1.0, 0.0]])
    free, near = np.full(360, np.inf), np.full(360, np.inf)
    near[120] = 0.13                                   # inside the circumscribed radius + margin
    for ranges, turns in ((free, True), (near, False)):
        watch.turn = None
        upd = Update(append=behind)
        watch._start_turn(0.0, (0.0, 0.0, 0.0), ranges, upd)
        assert (watch.turn is not None) == turns and (upd.speed_scale == 0.0) == turns
    ahead = Update(append=-behind)
    watch.turn = None
    watch._start_turn(0.0, (0.0, 0.0, 0.0), free, ahead)
    assert watch.turn is None and ahead.speed_scale is None


def test_a_law_with_no_yaw_rate_at_standstill_ends_the_turn_and_drives_on():
    """The textbook law (w = v·κ) cannot turn at speed 0: the turn ends after the settling ticks
    instead of holding the robot for ever."""
    gm, path = _ring()
    run = pp.simulate(path, gridmap=gm, obstacles=[RING_BOX], replan=True, time_limit=60,
                      law="textbook")
    t0 = float(run.events.loc[run.events.event == "turn", "t"].iloc[0])
    log = run.log[run.log.t > t0]
    assert (log["v"] > 0).any()
    assert float(log.loc[log["v"] > 0, "t"].iloc[0]) - t0 <= 0.05 * (TURN_SETTLE + 2)
    assert run.metrics["stop_reason"] != "time_limit"


# issue 14's benchmark, sudden family, placement 10 (rounded): a box appears in a door of
# alternative map 2; the recovery re-plans through the door beside it
SUDDEN_START, SUDDEN_GOAL = (-2.675, 5.025), (1.425, -3.025)
SUDDEN_BOX = pp.Box((-2.33, 0.87), (0.4, 0.56), yaw=1.155, appear_at=8.1)


def test_an_obstruction_on_the_recovery_path_is_replanned_not_diverted_from(monkeypatch):
    """Coming round to the door on the recovery path, the robot sees a face of the box the
    re-plan had not seen, within the detection band: mode 1 diverted away from the door, three
    recoveries re-planned back and the mission stopped no_opening. Re-planned with that face
    marked, the robot goes through the door."""
    from ppbook import replanner
    from ppbook.robustness import footprint_collisions

    gm = pp.load_map("alt2")
    route = pp.plan(pp.seed_costmap(gm), SUDDEN_START, SUDDEN_GOAL)
    monkeypatch.setattr(replanner, "MAX_REFRESHES", 0)
    old = pp.simulate(route, gridmap=gm, obstacles=[SUDDEN_BOX], replan=True)
    assert old.metrics["stop_reason"] == "no_opening" and footprint_collisions(old) == 0
    assert (old.events.event == "replanned").sum() == replanner.MAX_RECOVERIES
    monkeypatch.undo()
    run = pp.simulate(route, gridmap=gm, obstacles=[SUDDEN_BOX], replan=True)
    assert run.metrics["reached_goal"] and footprint_collisions(run) == 0
    details = run.events.loc[run.events.event == "replanned", "detail"].tolist()
    assert details[0].startswith("recovery 1") and len(details) >= 2
    assert all(d.startswith("on the recovery path") for d in details[1:])
    assert run.metrics["duration"] < old.metrics["duration"]


def test_a_rejoin_with_the_goal_behind_turns_in_place_instead_of_orbiting_the_goal():
    """issue 14's benchmark, near_goal family, placement 75 (rounded): the return point lies
    0.12 m from the goal, 94° off the heading on arrival. Driving on, the seed's law circles
    the goal at its turning radius (0.22 m/s / 2.84 rad/s = 0.077 m, over the 0.05 m goal
    tolerance) until the time limit; turning in place first, the robot reaches it."""
    gm = pp.load_map("default")
    route = pp.plan(pp.seed_costmap(gm), (0.575, 2.725), (2.025, -2.175))
    cyl = pp.Cylinder((2.177, -1.673), 0.156)
    run = pp.simulate(route, gridmap=gm, obstacles=[cyl], replan=True)
    assert run.metrics["reached_goal"], run.metrics["stop_reason"]
    ev = run.events
    k = int(np.flatnonzero(ev.event.to_numpy() == "rejoined")[0])
    assert ev.event.iloc[k + 1] == "turn" and ev.t.iloc[k + 1] == ev.t.iloc[k]
    assert run.metrics["duration"] < 60


def test_mode2_widens_its_window_where_the_bubble_closes_the_only_opening():
    """Found by hypothesis in notebook 03's claim (any window 30..60°, d·tan α − b > 0.5 m): at
    α = 54°, b = 1 m, d = 3.3 m the second mode-2 segment heads into the box's far corner; the
    only opening lies just right of straight ahead, outside the lateral window, and the bubble
    closes the rest (``no_opening`` beside the box). Widened to the other side, the next segment
    passes the corner and the robot rejoins."""
    old = n03.simulate_case(1.0, 3.3, alpha_deg=54.0, variant="ppbook",
                            params={"mode2_widen_deg": 0.0})
    assert old.metrics["stop_reason"] == "no_opening" and not old.metrics["collided"]
    run = n03.simulate_case(1.0, 3.3, alpha_deg=54.0, variant="ppbook")
    assert run.metrics["reached_goal"] and not run.metrics["collided"]
    assert "rejoined" in set(run.events.event)
    from ppbook.replanner import ReplannerParams

    assert ReplannerParams(variant="seed", mode2_widen_deg=45.0).rules().mode2_widen_deg == 0.0
    with pytest.raises(pp.ParameterError, match="mode2_widen_deg"):
        ReplannerParams(mode2_widen_deg=-1)
