"""Linear predictions against the nonlinear simulation, and the notebook tables (ppbook.studies)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ppbook import analysis as an
from ppbook import studies as st


@pytest.mark.parametrize("lookahead", [0.14, 0.2, 0.5])
def test_simulated_undershoot_matches_prediction(lookahead):
    # Offset e0 = 0.02 m with e0/L <= 0.14: the neglected terms (sin, the circle's chord) are
    # O((e0/L)^2) ~ 1-2 % of the undershoot itself, i.e. < 0.1 percentage point on 4.3 %.
    # The sampled prediction also carries the 20 Hz hold, so it should be closer still.
    c = st.offset_response(lookahead, "textbook", offset=0.02)
    t = c.table
    sim = t.loc["undershoot [%]", "simulation"]
    assert sim == pytest.approx(100 * math.exp(-math.pi), abs=0.1)
    assert sim == pytest.approx(t.loc["undershoot [%]", "linear, sampled"], abs=0.05)
    # settling and the undershoot peak agree with the sampled model to within one tick of travel
    tick = 0.22 * 0.05
    for row in ("settling distance (2 %) [m]", "distance to the undershoot peak [m]"):
        assert abs(t.loc[row, "simulation"] - t.loc[row, "linear, sampled"]) <= tick + 1e-9
    # and the continuous model to within the hold's shift (a few ticks)
    assert abs(t.loc["settling distance (2 %) [m]", "simulation"]
               - t.loc["settling distance (2 %) [m]", "linear, continuous"]) < 4 * tick


def test_undershoot_grows_with_offset_as_linearisation_fails():
    small = st.offset_response(0.2, "textbook", offset=0.01).measured.undershoot
    large = st.offset_response(0.2, "textbook", offset=0.15).measured.undershoot
    assert abs(small - math.exp(-math.pi)) < abs(large - math.exp(-math.pi))


def test_seed_law_is_overdamped_in_simulation():
    c = st.offset_response(0.2, "seed", offset=0.02)
    assert c.model.zeta > 1.5
    assert c.measured.undershoot < 1e-3
    assert c.measured.settling_distance == pytest.approx(c.sampled.settling_distance, abs=0.011)


def test_law_table_matches_linear_predictions_and_is_deterministic():
    a = st.law_table((0.14, 0.35, 1.0))
    b = st.law_table((0.14, 0.35, 1.0))
    pd.testing.assert_frame_equal(a, b)
    assert np.allclose(a["settling predicted [m]"], a["settling simulated [m]"], atol=0.012)
    text, seed = a[a.law == "textbook"], a[a.law == "seed"]
    assert np.all(np.diff(text["L path RMS [mm]"]) > 0)  # RMS grows with L
    # the seed law (1/v heading gain, overdamped) tracks worse than the textbook at every L
    assert np.all(seed["L path RMS [mm]"].to_numpy() > text["L path RMS [mm]"].to_numpy())
    assert np.allclose(seed["heading gain k_psi [1/s]"].to_numpy()
                       / text["heading gain k_psi [1/s]"].to_numpy(), 1 / 0.22)


def test_textbook_path_is_independent_of_speed_seed_law_is_not():
    t = st.speed_table((0.05, 0.22), 0.2)
    text = t[t.law == "textbook"]["L path RMS [mm]"].to_numpy()
    seed = t[t.law == "seed"]["L path RMS [mm]"].to_numpy()
    # sampling (v·dt/L from 0.0125 to 0.055) leaves a few percent; the seed law changes far more
    assert abs(text[1] / text[0] - 1) < 0.1
    assert abs(seed[1] / seed[0] - 1) > 3 * abs(text[1] / text[0] - 1)


def test_lateral_p_controller_with_gain_2_over_L2_is_seed_pure_pursuit():
    row = st.lateral_pid_identity(0.2).iloc[0]
    assert row["same length"]
    assert row["max |Δw| [rad/s]"] < 1e-6
    assert row["max position gap [m]"] < 1e-6


def test_saturation_bound_holds_when_the_target_is_within_L():
    t = st.saturation_table((0.1, 0.155, 0.2, 0.35, 1.0))
    guaranteed = t[t["never saturates (predicted)"] & (t["farthest target / L"] <= 1 + 1e-6)]
    assert len(guaranteed) >= 4
    assert (guaranteed["saturated [%]"] == 0).all()
    # the seed law's bound is 2/w_max = 0.70 m; below 0.2 m it does saturate on this path
    seed = t[(t.law == "seed") & (t["L [m]"] <= 0.155)]
    assert (seed["saturated [%]"] > 0).all()


def test_delay_chatter_follows_sampled_stability():
    t = st.delay_table(0.14, (0.0, 0.1, 0.2))
    unstable = t[~t["stable (predicted)"]]
    stable = t[t["stable (predicted)"]]
    assert set(unstable.law) == {"seed"}
    assert unstable["w sign reversals"].min() >= 10  # chatter
    undelayed = t[t["delay [s]"] == 0.0].set_index("law")
    assert (undelayed["w sign reversals"] <= 3).all()
    # where the sampled loop is predicted stable, tracking stays close to the undelayed run
    for _, row in stable.iterrows():
        assert row["RMS [mm]"] < 1.5 * undelayed.loc[row.law, "RMS [mm]"] + 1.0
    seed_01 = t[(t.law == "seed") & (t["delay [s]"] == 0.1)].iloc[0]
    assert seed_01["delay margin [s]"] == pytest.approx(0.1017, abs=5e-4)
    assert seed_01["sampled margin [s]"] < 0.1


def test_lag_stability_away_from_the_boundary():
    t = st.lag_table(0.2, (0.5, 1.25))
    assert list(t["stable (continuous)"]) == [True, False]
    assert list(t["stable (simulated)"]) == [True, False]


def test_supply_and_end_of_path_tables():
    s = st.supply_table((0.5,))
    by = s.set_index("target supply")
    # the seed's supply holds each target until reached: it uses far fewer distinct targets
    assert by.loc["seed", "distinct targets"] < by.loc["continuous", "distinct targets"] / 5
    assert by.loc["continuous", "mean target distance [m]"] == pytest.approx(0.5, rel=0.1)
    e = st.end_of_path_table((0.2, 1.5))
    assert e["reached goal"].all()
    slow = e[(e["L [m]"] == 1.5)].set_index("adaptive end L")
    assert slow.loc[True, "time [s]"] < slow.loc[False, "time [s]"]


def test_pp_vs_pid_table_is_deterministic_and_claims_are_checked():
    a, b = st.compare_controllers(), st.compare_controllers()
    pd.testing.assert_frame_equal(a.table, b.table)
    t = a.table
    pid = t.loc["go-to-goal PID (diff_drive)"]
    pp_ = t.loc["pure pursuit, textbook law"]
    assert pid["stopped [s]"] > 0.5 and pp_["stopped [s]"] == 0  # stop-and-turn vs smooth
    assert pid["min speed near corners [m/s]"] < 0.05 < pp_["min speed near corners [m/s]"]
    # each controller is scored against the path it was given: on the L path both are the
    # straight legs, so the two error columns agree
    assert (t["RMS [mm]"] == t["RMS vs local path [mm]"]).all()
    sens = st.parameter_sensitivity()
    assert set(sens.controller) == {st.PP_TEXTBOOK, st.PP_SEED, st.PID}
    assert sens[sens.parameter == "lookahead"].matters.all()
    # a top speed is only lowered and counts only through the error (time ∝ 1/v for any law)
    speed = sens[sens["speed parameter"]]
    assert set(speed.parameter) == {"speed_normal", "pid_max_speed"}
    textbook = sens[(sens.controller == st.PP_TEXTBOOK) & sens.matters]
    assert list(textbook.parameter) == ["lookahead"]   # the textbook law's drawn path: L only
    claims = st.seed_claims_5_11(a, sens)
    assert list(claims.columns) == ["section", "claim", "measured", "verdict"]
    assert len(claims) == 5


def test_map_path_scores_the_pid_against_its_own_polyline():
    comparisons, _ = st.compare_on_both_paths()
    t = comparisons["map path"].table
    pid = t.loc[st.PID]
    # the seed spline bulges off the polyline the PID was given: scoring the PID against it
    # inflates its error several times
    assert pid["RMS vs local path [mm]"] > 3 * pid["RMS [mm]"]
    pp_ = t.loc[st.PP_TEXTBOOK]
    assert pp_["RMS [mm]"] == pp_["RMS vs local path [mm]"]


def test_straight_path_rejects_bad_length():
    from ppbook import PPBookError

    with pytest.raises(PPBookError, match="length"):
        st.straight_path(-1.0)


def test_explorers_refresh():
    from ppbook.widgets import control

    boxes = [control.geometry_explorer(), control.law_explorer(st.l_path()),
             control.gains_explorer(st.L_PATH_WAYPOINTS)]
    for box in boxes:
        box.refresh()
        first = next(iter(box.controls.values()))
        first.value = first.value * 0.9 if first.value else 0.1  # triggers a redraw
        assert box.last_error is None and box.figures.children
    assert boxes[0].controls["lookahead"].value == pytest.approx(0.2)
    g = an.pursuit_geometry(math.radians(boxes[0].controls["bearing_deg"].value), 0.2)
    assert g.curvature == pytest.approx(2 * g.target[1] / 0.04)


@pytest.mark.parametrize("value, expected", [("1", True), ("true", True), ("TRUE", True), ("0", False),
                                             ("false", False), ("", False), (None, False)])
def test_fast_mode_reads_the_variable_one_way(monkeypatch, value, expected):
    if value is None:
        monkeypatch.delenv("PPBOOK_FAST", raising=False)
    else:
        monkeypatch.setenv("PPBOOK_FAST", value)
    assert st.fast_mode() is expected
