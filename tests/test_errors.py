"""Bad input gets a clear ppbook error naming the problem, not a raw TypeError or numpy error."""

from __future__ import annotations

import numpy as np
import pytest

import ppbook as pp
from ppbook.errors import ParameterError, is_finite_number


@pytest.mark.parametrize("call, match", [
    (lambda: pp.PurePursuitParams(lookahead="0.2"), r"lookahead must be a positive finite number, got '0\.2' \(str\)"),
    (lambda: pp.interpolate([[0, 0], [1, 0]], points_per_m=None), "points_per_m must be a positive number"),
    (lambda: pp.InterpolationParams(points_per_m=-1), "points_per_m must be a positive number"),
    (lambda: pp.InterpolationParams(interp_dim=5), "interp_dim must be 2"),
    (lambda: pp.InterpolationParams(interp_dim=True), "interp_dim must be 2"),
    (lambda: pp.InterpolationParams(method="spline"), "unknown interpolation method"),
    (lambda: pp.RobotParams(seed=1.5), r"seed must be an integer >= 0, got 1\.5"),
    (lambda: pp.RobotParams(seed=True), "seed must be an integer"),
    (lambda: pp.load_map(123), "built-in map name .* or the path of a map_server"),
    (lambda: pp.inflate(pp.load_map("default"), "3", 1.2), "inflation_radius must be a finite number"),
])
def test_clear_errors(call, match):
    with pytest.raises(ParameterError, match=match):
        call()


def test_strings_are_not_numbers():
    assert not is_finite_number("0.2") and not is_finite_number(True) and not is_finite_number(None)
    assert is_finite_number(np.float32(0.2)) and is_finite_number(3)


def test_huge_inflation_radius_is_capped_by_the_map():
    """inflation_radius = 1e9 m used to ask numpy for a 1e20-entry table; beyond the map's
    diagonal every cell is already within reach, so the result equals a radius just past it."""
    occ = np.zeros((30, 40), np.int8)
    occ[10, 12] = 100
    gm = pp.GridMap(occ, 0.05)
    huge = pp.inflate(gm, 1e9, 1.0, robot_radius=0.1)
    diagonal = np.hypot(*occ.shape) * 0.05 + 0.1
    np.testing.assert_array_equal(huge.cost, pp.inflate(gm, diagonal, 1.0, robot_radius=0.1).cost)
    assert (huge.cost > 0).all()   # every cell is inflated (k = 1/m leaves cost > 0 over 2.5 m)
