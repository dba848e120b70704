"""Notebook 04's studies and findings, asserted from the package (issue 7)."""

from __future__ import annotations

import pytest

import ppbook as pp
from ppbook import replan_studies as rs


@pytest.fixture(scope="module")
def findings():
    return {f.claim: f for f in rs.findings_04()}


def _verdict(findings, start):
    (f,) = [f for claim, f in findings.items() if claim.startswith(start)]
    return f.verdict


def test_findings_04_verdicts(findings):
    assert _verdict(findings, "modes 1, 2 and 3") == "holds"
    assert _verdict(findings, "two obstacles") == "holds"
    assert _verdict(findings, "a short mode-2 segment") == "holds"
    assert _verdict(findings, "the adaptive L") == "partly"
    assert _verdict(findings, "with the textbook law") == "holds"
    assert _verdict(findings, "the seed's rule") == "does not hold"
    assert _verdict(findings, "a detection tolerance") == "holds"
    assert pp.findings_table(findings.values()).shape == (7, 4)


def test_segment_length_extremes_fail_in_the_ways_the_seed_names():
    t = rs.segment_length_study(lengths=(0.25, 1.0, 3.0)).set_index("mode2_segment_length")
    assert not t.loc[0.25, "reached_goal"] and not t.loc[0.25, "collided"]
    assert t.loc[0.25, "w_sign_reversals"] > t.loc[1.0, "w_sign_reversals"]
    assert t.loc[1.0, "reached_goal"]
    assert t.loc[3.0, "stop_reason"] == "no_return_point"
    assert t.loc[3.0, "max_deviation_original"] > 3 * t.loc[1.0, "max_deviation_original"]


def test_detection_study_rows_and_rules():
    t = rs.detection_study(offsets=(0.0, 0.25))
    assert len(t) == 4 and set(t["detection"]) == {"seed", "footprint"}
    assert t[(t.detection == "footprint")]["reached_goal"].all()


def test_the_explorer_redraws_with_the_replanner_on():
    from ppbook.widgets.replanner import replanner_explorer

    box = replanner_explorer()
    assert box.last_error is None and len(box.figures.children) == 1
    first = box.figures.children[0].value
    box.controls["offset"].value = 0.3
    box.refresh(raise_errors=True)
    assert box.figures.children[0].value != first
