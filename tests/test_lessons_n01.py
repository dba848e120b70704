"""Notebook 01's lesson module: the footprint, inflation and cost-weight studies, the random-grid
family against the exact optimum, and the findings."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import ppbook as pp
from ppbook.lessons import n01_costmap_and_lazy_theta_star as n01


def test_verdicts_by_key():
    assert n01.findings().verdicts == {
        "footprint_twice": "does not hold", "footprint_safer": "holds", "inflation_safer": "holds",
        "centre_clearance": "holds", "cost_weight_trade": "holds",
        "waypoints_at_heading_changes": "holds", "lazy_fewer_checks": "holds",
        "lazy_as_short": "holds", "astar_bound": "holds", "any_angle_not_optimal": "holds"}


def test_fast_and_full_mode_give_the_same_verdicts(monkeypatch):
    verdicts = {}
    for flag in ("1", "0"):
        monkeypatch.setenv("PPBOOK_FAST", flag)
        n01.grid_family.cache_clear()
        verdicts[flag] = n01.findings().verdicts
    assert verdicts["1"] == verdicts["0"]


def _inflation(plain, aware):
    """A synthetic inflation study: closest approach (low, high) per cost weight."""
    rows = []
    for weight, (lo, hi) in ((0.0, plain), (5.0, aware)):
        for radius, clear in ((0.6, lo), (3.0, hi)):
            rows.append(dict(inflation_radius=radius, cost_scaling_factor=1.2, cost_weight=weight,
                             length_m=10.0, min_clearance_m=clear, mean_clearance_m=clear))
    return pd.DataFrame(rows)


@pytest.mark.parametrize("plain, aware, verdict", [
    ((0.56, 0.56), (0.60, 0.80), "holds"),             # the cost-aware plan gains 0.20 m
    ((0.56, 0.70), (0.60, 0.62), "does not hold"),     # only the distance-only one (not measured)
    ((0.56, 0.56), (0.60, 0.60), "does not hold"),
])
def test_the_inflation_rule_reads_the_cost_aware_planner(plain, aware, verdict):
    gain, detail = n01.inflation_gain(_inflation(plain, aware))
    assert gain == pytest.approx(aware[1] - aware[0])
    assert "cost_weight 0" in detail and "cost_weight 5" in detail
    claim = next(c for c in n01.CLAIMS if c.key == "inflation_safer")
    assert claim.test(gain).verdict == verdict


def test_the_inflation_gain_needs_its_radii_and_weight():
    with pytest.raises(ValueError, match="cost_weight 2"):
        n01.inflation_gain(_inflation((0.5, 0.5), (0.6, 0.7)), weight=2.0)
    with pytest.raises(ValueError, match="inflation radii"):
        n01.inflation_gain(_inflation((0.5, 0.5), (0.6, 0.7)), high=2.0)


def test_inflation_settings_move_only_the_cost_aware_plan():
    """The seed's 3.1: inflation settings shape costs 1..252, so only a cost-aware search sees them."""
    gm = pp.load_map("default")
    start, goal = n01.QUERY
    study = n01.inflation_study(gm, start, goal, inflation_radii=(0.6, 3.0),
                                cost_scaling_factors=(1.2, 5.0), cost_weights=(0.0, 5.0))
    plain, aware = study[study.cost_weight == 0], study[study.cost_weight > 0]
    assert plain.same_as_shortest.all() and plain.length_m.nunique() == 1
    assert not aware.same_as_shortest.any()
    assert (aware.min_clearance_m.to_numpy() > plain.min_clearance_m.to_numpy()).all()
    assert aware.length_m.nunique() > 1                               # the settings now matter
    from ppbook.widgets.planning import inflation_planner_explorer

    box = inflation_planner_explorer(gm, start, goal)
    box.controls["cost_weight"].value = 0.0
    box.refresh(raise_errors=True)
    assert box.last_error is None and len(box.figures.children) == 1


def test_cost_weight_study_trades_length_for_clearance():
    cm = pp.seed_costmap(pp.load_map("default"))
    t = n01.cost_weight_study(cm, *n01.QUERY, weights=(0.0, 5.0)).set_index("cost_weight")
    assert t.loc[5.0, "length_m"] >= t.loc[0.0, "length_m"] - 1e-9     # distance-only is shortest
    assert t.loc[5.0, "min_clearance_m"] > t.loc[0.0, "min_clearance_m"]


def test_footprint_study_uses_both_footprints_on_both_queries():
    t = n01.footprint_study(pp.load_map("default"))
    assert len(t) == 4 and t.footprint.nunique() == 2
    seed, burger = (g["inscribed radius [m]"].iat[0] for _, g in t.groupby("footprint", sort=False))
    assert seed == pytest.approx(0.55, abs=0.01) and burger < 0.12


def test_path_length_study():
    table = n01.path_length_study(shapes=((12, 12),), fractions=(0.1, 0.3), n_trials=4, seed=2)
    assert len(table) == 2 * 4 * 3
    assert (table["ratio"] >= 1 - 1e-9).all()
    mean = table.groupby("algorithm")["ratio"].mean()
    assert mean["lazy_theta_star"] < mean["astar"] and mean["theta_star"] < mean["astar"]
    los = table.groupby("algorithm")["los_checks"].sum()
    assert los["lazy_theta_star"] < los["theta_star"]


def test_random_free_corner_touches_a_free_cell():
    grid = pp.planning.random_grid((8, 9), 0.6, seed=1)
    rng = np.random.default_rng(0)
    pad = np.pad(grid, 1, constant_values=True)
    for _ in range(50):
        x, y = n01.random_free_corner(grid, rng)
        assert not pad[y:y + 2, x:x + 2].all()


def test_waypoint_table_segments_add_up_to_the_plan_length():
    cm = pp.seed_costmap(pp.load_map("default"))
    p = pp.plan(cm, *n01.SEED_QUERY)
    t = n01.waypoint_table(p)
    assert len(t) == len(p.waypoints)
    assert t["to next [m]"].sum() == pytest.approx(p.length, abs=0.01)
    assert (t["turn here [deg]"].iloc[1:-1] > 0).all()
