"""Notebook 07's exercise: diff_drive's go-to-goal law (the seed's "PID", section 5.11)."""

from __future__ import annotations

import math

from ._grader import Exercise, Mistake, close


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def go_to_goal(x, y, theta, gx, gy, gtheta, kp, ka, kb):
    """diff_drive's go-to-goal command (v [m/s], ω [rad/s]) from the pose (x, y, θ) to the goal
    (gx, gy, θg): ρ = distance, α = wrap(bearing to the goal − θ), β = wrap(θg − θ − α);
    v = kp·ρ, ω = ka·α + kb·β (no speed limits).

    Parameters
    ----------
    x, y, theta : float
        The robot's pose [m, m, rad].
    gx, gy, gtheta : float
        The goal pose [m, m, rad].
    kp, ka, kb : float
        Gains (diff_drive's defaults 3.0, 8.0, −1.5).
    """
    rho = math.hypot(gx - x, gy - y)
    alpha = (math.atan2(gy - y, gx - x) - theta + math.pi) % (2 * math.pi) - math.pi
    beta = (gtheta - theta - alpha + math.pi) % (2 * math.pi) - math.pi
    return kp * rho, ka * alpha + kb * beta


def _strategy():
    from hypothesis import strategies as st

    angle = st.floats(-3.1, 3.1)
    coord = st.floats(-3.0, 3.0)

    def away_from_pi(args):
        x, y, th, gx, gy, gth, *_ = args
        if math.hypot(gx - x, gy - y) < 0.05:
            return False
        a = _wrap(math.atan2(gy - y, gx - x) - th)
        return abs(abs(a) - math.pi) > 0.05 and abs(abs(_wrap(gth - th - a)) - math.pi) > 0.05

    return st.tuples(coord, coord, angle, coord, coord, angle, st.just(3.0), st.just(8.0),
                     st.just(-1.5)).filter(away_from_pi)


def _model(alpha_of, beta_of, w_of=lambda ka, kb, a, b: ka * a + kb * b):
    def model(x, y, th, gx, gy, gth, kp, ka, kb):
        a = alpha_of(x, y, th, gx, gy)
        b = beta_of(th, gth, a)
        return kp * math.hypot(gx - x, gy - y), w_of(ka, kb, a, b)
    return model


def _alpha(x, y, th, gx, gy):
    return _wrap(math.atan2(gy - y, gx - x) - th)


def _beta(th, gth, a):
    return _wrap(gth - th - a)


EXERCISES = (Exercise(
    name="go_to_goal", notebook="07",
    title="diff_drive's go-to-goal law (ρ, α, β)",
    task="Write `go_to_goal(x, y, theta, gx, gy, gtheta, kp, ka, kb)` returning (v, ω): "
         "ρ = distance to the goal, α = wrap(atan2(gy − y, gx − x) − θ), β = wrap(θg − θ − α), "
         "v = kp·ρ, ω = ka·α + kb·β, with wrap to [−π, π).",
    reference=go_to_goal,
    cases=((0, 0, 0, 1, 0, 0, 3.0, 8.0, -1.5), (0, 0, 0, 1, 1, 1.5708, 3.0, 8.0, -1.5),
           (0, 0, 3.0, 1, -0.5, 0, 3.0, 8.0, -1.5), (1, 2, -2.5, -1, 0, 2.8, 3.0, 8.0, -1.5)),
    strategy=_strategy,
    equal=lambda a, b: close(a, b, rtol=1e-6, atol=1e-7),
    mistakes=(
        Mistake("no_wrap", "Wrap α and β to [−π, π): without it the robot turns the long way "
                           "round.",
                _model(lambda x, y, th, gx, gy: math.atan2(gy - y, gx - x) - th,
                       lambda th, gth, a: gth - th - a)),
        Mistake("world_bearing", "α is the bearing to the goal seen from the robot: subtract "
                                 "its heading θ.",
                _model(lambda x, y, th, gx, gy: _wrap(math.atan2(gy - y, gx - x)), _beta)),
        Mistake("beta_sign", "β = θg − θ − α (the goal's heading relative to the robot, less α).",
                _model(_alpha, lambda th, gth, a: _wrap(th - gth - a))),
        Mistake("gains_swapped", "ka multiplies α and kb multiplies β.",
                _model(_alpha, _beta, lambda ka, kb, a, b: kb * a + ka * b)),
    ),
),)
