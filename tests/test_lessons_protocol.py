"""The claim protocol of ``ppbook.lessons``: rules decide every way, intervals cap a verdict, the
findings table renders whole, and ppbook's departures from the seed are recorded in the code."""

from __future__ import annotations

import html
import re

import pytest

from ppbook import lessons as ls
from ppbook.departures import all_departures
from ppbook.errors import ParameterError


@pytest.mark.parametrize("rule, value, expected", [
    (ls.at_least(2.0, partly=1.2), 2.0, ls.HOLDS),
    (ls.at_least(2.0, partly=1.2), 1.5, ls.PARTLY),
    (ls.at_least(2.0, partly=1.2), 1.0, ls.NOT_HOLD),
    (ls.at_most(0.01, partly=0.05), 0.004, ls.HOLDS),
    (ls.at_most(0.01, partly=0.05), 0.03, ls.PARTLY),
    (ls.at_most(0.01, partly=0.05), 0.2, ls.NOT_HOLD),
    (ls.at_least(2.0), float("nan"), ls.NOT_HOLD),
    (ls.is_true(), True, ls.HOLDS),
    (ls.is_true(), False, ls.NOT_HOLD),
    (ls.not_testable("no Gazebo here"), None, ls.NOT_TESTABLE),
])
def test_rules_decide_every_way(rule, value, expected):
    assert rule.decide(value) == expected


def test_a_proportion_holds_only_where_its_interval_supports_it():
    rule = ls.at_least(0.9, partly=0.6)
    assert rule.decide(ls.Proportion(200, 200)) == ls.HOLDS      # CI low 98 %
    assert rule.decide(ls.Proportion(19, 20)) == ls.PARTLY       # 95 % but CI low 76 %
    assert rule.decide(ls.Proportion(14, 20)) == ls.PARTLY       # 70 % >= partly
    assert rule.decide(ls.Proportion(5, 20)) == ls.NOT_HOLD
    fails = ls.at_most(0.05)
    assert fails.decide(ls.Proportion(0, 200)) == ls.HOLDS      # CI high 1.9 %
    assert fails.decide(ls.Proportion(0, 20)) == ls.PARTLY      # CI high 16 %


def test_wilson_interval_matches_the_formula_and_contains_the_estimate():
    lo, hi = ls.wilson_interval(0, 10)
    assert lo == 0.0 and 0.27 < hi < 0.28              # 3.84 / 13.84 = 0.2775
    for k, n in [(1, 3), (50, 100), (99, 100)]:
        lo, hi = ls.wilson_interval(k, n)
        assert lo < k / n < hi
    with pytest.raises(ValueError):
        ls.wilson_interval(3, 2)


def test_claims_are_attributed_honestly():
    with pytest.raises(ValueError, match="section"):
        ls.Claim("k", "the seed says so", ls.is_true(), source="seed")
    with pytest.raises(ValueError, match="must not stand under a seed section"):
        ls.Claim("k", "ppbook's own", ls.is_true(), section="5.2")
    seed = ls.Claim("k", "d > 1 m", ls.is_true(), source="seed", section="4.2.8",
                    quote="d > 1 metro")
    assert seed.who == "seed §4.2.8"
    with pytest.raises(ValueError, match="lenient side"):
        ls.at_least(1.0, partly=2.0)


def test_findings_table_renders_every_claim_whole():
    long = "a claim whose text is far longer than pandas' fifty-character column width " * 3
    claim = ls.Claim("long", long.strip(), ls.at_least(0.9, partly=0.5, unit="%"),
                     measure="share of placements reached", scenarios="160 random boxes")
    finding = claim.test(ls.Proportion(151, 160), detail="9 stopped no_opening, 0 collided")
    table = ls.findings_table([finding])
    rendered = table._repr_html_()
    assert html.escape(long.strip()) in rendered and "9 stopped no_opening, 0 collided" in rendered
    assert "..." not in rendered and "…" not in rendered
    assert "151/160" in rendered and "95 % CI" in rendered
    assert table.verdicts == {"long": ls.PARTLY}
    assert list(table.frame.columns) == list(ls.FindingsTable.COLUMNS)
    with pytest.raises(ValueError, match="repeat"):
        ls.findings_table([finding, finding])


@pytest.mark.parametrize("raw, expected", [("1", True), ("TRUE", True), ("yes", True), ("0", False),
                                           ("", False), ("off", False)])
def test_fast_mode_reads_one_way(monkeypatch, raw, expected):
    monkeypatch.setenv("PPBOOK_FAST", raw)
    assert ls.fast_mode() is expected


def test_fast_mode_refuses_what_it_cannot_read(monkeypatch):
    monkeypatch.setenv("PPBOOK_FAST", "maybe")
    with pytest.raises(ParameterError, match="PPBOOK_FAST"):
        ls.fast_mode()


#: the departures issue 13 names; each must be recorded next to its code
NAMED = ("detection_rule", "gap_bubble", "release_passed_target", "collision_monitor", "mode2_cap",
         "mode2_segment_length", "mode_lookaheads", "speeds", "pid_goal_heading",
         "seed_target_last_waypoint", "costmap_cruise", "replanner_variant")


def test_every_named_departure_is_recorded_whole():
    records = {d.key: d for d in all_departures()}
    assert set(NAMED) <= set(records), sorted(set(NAMED) - set(records))
    for d in records.values():
        assert d.what and d.seed and d.ppbook and d.why, d.key
        assert all(re.fullmatch(r"0[0-8]", n) for n in d.notebooks), d.key
    table = ls.departures_table()
    assert set(table.index) == set(records)
    assert set(ls.departures_table("08").index) < set(records)


def test_a_departure_with_a_parameter_names_its_default():
    records = {d.key: d for d in all_departures()}
    assert records["detection_rule"].parameter == "detection='footprint'"
    assert records["pid_goal_heading"].parameter == "goal_heading='next'"
    assert records["seed_target_last_waypoint"].parameter == ""


def test_straight_path_refuses_bad_lengths():
    with pytest.raises(ParameterError, match="length"):
        ls.straight_path(-1.0)
    path = ls.straight_path(2.0, points_per_m=10)
    assert path.shape == (21, 2) and path[-1, 0] == 2.0
