"""Analytic facts of the linearised pure pursuit loop (ppbook.analysis, python-control)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ppbook as pp
from ppbook import analysis as an

SPEEDS_AND_LOOKAHEADS = [(0.05, 0.1), (0.1, 0.3), (0.22, 0.14), (0.22, 0.2), (0.5, 1.0), (1.3, 0.7)]


@pytest.mark.parametrize("v, L", SPEEDS_AND_LOOKAHEADS)
def test_textbook_damping_is_one_over_root_two_and_shape_depends_on_L_only(v, L):
    m = an.pure_pursuit_linear_model(v, L, "textbook")
    assert m.zeta == pytest.approx(1 / math.sqrt(2), rel=1e-9)
    assert m.wn == pytest.approx(math.sqrt(2) * v / L, rel=1e-9)
    # wn/v is constant for a given L: the path (e against distance) does not depend on v
    assert m.wn / v == pytest.approx(math.sqrt(2) / L, rel=1e-9)


def test_textbook_error_against_distance_is_independent_of_speed():
    slow = an.pure_pursuit_linear_model(0.05, 0.3).response(0.02)
    fast = an.pure_pursuit_linear_model(0.5, 0.3).response(0.02)
    s = np.linspace(0.0, 2.0, 50)
    assert np.allclose(np.interp(s, slow.distance, slow.e), np.interp(s, fast.distance, fast.e),
                       atol=1e-6)


@pytest.mark.parametrize("v, L", SPEEDS_AND_LOOKAHEADS)
def test_seed_law_damping(v, L):
    m = an.pure_pursuit_linear_model(v, L, "seed")
    assert m.zeta == pytest.approx(1 / math.sqrt(2 * v), rel=1e-9)
    assert m.wn == pytest.approx(math.sqrt(2 * v) / L, rel=1e-9)


def test_seed_law_at_burger_speed_is_overdamped_by_the_missing_v():
    m = an.pure_pursuit_linear_model(0.22, 0.2, "seed")
    assert m.zeta == pytest.approx(1.508, abs=1e-3)
    k_text, k_seed = an.law_gains(0.22, 0.2, "textbook"), an.law_gains(0.22, 0.2, "seed")
    assert k_seed[1] / k_text[1] == pytest.approx(1 / 0.22)  # 4.5x heading gain
    assert np.all(np.abs(m.poles.imag) < 1e-12)


def test_textbook_poles_are_minus_one_plus_minus_j_times_v_over_L():
    m = an.pure_pursuit_linear_model(0.22, 0.2)
    a = 0.22 / 0.2
    assert np.allclose(sorted(m.poles, key=lambda p: p.imag), [complex(-a, -a), complex(-a, a)])


def test_c2d_poles_are_exp_p_dt_and_sampled_loop_differs():
    m = an.pure_pursuit_linear_model(0.22, 0.14, "seed")
    d = an.discretise(m, dt=0.05)
    assert np.allclose(np.sort_complex(d.c2d_poles), np.sort_complex(np.exp(m.poles * 0.05)))
    # sampling the feedback moves the fast pole: far more than rounding
    assert np.max(np.abs(np.sort_complex(d.poles) - np.sort_complex(d.c2d_poles))) > 0.05
    # ... and the move shrinks with dt (the sampled loop tends to the continuous one)
    fine = an.discretise(m, dt=0.0005)
    assert np.allclose(np.sort_complex(fine.equivalent_poles), np.sort_complex(m.poles), rtol=0.01)


def test_sampled_response_matches_continuous_for_small_dt():
    m = an.pure_pursuit_linear_model(0.22, 0.2)
    cont = m.response(0.05)
    samp = an.discretise(m, dt=0.001).response(0.05)
    assert samp.undershoot == pytest.approx(cont.undershoot, rel=0.02)


@pytest.mark.parametrize("law", an.LAWS)
@pytest.mark.parametrize("v, L", [(0.22, 0.14), (0.22, 0.5), (0.8, 0.3)])
def test_lag_stability_boundary_is_L_over_v(law, v, L):
    m = an.pure_pursuit_linear_model(v, L, law)
    limit = an.lag_stability_limit(m)
    assert limit == pytest.approx(L / v)
    assert an.with_actuator_lag(m, 0.99 * limit).stable
    assert not an.with_actuator_lag(m, 1.01 * limit).stable


@pytest.mark.parametrize("v, L", SPEEDS_AND_LOOKAHEADS)
def test_textbook_delay_margin_formula(v, L):
    # |L(jw)| = 1 at w = (v/L)·sqrt(2 + 2·sqrt(2)); margin = atan(w·L/v) / w
    wc = v / L * math.sqrt(2 + 2 * math.sqrt(2))
    expected = math.atan(wc * L / v) / wc
    m = an.pure_pursuit_linear_model(v, L)
    assert an.delay_margin(m) == pytest.approx(expected, rel=1e-4)
    assert an.delay_margin(m) == pytest.approx(0.5206 * L / v, rel=1e-3)


def test_seed_delay_margin_at_014():
    v, L = 0.22, 0.14
    wc = math.sqrt(2 / L**2 * (1 + math.sqrt(1 + v**2)))
    expected = math.atan(wc * L / v) / wc
    margin = an.delay_margin(an.pure_pursuit_linear_model(v, L, "seed"))
    assert margin == pytest.approx(expected, rel=1e-4)
    assert 0.095 < margin < 0.105


@pytest.mark.parametrize("law", an.LAWS)
def test_continuous_delay_margin_is_the_stability_boundary(law):
    m = an.pure_pursuit_linear_model(0.22, 0.14, law)
    margin = an.delay_margin(m)
    dt = 1e-3  # fine sampling approximates the continuous delay (hold adds ~dt/2)
    assert an.discretise(m, dt, delay=dt * math.floor(0.9 * margin / dt)).stable
    assert not an.discretise(m, dt, delay=dt * math.ceil(1.1 * margin / dt)).stable


def test_sampled_delay_margin_is_below_continuous():
    for law in an.LAWS:
        m = an.pure_pursuit_linear_model(0.22, 0.14, law)
        assert an.sampled_delay_margin(m, 0.05) < an.delay_margin(m)
    # the seed law at L = 0.14 cannot survive a 0.1 s (2-tick) delay at 20 Hz
    assert not an.discretise(an.pure_pursuit_linear_model(0.22, 0.14, "seed"), 0.05, 0.1).stable
    assert an.discretise(an.pure_pursuit_linear_model(0.22, 0.14, "textbook"), 0.05, 0.1).stable


def test_predicted_undershoot_equals_step_overshoot_formula():
    for v, L in SPEEDS_AND_LOOKAHEADS:
        m = an.pure_pursuit_linear_model(v, L)
        assert an.predicted_undershoot(m) == pytest.approx(math.exp(-math.pi), rel=1e-3)
    # an underdamped seed law (v > 0.5 m/s): exp(-pi*zeta/sqrt(1-zeta^2))
    m = an.pure_pursuit_linear_model(1.3, 0.7, "seed")
    z = 1 / math.sqrt(2 * 1.3)
    assert an.predicted_undershoot(m) == pytest.approx(math.exp(-math.pi * z / math.sqrt(1 - z * z)),
                                                       rel=1e-3)
    assert an.predicted_undershoot(an.pure_pursuit_linear_model(0.22, 0.2, "seed")) == 0.0


def test_response_features_of_textbook_loop():
    v, L = 0.22, 0.2
    r = an.pure_pursuit_linear_model(v, L).response(0.05)
    assert r.damped_frequency == pytest.approx(v / L, rel=1e-3)  # wd = wn*sqrt(1-zeta^2) = v/L
    assert 3.5 * L < r.settling_distance < 5 * L  # "about 4 L of travel"


def test_pole_map_table():
    pm = an.pole_map(0.22, [0.1, 0.2, 0.4])
    t = pm.table
    assert len(t) == 2 * 3 * 2
    text = t[t.law == "textbook"]
    assert np.allclose(text.real, -0.22 / text.lookahead)
    assert np.allclose(np.abs(text.imag), 0.22 / text.lookahead)
    seed = t[t.law == "seed"]
    expected = np.sort(np.concatenate([(-1 + s * math.sqrt(1 - 0.44)) / np.array([0.1, 0.2, 0.4])
                                       for s in (1, -1)]))
    assert np.allclose(np.sort(seed.real), expected)


def test_minimum_lookahead_for_saturation():
    assert an.minimum_lookahead_for_saturation(0.22, 2.84) == pytest.approx(0.1549, abs=1e-4)
    assert an.minimum_lookahead_for_saturation(0.22, 2.84, "seed") == pytest.approx(2 / 2.84)
    # the bound is tight: a target straight to the side at that L commands exactly w_max
    L = an.minimum_lookahead_for_saturation(0.22, 2.84)
    g = an.pursuit_geometry(math.pi / 2 - 1e-12, L)
    assert 0.22 * g.curvature == pytest.approx(2.84, rel=1e-9)


@pytest.mark.parametrize("bearing", [-2.5, -0.7, 0.3, 1.2, 3.0])
def test_geometry_arc_reaches_target_tangent_to_heading(bearing):
    g = an.pursuit_geometry(bearing, 0.25)
    assert g.curvature == pytest.approx(2 * g.target[1] / 0.25**2)
    arc = g.arc(200)
    assert np.allclose(arc[0], [0, 0]) and np.allclose(arc[-1], g.target)
    # every arc point lies on the circle of centre (0, r)
    assert np.allclose(np.hypot(arc[:, 0] - g.centre[0], arc[:, 1] - g.centre[1]), abs(g.radius))
    # the seed's triangle: (r - lateral)^2 + forward^2 = r^2
    assert g.d**2 + g.target[0] ** 2 == pytest.approx(g.radius**2)


@pytest.mark.parametrize("bad", [
    dict(v=0.22, lookahead=0.0), dict(v=0.22, lookahead=float("nan")), dict(v=-1, lookahead=0.2),
    dict(v=0.22, lookahead=0.2, law="coulter"),
])
def test_bad_inputs_raise_ppbook_errors(bad):
    with pytest.raises(pp.PPBookError, match="lookahead|v must|law"):
        an.pure_pursuit_linear_model(**bad)


def test_bad_delay_and_lag():
    m = an.pure_pursuit_linear_model()
    with pytest.raises(pp.ParameterError, match="whole number"):
        an.discretise(m, 0.05, delay=0.07)
    with pytest.raises(pp.ParameterError, match="tau"):
        an.with_actuator_lag(m, -0.1)
    with pytest.raises(pp.ParameterError, match="bearing"):
        an.pursuit_geometry(math.pi, 0.2)


def test_plots_draw_the_data():
    m = an.pure_pursuit_linear_model(0.22, 0.2, "seed")
    ax = m.plot()
    assert np.allclose(np.sort(ax.lines[0].get_xdata()), np.sort(m.poles.real))
    pm = an.pole_map(0.22, [0.2, 0.4])
    ax = pm.plot()
    offsets = np.vstack([c.get_offsets() for c in ax.collections])
    assert np.allclose(np.sort(offsets[:, 0]), np.sort(pm.table["real"]))
    assert ax.get_xscale() == "linear" and ax.get_aspect() == 1.0   # the 45° lines are at 45°
    assert any("45°" in line.get_label() for line in ax.lines)
    assert len(an.stability_margins(m).plot()) == 2
    zax = an.discretise(m, 0.05, 0.1).plot()
    assert np.allclose(np.sort(zax.lines[-1].get_xdata()), np.sort(an.discretise(m, 0.05, 0.1).poles.real))
    r = m.response()
    rax = r.plot()
    assert np.allclose(rax.lines[0].get_ydata(), r.e / r.offset)
    g = an.pursuit_geometry(0.5, 0.2)
    gax = g.plot()
    assert np.allclose(gax.lines[0].get_xydata(), g.arc())


def test_public_contract():
    m = pp.analysis.pure_pursuit_linear_model(0.22, 0.2, law="textbook")
    import control

    assert isinstance(m.sys, control.LTI)
    assert m.zeta > 0 and m.wn > 0
