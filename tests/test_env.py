"""The Gymnasium environment: gymnasium's own checker passes, a hand-written pure pursuit reaches
the goal through it, a collision and the time limit end an episode as they should."""

from __future__ import annotations

import math

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import ppbook as pp  # noqa: E402
from ppbook.env import make_env  # noqa: E402


def _straight(obstacles=()):
    return pp.Scenario("env straight", waypoints=((0.0, 0.0), (3.0, 0.0)), obstacles=obstacles)


def pursue(obs, lookahead=0.3, speed=0.22):
    """Pure pursuit on the observation alone: the first waypoint ahead at >= L."""
    ahead = obs["path_ahead"]
    d = np.hypot(ahead[:, 0], ahead[:, 1])
    far = np.flatnonzero(d >= lookahead)
    x, y = ahead[far[0]] if len(far) else ahead[-1]
    return np.array([speed, speed * 2.0 * y / max(x * x + y * y, 1e-6)], dtype=np.float32)


def test_gymnasium_check_env_passes():
    from gymnasium.utils.env_checker import check_env

    check_env(make_env(_straight(), path_ahead=30), skip_render_check=True)


def test_a_hand_written_pure_pursuit_reaches_the_goal():
    env = make_env(pp.get_scenario("l_path"), path_ahead=40)
    obs, info = env.reset(seed=0)
    assert obs["scan"].shape == (360,) and obs["path_ahead"].shape == (40, 2)
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(pursue(obs))
        total += reward
        done = terminated or truncated
    assert info["stop_reason"] == "goal" and terminated and not truncated
    assert total > 3.5          # about the 4 m of the path, less a little cross-track
    assert info["t"] < 30


def test_driving_into_an_obstacle_terminates_with_a_collision():
    env = make_env(_straight(obstacles=(pp.Box((1.5, 0.0), (0.4, 1.0)),)), path_ahead=20)
    obs, _ = env.reset()
    assert float(obs["scan"][0]) < 1.5          # the box is seen ahead
    for _ in range(400):
        obs, reward, terminated, truncated, info = env.step([0.22, 0.0])
        if terminated or truncated:
            break
    assert terminated and info["stop_reason"] == "collision"


def test_standing_still_is_truncated_at_the_time_limit():
    env = make_env(_straight(), path_ahead=5)
    env.reset()
    steps = 0
    while True:
        _, reward, terminated, truncated, info = env.step([0.0, 0.0])
        steps += 1
        assert reward == pytest.approx(0.0, abs=1e-9) and not terminated
        if truncated:
            break
    assert info["stop_reason"] == "time_limit" and steps == pytest.approx(env.time_limit / env.dt, abs=1)


def test_commands_are_clipped_to_the_burger_and_bad_actions_refused():
    env = make_env(_straight(), path_ahead=5)
    env.reset()
    env.step([5.0, 0.0])
    assert env.x == pytest.approx(0.22 * env.dt, rel=1e-6)     # 0.22 m/s at most
    with pytest.raises(pp.ParameterError, match="two finite numbers"):
        env.step([math.nan, 0.0])
    with pytest.raises(pp.ParameterError, match="path_ahead"):
        make_env(_straight(), path_ahead=0)


def test_render_draws_the_run():
    env = make_env(_straight(), render_mode="rgb_array")
    env.reset()
    env.step([0.2, 0.1])
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.std() > 5          # not a blank canvas
