"""Path-tracking controllers: pure pursuit (every variant), Regulated PP, go-to-goal and lateral PID.

Each controller is built on a local path (the seed's ``/waypoints_local``) and called once
per control tick with the pose the robot believes it has; it returns the (v, w) command
[m/s, rad/s] and exposes what the log records (``target_index``, ``target_x``, ``target_y``,
``dy``, ``lookahead``, ``goal_reached``). The per-tick code is scalar ``math`` on Python
lists (no numpy), because a tick must cost microseconds; world -> robot frames follow
:func:`ppbook.geometry.world_to_robot` (the tests check the logged ``dy`` against it).

Waypoint supply (the seed's section 5.3), selected by ``target``:

``"seed"``
    The seed's ``controladorPP`` (5.3/5.4): starting at the robot, the first local waypoint
    at distance >= L becomes the target and is kept until the robot is within
    ``waypoint_tolerance`` of it; then the search continues from there.
``"sequential"``
    The seed's first, "erroneous" design (5.8): waypoints in order, advancing by at most one
    waypoint per tick once the current one is closer than L.
``"continuous"``
    Coulter / Nav2: the lookahead point is the intersection of the circle of radius L with
    the path, searched forward from the robot's projection on the path (monotone progress).

Control law, selected by ``law``: ``"textbook"`` (Coulter) w = v·2·dy/L²; ``"seed"``
(section 5.4, ``yaw = 2*dy/L**2``) w = 2·dy/L², i.e. the textbook law with a gain 1/v.
"""

from __future__ import annotations

import itertools
import math
import operator
from dataclasses import dataclass

import numpy as np
from typing import Protocol, runtime_checkable

from .departures import departs, departure
from .errors import (ParameterError, PPBookError, is_finite_number, require, require_bool,
                     require_non_negative, require_positive)
from .robot import RobotParams

LAWS = ("textbook", "seed")
TARGETS = ("seed", "sequential", "continuous")
CONTROLLERS = ("pure_pursuit", "regulated_pure_pursuit", "pid", "lateral_pid")
RELEASE_RULES = ("replan", "never", "always")
#: the heading rules of the go-to-goal controller's pose goals (GoToGoalParams.goal_heading)
GOAL_HEADINGS = ("next", "incoming", "bisector")


@runtime_checkable
class Controller(Protocol):
    """What the control loop (:func:`ppbook.simulate`) needs of a controller.

    Per tick the loop calls :meth:`step` with the pose the robot believes it has; the
    replanner's edits reach it through :meth:`extend`, :meth:`follow` and :meth:`configure`.
    The attributes are what the log records (``target_index``, ``target_x``, ``target_y`` [m],
    ``dy`` [m], ``lookahead`` [m], nan when the controller has none) and the stop signal
    ``goal_reached``.
    """

    target_index: int
    target_x: float
    target_y: float
    dy: float
    lookahead: float
    goal_reached: bool

    def step(self, x: float, y: float, yaw: float) -> tuple[float, float]:
        """The command (v [m/s], w [rad/s]) at the believed pose (x, y [m], yaw [rad])."""

    def extend(self, points) -> None:
        """Append local waypoints (k, 2) [m] (``/waypoints_local`` grows)."""

    def follow(self, first: int, last: int) -> None:
        """Track the local waypoints ``first..last`` from the next tick on."""

    def configure(self, *, speed: float, lookahead: float | None = None,
                  release_passed: bool = False) -> None:
        """The replanner's settings for the next ticks: the cruise ``speed`` [m/s] (seed
        ``velocidad_normal`` / ``velocidad_replan``), an L override [m] (None: the normal L)
        and whether a passed held target is let go (:class:`SeedTarget`)."""


# --------------------------------------------------------------------------- the laws, pure
# One pure pursuit law and Regulated Pure Pursuit's rules as small pure functions (as Nav2's
# ``regulation_functions``), shared by the controllers below and by :mod:`ppbook.analysis`.


def pursuit_curvature(dy, lookahead):
    """Curvature κ = 2·dy/L² [1/m] of the arc through the robot and a target at lateral
    offset ``dy`` [m] and distance ``lookahead`` [m] (seed section 5.2, figure 5.3).

    Parameters
    ----------
    dy : float
        Target's lateral offset in the robot frame [m] (left positive).
    lookahead : float
        Distance L to the target [m], > 0.

    >>> round(pursuit_curvature(0.1, 0.2), 9)
    5.0
    """
    return 2.0 * dy / (lookahead * lookahead)


def law_gain(speed, lookahead, law="textbook"):
    """The gain g·2/L² of pure pursuit's w = gain·dy [rad/(s·m)]: g = v for the textbook law
    (Coulter, w = v·κ), g = 1 for the seed's ``yaw = 2*dy/L**2`` (section 5.4).

    Parameters
    ----------
    speed : float
        Linear speed v [m/s].
    lookahead : float
        L [m], > 0.
    law : {"textbook", "seed"}
        The control law.

    >>> round(law_gain(0.2, 0.2, "seed"), 9), round(law_gain(0.2, 0.2, "textbook"), 9)
    (50.0, 10.0)
    """
    g = speed if law == "textbook" else 1.0
    return g * pursuit_curvature(1.0, lookahead)


def curvature_regulated_speed(speed, curvature, min_radius):
    """Nav2 RPP's curvature heuristic: below the path radius ``min_radius`` [m] the speed is
    scaled by radius / min_radius.

    Parameters
    ----------
    speed : float
        Cruise speed [m/s].
    curvature : float
        Commanded curvature [1/m] (signed).
    min_radius : float
        ``regulated_min_radius`` [m].

    >>> round(curvature_regulated_speed(0.2, 2.0, 0.9), 6)      # radius 0.5 m < 0.9 m
    0.111111
    """
    if curvature != 0.0:
        radius = 1.0 / abs(curvature)
        if radius < min_radius:
            return speed * radius / min_radius
    return speed


