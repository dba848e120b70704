"""The map, planner and trace explorers compute each setting once: a slider moved back only
re-plots."""

from __future__ import annotations

import ppbook as pp
from ppbook.widgets import maps, planning


def _count(monkeypatch, module, name):
    calls = []
    real = getattr(module, name)

    def counted(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(module, name, counted)
    return calls


def _moves(box, key, a, b):
    images = []
    for value in (b, a, b, a):
        box.controls[key].value = value
        assert box.last_error is None
        images.append(box.figures.children[0].value)
    return images


def test_costmap_explorer_inflates_each_setting_once(monkeypatch):
    calls = _count(monkeypatch, maps, "inflate")
    gridmap = pp.GridMap(pp.load_map("alt1").occupancy[:80, :80], 0.05)
    box = maps.costmap_explorer(gridmap)
    first = len(calls)
    images = _moves(box, "inflation_radius", 3.0, 1.0)
    assert len(calls) == first + 1                  # 1.0 computed once, 3.0 kept from the start
    assert images[0] != images[1] and images[0] == images[2]   # the figure follows the slider


def test_planner_explorers_plan_each_setting_once(monkeypatch):
    calls = _count(monkeypatch, planning, "plan")
    gm = pp.load_map("default")
    costmap = pp.seed_costmap(gm)
    box = planning.planner_explorer(costmap, (0.0, 0.0), (1.0, 3.0))
    first = len(calls)
    images = _moves(box, "cost_weight", 1.0, 0.0)
    assert len(calls) == first + 1 and images[0] == images[2]
    inflated = _count(monkeypatch, planning, "plan_inflated")
    box = planning.inflation_planner_explorer(gm, (0.0, 0.0), (1.0, 3.0))
    first = len(inflated)
    _moves(box, "cost_weight", 5.0, 0.0)
    assert len(inflated) == first + 1


def test_trace_explorer_searches_once_per_algorithm(monkeypatch):
    calls = _count(monkeypatch, planning, "plan_grid")
    small = pp.planning.random_grid((16, 24), 0.2, seed=3, kind="rectangles")
    box = planning.trace_explorer(small, (0, 0), (24, 16))
    first = len(calls)                              # the step range's search + the first trace
    step = box.controls["step"]
    images = _moves(box, "step", step.value, step.value + 5)
    assert len(calls) == first                      # a step is a snapshot of the kept search
    assert images[0] != images[1] and images[0] == images[2]
