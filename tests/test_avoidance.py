"""The avoidance condition (seed 4.2.8): its algebra, ppbook's window condition, the simulated
study, and hypothesis tests over random placements that satisfy the seed's condition."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import ppbook as pp
from ppbook import avoidance as av
from ppbook.findings import VERDICTS

# Cases on the study's 0.05 m grid (b in 0.05..1.3 m, d in 0.5..2.5 m, centred cubes) that satisfy
# the seed's condition d·tan45° − b > 0.5 m and still are NOT avoided: the replanner stops with
# "no_opening" in mode 2 (the mode-1 waypoint ends in front of the wide box's face). Found by
# simulating all 689 grid cells that satisfy the condition; reported to the lead. Only these
# cells are exempt from the success assertion, and for them the measured failure is asserted.
KNOWN_FAILURES = {(1.15, 1.7), (1.2, 1.75), (1.25, 1.8), (1.25, 1.85), (1.3, 1.85), (1.3, 1.9)}


def test_condition_algebra_matches_the_seed():
    g = av.avoidance_geometry(1.3, 0.5, 45.0)
    assert g.e == pytest.approx(0.8)
    assert g.feasible
    assert g.min_detect_distance == pytest.approx(1.0)
    # the margin is exactly zero on the boundary d = (b + box)/tan(alpha), for any alpha
    b, alpha = np.linspace(0, 1.2, 7), np.radians(np.linspace(20, 70, 7))
    assert np.allclose(pp.avoidance_margin(av.min_detect_distance(b, alpha), b, alpha), 0.5)


def test_window_condition_is_the_opening_and_the_waypoint():
    low, high, mid = av.mode1_opening(1.3, 0.5, math.pi / 4)
    assert low == pytest.approx(math.atan2(0.5, 1.3) + math.asin(0.25 / math.hypot(1.3, 0.5)))
    assert mid == pytest.approx(0.5 * (low + math.pi / 4))
    # a closed window gives NaN and a failed condition
    low, _, mid = av.mode1_opening(0.6, 1.0, math.pi / 4)
    assert np.isnan(low) and np.isnan(mid)
    assert not av.window_condition(0.6, 1.0, math.pi / 4)
    # vectorised over arrays
    assert av.window_condition(np.array([1.3, 0.6]), np.array([0.5, 1.0]), math.pi / 4).tolist() == [True, False]


def test_geometry_rejects_bad_input():
    with pytest.raises(pp.ParameterError, match="alpha_deg"):
        av.avoidance_geometry(1.3, 0.5, 95.0)
    with pytest.raises(pp.ParameterError, match="d must be"):
        av.avoidance_geometry(-1.0, 0.5)


def test_geometry_figure_and_table():
    ax = av.avoidance_geometry(1.3, 0.5).plot()
    assert "e = d·tan α − b = 0.80 m" in ax.get_title()
    t = av.condition_table(d=(0.8, 1.3), b=0.5)
    assert t["seed: e > 0.5 m"].tolist() == [False, True]


def test_outcome_classes():
    ok = av.simulate_case(0.3, 1.3)
    assert av.outcome(ok) == "avoided"
    closed = av.simulate_case(1.0, 0.8)   # e = -0.2 m: the front window has no opening
    assert av.outcome(closed) == "stopped" and closed.metrics["stop_reason"] == "no_opening"
    assert not closed.metrics["collided"]


@pytest.fixture(scope="module")
def study():
    return av.feasibility_study(n=24, seed=0)     # the notebook's size under PPBOOK_FAST=1


def test_study_table_and_agreement(study):
    t = study.table
    assert len(t) == 24
    assert set(t["outcome"]) <= set(av.OUTCOMES)
    assert np.allclose(t["e"], t["d"] - t["b"])                # alpha = 45°
    assert study.agreement == pytest.approx(float((t["predicted"] == t["avoided"]).mean()))
    assert 0.0 <= study.agreement <= 1.0
    assert (study.disagreements["reason"] != "").all()
    assert int(study.confusion().to_numpy().sum()) == 24
    assert study.plot().get_title().startswith("24 simulated cases")


def test_findings_03_verdicts(study):
    found = av.findings_03(study)
    assert all(f.verdict in VERDICTS for f in found)
    # the algebra holds; e > box is sufficient only partly (wide boxes stop in mode 2) and not
    # necessary (smaller boxes are avoided below the line), so it predicts the outcome partly;
    # ppbook's window condition predicts better; nothing collides. (The 160-case study of the
    # full notebook gives the same verdicts.)
    assert [f.verdict for f in found] == ["holds", "partly", "does not hold", "partly", "holds",
                                          "holds"]
    assert study.window_agreement > study.agreement


def test_off_centre_finding(study):
    shifted = av.feasibility_study(n=24, offset_range=(0.0, 0.3), seed=1)
    assert (shifted.table["offset"].abs() > 0).all()
    found = av.findings_03(study, shifted=shifted)
    assert len(found) == 7 and found[-1].verdict == "holds"


def _rejoined_and_reached(run):
    """The robot rejoined the original path past the obstacle and reached the goal."""
    m = run.metrics
    ev = run.events
    back = run.obstacles[0].center[0] + 0.5 * run.obstacles[0].size[0]
    rejoin = ev[ev["event"] == "rejoined"]
    ret = ev[ev["event"] == "mode3"]
    assert m["reached_goal"], m["stop_reason"]
    assert not m["collided"]
    assert len(rejoin) >= 1 and len(ret) >= 1
    assert float(ret["x"].iloc[-1]) > back                     # the return point is past the box
    after = run.log[run.log["t"] >= float(rejoin["t"].iloc[0])]
    assert float(np.abs(after["y"]).min()) < 0.05              # back on the original path y = 0


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(b=st.floats(0.05, 0.75), offset=st.floats(-0.2, 0.2), depth=st.floats(0.2, 1.2))
def test_seed_distance_avoids_any_box_inside_the_condition(b, offset, depth):
    """At the seed's d = 1.3 m the condition is b < 0.8 m: every such box, shifted across the
    path and of any depth, is avoided without contact and the robot rejoins the path."""
    assert pp.avoidance_margin(1.3, b, math.pi / 4) > 0.5
    run = av.simulate_case(b, 1.3, offset=offset, depth=depth)
    _rejoined_and_reached(run)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(b_cells=st.integers(1, 26), d_cells=st.integers(10, 50))
def test_any_grid_case_inside_the_condition_is_avoided(b_cells, d_cells):
    """Random (b, d) on the 0.05 m grid with e > 0.5 m: avoided, rejoined, goal reached, except
    the explicit KNOWN_FAILURES, for which the measured failure (a stated stop, no contact) is
    asserted instead."""
    b, d = round(0.05 * b_cells, 2), round(0.05 * d_cells, 2)
    assume(d - b > 0.5 + 1e-9)
    run = av.simulate_case(b, d)
    if (b, d) in KNOWN_FAILURES:
        assert run.metrics["stop_reason"] == "no_opening" and not run.metrics["collided"]
        return
    _rejoined_and_reached(run)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(alpha_deg=st.floats(30.0, 60.0), b=st.floats(0.05, 1.0), frac=st.floats(0.01, 1.0))
def test_other_front_windows_inside_the_condition(alpha_deg, b, frac):
    """Any window half-width 30..60° (``front_window_deg``) and any d with d·tan(alpha) − b >
    0.5 m (up to 3.3 m, inside the lidar's 3.5 m): avoided, rejoined, goal reached. (Boxes reach
    at most 1 m across here; wider ones are the grid test's, with its known failures.)"""
    d_min = float(av.min_detect_distance(b, math.radians(alpha_deg))) + 0.01
    assume(d_min < 3.3)
    d = d_min + frac * (3.3 - d_min)
    assert pp.avoidance_margin(d, b, math.radians(alpha_deg)) > 0.5
    _rejoined_and_reached(av.simulate_case(b, d, alpha_deg=alpha_deg))


@pytest.mark.parametrize("b, d", sorted(KNOWN_FAILURES))
def test_known_failures_stop_before_the_box(b, d):
    """Each known counterexample ends with a stated stop in mode 2, in front of the box."""
    run = av.simulate_case(b, d)
    assert run.metrics["stop_reason"] == "no_opening"
    assert "lateral" in run.events["detail"].iloc[-1]
    assert not run.metrics["collided"]
    assert run.metrics["min_clearance"] > 0.3


def test_explorers_redraw():
    from ppbook.widgets import avoidance as wa

    geo = wa.geometry_explorer()
    assert len(geo.figures.children) == 1
    geo.controls["b"].value = 1.2
    geo.refresh(raise_errors=True)
    case = wa.case_explorer()
    assert len(case.figures.children) == 1
    case.controls["d"].value = 0.8
    case.refresh(raise_errors=True)


def test_lessons_findings_03_is_the_notebooks():
    from ppbook import lessons

    assert [f.verdict for f in lessons.findings_03()] == ["holds", "partly", "does not hold",
                                                          "partly", "holds", "holds", "holds"]
