"""Interpolator (seed section 4.1): the seed's walk, the other methods, measures, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

import ppbook as pp
from ppbook.costmap import LETHAL, Costmap
from ppbook.costmap import clearance_at
from ppbook.geometry import point_to_polyline_distance
from ppbook.interpolation import (
    clean_waypoints,
    interpolate_pieces,
    interpolation_metrics,
    monotonicity_case,
)
from ppbook.maps import GridMap

WAYPOINT_METHODS = ("seed", "linear", "best_triples")

# coordinates on a 0.25 m lattice, so vertical/horizontal segments and repeats are common
coord = st.integers(-12, 12).map(lambda k: 0.25 * k)
paths = st.lists(st.tuples(coord, coord), min_size=2, max_size=8).filter(
    lambda p: len(clean_waypoints_or_none(p)) >= 2)


def clean_waypoints_or_none(p):
    try:
        return clean_waypoints(p)
    except pp.PPBookError:
        return []


def spacing(points):
    return np.hypot(*np.diff(points, axis=0).T)


def reference_seed_walk(w, interp_dim=3):
    """The seed's rule written plainly: at i try (i, i+1, i+2), x before y, else a pair."""
    out, i = [], 0
    while i < len(w) - 1:
        if interp_dim == 3 and i + 2 <= len(w) - 1:
            xs, ys = w[i:i + 3, 0], w[i:i + 3, 1]
            if (xs[0] < xs[1] < xs[2]) or (xs[0] > xs[1] > xs[2]):
                out.append(("x-monotone", (i, i + 1, i + 2)))
                i += 2
                continue
            if (ys[0] < ys[1] < ys[2]) or (ys[0] > ys[1] > ys[2]):
                out.append(("y-monotone", (i, i + 1, i + 2)))
                i += 2
                continue
        out.append(("linear", (i, i + 1)))
        i += 1
    return out


# ---------------------------------------------------------------------------------- properties


@settings(max_examples=60, deadline=None)
@given(paths, st.sampled_from(WAYPOINT_METHODS), st.sampled_from([3.0, 20.0, 60.0]))
def test_waypoint_methods_pass_through_every_waypoint_in_order(raw, method, ppm):
    r = interpolate_pieces(raw, ppm, method)
    w = clean_waypoints(raw)
    p = r.points
    assert np.array_equal(p[0], w[0]) and np.array_equal(p[-1], w[-1])
    # every global waypoint appears exactly, at increasing indices
    index = [np.flatnonzero(np.all(p == q, axis=1)) for q in w]
    assert all(len(i) for i in index)
    chosen, last = [], -1
    for i in index:
        nxt = i[i > last]
        assert len(nxt), "waypoints out of order"
        last = nxt[0]
        chosen.append(last)
    assert chosen[-1] == len(p) - 1
    assert spacing(p).max() <= 1.0 / ppm * (1 + 1e-6) + 1e-12
    assert spacing(p).min() > 0