def approach_regulated_speed(speed, to_end, remaining, approach_distance, min_speed):
    """Nav2 RPP's approach slow-down: once the remaining path length [m] is below
    ``approach_distance`` [m], the speed is scaled by the straight-line distance to the end
    ``to_end`` [m] over ``approach_distance``, floored at ``min_speed`` [m/s].

    Parameters
    ----------
    speed : float
        Speed before the rule [m/s].
    to_end : float
        Euclidean distance from the robot to the path's end [m].
    remaining : float
        Path length still to drive [m].
    approach_distance : float
        Nav2's ``approach_velocity_scaling_dist`` [m]; 0 disables the rule.
    min_speed : float
        Nav2's ``min_approach_linear_velocity`` [m/s].

    >>> approach_regulated_speed(0.2, 0.3, 0.3, 0.6, 0.05)
    0.1
    """
    if approach_distance > 0 and remaining < approach_distance:
        return min(speed, max(speed * to_end / approach_distance, min_speed))
    return speed


def should_rotate_to_heading(dx, dy, angle):
    """Nav2 RPP's rotate-to-heading trigger: the carrot (dx, dy) [m, robot frame] is more than
    ``angle`` [rad] off the heading.

    Parameters
    ----------
    dx, dy : float
        The carrot in the robot frame [m].
    angle : float
        ``rotate_to_heading_angle`` [rad].

    >>> should_rotate_to_heading(0.0, 0.3, 0.785), should_rotate_to_heading(0.3, 0.1, 0.785)
    (True, False)
    """
    return abs(math.atan2(dy, dx)) > angle


def rotate_to_heading_rate(dy, w_last, rate, max_rate, max_step):
    """Nav2 RPP's in-place rotation: the yaw rate toward the carrot's side, at most ``rate``
    and ``max_rate`` [rad/s], moved at most ``max_step`` [rad/s] from ``w_last`` (the angular
    acceleration limit times dt).

    Parameters
    ----------
    dy : float
        The carrot's lateral offset [m] (its sign picks the direction).
    w_last : float
        The previous yaw rate [rad/s].
    rate : float
        ``rotate_to_heading_rate`` [rad/s].
    max_rate : float
        The robot's yaw-rate limit [rad/s].
    max_step : float
        ``max_angular_accel``·dt [rad/s].

    >>> rotate_to_heading_rate(0.1, 0.0, 1.8, 2.84, 0.16)
    0.16
    """
    want = math.copysign(min(rate, max_rate), dy)
    return min(max(want, w_last - max_step), w_last + max_step)





@dataclass(frozen=True)
class PurePursuitParams:
    """Pure pursuit's parameters (the seed's ``Pure_Pursuit.py`` and its parametros.yaml).

    Parameters
    ----------
    lookahead : float
        L, lookahead distance [m] (seed ``L``; its best value 0.2).
    law : {"seed", "textbook"}
        Control law (module docstring). Default: the seed's.
    target : {"seed", "sequential", "continuous"}
        Waypoint supply (module docstring). Default: the seed's.
    waypoint_tolerance : float
        Distance [m] at which the held target counts as reached (seed ``wp_tolerancia`` /
        ``tolerancia_wp_replan``, 0.05).
    goal_tolerance : float
        Distance [m] to the last waypoint at which the stop signal (``/parada``) is raised.
    adaptive_end_lookahead : bool
        The seed's section 5.9: once no waypoint at distance >= L remains, the law uses the
        distance to the last waypoint (at least ``goal_tolerance``) instead of L, so the
        robot can finish; False keeps L (with large L the robot may then miss the goal).
    speed_normal, speed_replan : float
        Constant linear speed [m/s] outside / inside replanning (seed ``velocidad_normal``,
        ``velocidad_replan``; the seed gives no numbers: the Burger's maximum
        (``RobotParams.max_speed``) and 0.1 are ppbook's choice).
    curvature_gain : float
        Curvature-adaptive L (:func:`curvature_lookahead`): 0 keeps L fixed; > 0 shortens it
        ahead of bends, L = clip(L / (1 + gain·L·κ), curvature_min_lookahead, L) [-].
    curvature_min_lookahead : float
        The shortest L of the curvature-adaptive L [m].
    release_passed_target : {"replan", "never", "always"}
        When the seed's held target (``target="seed"``) is let go once it is behind the robot:
        only while replanning (default; with the textbook law the seed's rule circles the first
        mode-1 waypoint), never (the seed's rule: the robot turns back for a missed waypoint,
        its section 4.2.13), or always.
    """

    lookahead: float = 0.2
    law: str = "seed"
    target: str = "seed"
    waypoint_tolerance: float = 0.05
    goal_tolerance: float = 0.05
    adaptive_end_lookahead: bool = True
    speed_normal: float = departs(
        RobotParams.max_speed, key="speeds", what="linear speeds outside / inside replanning",
        seed="velocidad_normal and velocidad_replan, with no values given (5.4)",
        ppbook="0.22 m/s (the Burger's maximum) and 0.1 m/s", why="the seed gives no numbers",
        notebooks=("05", "06", "07", "08"))
    speed_replan: float = 0.1
    release_passed_target: str = departs(
        "replan", key="release_passed_target", what="a held target the robot has passed",
        seed="held until reached: 'el robot dará la vuelta' for a missed waypoint (4.2.13)",
        ppbook="let go while replanning once it is behind the robot",
        why="with the textbook law the seed's rule circles the first mode-1 waypoint",
        seed_setting='release_passed_target="never"', notebooks=("04", "06"))
    curvature_gain: float = 0.0
    curvature_min_lookahead: float = 0.1

    def __post_init__(self):
        require_positive(self, "lookahead", "speed_normal", "speed_replan", "curvature_min_lookahead")
        require_non_negative(self, "curvature_gain")
        require(self.release_passed_target in RELEASE_RULES,
                f"release_passed_target must be one of {RELEASE_RULES}, got "
                f"{self.release_passed_target!r}")
        require_non_negative(self, "waypoint_tolerance", "goal_tolerance")
        require(self.law in LAWS, f"law must be one of {LAWS}, got {self.law!r}")
        require(self.target in TARGETS, f"target must be one of {TARGETS}, got {self.target!r}")
        require_bool(self, "adaptive_end_lookahead")


