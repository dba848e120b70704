"""The TurtleBot3 Burger as a differential-drive (unicycle) model with its limits.

The seed's robot is a Gazebo TurtleBot3 Burger driven by ``/cmd_vel`` (v, w); ppbook replaces
Gazebo with the exact kinematics below. Limits and footprint from the ROBOTIS e-manual:
0.22 m/s, 2.84 rad/s, 0.138 m long x 0.178 m wide.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import is_finite_number, require, require_int, require_non_negative, require_positive

FOOTPRINT_MODELS = ("rectangle", "circle")


@dataclass(frozen=True)
class RobotParams:
    """The Burger's limits, footprint and the optional non-idealities of the simulated drive.

    Parameters
    ----------
    max_speed : float
        Linear speed limit [m/s] (Burger: 0.22).
    max_yaw_rate : float
        Angular speed limit [rad/s] (Burger: 2.84); the seed's section 5.6 saturation.
    footprint_length, footprint_width : float
        Body rectangle along x (forward) and y (left) [m], centred on the rotation centre
        (a simplification: the real Burger's axle is 0.03 m behind the body centre).
    footprint_model : {"rectangle", "circle"}
        Collision shape: the rectangle, or its circumscribed circle (radius 0.1126 m).
    actuator_tau : float
        First-order lag of the drive [s]; 0 applies each command at once.
    command_delay : float
        Transport delay of ``/cmd_vel`` [s], rounded to whole control ticks.
    odometry_noise_linear : float
        Relative standard deviation of each odometry distance increment [-] (0 = perfect).
    odometry_noise_angular : float
        Standard deviation of the odometry heading increment per metre driven [rad/m].
    seed : int
        Seed of the odometry noise generator (runs are deterministic for a fixed seed).
    """

    max_speed: float = 0.22
    max_yaw_rate: float = 2.84
    footprint_length: float = 0.138
    footprint_width: float = 0.178
    footprint_model: str = "rectangle"
    actuator_tau: float = 0.0
    command_delay: float = 0.0
    odometry_noise_linear: float = 0.0
    odometry_noise_angular: float = 0.0
    seed: int = 0

    def __post_init__(self):
        require_positive(self, "max_speed", "max_yaw_rate", "footprint_length", "footprint_width")
        require_non_negative(self, "actuator_tau", "command_delay", "odometry_noise_linear",
                             "odometry_noise_angular")
        require_int(self, "seed", minimum=0)
        require(self.footprint_model in FOOTPRINT_MODELS,
                f"footprint_model must be one of {FOOTPRINT_MODELS}, got {self.footprint_model!r}")

    @property
    def circumscribed_radius(self) -> float:
        """Radius [m] of the circle around the footprint rectangle."""
        return 0.5 * math.hypot(self.footprint_length, self.footprint_width)

    def footprint(self, pose) -> np.ndarray:
        """World corners (4, 2) [m] of the footprint rectangle at ``pose`` = (x, y, yaw)."""
        from .geometry import robot_to_world

        hx, hy = 0.5 * self.footprint_length, 0.5 * self.footprint_width
        corners = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
        return robot_to_world(corners, pose)




def arc_step(x: float, y: float, yaw: float, v: float, w: float, dt: float):
    """Pose after driving (v [m/s], w [rad/s]) for ``dt`` [s]: the exact unicycle arc.

    Scalar math (no numpy) because the 20 Hz loop calls it once per tick. For |w·dt| below
    1e-9 the straight-line limit is used.

    Parameters
    ----------
    x, y : float
        Position [m].
    yaw : float
        Heading [rad].
    v : float
        Linear speed [m/s].
    w : float
        Angular speed [rad/s].
    dt : float
        Duration [s] of the command.

    >>> [round(c, 6) for c in arc_step(0.0, 0.0, 0.0, 1.0, math.pi / 2, 1.0)]
    [0.63662, 0.63662, 1.570796]
    """
    dyaw = w * dt
    new_yaw = yaw + dyaw
    if abs(dyaw) < 1e-9:
        return x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), new_yaw
    r = v / w
    return (x + r * (math.sin(new_yaw) - math.sin(yaw)),
            y - r * (math.cos(new_yaw) - math.cos(yaw)),
            new_yaw)


def integrate(pose, v, w, dt: float) -> np.ndarray:
    """Poses (n+1, 3) reached by applying the commands v (n,) [m/s], w (n,) [rad/s] for ``dt`` each.

    The vectorised counterpart of :func:`arc_step` (headings accumulate, then every arc is
    integrated exactly at once); handy for open-loop checks and tests.

    Parameters
    ----------
    pose : (x, y, yaw)
        Start pose [m, m, rad].
    v : array_like (n,)
        Linear speeds [m/s], one per step.
    w : float or array_like (n,)
        Angular speeds [rad/s], broadcast to the shape of ``v``.
    dt : float
        Duration [s] of each step.

    >>> integrate((0, 0, 0), [0.2, 0.2], [0.0, 0.0], 0.5)[-1].round(12).tolist()
    [0.2, 0.0, 0.0]
    """
    require(is_finite_number(dt) and dt > 0, f"dt must be a positive number of seconds, got {dt!r}")
    v = np.asarray(v, dtype=float)
    w = np.broadcast_to(np.asarray(w, dtype=float), v.shape)
    yaw0 = np.concatenate([[float(pose[2])], float(pose[2]) + np.cumsum(w * dt)])
    dyaw = w * dt
    straight = np.abs(dyaw) < 1e-9
    safe_w = np.where(straight, 1.0, w)
    dx = np.where(straight, v * dt * np.cos(yaw0[:-1]),
                  v / safe_w * (np.sin(yaw0[1:]) - np.sin(yaw0[:-1])))
    dy = np.where(straight, v * dt * np.sin(yaw0[:-1]),
                  -v / safe_w * (np.cos(yaw0[1:]) - np.cos(yaw0[:-1])))
    x = float(pose[0]) + np.concatenate([[0.0], np.cumsum(dx)])
    y = float(pose[1]) + np.concatenate([[0.0], np.cumsum(dy)])
    return np.stack([x, y, yaw0], axis=1)


def saturate(v: float, w: float, params: RobotParams):
    """Clip a command to the Burger's limits; returns (v, w, saturated) with saturated a bool.

    The saturation of the seed's section 5.6. Each component is clipped on its own, so a
    clipped command no longer has the curvature w/v that was asked for.

    Parameters
    ----------
    v : float
        Linear speed command [m/s].
    w : float
        Angular speed command [rad/s].
    params : RobotParams
        Gives the limits ``max_speed`` [m/s] and ``max_yaw_rate`` [rad/s].
    """
    vmax, wmax = params.max_speed, params.max_yaw_rate
    sat = False
    if v > vmax:
        v, sat = vmax, True
    elif v < -vmax:
        v, sat = -vmax, True
    if w > wmax:
        w, sat = wmax, True
    elif w < -wmax:
        w, sat = -wmax, True
    return v, w, sat


__all__ = ["RobotParams", "arc_step", "integrate", "saturate"]