@settings(max_examples=60, deadline=None)
@given(paths, st.sampled_from([2, 3]))
def test_seed_walk_matches_the_rule_and_pieces_are_single_valued(raw, interp_dim):
    r = interpolate_pieces(raw, 40.0, "seed", interp_dim=interp_dim)
    w = clean_waypoints(raw)
    assert [(p.case, p.waypoints) for p in r.pieces] == reference_seed_walk(w, interp_dim)
    for piece in r.pieces:
        seg = r.points[piece.start:piece.end + 1]
        assert np.array_equal(seg[0], w[piece.waypoints[0]])
        assert np.array_equal(seg[-1], w[piece.waypoints[-1]])
        if piece.case == "linear":
            continue
        u = 0 if piece.case == "x-monotone" else 1
        du = np.diff(seg[:, u])
        assert np.all(du > 0) or np.all(du < 0), "piece is not single-valued in its variable"
        knots = w[list(piece.waypoints)]
        order = np.argsort(knots[:, u])
        spline = CubicSpline(knots[order, u], knots[order, 1 - u])  # the seed's call
        np.testing.assert_allclose(seg[:, 1 - u], spline(seg[:, u]), atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(paths, st.sampled_from([0.02, 0.1, 0.3]))
def test_smooth_stays_within_max_deviation_and_has_no_heading_jump(raw, dev):
    ppm = 60.0
    r = interpolate_pieces(raw, ppm, "smooth", max_deviation=dev)
    w = r.waypoints
    p = r.points
    assert np.array_equal(p[0], w[0]) and np.array_equal(p[-1], w[-1])
    assert spacing(p).max() <= 1.0 / ppm * (1 + 1e-6) + 1e-12
    m = r.metrics()
    assert m["max_deviation_m"] <= dev + 1e-9
    # ordered: walking the local points forwards, each waypoint is met within dev plus the
    # sagitta of a chord (at most half the spacing)
    last, tol = 0, dev + 0.5 / ppm + 1e-9
    for q in w:
        near = np.flatnonzero(np.hypot(*(p[last:] - q).T) <= tol)
        assert len(near), "a waypoint is missed, or met out of order"
        last += int(near[0])
    # the continuous arcs pass within dev of every waypoint (dense sampling: sagitta ~ 0)
    fine = pp.interpolate(raw, 5000.0, "smooth", max_deviation=dev)
    assert point_to_polyline_distance(w, fine).max() <= dev + 0.5 / 5000.0 + 1e-9
    # no sharp corner left unless a corner was too tight to round (U-turn)
    lin = interpolate_pieces(raw, ppm, "linear").metrics()
    assert m["max_heading_jump_deg"] <= lin["max_heading_jump_deg"] + 1e-9


def test_smooth_corner_matches_the_arc_geometry():
    # 90 deg corner, long legs: setback t = dev / tan(22.5 deg), radius R = t
    dev, ppm = 0.1, 60.0
    r = interpolate_pieces([[0, 0], [2, 0], [2, 2]], ppm, "smooth", max_deviation=dev)
    radius = dev / np.tan(np.pi / 8)
    m = r.metrics()
    assert [p.case for p in r.pieces] == ["linear", "arc", "linear"]
    np.testing.assert_allclose(m["max_waypoint_miss_m"], dev, atol=(1 / ppm) ** 2 / (8 * radius) + 1e-9)
    arc = r.points[r.pieces[1].start:r.pieces[1].end + 1]
    np.testing.assert_allclose(np.hypot(*(arc - [2 - radius, radius]).T), radius, atol=1e-9)
    # length: two legs shortened by t plus a quarter circle
    np.testing.assert_allclose(m["length_m"], 4 - 2 * radius + np.pi * radius / 2, rtol=1e-4)
    assert m["max_heading_jump_deg"] < np.degrees(1 / ppm / radius) * 1.05


def test_best_triples_never_worse_than_seed_and_beats_first_triple():
    # x-monotone run of four points: the seed takes (0,1,2), the best choice is (1,2,3)
    w = np.array([[0, 0], [1, 1.6], [2, 1.9], [3, 2.0], [3.5, 3.0]])
    seed = interpolate_pieces(w, 2000.0, "seed")
    best = interpolate_pieces(w, 2000.0, "best_triples")
    assert seed.pieces[0].waypoints == (0, 1, 2)
    s, b = seed.metrics(), best.metrics()
    assert np.sum(b["heading_jumps_deg"] ** 2) <= np.sum(s["heading_jumps_deg"] ** 2) + 1e-3
    assert b["max_heading_jump_deg"] < s["max_heading_jump_deg"]


@settings(max_examples=30, deadline=None)
@given(paths)
def test_best_triples_minimises_the_squared_joint_jumps(raw):
    seed = interpolate_pieces(raw, 1000.0, "seed").metrics()
    best = interpolate_pieces(raw, 1000.0, "best_triples").metrics()
    lin = interpolate_pieces(raw, 1000.0, "linear").metrics()
    cost = {k: np.sum(np.radians(m["heading_jumps_deg"]) ** 2) for k, m in
            (("seed", seed), ("best", best), ("linear", lin))}
    assert cost["best"] <= min(cost["seed"], cost["linear"]) + 1e-3


# ---------------------------------------------------------------------------------- cases


def test_repeated_points_are_cleaned_not_errors():
    a = pp.interpolate([[0, 0], [0, 0], [1, 1], [1, 1], [2, 0]], 30)
    b = pp.interpolate([[0, 0], [1, 1], [2, 0]], 30)
    np.testing.assert_array_equal(a, b)


def test_decreasing_x_runs_from_start_to_end():
    r = interpolate_pieces([[2, 0], [1, 1], [0, 0.5]], 50, "seed")
    assert r.pieces[0].case == "x-monotone"
    assert np.all(np.diff(r.points[:, 0]) < 0)


# ---------------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("waypoints, ppm, kwargs, words", [
    ([[0, 0]], 10, {}, "at least two"),
    ([], 10, {}, "shape"),
    ([[0, 0], [np.nan, 1]], 10, {}, "NaN"),
    ([[1, 1], [1, 1], [1, 1]], 10, {}, "same point"),
    ([[0, 0], [1, 1]], 0, {}, "points_per_m"),
    ([[0, 0], [1, 1]], -3, {}, "points_per_m"),
    ([[0, 0], [1, 1]], np.nan, {}, "points_per_m"),
    ([[0, 0], [1, 1]], 10, {"method": "cubic"}, "method"),
    ([[0, 0], [1, 1]], 10, {"interp_dim": 4}, "interp_dim"),
    ([[0, 0], [1, 1]], 10, {"method": "smooth", "max_deviation": -1}, "max_deviation"),
    ([[0, 0, 0], [1, 1, 1]], 10, {}, "shape"),
    ([[0, 0], [1e4, 0]], 1e4, {}, "smaller density"),
])
def test_bad_input_raises_a_ppbook_error(waypoints, ppm, kwargs, words):
    with pytest.raises(pp.PPBookError, match=words):
        pp.interpolate(waypoints, ppm, **kwargs)


