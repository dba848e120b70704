"""The Burger model: exact arc integration, limits, footprint, parameter checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ppbook.errors import ParameterError, PPBookError
from ppbook.robot import RobotParams, arc_step, integrate, saturate


def _euler(pose, v, w, dt, substeps=20000):
    x, y, yaw = pose
    h = dt / substeps
    for _ in range(substeps):
        x += v * h * math.cos(yaw + 0.5 * w * h)   # midpoint Euler, second order
        y += v * h * math.sin(yaw + 0.5 * w * h)
        yaw += w * h
    return x, y, yaw


@settings(max_examples=15, deadline=None)
@given(v=st.floats(-0.22, 0.22), w=st.floats(-2.84, 2.84), yaw=st.floats(-4, 4),
       dt=st.floats(0.01, 0.5))
def test_arc_step_matches_a_fine_euler_integration(v, w, yaw, dt):
    exact = arc_step(0.3, -0.2, yaw, v, w, dt)
    fine = _euler((0.3, -0.2, yaw), v, w, dt)
    assert np.allclose(exact, fine, atol=1e-9)


def test_arc_step_quarter_circle_and_straight_limit():
    x, y, yaw = arc_step(0.0, 0.0, 0.0, 0.5 * math.pi / 2, math.pi / 2, 1.0)   # r = 0.5
    assert (x, y, yaw) == pytest.approx((0.5, 0.5, math.pi / 2), abs=1e-12)
    straight = arc_step(1.0, 2.0, 0.7, 0.2, 0.0, 0.5)
    almost = arc_step(1.0, 2.0, 0.7, 0.2, 1e-7, 0.5)
    assert straight == pytest.approx((1.0 + 0.1 * math.cos(0.7), 2.0 + 0.1 * math.sin(0.7), 0.7))
    assert np.allclose(straight, almost, atol=1e-8)


def test_integrate_equals_repeated_arc_steps():
    rng = np.random.default_rng(3)
    v, w = rng.uniform(-0.22, 0.22, 50), rng.uniform(-2.84, 2.84, 50)
    w[::7] = 0.0
    poses = integrate((1.0, -1.0, 0.3), v, w, 0.05)
    pose = (1.0, -1.0, 0.3)
    for k in range(50):
        pose = arc_step(*pose, v[k], w[k], 0.05)
        assert np.allclose(poses[k + 1], pose, atol=1e-12)


def test_saturate_clips_to_the_burger_limits():
    p = RobotParams()
    assert saturate(0.3, -3.0, p) == (0.22, -2.84, True)
    assert saturate(-0.3, 3.0, p) == (-0.22, 2.84, True)
    assert saturate(0.1, 1.0, p) == (0.1, 1.0, False)


def test_footprint_is_the_burger_rectangle():
    p = RobotParams()
    corners = p.footprint((1.0, 2.0, math.pi / 2))
    assert corners[:, 0].max() - corners[:, 0].min() == pytest.approx(0.178)
    assert corners[:, 1].max() - corners[:, 1].min() == pytest.approx(0.138)
    assert p.circumscribed_radius == pytest.approx(math.hypot(0.069, 0.089))


@pytest.mark.parametrize("kwargs", [{"max_speed": 0.0}, {"max_yaw_rate": float("nan")},
                                    {"actuator_tau": -0.1}, {"command_delay": -1.0},
                                    {"footprint_model": "hexagon"}, {"footprint_width": -0.1}])
def test_bad_robot_parameters_raise_ppbook_errors(kwargs):
    with pytest.raises(ParameterError):
        RobotParams(**kwargs)


def test_integrate_rejects_bad_dt():
    with pytest.raises(PPBookError, match="dt"):
        integrate((0, 0, 0), [0.1], [0.0], 0.0)