@dataclass(frozen=True)
class RegulatedPurePursuitParams:
    """Nav2 Regulated Pure Pursuit's extras (nav2_regulated_pure_pursuit_controller).

    The carrot is interpolated on the path (``target="continuous"``) and the law is the
    textbook one with the carrot's distance, w = v·2·dy/d². Speed and ``goal_tolerance``
    come from :class:`PurePursuitParams`.

    Parameters
    ----------
    lookahead_time : float
        Velocity-scaled lookahead L = |v|·lookahead_time [s] (Nav2 1.5).
    min_lookahead, max_lookahead : float
        Clamp of the scaled lookahead [m] (Nav2 0.3 / 0.9).
    use_velocity_scaled_lookahead : bool
        False uses ``lookahead`` of :class:`PurePursuitParams` instead.
    regulated_min_radius : float
        Below this path radius [m] the speed is scaled by radius / regulated_min_radius (Nav2 0.9).
    regulated_min_speed : float
        Floor [m/s] of the curvature-regulated speed. Nav2's default 0.25 is above the Burger's
        0.22 m/s, which silently disables the regulation; ppbook uses 0.05.
    approach_distance : float
        Remaining path length [m] below which the speed is scaled down towards the goal, by the
        straight-line distance to the path's end over this distance (Nav2's
        ``approach_velocity_scaling_dist``, 0.6: the trigger integrates the path, the scaling uses
        the Euclidean distance, "to get smooth scaling, regardless of path density").
    min_approach_speed : float
        Floor [m/s] of the approach slow-down (Nav2 0.05).
    rotate_to_heading_angle : float
        Rotate in place when the carrot is more than this far off the heading [rad] (Nav2 0.785).
    rotate_to_heading_rate : float
        Yaw rate of that rotation [rad/s] (Nav2 1.8).
    max_angular_accel : float
        Angular acceleration limit of the rotation [rad/s²] (Nav2 3.2): each tick the yaw rate
        moves at most ``max_angular_accel·dt`` toward ``rotate_to_heading_rate``.
    """

    lookahead_time: float = 1.5
    min_lookahead: float = 0.3
    max_lookahead: float = 0.9
    use_velocity_scaled_lookahead: bool = True
    regulated_min_radius: float = 0.9
    regulated_min_speed: float = 0.05
    approach_distance: float = 0.6
    min_approach_speed: float = 0.05
    rotate_to_heading_angle: float = 0.785
    rotate_to_heading_rate: float = 1.8
    max_angular_accel: float = 3.2

    def __post_init__(self):
        require_positive(self, "lookahead_time", "min_lookahead", "max_lookahead",
                  "regulated_min_radius", "rotate_to_heading_angle", "rotate_to_heading_rate",
                  "max_angular_accel")
        require_non_negative(self, "regulated_min_speed", "approach_distance", "min_approach_speed")
        require_bool(self, "use_velocity_scaled_lookahead")
        require(self.min_lookahead <= self.max_lookahead,
                f"min_lookahead ({self.min_lookahead}) must not exceed max_lookahead "
                f"({self.max_lookahead})")


@dataclass(frozen=True)
class GoToGoalParams:
    """diff_drive's go-to-goal controller (merose/diff_drive ``goal_controller.py``), the seed's "PID".

    Parameters
    ----------
    kp, ka, kb : float
        Gains of v = kp·ρ and w = ka·α + kb·β (code defaults 3.0, 8.0, -1.5).
    pid_max_speed, pid_max_yaw_rate : float
        diff_drive's limits [m/s], [rad/s] (0.2, 1.0); the Burger's limits also apply. When a
        command exceeds a limit, v and w are scaled by the same factor (curvature kept).
    pid_linear_tolerance : float
        Goal reached when ρ < this [m] (0.05) ...
    pid_angular_tolerance : float
        ... and then, after turning in place, the heading error is below this [rad] (3°).
    goal_heading : {"next", "incoming", "bisector"}
        The heading each pose goal asks for (:data:`GOAL_HEADINGS`): along the next segment,
        along the segment that arrives at the goal, or their bisector.
    """

    kp: float = 3.0
    ka: float = 8.0
    kb: float = -1.5
    pid_max_speed: float = 0.2
    pid_max_yaw_rate: float = 1.0
    pid_linear_tolerance: float = 0.05
    pid_angular_tolerance: float = math.radians(3.0)
    goal_heading: str = departs(
        "next", key="pid_goal_heading", what="the heading of each go-to-goal pose",
        seed="diff_drive's go-to-goal PID driven through the waypoints; headings not stated (5.11)",
        ppbook="each waypoint's heading points along the next segment (the last keeps the final one)",
        why="diff_drive needs a pose goal; the seed does not say which heading it sent",
        notebooks=("07",))

    def __post_init__(self):
        require(self.goal_heading in GOAL_HEADINGS,
                f"goal_heading must be one of {GOAL_HEADINGS}, got {self.goal_heading!r}")
        for name in ("kp", "ka", "kb"):
            require(is_finite_number(getattr(self, name)),
                    f"{name} must be a finite number, got {getattr(self, name)!r}")
        require_positive(self, "pid_max_speed", "pid_max_yaw_rate", "pid_linear_tolerance",
                  "pid_angular_tolerance")


@dataclass(frozen=True)
class LateralPIDParams:
    """A PID on the lateral offset dy of the pure-pursuit target: w = kp·dy + ki·∫dy + kd·ḋy.

    With ``lateral_ki = lateral_kd = 0`` and ``lateral_kp = 2/L²`` it is the seed's law
    (Coulter's remark that pure pursuit is a P controller with gain 2/L², section 5.2).

    Parameters
    ----------
    lateral_kp : float or None
        Proportional gain [1/(m·s)]; None means 2/L² with L = ``lookahead``.
    lateral_ki : float
        Integral gain [1/(m·s²)].
    lateral_kd : float
        Derivative gain [1/m].
    """

    lateral_kp: float | None = None
    lateral_ki: float = 0.0
    lateral_kd: float = 0.0

    def __post_init__(self):
        if self.lateral_kp is not None:
            require(is_finite_number(self.lateral_kp),
                    f"lateral_kp must be finite or None, got {self.lateral_kp!r}")
        for name in ("lateral_ki", "lateral_kd"):
            require(is_finite_number(getattr(self, name)),
                    f"{name} must be a finite number, got {getattr(self, name)!r}")