# ---------------------------------------------------------------------------------- costmap


def _corner_world():
    """A 4 x 4 m map with a block in the inside of an L-shaped path's corner."""
    occ = np.zeros((80, 80), np.int8)
    occ[44:50, 28:34] = 100  # x 1.40-1.70, y 2.20-2.50 (inside the corner at (1.8, 2.6))
    return GridMap(occ, 0.05, (0.0, 0.0, 0.0), name="corner")


def test_smooth_shrinks_arcs_that_would_hit_obstacles():
    gm = _corner_world()
    w = np.array([[0.2, 2.6], [1.8, 2.6], [1.8, 0.2]])
    free = interpolate_pieces(w, 60, "smooth", max_deviation=0.3)
    assert clearance_at(gm, free.points).min() == 0.0  # the uncorrected arc cuts the block
    safe = interpolate_pieces(w, 60, "smooth", max_deviation=0.3, costmap=gm)
    m = safe.metrics()
    assert m["min_clearance_m"] > 0.0
    assert m["max_waypoint_miss_m"] < 0.3
    assert m["max_heading_jump_deg"] < 90.0


def test_smooth_respects_the_inscribed_radius_of_a_costmap():
    gm = _corner_world()
    lethal = gm.occupancy >= 100
    cost = np.where(lethal, LETHAL, 0).astype(np.uint8)
    cm = Costmap(cost, gm, inscribed_radius=0.15, circumscribed_radius=0.2)
    w = np.array([[0.2, 2.6], [1.8, 2.6], [1.8, 0.2]])
    poly = interpolation_metrics(pp.interpolate(w, 60, "linear"), w, cm)
    safe = interpolate_pieces(w, 60, "smooth", max_deviation=0.3, costmap=cm).metrics()
    required = min(0.15, poly["min_clearance_m"])
    assert safe["min_clearance_m"] >= required - 1e-9
    assert safe["max_heading_jump_deg"] < 45.0  # still rounded, not left sharp


def test_metrics_of_a_known_corner():
    m = interpolation_metrics([[0, 0], [1, 0], [1, 1]], [[0, 0], [1, 0], [1, 1]])
    assert m["max_heading_jump_deg"] == pytest.approx(90.0)
    assert m["mean_heading_jump_deg"] == pytest.approx(90.0)
    assert m["curvature"][0] == pytest.approx(np.pi / 2)  # 90 deg over a mean step of 1 m
    assert m["length_m"] == pytest.approx(2.0)
    # a point 0.3 m off the polyline
    m2 = interpolation_metrics([[0, 0], [0.5, 0.3], [1, 0]], [[0, 0], [1, 0]])
    assert m2["max_deviation_m"] == pytest.approx(0.3)
