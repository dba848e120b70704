"""Notebook 05's lesson module: the linear model against the simulation, the law x supply
comparison, the supply studies, and the findings' verdicts (by key, equal in fast and full mode)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ppbook import PPBookError, lessons
from ppbook.lessons import n05_pure_pursuit_derivation as n05

EXPECTED = {
    "curvature": "holds",
    "p_controller": "holds",
    "settles_shorter": "holds",
    "sampled_model": "holds",
    "law_depends_on_supply": "partly",
    "shorter_lookahead_explains": "does not hold",
    "on_path_at_switch": "holds",
    "sequential_more_faithful": "does not hold",
    "sequential_no_effect": "does not hold",
    "saturation_small_L": "holds",
    "saturation_bound": "holds",
    "delay_textbook": "does not hold",
    "delay_seed_chatters": "holds",
}


@pytest.fixture(scope="module")
def studies():
    """Every study behind the verdicts, computed once in full mode."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("PPBOOK_FAST", "0")
        supply = n05.supply_table()
        return {"law": n05.law_table((0.14, 0.2, 0.35, 0.7, 1.0)), "laws": n05.law_supply_table(),
                "supply": supply, "equal": n05.equal_distance_table(supply),
                "saturation": n05.saturation_study(), "delay": n05.delay_table(0.14, (0.0, 0.1, 0.2)),
                "identity": n05.lateral_pid_identity(0.2), "comparison": n05.offset_response(0.2),
                "curvature": n05.curvature_check(), "straight": n05.sequential_straight_table()}


@pytest.fixture(scope="module")
def full(studies):
    return n05.findings(**studies)


def test_claims_are_declared_once_with_their_sources():
    keys = [c.key for c in n05.CLAIMS]
    assert len(keys) == len(set(keys)) == len(EXPECTED)
    for c in n05.CLAIMS:
        assert (c.source == "seed") == bool(c.section)
    # the statements this notebook withdrew stand under ppbook, never under a seed section
    for key in ("settles_shorter", "law_depends_on_supply", "shorter_lookahead_explains",
                "delay_textbook", "delay_seed_chatters"):
        assert n05.claim(key).source == "ppbook", key
    with pytest.raises(KeyError, match="no claim"):
        n05.claim("nope")


def test_verdicts_by_key(full):
    assert full.verdicts == EXPECTED


def test_fast_and_full_mode_give_the_same_verdicts(full, monkeypatch):
    monkeypatch.setenv("PPBOOK_FAST", "1")
    assert n05.findings().verdicts == full.verdicts


def test_findings_render_whole(full):
    import html

    page = full._repr_html_()
    for f in full:
        assert html.escape(f.claim.statement) in page and html.escape(f.measured) in page


# ------------------------------------------------------------------------------ the linear model


@pytest.mark.parametrize("lookahead", [0.14, 0.2, 0.5])
def test_simulated_undershoot_matches_prediction(lookahead):
    # e0 = 0.02 m with e0/L <= 0.14: the neglected terms are O((e0/L)^2) of the undershoot
    t = n05.offset_response(lookahead, "textbook", offset=0.02).table
    sim = t.loc["undershoot [%]", "simulation"]
    assert sim == pytest.approx(100 * math.exp(-math.pi), abs=0.1)
    assert sim == pytest.approx(t.loc["undershoot [%]", "linear, sampled"], abs=0.05)
    tick = 0.22 * 0.05
    for row in ("settling distance (2 %) [m]", "distance to the undershoot peak [m]"):
        assert abs(t.loc[row, "simulation"] - t.loc[row, "linear, sampled"]) <= tick + 1e-9
    assert abs(t.loc["settling distance (2 %) [m]", "simulation"]
               - t.loc["settling distance (2 %) [m]", "linear, continuous"]) < 4 * tick


def test_undershoot_grows_with_offset_as_linearisation_fails():
    small = n05.offset_response(0.2, "textbook", offset=0.01).measured.undershoot
    large = n05.offset_response(0.2, "textbook", offset=0.15).measured.undershoot
    assert abs(small - math.exp(-math.pi)) < abs(large - math.exp(-math.pi))


def test_seed_law_is_overdamped_in_simulation():
    c = n05.offset_response(0.2, "seed", offset=0.02)
    assert c.model.zeta > 1.5
    assert c.measured.undershoot < 1e-3
    assert c.measured.settling_distance == pytest.approx(c.sampled.settling_distance, abs=0.011)