def curvature_lookahead(path, l_max=0.5, l_min=0.1, gain=1.0):
    """A lookahead per local waypoint [m]: shorter where the path bends (seed 5.5 point 1 and
    5.10's closing idea; ``curvature_gain`` of :class:`PurePursuitParams`).

    L_i = clip(l_max / (1 + gain·l_max·κ_i), l_min, l_max), with κ_i the largest curvature
    [1/m] within ``l_max`` of arc length ahead of waypoint i (so L shrinks before a bend,
    not in it). ``gain`` = 0 gives a fixed L = l_max.

    Parameters
    ----------
    path : array_like (N, 2)
        Local waypoints [m].
    l_max, l_min : float
        Longest and shortest L [m], 0 < l_min <= l_max.
    gain : float
        Dimensionless gain, >= 0.

    Returns
    -------
    np.ndarray (N,)

    >>> L = curvature_lookahead([[0, 0], [1, 0], [2, 0], [2, 1], [2, 2]], 0.5, 0.1, 1.0)
    >>> L.round(3).tolist()          # the corner (index 2) gets a shorter L
    [0.5, 0.5, 0.293, 0.5, 0.5]
    """
    import numpy as np

    from .geometry import path_curvature

    require(0 < l_min <= l_max, f"need 0 < l_min <= l_max, got {l_min!r}, {l_max!r}")
    require(gain >= 0, f"gain must be >= 0, got {gain!r}")
    p = np.asarray(path, dtype=float)
    k = path_curvature(p)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
    end = np.searchsorted(s, s + l_max, side="right")
    ahead = np.array([k[i:max(i + 1, j)].max() for i, j in enumerate(end)])
    return np.clip(l_max / (1.0 + gain * l_max * ahead), l_min, l_max)


# --------------------------------------------------------------------------- waypoint supply


