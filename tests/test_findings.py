"""Each notebook's findings table, recomputed from the package: if a change of the code changes a
conclusion the notebooks state, this fails (and the notebook's prose must change with it)."""

from __future__ import annotations

import pytest

from ppbook import lessons
from ppbook.findings import VERDICTS

HOLDS, PARTLY, NOT = VERDICTS

EXPECTED = {
    "00": [HOLDS, HOLDS, HOLDS],
    # footprint "twice the robot"; inscribed clearance; inflation makes paths safer (only with a
    # cost weight); Lazy Theta* vs Theta*; A* bound; any-angle not optimal
    "01": [NOT, HOLDS, PARTLY, HOLDS, HOLDS, HOLDS],
    # best_triples better; smooth lowers the jump on every path; smooth keeps clearance;
    # corner waypoints "a few cm apart"; 60 points/m > 10 per L
    "02": [PARTLY, PARTLY, HOLDS, PARTLY, HOLDS],
    # d > 1 m from the condition; sufficient; necessary; predicts the outcome; the window
    # condition; no collision; off-centre boxes
    "03": [HOLDS, PARTLY, NOT, PARTLY, HOLDS, HOLDS, HOLDS],
    # modes 1-3 round one obstacle; two obstacles; mode-2 segment length; adaptive L (5.7);
    # textbook law circles a held target; the seed's rule sees every obstacle; tolerance slip
    "04": [HOLDS, HOLDS, HOLDS, PARTLY, HOLDS, NOT, HOLDS],
    # overdamped -> slower; P identity; sampled model; sequential vs 5.3; "L no effect";
    # textbook under delay; seed law chatters at 0.1 s
    "05": [NOT, HOLDS, HOLDS, NOT, NOT, PARTLY, HOLDS],
    # time; 1 vs 3 parameters; tolerances; zero-error seeking; "ten times" error
    "07": [HOLDS, PARTLY, PARTLY, PARTLY, PARTLY],
    # alt1 tests 1-2, alt2 tests 1-2; re-planning reaches as often, sooner; no collision;
    # chapter 7's mode times; a bad mode-2 segment length loses the robot
    "08": [HOLDS] * 5 + [PARTLY, HOLDS, PARTLY, HOLDS],
}


@pytest.fixture(scope="module", params=sorted(EXPECTED))
def findings(request):
    return request.param, getattr(lessons, f"findings_{request.param}")()


def test_verdicts(findings):
    notebook, rows = findings
    got = [f.verdict for f in rows]
    detail = "\n".join(f"{f.verdict:14s} {f.claim} | {f.measured}" for f in rows)
    assert got == EXPECTED[notebook], f"notebook {notebook}'s findings changed:\n{detail}"


def test_measured_values_are_formatted_numbers(findings):
    _, rows = findings
    assert all(any(ch.isdigit() for ch in f.measured) for f in rows)
