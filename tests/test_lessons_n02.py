"""Notebook 02's lesson module: the three-point cases, the methods on planned paths, the
first-triple limitation on three sets of paths, points per lookahead and the findings."""

from __future__ import annotations

import numpy as np
import pytest

import ppbook as pp
from ppbook.interpolation import interpolate_pieces, interpolation_metrics, monotonicity_case
from ppbook.lessons import n02_interpolation_monotonicity as n02


@pytest.fixture(scope="module")
def studies():
    return n02.default_studies()


def test_verdicts_by_key(studies):
    assert n02.findings().verdicts == {
        "few_triples": "does not hold", "corner_clusters": "partly", "splines_soften": "partly",
        "triples_better": "partly", "smooth_lowers_turn": "partly",
        "smooth_keeps_clearance": "holds", "ten_points_per_L": "holds"}


def test_fast_and_full_mode_give_the_same_verdicts(monkeypatch):
    verdicts = {}
    for flag in ("1", "0"):
        monkeypatch.setenv("PPBOOK_FAST", flag)
        n02._default_studies.cache_clear()
        verdicts[flag] = n02.findings().verdicts
    assert verdicts["1"] == verdicts["0"]


def test_the_new_name_measures_the_same_as_the_old():
    m = interpolation_metrics([[0, 0], [1, 0], [1, 1]], [[0, 0], [1, 0], [1, 1]])
    assert m["max_turn_per_step_deg"] == m["max_heading_jump_deg"] == pytest.approx(90.0)
    t = n02.compare_methods([[0, 0], [1, 0], [1, 1]])
    assert "max_turn_per_step_deg" in t.columns and "max_heading_jump_deg" not in t.columns


def test_methods_table_keeps_the_columns_a_student_needs():
    t = n02.methods_table(n02.compare_methods(n02.BEST_TRIPLES_DEMO))
    assert len(t.columns) <= 5 and all("[" in c for c in t.columns)


def test_held_out_family_is_deterministic_and_far_apart(studies):
    cms = studies[0]
    a = n02.planned_family(cms, n=4)
    b = n02.planned_family(cms, n=4)
    for (na, sa, ga, pa), (nb, sb, gb, pb) in zip(a, b):
        assert (na, sa, ga) == (nb, sb, gb)
        np.testing.assert_array_equal(pa.waypoints, pb.waypoints)
        assert np.hypot(sa[0] - ga[0], sa[1] - ga[1]) >= n02.FAMILY["min_distance"]
    assert {n for n, *_ in a} == set(cms)                  # the costmaps take turns


def test_triples_outcomes_count_better_only_where_the_choice_changes_the_path(studies):
    _, six, family = studies
    for table in (six, family, n02.demo_row()):
        o = n02.triples_outcomes(table)
        assert not (o.better & ~o.differs).any()
        assert not (o.better & ~o["lower turn"]).any()
    demo = n02.triples_outcomes(n02.demo_row())
    assert demo.differs.all() and demo["lower turn"].all() and not demo.better.any()  # strays too far


def test_compare_on_plans_reports_the_seed_spline_pieces(studies):
    cms, six, _ = studies
    name, start, goal, plan = n02.six_plans(cms)[0]
    pieces = interpolate_pieces(plan.waypoints, method="seed").pieces
    assert six["seed spline_pieces"].iat[0] == sum(p.case != "linear" for p in pieces)
    assert six["pieces"].iat[0] == len(pieces)


def test_case_grid_fits_the_output_area():
    fig = n02.case_grid()
    w, h = fig.get_size_inches()
    assert w <= 9.6 and h <= 7.0
    assert sum(ax.get_visible() and ax.axison for ax in fig.axes) == len(n02.triple_presets())


def test_pieces_table_covers_the_path():
    r = interpolate_pieces([[0, 0], [1, 1], [2, 0], [2, -1]], 30)
    t = n02.pieces_table(r)
    assert len(t) == len(r.pieces)
    assert t["length [m]"].sum() == pytest.approx(interpolation_metrics(r.points, r.waypoints)["length_m"],
                                                 abs=0.01)


# ---------------------------------------------------------------------------------- moved from test_interpolation


@pytest.mark.parametrize("name, expected", [
    ("increasing x", "x-monotone"), ("decreasing x", "x-monotone"), ("y-monotone only", "y-monotone"),
    ("neither", "neither"), ("vertical segment", "y-monotone"), ("horizontal segment", "neither"),
    ("repeated point", "neither"),
])
def test_presets_cover_every_case(name, expected):
    p = n02.triple_presets()[name]
    assert monotonicity_case(*p) == expected
    c = n02.compare_triple(*p)
    cases = [piece.case for piece in c.seed.pieces]
    if expected == "neither":
        assert set(cases) == {"linear"}
    else:
        assert cases == [expected]


def test_lookahead_density_rejects_bad_lookahead():
    with pytest.raises(pp.ParameterError, match="lookahead"):
        n02.lookahead_density([[0, 0], [1, 0]], 60, 0.0)


def test_lookahead_density_counts_points_per_lookahead():
    for ppm, L in ((60, 0.2), (20, 0.5), (100, 0.14)):
        d = n02.lookahead_density([[0, 0], [3, 0]], ppm, L)
        assert d.points_per_lookahead == round(ppm * L)
        assert d.max_spacing <= 1 / ppm + 1e-12
        p = d.interpolation.points
        assert np.hypot(*(p[d.target_index] - p[d.position_index])) >= L


def test_plots_and_widgets_run():
    from ppbook.widgets.interpolation import density_explorer, triple_explorer

    r = interpolate_pieces([[0, 0], [1, 1], [2, 0], [2, -1]], 30)
    ax = r.plot()
    assert len(ax.lines) >= 3
    box = triple_explorer()
    box.refresh()
    box.preset.value = "neither"
    assert (box.controls["x1"].value, box.controls["y1"].value) == n02.triple_presets()["neither"][1]
    density_explorer([[0, 0], [1, 1], [2, 0]]).refresh()


def test_the_case_dropdown_follows_the_points():
    from ppbook.widgets.interpolation import CUSTOM, triple_explorer

    box = triple_explorer("increasing x")
    assert box.preset.value == "increasing x"
    box.controls["y1"].value = 1.5                  # no example has these points
    assert box.preset.value == CUSTOM and box.last_error is None
    for k, (x, y) in enumerate(n02.triple_presets()["neither"]):
        box.controls[f"x{k}"].value, box.controls[f"y{k}"].value = x, y
    assert box.preset.value == "neither"            # the points match an example again
    box.preset.value = "vertical segment"           # choosing an example still moves the sliders
    assert (box.controls["x2"].value, box.controls["y2"].value) == n02.triple_presets()["vertical segment"][2]
    assert box.preset.value == "vertical segment"
