"""Scenarios: frozen and hashable, planned once, simulated cheaply; the named seed missions."""

from __future__ import annotations

import numpy as np
import pytest

import ppbook as pp
from ppbook import scenario as sc


def test_named_scenarios_are_listed_and_reach_their_goal():
    names = pp.list_scenarios()
    assert {"l_path", "seed_query", "simple", "curvy", "demanding"} <= set(names)
    for name in names:
        run = pp.get_scenario(name).simulate()
        assert run.metrics["reached_goal"], name
        assert not run.metrics["collided"], name


def test_unknown_scenario_names_close_matches():
    with pytest.raises(pp.ParameterError, match="'curvy'"):
        pp.get_scenario("curvi")


def test_frozen_hashable_and_equal_by_content():
    a = pp.Scenario("x", waypoints=[[0, 0], [1, 0]], params={"lookahead": 0.3, "law": "seed"})
    b = pp.Scenario("x", waypoints=((0.0, 0.0), (1.0, 0.0)), params={"law": "seed", "lookahead": 0.3})
    assert a == b and hash(a) == hash(b) and a.key() == b.key()
    assert a.with_params(lookahead=0.4) != a
    with pytest.raises(AttributeError):
        a.name = "y"


def test_bad_scenarios_are_refused():
    with pytest.raises(pp.ParameterError, match="lookahead"):
        pp.Scenario("x", waypoints=[[0, 0], [1, 0]], params={"lookahed": 0.3})
    with pytest.raises(pp.ParameterError, match="waypoints or a map"):
        pp.Scenario("x", map="default")
    with pytest.raises(pp.ParameterError, match="two numbers"):
        pp.Scenario("x", map="default", start=(0, "a"), goal=(1, 3))


def test_plans_once_and_simulates_like_simulate():
    s = pp.get_scenario("seed_query")
    assert s.plan is s.plan                       # cached per process
    run = s.simulate(lookahead=0.3)
    direct = pp.simulate(s.plan, gridmap=s.gridmap, lookahead=0.3)
    assert run.metrics == pytest.approx(direct.metrics, nan_ok=True)
    assert np.array_equal(run.waypoints, s.plan.waypoints)


def test_a_gridmap_scenario_is_keyed_by_its_content():
    g = pp.load_map("default")
    a = pp.Scenario("g", map=g, start=(0, 0), goal=(1, 3))
    b = pp.Scenario("g", map=pp.load_map("default"), start=(0, 0), goal=(1, 3))
    assert a == b and a.key() == b.key()
    occ = g.occupancy.copy()
    occ[0, 0] = 100
    c = pp.Scenario("g", map=pp.GridMap(occ, g.resolution, g.origin), start=(0, 0), goal=(1, 3))
    assert c != a and c.key() != a.key()


def test_obstacles_and_replan_flow_into_simulate(monkeypatch):
    seen = {}

    def fake_simulate(path, **kwargs):
        seen.update(kwargs)
        return "run"

    monkeypatch.setattr("ppbook.sim.simulate", fake_simulate)
    box = pp.Box((1.0, 0.5), (0.2, 0.2))
    s = pp.Scenario("obst", waypoints=[[0, 0], [2, 0]], obstacles=(box,), replan=True,
                    params={"lookahead": 0.3})
    assert s.simulate(waypoint_tolerance=0.1) == "run"
    assert seen["obstacles"] == (box,) and seen["replan"] is True
    assert seen["lookahead"] == 0.3 and seen["waypoint_tolerance"] == 0.1
    s.simulate(**pp.load_params({"modo_replanificar": False, "modo_pid": True}).flat())
    assert seen["replan"] is False and seen["controller"] == "pid"   # a parametros.yaml's modes


def test_register_scenario_hook(monkeypatch):
    monkeypatch.setattr(sc, "_REGISTRY", dict(sc._REGISTRY))
    calls = []

    def factory():
        calls.append(1)
        return pp.Scenario("mine", waypoints=[[0, 0], [1, 1]])

    sc.register_scenario("mine", factory)
    assert calls == []                            # lazy: built on first use
    assert pp.get_scenario("mine").name == "mine" and "mine" in pp.list_scenarios()
    with pytest.raises(pp.ParameterError, match="already registered"):
        sc.register_scenario("mine", factory)
    sc._resolve.cache_clear()


def test_the_seeds_map_experiments_are_scenarios_too():
    from ppbook.scenario import SEED_EXPERIMENTS

    assert set(SEED_EXPERIMENTS) <= set(pp.list_scenarios())
    scenario = pp.get_scenario("default_obstacle")
    assert scenario.replan and scenario.obstacles and scenario.plan is not None


@pytest.fixture(scope="module")
def short_obstacle_mission():
    """The seed's planner query with a box 1.2 m along the planned path (a short replanning
    mission: cheap enough for every method and strategy)."""
    base = pp.get_scenario("seed_query")
    local = np.asarray(pp.interpolate(base.plan.waypoints), dtype=float)
    box = sc.Placement(1.2, (0.3, 0.3)).resolve(local)
    import dataclasses

    return dataclasses.replace(base, name="seed_query_box", obstacles=(box,), replan=True)


@pytest.mark.parametrize("strategy", ["modes", "costmap"])
@pytest.mark.parametrize("method", pp.interpolation.METHODS)
def test_a_scenario_is_the_same_mission_as_simulate_of_its_plan(short_obstacle_mission, method,
                                                                strategy):
    s = short_obstacle_mission
    run = s.simulate(method=method, strategy=strategy)
    direct = pp.simulate(s.plan, gridmap=s.gridmap, obstacles=s.obstacles, replan=True,
                         method=method, strategy=strategy)
    assert run.log.equals(direct.log)
    assert run.metrics == pytest.approx(direct.metrics, nan_ok=True)
    assert np.array_equal(run.local_waypoints, direct.local_waypoints)


def test_smooth_interpolation_of_a_scenario_uses_the_plans_costmap(monkeypatch):
    """The plan's costmap reaches the interpolator (it used to get the bare waypoints)."""
    seen = []
    real = pp.interpolation.interpolate

    def spy(*args, **kwargs):
        seen.append(kwargs.get("costmap"))
        return real(*args, **kwargs)

    monkeypatch.setattr(pp.interpolation, "interpolate", spy)
    s = pp.get_scenario("seed_query")
    s.simulate(method="smooth")
    assert seen and seen[-1] is s.plan.source


def test_every_seed_map_experiment_is_registered_with_its_plan():
    for name, spec in sc.SEED_EXPERIMENTS.items():
        scenario = pp.get_scenario(name)
        assert scenario.map == spec[3] and scenario.start == spec[4] and scenario.goal == spec[5]
        assert scenario.plan is not None and scenario.plan.source is not None
        assert len(scenario.obstacles) == len(spec[6]) and scenario.replan == bool(spec[6])
