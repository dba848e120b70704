"""A Gymnasium environment over ppbook's world: bring your own loop (or reinforcement learning).

``pp.make_env(scenario, **params)`` wraps one :class:`ppbook.Scenario` (map, path, obstacles) in
the F1TENTH-gym convention: the agent sends (v, ω), the environment moves the Burger by the exact
unicycle arc at the scenario's control period (the seed's 20 Hz), clipped to the Burger's limits,
and answers with

* ``pose``: (x, y, yaw) [m, m, rad] in the world frame;
* ``path_ahead``: the next ``path_ahead`` local waypoints (K, 2) [m] in the robot frame (x ahead,
  y to the left), from the waypoint nearest the robot on; the last one repeats near the end;
* ``scan``: the LDS-01's 360 ranges [m] (beam i at i degrees counter-clockwise), with readings
  beyond the range given as ``range_max`` and those below ``range_min`` as 0.

Reward per step: the progress along the path [m] minus ``cross_track_weight`` times the
cross-track error [m] times dt [s]. ``terminated`` at the goal (within ``goal_tolerance``), on a
collision or on leaving the map; ``truncated`` at the time limit; ``info["stop_reason"]`` says
which (``goal``, ``collision``, ``left_map``, ``time_limit``). Needs the ``gym`` extra
(``pip install 'ppbook[gym]'``).
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError, require


def make_env(scenario, *, path_ahead: int = 10, cross_track_weight: float = 1.0,
             render_mode: str | None = None, **params):
    """A Gymnasium environment for ``scenario`` (module docstring).

    Parameters
    ----------
    scenario : Scenario or str
        The mission (a registered name is looked up with :func:`ppbook.get_scenario`).
    path_ahead : int
        Waypoints in the ``path_ahead`` observation.
    cross_track_weight : float
        Weight of the cross-track error in the reward [1/s].
    render_mode : {None, "rgb_array"}
        ``"rgb_array"``: ``render()`` returns the run figure as an (h, w, 3) uint8 array.
    **params
        ppbook parameters by name (``dt``, ``goal_tolerance``, ``points_per_m``, the lidar's ...).
    """
    return env_class()(scenario, path_ahead=path_ahead, cross_track_weight=cross_track_weight,
                       render_mode=render_mode, **params)


_CLASS = []


def env_class():
    """The ``PathTrackingEnv`` class (a ``gymnasium.Env``), built on first use so that ppbook
    imports without gymnasium."""
    if not _CLASS:
        _CLASS.append(_build_class())
    return _CLASS[0]


def _build_class():
    try:
        import gymnasium as gym
    except ImportError as exc:  # depends on the installed extras
        raise ImportError("ppbook's Gymnasium environment needs gymnasium: "
                          "pip install 'ppbook[gym]'") from exc
    spaces = gym.spaces

    class PathTrackingEnv(gym.Env):
        """Path tracking of the Burger as a Gymnasium environment (:func:`make_env`).

        Parameters
        ----------
        scenario : Scenario or str
            The mission.
        path_ahead : int
            Waypoints in the ``path_ahead`` observation.
        cross_track_weight : float
            Weight of the cross-track error in the reward [1/s].
        render_mode : {None, "rgb_array"}
            How :meth:`render` draws.
        **params
            ppbook parameters by name.
        """

        metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

        def __init__(self, scenario, *, path_ahead=10, cross_track_weight=1.0, render_mode=None,
                     **params):
            from .config import Params
            from .lidar import Lidar
            from .scenario import Scenario, _PlanLike, get_scenario
            from .sim import _default_start, _local_path, _time_limit

            scenario = get_scenario(scenario) if isinstance(scenario, str) else scenario
            require(isinstance(scenario, Scenario),
                    f"make_env takes a pp.Scenario or a registered scenario name, got "
                    f"{type(scenario).__name__}")
            require(isinstance(path_ahead, int) and not isinstance(path_ahead, bool)
                    and path_ahead >= 1, f"path_ahead must be a whole number >= 1, got "
                                         f"{path_ahead!r}")
            require(math.isfinite(cross_track_weight) and cross_track_weight >= 0,
                    f"cross_track_weight must be a finite number >= 0, got {cross_track_weight!r}")
            require(render_mode in (None, "rgb_array"),
                    f"render_mode must be None or 'rgb_array', got {render_mode!r}")
            self.scenario = scenario
            self.params = p = Params.build(**{**dict(scenario.params), **params})
            self.render_mode = render_mode
            self.k, self.cross_track_weight = path_ahead, float(cross_track_weight)
            self.path, _ = _local_path(scenario.plan or _PlanLike(scenario.global_waypoints), p)
            self.start = (tuple(scenario.start_pose) if scenario.start_pose is not None
                          else _default_start(self.path))
            self.world = scenario.world
            self.lidar = Lidar(self.world, p.lidar)
            self.dt = p.sim.dt
            robot = p.robot
            self.time_limit = (scenario.time_limit if scenario.time_limit is not None else
                               _time_limit(None, self.path, min(p.pure_pursuit.speed_normal,
                                                                robot.max_speed)))
            self.segment_s = np.concatenate(
                [[0.0], np.cumsum(np.hypot(*np.diff(self.path, axis=0).T))])
            hi = np.array([robot.max_speed, robot.max_yaw_rate], dtype=np.float32)
            self.action_space = spaces.Box(-hi, hi, dtype=np.float32)
            big = np.float32(1e6)
            beams, rmax = p.lidar.lidar_beams, p.lidar.range_max
            self.observation_space = spaces.Dict({
                "pose": spaces.Box(-big, big, (3,), dtype=np.float32),
                "path_ahead": spaces.Box(-big, big, (path_ahead, 2), dtype=np.float32),
                "scan": spaces.Box(0.0, np.float32(rmax), (beams,), dtype=np.float32),
            })
            self._trail = []

        # -------------------------------------------------------------- gymnasium API

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            self.x, self.y, self.yaw = (float(v) for v in self.start)
            self.t, self.index = 0.0, 0
            self._trail = [(self.x, self.y)]
            self.index, self.cross = self._project()
            return self._observation(), {"stop_reason": None, "t": 0.0}

        def step(self, action):
            from .robot import arc_step, saturate

            require(self._trail, "call reset() before step()", ParameterError)
            a = np.asarray(action, dtype=float).reshape(-1)
            require(a.shape == (2,) and np.all(np.isfinite(a)),
                    f"action must be two finite numbers (v [m/s], w [rad/s]), got {action!r}")
            v, w, _ = saturate(float(a[0]), float(a[1]), self.params.robot)
            s_before = self._arc_length()
            self.x, self.y, self.yaw = arc_step(self.x, self.y, self.yaw, v, w, self.dt)
            self.t += self.dt
            self._trail.append((self.x, self.y))
            self.index, self.cross = self._project()
            reward = (self._arc_length() - s_before) - self.cross_track_weight * self.cross * self.dt
            reason = None
            if not self.world.inside(self.x, self.y):
                reason = "left_map"
            elif self.world.collides(self.x, self.y, self.yaw, self.t):
                reason = "collision"
            elif (math.hypot(self.path[-1, 0] - self.x, self.path[-1, 1] - self.y)
                  <= self.params.pure_pursuit.goal_tolerance):
                reason = "goal"
            terminated = reason is not None
            truncated = not terminated and self.t >= self.time_limit - 1e-9
            if truncated:
                reason = "time_limit"
            info = {"stop_reason": reason, "t": self.t, "cross_track": self.cross}
            return self._observation(), float(reward), terminated, truncated, info

        def render(self):
            if self.render_mode != "rgb_array":
                return None
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            from .plots.maps import plot_gridmap

            fig = Figure(figsize=(5, 5), dpi=80, layout="constrained")
            canvas = FigureCanvasAgg(fig)
            ax = fig.add_subplot()
            if self.scenario.gridmap is not None:
                plot_gridmap(self.scenario.gridmap, ax=ax)
            trail = np.asarray(self._trail)
            ax.plot(self.path[:, 0], self.path[:, 1], color="tab:blue", lw=1, label="path")
            ax.plot(trail[:, 0], trail[:, 1], color="gold", lw=2, label="driven")
            ax.plot(self.x, self.y, "o", color="k", ms=4)
            ax.set(aspect="equal", title=f"t = {self.t:.1f} s")
            canvas.draw()
            return np.asarray(canvas.buffer_rgba())[..., :3].copy()

        # -------------------------------------------------------------- helpers

        def _project(self):
            """(nearest waypoint index at or after the last one, cross-track distance [m])."""
            window = self.path[self.index:self.index + 400]
            d = np.hypot(window[:, 0] - self.x, window[:, 1] - self.y)
            k = int(np.argmin(d))
            return self.index + k, float(d[k])

        def _arc_length(self):
            return float(self.segment_s[self.index])

        def _observation(self):
            from .geometry import world_to_robot

            ahead = self.path[self.index:self.index + self.k]
            if len(ahead) < self.k:
                ahead = np.vstack([ahead, np.repeat(ahead[-1:], self.k - len(ahead), axis=0)])
            local = world_to_robot(ahead, (self.x, self.y, self.yaw))
            lp = self.params.lidar
            scan = np.asarray(self.lidar.scan((self.x, self.y, self.yaw), self.t), dtype=float)
            scan = np.where(np.isnan(scan), 0.0, np.minimum(scan, lp.range_max))
            return {"pose": np.array([self.x, self.y, self.yaw], dtype=np.float32),
                    "path_ahead": np.asarray(local, dtype=np.float32),
                    "scan": scan.astype(np.float32)}

    return PathTrackingEnv
