"""Lazy Theta* against the true optimal any-angle lengths of the MovingAI benchmark.

Data: ``movingai/anyangle_benchmark/expected_lengths.csv`` (Polyanya and Anya lengths; only rows
where the two agree are trusted). Start and goal are lattice corners, as in ppbook's planners.
Polyanya and Anya do not let a path squeeze through a corner where two blocked cells touch
diagonally, so the planners run with ``double_corners="block"`` (random512-20-0 has 12130 such
corners; the other maps 0 or 2). Rows where the benchmark's own Theta* comes out shorter than
the listed optimum are not trusted either (the data README names row 55 of random512-20-0: there
ppbook's Theta* reproduces that Theta* length to 1e-12 with a path the exact check accepts).
Pulled taut (``taut=True``), Lazy Theta*'s paths come within 0.1% of the optimum on every map.
To keep the test under a minute, a fixed subset is used: 25 trusted rows per map, evenly
spaced over the file (so short and long queries are both in).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from ppbook.maps import load_movingai
from ppbook.planning import path_is_free, plan_grid

pytestmark = pytest.mark.realdata

MAPS = ("AR0500SR", "maze512-2-5", "Milan_1_1024", "random512-20-0")
ROWS_PER_MAP = 25


def _map_path(realdata, name):
    bench = realdata / "movingai" / "anyangle_benchmark" / "maps" / f"{name}.map"
    return bench if bench.is_file() else realdata / "movingai" / name / f"{name}.map"


@pytest.fixture(scope="module")
def results(realdata):
    table = pd.read_csv(realdata / "movingai" / "anyangle_benchmark" / "expected_lengths.csv")
    records = []
    for name in MAPS:
        blocked = load_movingai(_map_path(realdata, name))
        rows = table[(table["map"] == f"{name}.map") & (table["polyanya_anya_agree"] == 1)
                     & (table["theta_star_length"] >= table["polyanya_length"] - 1e-6)]
        subset = rows.iloc[np.linspace(0, len(rows) - 1, ROWS_PER_MAP).round().astype(int)]
        for row in subset.itertuples():
            start, goal = (row.start_x, row.start_y), (row.goal_x, row.goal_y)
            for algorithm, taut in (("lazy_theta_star", False), ("astar", False), ("lazy_theta_star", True)):
                result = plan_grid(blocked, start, goal, algorithm, double_corners="block", taut=taut)
                records.append(dict(map=name, row=row.row, algorithm=algorithm + " taut" * taut,
                                    length=result.length, optimal=row.polyanya_length,
                                    valid=path_is_free(blocked, result.path, double_corners="block")))
    return pd.DataFrame(records)


def test_paths_are_valid(results):
    assert results["valid"].all(), results[~results["valid"]]


def test_never_shorter_than_the_optimum(results):
    assert (results["length"] >= results["optimal"] - 1e-6).all()


def test_lazy_theta_star_within_half_a_percent_and_astar_worse(results):
    ratio = (results["length"] / results["optimal"]).groupby([results["map"], results["algorithm"]]).mean()
    for name in MAPS:
        assert ratio[name, "lazy_theta_star"] <= 1.005, (name, ratio[name])
        assert ratio[name, "astar"] > ratio[name, "lazy_theta_star"], (name, ratio[name])


def test_taut_lazy_theta_star_within_a_thousandth_and_never_longer(results):
    lengths = results.pivot_table(index=["map", "row"], columns="algorithm", values="length")
    assert (lengths["lazy_theta_star taut"] <= lengths["lazy_theta_star"] + 1e-9).all()
    taut = results[results["algorithm"] == "lazy_theta_star taut"]
    ratio = (taut["length"] / taut["optimal"]).groupby(taut["map"]).mean()
    assert (ratio <= 1.001).all(), ratio


def test_double_corner_rule_only_matters_where_there_are_double_corners(realdata):
    blocked = load_movingai(_map_path(realdata, "AR0500SR"))  # no double corners
    for start, goal in [((103, 292), (271, 178)), ((239, 37), (133, 203))]:
        a = plan_grid(blocked, start, goal, double_corners="pass")
        b = plan_grid(blocked, start, goal, double_corners="block")
        np.testing.assert_array_equal(a.path, b.path)