def test_law_table_matches_linear_predictions(studies):
    a = studies["law"]
    assert np.allclose(a["settling predicted [m]"], a["settling simulated [m]"], atol=0.012)
    text, seed = a[a.law == "textbook"], a[a.law == "seed"]
    assert np.all(np.diff(text["L path RMS [mm]"]) > 0)  # RMS grows with L
    # with the continuous point the seed law tracks worse than the textbook at every L
    assert np.all(seed["L path RMS [mm]"].to_numpy() > text["L path RMS [mm]"].to_numpy())
    assert np.allclose(seed["heading gain k_psi [1/s]"].to_numpy()
                       / text["heading gain k_psi [1/s]"].to_numpy(), 1 / 0.22)


def test_textbook_path_is_independent_of_speed_seed_law_is_not():
    t = n05.speed_table((0.05, 0.22), 0.2)
    text = t[t.law == "textbook"]["L path RMS [mm]"].to_numpy()
    seed = t[t.law == "seed"]["L path RMS [mm]"].to_numpy()
    assert abs(text[1] / text[0] - 1) < 0.1
    assert abs(seed[1] / seed[0] - 1) > 3 * abs(text[1] / text[0] - 1)


def test_lateral_p_controller_with_gain_2_over_L2_is_seed_pure_pursuit(studies):
    row = studies["identity"].iloc[0]
    assert row["same length"]
    assert row["max |Δw| [rad/s]"] < 1e-6 and row["max position gap [m]"] < 1e-6


def test_curvature_check_reaches_every_target(studies):
    t = studies["curvature"]
    assert (t["gap arc end - target [m]"] < 1e-9).all() and t["leaves along the heading"].all()
    assert (np.sign(t["curvature 2y/L² [1/m]"]) == np.sign(t["bearing [deg]"])).all()


# ------------------------------------------------------------------------------ laws x supplies


def test_law_supply_table_holds_everything_else_equal(studies):
    t = studies["laws"]
    assert len(t) == 2 * len(n05.LAW_SUPPLY_LOOKAHEADS) * 2 * 2
    # a run that does not finish never counts, whatever its RMS
    assert not t[~t["finished"]]["counts"].any()
    assert (t[t["counts"]]["ω reversals [1/m]"] <= n05.MAX_REVERSALS_PER_M).all()
    # the textbook law with the seed's held target fails at the largest L (circles its target)
    big = t[(t.supply == "seed") & (t.law == "textbook") & (t["L [m]"] == 0.35)]
    assert not big["counts"].any()
    # the seed's numbers at L = 0.14 m: the seed law wins with its own supply
    small = t[(t.supply == "seed") & (t["L [m]"] == 0.14) & (t["lag [s]"] == 0)].set_index("law")
    assert small.loc["seed", "RMS [mm]"] < small.loc["textbook", "RMS [mm]"] / 2


def test_law_winners_pick_the_lower_rms_of_the_runs_that_count():
    t = pd.DataFrame({"supply": ["seed"] * 4, "L [m]": [0.2] * 4, "lag [s]": [0.0, 0.0, 0.1, 0.1],
                      "law": ["seed", "textbook"] * 2, "RMS [mm]": [5.0, 1.0, 5.0, 9.0],
                      "counts": [True, False, False, False]})
    w = n05.law_winners(t).set_index("lag [s]")["better law"]
    assert w.loc[0.0] == "seed"      # the textbook's lower RMS does not count (it failed)
    assert w.loc[0.1] == "none"


# ------------------------------------------------------------------------------ supplies


def test_supply_tables(studies):
    s, e = studies["supply"], studies["equal"]
    by = s[s["L [m]"] == 0.5].set_index("target supply")
    assert by.loc["seed", "distinct targets"] < by.loc["continuous", "distinct targets"] / 5
    assert by.loc["continuous", "mean target distance [m]"] == pytest.approx(0.5, rel=0.1)
    # holding targets shortens the mean distance below L ...
    seed = s[s["target supply"] == "seed"]
    assert (seed["mean target distance [m]"] < 0.8 * seed["L [m]"]).all()
    # ... but a continuous point at that distance tracks worse at the larger L
    assert e.set_index("L [m]").loc[1.0, "ratio continuous / seed supply"] > 1.5
    assert (e["seed supply: mean target distance [m]"]
            == seed["mean target distance [m]"].round(3).to_numpy()).all()