def _xy_lists(points):
    """The x and y coordinates [m] of points (k, 2) as two lists of Python floats (what the
    per-tick code indexes)."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return p[:, 0].tolist(), p[:, 1].tolist()


class _Target:
    """Common state of the waypoint-supply strategies: path as lists, active span, current target.

    The local path can grow while the robot drives (the replanner appends waypoints, as the
    seed's ``/waypoints_local`` does, figure 4.17): :meth:`extend` appends points and
    :meth:`follow` makes the span ``first..last`` of local indices the one to track.
    """

    __slots__ = ("px", "py", "first", "last", "index", "tx", "ty", "at_end")

    def __init__(self, path):
        self.px, self.py = _xy_lists(path)
        self.first, self.last = 0, len(self.px) - 1
        self.index = 0
        self.tx, self.ty = self.px[0], self.py[0]
        self.at_end = False

    def extend(self, points):
        """Append local waypoints (k, 2) [m] at the end of the vector."""
        for p in points:
            self.px.append(float(p[0]))
            self.py.append(float(p[1]))

    def follow(self, first, last):
        """Track the local waypoints ``first..last`` (indices into the whole vector) from now on."""
        require(0 <= first <= last < len(self.px),
                f"span {first}..{last} is outside the {len(self.px)} local waypoints")
        self.first, self.last, self.index = int(first), int(last), int(first)
        self.tx, self.ty = self.px[self.first], self.py[self.first]
        self.at_end = False


departure(
    "seed_target_last_waypoint", what="the seed's waypoint supply at the end of the path",
    seed="with no waypoint at >= L left the robot 'se queda atascado' unless L shrinks (5.9)",
    ppbook="SeedTarget holds the last waypoint, so the stall of 5.9 cannot occur",
    why="the seed's own fix (a small L at the end) is what its final code does",
    notebooks=("05", "06"))


class SeedTarget(_Target):
    """The seed's waypoint supply (5.3/5.4): hold the first waypoint at >= L until reached.

    With ``release_passed`` a held target that has fallen behind the robot (negative x in the
    robot frame) is let go and the search goes on: without it the textbook law circles back to
    a missed target (the seed's "movimientos circulares", section 5.10).
    """

    __slots__ = ("tolerance", "holding", "release_passed")

    def __init__(self, path, tolerance):
        super().__init__(path)
        self.tolerance = tolerance
        self.holding = False
        self.release_passed = False

    def follow(self, first, last):
        super().follow(first, last)
        self.holding = False

    def update(self, x, y, lookahead, yaw=None):
        px, py, i = self.px, self.py, self.index
        if self.holding:
            ex, ey = px[i] - x, py[i] - y
            if math.hypot(ex, ey) <= self.tolerance:
                self.holding = False
            elif (self.release_passed and yaw is not None and i < self.last
                  and math.cos(yaw) * ex + math.sin(yaw) * ey < 0.0):
                self.holding = False
                i += 1
        if not self.holding:
            while i < self.last and math.hypot(px[i] - x, py[i] - y) < lookahead:
                i += 1
            self.holding = True
        self.index = i
        self.tx, self.ty = px[i], py[i]
        self.at_end = i == self.last and math.hypot(px[i] - x, py[i] - y) < lookahead


class SequentialTarget(_Target):
    """The seed's "erroneous" supply (5.8): every waypoint in order, one step per tick at most."""

    __slots__ = ()

    def update(self, x, y, lookahead, yaw=None):
        i = self.index
        if i < self.last and math.hypot(self.px[i] - x, self.py[i] - y) < lookahead:
            i += 1
        self.index = i
        self.tx, self.ty = self.px[i], self.py[i]
        self.at_end = (i == self.last
                       and math.hypot(self.px[i] - x, self.py[i] - y) < lookahead)


class ContinuousTarget(_Target):
    """Coulter / Nav2 lookahead point: circle-segment intersection ahead of the projection.

    On the first update, and after every :meth:`follow`, the robot's projection is searched over
    the whole span (as PythonRobotics does once); afterwards it descends locally along the path
    (Nav2 searches a window around the robot), so from a pose beside a later leg it does not lock
    onto an earlier one. The carrot (segment ``cseg``, parameter ``cu``) never moves backwards.
    """

    __slots__ = ("seg", "u", "cseg", "cu", "cum", "remaining", "searched")

    def __init__(self, path):
        super().__init__(path)
        self.seg, self.u = 0, 0.0
        self.cseg, self.cu = 0, 0.0
        self.cum = [0.0]
        self._accumulate(1)
        self.remaining = self.cum[-1]
        self.searched = False

    def _accumulate(self, start):
        """Append to :attr:`cum` the arc length [m] at local waypoints ``start..`` (each step's
        ``math.hypot``, summed in order: the plain loop's floats, at C speed)."""
        px, py = self.px, self.py
        steps = map(math.hypot, map(operator.sub, px[start:], px[start - 1:-1]),
                    map(operator.sub, py[start:], py[start - 1:-1]))
        sums = itertools.accumulate(steps, initial=self.cum[-1])
        next(sums)
        self.cum.extend(sums)

    def extend(self, points):
        n = len(self.px)
        super().extend(points)
        self._accumulate(n)

    def follow(self, first, last):
        super().follow(first, last)
        self.seg = self.cseg = self.first
        self.u = self.cu = 0.0
        self.searched = False

    def _nearest(self, x, y):
        """Global search of the span for the robot's projection (segment, parameter): the
        arithmetic of :meth:`update`'s descent on every segment at once (numpy for the
        parameters, ``math.hypot`` for the distances), the first of equal minima."""
        first, last = self.first, self.last
        if last <= first:
            return first, 0.0
        ax, ay = np.array(self.px[first:last]), np.array(self.py[first:last])
        bx, by = np.array(self.px[first + 1:last + 1]) - ax, np.array(self.py[first + 1:last + 1]) - ay
        ab2 = bx * bx + by * by
        u = np.zeros(len(ab2))
        np.divide((x - ax) * bx + (y - ay) * by, ab2, out=u, where=ab2 != 0.0)
        u = np.minimum(1.0, np.maximum(0.0, u))
        d = list(map(math.hypot, (ax + u * bx - x).tolist(), (ay + u * by - y).tolist()))
        k = min(range(len(d)), key=d.__getitem__)
        return first + k, float(u[k])

    def update(self, x, y, lookahead, yaw=None):
        px, py, last = self.px, self.py, self.last
        if last == self.first:                              # a one-point span: aim at it
            self.index, self.tx, self.ty = last, px[last], py[last]
            self.remaining = 0.0
            self.at_end = math.hypot(self.tx - x, self.ty - y) < lookahead
            return
        # 1. projection: a global search once, then local descent, never past the carrot
        if not self.searched:
            self.seg, self.u = self._nearest(x, y)
            self.cseg, self.cu = self.seg, self.u
            self.searched = True
        j = self.seg
        d = math.inf
        while True:                         # the projection on segment j (the hot path)
            ax, ay = px[j], py[j]
            bx, by = px[j + 1] - ax, py[j + 1] - ay
            ab2 = bx * bx + by * by
            if ab2 == 0.0:
                uj = 0.0
            else:
                uj = ((x - ax) * bx + (y - ay) * by) / ab2
                uj = uj if uj > 0.0 else 0.0
                uj = uj if uj < 1.0 else 1.0
            dj = math.hypot(ax + uj * bx - x, ay + uj * by - y)
            if dj > d:
                break
            k, u, d = j, uj, dj
            if j + 1 >= last:
                break
            j += 1
        self.seg, self.u = k, u
        cum = self.cum
        self.remaining = cum[last] - (cum[k] + u * (cum[k + 1] - cum[k]))
        # 2. carrot: start at the later of the projection and the previous carrot
        if k > self.cseg or (k == self.cseg and u > self.cu):
            self.cseg, self.cu = k, u
        k, u = self.cseg, self.cu
        r2 = lookahead * lookahead
        while True:
            ax, ay = px[k], py[k]
            bx, by = px[k + 1] - ax, py[k + 1] - ay
            sx, sy = ax + u * bx - x, ay + u * by - y       # start point, robot-relative
            if sx * sx + sy * sy >= r2:                     # already outside: hold it
                break
            a = bx * bx + by * by
            if a > 0.0:
                b = sx * bx + sy * by                       # solve |s + t·ab|² = L², t >= 0
                c = sx * sx + sy * sy - r2
                t = (-b + math.sqrt(b * b - a * c)) / a
                if u + t <= 1.0:
                    u += t
                    break
            if k + 1 == last:                               # end of the path inside the circle
                u = 1.0
                break
            k, u = k + 1, 0.0
        self.cseg, self.cu = k, u
        self.index = k + 1 if u > 0.0 else k
        self.tx = px[k] + u * (px[k + 1] - px[k])
        self.ty = py[k] + u * (py[k + 1] - py[k])
        self.at_end = k + 1 == last and u == 1.0 and math.hypot(
            self.tx - x, self.ty - y) < lookahead


def make_target(path, params: PurePursuitParams):
    """The waypoint-supply strategy named by ``params.target`` on ``path`` (N, 2).

    Parameters
    ----------
    path : array_like (N, 2)
        Local waypoints [m] (the seed's ``/waypoints_local``).
    params : PurePursuitParams
        Its ``target`` picks the strategy (module docstring), its ``waypoint_tolerance`` [m]
        is the seed strategy's reach distance.
    """
    if params.target == "seed":
        return SeedTarget(path, params.waypoint_tolerance)
    if params.target == "sequential":
        return SequentialTarget(path)
    return ContinuousTarget(path)


# --------------------------------------------------------------------------- controllers


class _Tracker:
    """Shared goal logic, path edits and logged fields of the target-based controllers.

    Path edits (what the replanner changes, seed sections 4.2.11 and 5.4): :meth:`extend`
    appends local waypoints, :meth:`follow` selects the span to track (the return index is the
    first index of the span that rejoins the original path), and :meth:`configure` sets the
    constant linear speed (``velocidad_normal`` / ``velocidad_replan``), an L override for the
    next ticks (the adaptive L of 5.7; None: ``lookahead``) and whether the seed's held target
    is let go once it is behind the robot. The goal stays the original path's end.
    """

    def __init__(self, path, pp: PurePursuitParams, target=None):
        self.pp = pp
        self.target = target if target is not None else make_target(path, pp)
        self.gx, self.gy = self.target.px[-1], self.target.py[-1]
        self.target_index, self.target_x, self.target_y = 0, self.gx, self.gy
        self.dy = 0.0
        self.lookahead = pp.lookahead
        self.lookahead_override = None
        self.goal_reached = False
        self.speed = pp.speed_normal
        self.schedule = None
        self._schedule()

    def _schedule(self):
        """The curvature-adaptive L per local waypoint (None when ``curvature_gain`` is 0)."""
        pp = self.pp
        if pp.curvature_gain > 0:
            path = list(zip(self.target.px, self.target.py))
            self.schedule = curvature_lookahead(
                path, pp.lookahead, min(pp.curvature_min_lookahead, pp.lookahead),
                pp.curvature_gain).tolist()

    def configure(self, *, speed, lookahead=None, release_passed=False):
        """The cruise ``speed`` [m/s], an L override [m] (None: the normal L) and the seed
        target's release rule for the next ticks (:class:`Controller`)."""
        self.speed = speed
        self.lookahead_override = lookahead
        if isinstance(self.target, SeedTarget):
            self.target.release_passed = bool(release_passed)

    def extend(self, points):
        """Append local waypoints (k, 2) [m] (``/waypoints_local`` grows)."""
        self.target.extend(points)
        self._schedule()

    def follow(self, first, last):
        """Track local waypoints ``first..last`` from the next tick on."""
        self.target.follow(first, last)

    @property
    def base_lookahead(self) -> float:
        """L before the end-of-path adaptation: the override when set, else the curvature-adaptive
        L at the current target, else ``lookahead``."""
        if self.lookahead_override is not None:
            return self.lookahead_override
        if self.schedule is not None:
            return self.schedule[self.target.index]
        return self.pp.lookahead

    def _locate(self, x, y, yaw, lookahead):
        """Update the target and return its robot-frame offsets (dx, dy) and distance."""
        tg = self.target
        tg.update(x, y, lookahead, yaw)
        self.target_index, self.target_x, self.target_y = tg.index, tg.tx, tg.ty
        c, s = math.cos(yaw), math.sin(yaw)
        ex, ey = tg.tx - x, tg.ty - y
        dx, dy = c * ex + s * ey, -s * ex + c * ey      # geometry.world_to_robot, inlined
        self.dy = dy
        return dx, dy

    def _at_goal(self, x, y):
        if math.hypot(self.gx - x, self.gy - y) <= self.pp.goal_tolerance:
            self.goal_reached = True
        return self.goal_reached

    def _law_lookahead(self, x, y, lookahead):
        """L of the law; the seed's 5.9 end adaptation shrinks it near the last waypoint."""
        if self.pp.adaptive_end_lookahead and self.target.at_end:
            d = math.hypot(self.target_x - x, self.target_y - y)
            return min(lookahead, max(d, self.pp.goal_tolerance, 1e-3))
        return lookahead


class PurePursuit(_Tracker):
    """Pure pursuit with the seed's or the textbook law (seed ``controladorPP``, section 5.4)."""

    def step(self, x, y, yaw):
        if self._at_goal(x, y):
            return 0.0, 0.0
        L0 = self.base_lookahead
        _, dy = self._locate(x, y, yaw, L0)
        L = self._law_lookahead(x, y, L0)
        self.lookahead = L
        return self.speed, law_gain(self.speed, L, self.pp.law) * dy


class LateralPID(_Tracker):
    """PID on dy of the same target sequence as pure pursuit (section 5.2's P-controller analogy).

    The logged ``lookahead`` is the L the target search uses (the replanner's override
    included); :meth:`follow` starts a new span, so it resets the integral and the derivative.
    """

    def __init__(self, path, pp, pid: LateralPIDParams, dt):
        super().__init__(path, pp)
        self.kp = (law_gain(1.0, pp.lookahead, "seed") if pid.lateral_kp is None
                   else float(pid.lateral_kp))
        self.ki, self.kd, self.dt = pid.lateral_ki, pid.lateral_kd, dt
        self.integral, self.previous = 0.0, None

    def follow(self, first, last):
        """Track local waypoints ``first..last`` from the next tick on; the integral restarts."""
        super().follow(first, last)
        self.integral, self.previous = 0.0, None

    def step(self, x, y, yaw):
        if self._at_goal(x, y):
            return 0.0, 0.0
        L = self.base_lookahead
        self.lookahead = L
        _, dy = self._locate(x, y, yaw, L)
        self.integral += dy * self.dt
        derivative = 0.0 if self.previous is None else (dy - self.previous) / self.dt
        self.previous = dy
        return self.speed, self.kp * dy + self.ki * self.integral + self.kd * derivative


class RegulatedPurePursuit(_Tracker):
    """Nav2 Regulated Pure Pursuit (velocity-scaled lookahead, curvature and approach regulation)."""

    def __init__(self, path, pp, rpp: RegulatedPurePursuitParams, max_yaw_rate, dt):
        super().__init__(path, pp, ContinuousTarget(path))
        self.rpp = rpp
        self.max_yaw_rate = max_yaw_rate
        self.dw = rpp.max_angular_accel * dt
        self.v_last = self.w_last = 0.0

    def step(self, x, y, yaw):
        if self._at_goal(x, y):
            return 0.0, 0.0
        rpp = self.rpp
        if self.lookahead_override is not None:
            L = self.lookahead_override
        elif rpp.use_velocity_scaled_lookahead:
            L = min(rpp.max_lookahead, max(rpp.min_lookahead, abs(self.v_last) * rpp.lookahead_time))
        else:
            L = self.pp.lookahead
        dx, dy = self._locate(x, y, yaw, L)
        self.lookahead = L
        if should_rotate_to_heading(dx, dy, rpp.rotate_to_heading_angle):
            w = rotate_to_heading_rate(dy, self.w_last, rpp.rotate_to_heading_rate,
                                       self.max_yaw_rate, self.dw)
            self.v_last, self.w_last = 0.0, w
            return 0.0, w
        d = math.sqrt(dx * dx + dy * dy)
        curvature = pursuit_curvature(dy, d) if d > 1e-6 else 0.0
        v = curvature_regulated_speed(self.speed, curvature, rpp.regulated_min_radius)
        v = max(v, rpp.regulated_min_speed)
        tg = self.target
        v = approach_regulated_speed(v, math.hypot(tg.px[tg.last] - x, tg.py[tg.last] - y),
                                     tg.remaining, rpp.approach_distance, rpp.min_approach_speed)
        v = min(v, self.speed)
        self.v_last, self.w_last = v, v * curvature
        return v, v * curvature


def _pose_goals(px, py, first, last, rule="next"):
    """diff_drive pose goals for path points first+1..last: (x, y, heading, index) each. The
    heading (``rule``, :data:`GOAL_HEADINGS`) is along the next distinct segment ("next"; the
    last goal keeps its incoming heading), along the incoming one ("incoming"), or the bisector
    of the two ("bisector")."""
    goals = []
    for k in range(first + 1, last + 1):
        if goals and math.hypot(px[k] - goals[-1][0], py[k] - goals[-1][1]) < 1e-9:
            continue
        i = k - 1
        while i > first and math.hypot(px[k] - px[i], py[k] - py[i]) < 1e-9:
            i -= 1
        incoming = math.atan2(py[k] - py[i], px[k] - px[i])
        j = k + 1
        while j <= last and math.hypot(px[j] - px[k], py[j] - py[k]) < 1e-9:
            j += 1
        following = math.atan2(py[j] - py[k], px[j] - px[k]) if j <= last else incoming
        if rule == "incoming":
            heading = incoming
        elif rule == "bisector":
            heading = math.atan2(math.sin(incoming) + math.sin(following),
                                 math.cos(incoming) + math.cos(following))
        else:
            heading = following
        goals.append((px[k], py[k], heading, k))
    return goals


class GoToGoal:
    """diff_drive's polar go-to-goal controller driven goal by goal (seed section 5.11's "PID").

    Every path point after the first is a pose goal whose heading points along the next
    segment (the last one keeps the final segment's heading). ρ, α = wrap(bearing − θ),
    β = −wrap(θ − θ_goal) − α; v = kp·ρ, w = ka·α + kb·β, forward only; within
    ``pid_linear_tolerance`` it turns in place (w = kb·wrap(θ − θ_goal)) until the heading is
    within ``pid_angular_tolerance``, then takes the next goal. It honours the same path edits
    as pure pursuit (:meth:`extend`, :meth:`follow`; :meth:`configure`'s speed caps its top
    speed; it has no L).
    """

    def __init__(self, path, pid: GoToGoalParams, robot):
        self.px, self.py = _xy_lists(path)
        self.goals = _pose_goals(self.px, self.py, 0, len(self.px) - 1, pid.goal_heading)
        require(self.goals, "the path has no goal distinct from its start; give at least two "
                            "different points")
        self.final = self.goals[-1]
        self.goal = 0
        self.p = pid
        self.robot_max_speed, self.wmax = robot.max_speed, min(pid.pid_max_yaw_rate,
                                                               robot.max_yaw_rate)
        self.speed = pid.pid_max_speed
        gx, gy, _, k = self.goals[0]
        self.target_index, self.target_x, self.target_y = k, gx, gy
        self.dy, self.lookahead, self.goal_reached = 0.0, math.nan, False

    def extend(self, points):
        """Append local waypoints (k, 2) [m]."""
        self.px.extend(float(p[0]) for p in points)
        self.py.extend(float(p[1]) for p in points)

    def configure(self, *, speed, lookahead=None, release_passed=False):
        """``speed`` [m/s] caps the top speed; go-to-goal has no L and no held target, so
        ``lookahead`` and ``release_passed`` do not apply (:class:`Controller`)."""
        self.speed = speed

    def follow(self, first, last):
        """Drive to the pose goals of local waypoints ``first+1..last`` from the next tick on."""
        require(0 <= first <= last < len(self.px),
                f"span {first}..{last} is outside the {len(self.px)} local waypoints")
        goals = _pose_goals(self.px, self.py, first, last, self.p.goal_heading)
        self.goals = goals or [(self.px[last], self.py[last], 0.0, last)]
        self.goal = 0

    def step(self, x, y, yaw):
        if self.goal_reached:
            return 0.0, 0.0
        p = self.p
        while True:
            gx, gy, gyaw, k = self.goals[self.goal]
            rho = math.hypot(gx - x, gy - y)
            theta = _wrap(yaw - gyaw)
            if rho < p.pid_linear_tolerance and abs(theta) < p.pid_angular_tolerance:
                if (gx, gy, k) == (self.final[0], self.final[1], self.final[3]):
                    self.goal_reached = True
                    return 0.0, 0.0
                if self.goal + 1 < len(self.goals):
                    self.goal += 1
                    continue
            break
        self.target_index, self.target_x, self.target_y = k, gx, gy
        self.dy = -math.sin(yaw) * (gx - x) + math.cos(yaw) * (gy - y)
        if rho < p.pid_linear_tolerance:
            v, w = 0.0, p.kb * theta
        else:
            alpha = _wrap(math.atan2(gy - y, gx - x) - yaw)
            beta = _wrap(-theta - alpha)
            v, w = p.kp * rho, p.ka * alpha + p.kb * beta
        vmax = min(self.speed, self.robot_max_speed)
        if abs(v) > vmax:
            ratio = vmax / abs(v)
            v, w = v * ratio, w * ratio
        if abs(w) > self.wmax:
            ratio = self.wmax / abs(w)
            v, w = v * ratio, w * ratio
        return v, w


def _wrap(angle):
    """Scalar twin of :func:`ppbook.geometry.wrap_angle` for the per-tick loop: [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Observation:
    """What a user's controller function sees each tick (``simulate(..., controller=fn)``).

    Attributes
    ----------
    x, y, yaw : float
        The pose the robot believes it has [m, m, rad] (odometry).
    t, dt : float
        The time [s] and the control period [s].
    path : ndarray (M, 2)
        The local waypoints to track now [m]: the original path, or the span the replanner
        appended and asks to follow (``/waypoints_local``).
    scan : ndarray (360,) or None
        The latest lidar ranges [m] (inf beyond the range, nan below it), None without the lidar.
    speed : float
        The cruise speed the loop asks for now [m/s] (``speed_normal``, or ``speed_replan``
        while replanning).
    lookahead : float
        The L the loop asks for now [m] (the replanner's override, else ``lookahead``).
    params : Params
        Every parameter of the run.
    """

    x: float
    y: float
    yaw: float
    t: float
    dt: float
    path: object
    scan: object
    speed: float
    lookahead: float
    params: object


class FunctionController:
    """A user's ``fn(obs) -> (v, w)`` behind the loop's :class:`Controller` protocol.

    The replanner's edits change :attr:`Observation.path` (appended spans, the span to follow);
    the goal is the original path's end, reached within ``goal_tolerance``, as for the built-in
    controllers; the log's target columns hold the nearest waypoint of the span.

    Parameters
    ----------
    fn : callable
        ``fn(obs) -> (v, w)`` [m/s, rad/s]; the Burger's limits are applied after it.
    path : array_like (N, 2)
        Local waypoints [m].
    params : Params
        The run's parameters.
    dt : float
        Control period [s].
    """

    def __init__(self, fn, path, params, dt):
        self.fn, self.params, self.dt = fn, params, float(dt)
        self.points = np.asarray(path, dtype=float)
        self.first, self.last = 0, len(self.points) - 1
        self.gx, self.gy = self.points[-1]
        self.ticks, self.scan = 0, None
        self.speed = params.pure_pursuit.speed_normal
        self.override = None
        self.target_index, self.target_x, self.target_y = 0, math.nan, math.nan
        self.dy, self.lookahead, self.goal_reached = math.nan, math.nan, False

    def configure(self, *, speed, lookahead=None, release_passed=False):
        self.speed, self.override = speed, lookahead

    def extend(self, points):
        self.points = np.vstack([self.points, np.asarray(points, dtype=float)])

    def follow(self, first, last):
        require(0 <= first <= last < len(self.points),
                f"span {first}..{last} is outside the {len(self.points)} local waypoints")
        self.first, self.last = first, last

    def observe(self, ranges):
        """The loop hands over each new scan before :meth:`step`."""
        self.scan = ranges

    def step(self, x, y, yaw):
        t = self.ticks * self.dt
        self.ticks += 1
        if math.hypot(self.gx - x, self.gy - y) <= self.params.pure_pursuit.goal_tolerance:
            self.goal_reached = True
            return 0.0, 0.0
        span = self.points[self.first:self.last + 1]
        k = int(np.argmin(np.hypot(span[:, 0] - x, span[:, 1] - y)))
        self.target_index = self.first + k
        self.target_x, self.target_y = span[k]
        lookahead = self.override if self.override is not None else self.params.pure_pursuit.lookahead
        obs = Observation(x, y, yaw, t, self.dt, span, self.scan, self.speed, lookahead, self.params)
        name = getattr(self.fn, "__name__", "controller")
        try:
            command = self.fn(obs)
        except PPBookError:
            raise
        except Exception as exc:
            raise ParameterError(f"your controller {name} raised {type(exc).__name__}: {exc} "
                                 f"at t = {t:.2f} s (pose {x:.3f}, {y:.3f}, {yaw:.3f})") from exc
        try:
            v, w = (float(c) for c in command)
        except (TypeError, ValueError):
            raise ParameterError(f"your controller {name} must return two numbers (v [m/s], "
                                 f"w [rad/s]); it returned {command!r}") from None
        require(math.isfinite(v) and math.isfinite(w),
                f"your controller {name} returned ({v}, {w}) at t = {t:.2f} s; v and w must be "
                f"finite numbers")
        return v, w


def make_controller(name, path, params, dt):
    """Build the controller ``name`` (one of :data:`CONTROLLERS`) for ``path`` and ``params``.

    Parameters
    ----------
    name : {"pure_pursuit", "regulated_pure_pursuit", "pid", "lateral_pid"}
        The controller; "pid" is the seed's go-to-goal "PID" (:class:`GoToGoal`).
    path : array_like (N, 2)
        Local waypoints [m] to track.
    params : ppbook.config.Params
        All parameters; each controller reads its own groups.
    dt : float
        Control period [s] (the lateral PID's integral and derivative, RPP's angular
        acceleration limit).
    """
    if name == "pure_pursuit":
        return PurePursuit(path, params.pure_pursuit)
    if name == "lateral_pid":
        return LateralPID(path, params.pure_pursuit, params.lateral_pid, dt)
    if name == "regulated_pure_pursuit":
        return RegulatedPurePursuit(path, params.pure_pursuit, params.regulated,
                                    params.robot.max_yaw_rate, dt)
    if name == "pid":
        return GoToGoal(path, params.go_to_goal, params.robot)
    import difflib

    close = difflib.get_close_matches(str(name), CONTROLLERS, n=2)
    hint = f" Did you mean {' or '.join(map(repr, close))}?" if close else ""
    raise ParameterError(f"unknown controller {name!r}; choose one of {CONTROLLERS}.{hint}")