def test_end_of_path_table():
    e = n05.end_of_path_table((0.2, 1.5))
    assert e["reached goal"].all()
    slow = e[(e["L [m]"] == 1.5)].set_index("adaptive end L")
    assert slow.loc[True, "time [s]"] < slow.loc[False, "time [s]"]


# ------------------------------------------------------------------------------ saturation, delay, lag


def test_saturation_bound_holds_when_the_target_is_within_L(studies):
    t = studies["saturation"].table
    guaranteed = t[t["never saturates (predicted)"] & (t["farthest target / L"] <= 1 + 1e-6)]
    assert len(guaranteed) >= 4
    assert (guaranteed["saturated [%]"] == 0).all()
    seed = t[(t.law == "seed") & (t["L [m]"] <= 0.155)]
    assert (seed["saturated [%]"] > 0).all()
    assert set(studies["saturation"].runs) == set(zip(t.law, t["L [m]"]))


def test_delay_chatter_follows_sampled_stability(studies):
    t = studies["delay"]
    unstable, stable = t[~t["stable (predicted)"]], t[t["stable (predicted)"]]
    assert set(unstable.law) == {"seed"}
    assert unstable["w sign reversals"].min() >= 10
    undelayed = t[t["delay [s]"] == 0.0].set_index("law")
    assert (undelayed["w sign reversals"] <= 3).all()
    for _, row in stable.iterrows():
        assert row["RMS [mm]"] < 1.5 * undelayed.loc[row.law, "RMS [mm]"] + 1.0
    seed_01 = t[(t.law == "seed") & (t["delay [s]"] == 0.1)].iloc[0]
    assert seed_01["delay margin [s]"] == pytest.approx(0.1017, abs=5e-4)
    assert seed_01["sampled margin [s]"] < 0.1


def test_lag_stability_away_from_the_boundary():
    t = n05.lag_table(0.2, (0.5, 1.25))
    assert list(t["stable (continuous)"]) == [True, False]
    assert list(t["stable (simulated)"]) == [True, False]


def test_sequential_design_on_a_straight_line_settles_later_at_large_L(studies):
    t = studies["straight"].set_index("L [m]")
    assert t["reached goal"].all()
    assert t.loc[1.0, "settling distance (10 %) [m]"] > t.loc[0.2, "settling distance (10 %) [m]"] > 0


def test_a_looping_run_does_not_count():
    m = {"reached_goal": True, "w_reversals_per_m": 0.1, "loops": 1}
    assert not n05._good(m) and n05._good({**m, "loops": 0})


def test_straight_path_length_is_passed_explicitly():
    assert lessons.straight_path(5.0)[-1, 0] == pytest.approx(5.0)
    with pytest.raises(PPBookError, match="length"):
        lessons.straight_path(-1.0)


def test_figures(studies):
    import matplotlib.pyplot as plt

    from ppbook.plots.analysis import plot_run_error

    ax_w, ax_s = studies["saturation"].plot()
    limits = sorted(round(abs(line.get_ydata()[0]), 2) for line in ax_w.lines if line.get_linestyle() == ":")
    assert limits == [2.84, 2.84]                                  # ±ω_max marked
    assert len([ln for ln in ax_s.lines if ln.get_linestyle() == "--"]) == 2   # both bounds
    run = studies["saturation"].runs[("seed", 0.2)]
    ax_map, ax_err = plot_run_error(run)
    assert ax_err.get_xlabel() == "distance driven [m]" and len(ax_err.lines) == 1
    assert max(fig.get_size_inches()[0] for fig in map(plt.figure, plt.get_fignums())) <= 9.6


def test_the_textbook_law_circles_a_held_target(studies):
    t = studies["laws"]
    held = t[(t.supply == "seed") & (t.law == "textbook") & (t["lag [s]"] == 0)].set_index("L [m]")
    assert held.loc[0.35, "loops"] >= 1 and not held.loc[0.35, "finished"]
    continuous = t[(t.supply == "continuous") & (t.law == "textbook")]
    assert (continuous["loops"] == 0).all() and continuous["finished"].all()
