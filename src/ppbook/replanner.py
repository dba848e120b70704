"""The seed's lidar replanner (SenseAndAvoid, modes 1-3; section 4.2) as a small state machine.

:meth:`Replanner.step` is called once per control tick with the time, the pose the robot
believes it has and the latest scan; it returns an :class:`Update` saying what changed (local
waypoints to append, the span of the local-waypoint vector to track, the lookahead, the stop
signal) and never drives: the loop applies the update to the controller.

Modes (the log's ``mode`` column):

0 detection (SenseAndAvoid)
    Scan points in the front 180° that fall on the not-yet-travelled path obstruct it. The
    seed's rule (``detection="seed"``) counts a point within ``detect_tolerance`` of a local
    waypoint; ppbook's default (``"footprint"``) counts a point the robot's body would touch,
    within half its width plus ``detect_margin`` of a waypoint. The first sighting is recorded;
    mode 1 starts when the obstruction is ``detect_distance`` away, and the robot stops
    (``/parada``) when the first sighting is already closer than that.
1 divert (4.2.9)
    In the front window (±``front_window_deg``, reordered across 0°), the middle of the widest
    opening gives a direction; a new global waypoint at ``detect_distance`` in that direction is
    interpolated and appended to the local waypoints.
2 go round (4.2.10)
    On reaching it, a lateral scan toward the obstacle's side (taken from the obstacle's
    bearing) gives the middle of the widest opening; a segment of ``mode2_segment_length`` that
    way is appended, again and again,
3 return (4.2.10)
    until the probe towards that opening meets the original path past the obstruction: the
    segment to that point is appended and its index published (``return_index``); on reaching
    it the controller rejoins the original path there and detection resumes.

Recovery (ppbook's, ``recovery``; not under ``variant="seed"``): where the modes would stop
(``no_opening``, ``no_return_point``, or the stop for an obstacle first seen too close) and the
mission has a map, the scan's hits are marked into it and Lazy Theta* re-plans from the pose to
the goal, cells within ``clearance`` of a hit blocked; the new path replaces the one watched
and the modes go on along it (event ``replanned``). An obstruction met on that path within
``detect_distance`` is a part of an obstacle the re-plan had not seen: it is marked and the
path re-planned again before the modes divert (at most :data:`MAX_REFRESHES` times). Without a
map the modes stop as the seed's. A new path that starts behind the robot begins with a turn in
place (``turn_in_place_deg``).

An opening is a run of beams that see farther than the distance to travel plus ``clearance``,
narrowed on both sides by the angle ``clearance`` subtends at each blocking reading (the
"safety bubble" of Follow-the-Gap, which the seed lacks): a gap narrower than the robot is no
gap. Equal widest openings: the first counter-clockwise from the window's start wins (in mode 1
that is the right-hand side).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .departures import departs, departure
from .errors import ParameterError, require, require_positive

DETECTION_RULES = ("footprint", "seed")
#: ``ReplannerParams.variant``: ppbook's fixed rules, or the seed's literal ones (for the lessons)
VARIANTS = ("ppbook", "seed")
STRATEGIES = ("modes", "costmap", "follow_the_gap")
departure(
    "follow_the_gap", what="a third strategy, Follow-the-Gap on the path",
    seed="none: the seed's modes 1-3 (its mode 1 resembles one gap-following step)",
    ppbook="F1TENTH's gap follower (nearest-point bubble, gaps, best point, speed by depth) "
           "while the path is obstructed; best point: the free beam nearest the path's "
           "direction, not the widest gap's; rejoin "
           "by a clear straight leg",
    why="the course standard the seed's mode 1 resembles, compared on equal terms (notebook 08)",
    seed_setting='strategy="modes"', notebooks=("08",))

#: stop reasons the replanner can raise (Run.metrics["stop_reason"])
REPLANNER_STOPS = ("stopped_obstacle", "goal_blocked", "no_opening", "no_return_point", "no_path")
MODE_NAMES = {0: "detection", 1: "divert", 2: "go round", 3: "return"}
#: re-plans a mission may make where the modes find no way on (``ReplannerParams.recovery``)
MAX_RECOVERIES = 3
#: re-plans a mission may make for obstructions met on a recovery path
MAX_REFRESHES = 6
#: stop reasons the recovery re-plans for (the stop for an obstacle first seen too close too)
RECOVERABLE = ("no_opening", "no_return_point", "stopped_obstacle")
#: ``Replanner.sighted`` after a rejoin: an obstacle in view then was seen before, not suddenly
KNOWN = "known"
#: a turn in place (``ReplannerParams.turn_in_place_deg``) ends within this bearing [deg] of its
#: aim, or when the yaw moves less than :data:`TURN_STALL` [rad] in a tick (a law that gives
#: no yaw rate at standstill, e.g. the textbook one), or after :data:`TURN_MAX_TICKS` ticks
TURN_ALIGNED_DEG = 15.0
TURN_STALL = 1e-3
TURN_MAX_TICKS = 100
#: ticks at the start of a turn in place before a stalled yaw ends it (a command delay, a lag)
TURN_SETTLE_TICKS = 5


class ReplannerWarning(UserWarning):
    """A replanner setting that lets obstacles go unseen (the detection tolerance)."""


@dataclass(frozen=True)
class ReplannerParams:
    """The obstacle replanner's parameters (seed sections 4.2.7-4.2.13 and 5.7).

    Parameters
    ----------
    variant : {"ppbook", "seed"}
        ppbook's rules where the seed's fail avoidably, or the seed's literal rules (for the
        lessons): ``"seed"`` acts as ``sighting_grace=0, goal_return=False,
        rejoin_lookout=False, sudden_divert=False, clear_corner=False, recovery=False,
        turn_in_place_deg=180, mode2_widen_deg=0, detection="seed"`` whatever those fields say
        (:meth:`rules`). The other departures (the opening bubble, the mode-2 cap, the collision
        monitor) keep their own settings. :mod:`ppbook.departures` lists each difference.
    strategy : {"modes", "costmap", "follow_the_gap"}
        The seed's modes 1-3, re-planning with Lazy Theta* on a costmap marked with the
        lidar's hits (:mod:`ppbook.reroute`), or Follow-the-Gap on the path
        (:mod:`ppbook.follow_gap`).
    front_window_deg : float
        Half-width of the front scan window in mode 1 [deg] (seed ``ang_ini`` 45 /
        ``ang_fin`` 315, i.e. ±45°).
    mode2_segment_length : float
        Length of each mode-2 segment [m] (seed ``longitud_tramos_modo_2``; the seed gives no
        number, 1.0 is ppbook's choice).
    detect_distance : float
        Detection distance d [m] satisfying d·tanα − b > 0.5 (seed section 4.2.8: 1.3); also
        the length of the mode-1 segment.
    detection : {"footprint", "seed"}
        Which scan points obstruct the path (module docstring).
    detect_tolerance : float
        The seed rule's coincidence tolerance [m] between a scan point and a waypoint; below
        half the waypoint spacing an obstacle can slip between waypoints (a warning says so).
    sighting_grace : float
        Distance [m] the robot may drive without seeing a sighted obstruction before the sighting
        is forgotten (0: the seed's reset at every miss).
    goal_return : bool
        Where at most ``detect_distance + mode2_segment_length`` of path is left past the
        obstacle and the probe meets none, accept a clear waypoint of the path's last
        ``detect_distance`` (the goal included) as a return point.
    rejoin_lookout : bool
        Do not rejoin where an obstruction lies closer than ``detect_distance`` ahead of the
        return point: go on round it in mode 2.
    sudden_divert : bool
        An obstruction first seen inside ``detect_distance`` starts mode 1 at once where the
        seed's condition holds at that range; otherwise (and always with False) the robot stops.
    clear_corner : bool
        Lengthen the mode-1 segment so that its end passes the obstacle's corner by ``clearance``.
    recovery : bool
        Where the modes would stop with ``no_opening`` or ``no_return_point`` and the mission has
        a map, re-plan from the pose to the goal on it with the scan's hits marked (cells within
        ``clearance`` blocked) and follow that path, the modes watching it (at most
        :data:`MAX_RECOVERIES` times); an obstruction within ``detect_distance`` on that path
        re-plans again with it marked (at most :data:`MAX_REFRESHES` times) before mode 1.
    turn_in_place_deg : float
        Where a new path (a recovery re-plan, a return segment, a costmap re-plan: any appended
        path) starts more than this bearing [deg] off the robot's heading, the robot first turns
        in place towards it (speed 0, the law's yaw rate) until within
        :data:`TURN_ALIGNED_DEG`, when nothing lies within its circumscribed radius +
        ``monitor_margin`` (event ``turn``); 180: never (the seed drives forward into the turn).
    mode2_widen_deg : float
        Where, after a first mode-2 segment, the lateral window (``lateral_window_deg``, from
        straight ahead towards the obstacle's side) holds no opening, the window is widened by
        this angle [deg] to the other side before the robot stops (``no_opening``): the next
        segment may then steer a little away from the obstacle, past a corner the bubble
        closed; 0: never (the seed). Mode 1's outcome, which notebook 03's window condition
        predicts, is unchanged.
    detect_margin : float
        The footprint rule's margin [m] beyond the robot's half-width.
    ignore_map_walls : bool
        Detection skips scan points on the map's own walls (the planner knew them; a perfect
        look-up of each hit in the map, :attr:`ppbook.lidar.Lidar.labels`) except those within
        half the robot's width + ``monitor_margin`` of the path, which the collision monitor
        would stop for (a seed spline cutting a corner 0.095 m from a wall tip leaves the
        footprint 6 mm, inside the monitor's 0.03 m margin): those count, and are gone round.
        The seed compared every point: the result differs only for walls between that reach and
        the detection band, which the planned path clears and which are not gone round.
        Openings, return points and the collision monitor always use every point.
    lateral_window_deg : float
        Width [deg] of the mode-2 lateral scan, from straight ahead toward the obstacle's side.
    clearance : float
        Half the seed's 0.5 m bounding box [m]: openings are narrowed by it and a return point
        must be this far from every scan point.
    max_mode2_segments : int
        Mode-2 segments after which the mission ends with ``"no_return_point"``.
    adaptive_lookahead : bool
        The seed's 5.7: L of ``lookahead_mode1/2/3`` in modes 1/2/3; False keeps ``lookahead``.
    lookahead_mode1, lookahead_mode2, lookahead_mode3 : float
        L [m] in each mode (larger while diverting and returning, smaller while going round).
    collision_monitor : bool
        A last safety layer (as Nav2's Collision Monitor): stop before contact whatever the mode.
    monitor_time : float
        The monitor's zone reaches the footprint plus ``v·monitor_time`` [s] ahead.
    monitor_margin : float
        Margin [m] of the monitor's zone around the footprint.
    monitor_min_points : int
        Scan points inside the zone that trigger the stop (Nav2: 4).
    """

    variant: str = departs(
        "ppbook", key="replanner_variant", what="the replanner's rules, all at once",
        seed="the seed's literal rules (4.2): its detection rule, a sighting that resets at every "
             "miss, a return point only where the probe meets the path, a rejoin wherever that is, "
             "the mode-1 waypoint at detect_distance",
        ppbook="the rules sighting_grace, goal_return, rejoin_lookout, sudden_divert, clear_corner, "
               "recovery, turn_in_place_deg and detection='footprint' (each its own departure)",
        why="the seed's rules stop for obstacles seen at 2.7 m, circle near the goal, rejoin in "
            "front of the next obstacle and stop in front of wide boxes",
        seed_setting='variant="seed"', notebooks=("03", "04", "08"))
    strategy: str = "modes"
    front_window_deg: float = 45.0
    mode2_segment_length: float = departs(
        1.0, key="mode2_segment_length", what="mode-2 segment length",
        seed="a parameter, longitud_tramos_modo_2, with no value given (4.2.10, 4.2.13)",
        ppbook="1.0 m", why="the seed gives no number", notebooks=("04", "08"))
    detect_distance: float = 1.3
    detection: str = departs(
        "footprint", key="detection_rule", what="which scan points obstruct the path",
        seed="a scan point coinciding with a local waypoint within a tolerance (4.2.3)",
        ppbook="a scan point the robot's body would touch (half-width + margin of a waypoint)",
        why="the seed's rule misses a box that grazes the path", seed_setting='detection="seed"',
        notebooks=("04",))
    detect_tolerance: float = 0.05
    sighting_grace: float = departs(
        1.0, key="sighting_grace", what="how long a sighting is kept",
        seed="each scan that misses the obstruction resets the first sighting (SenseAndAvoid)",
        ppbook="a sighting is kept until the robot has driven 1.0 m without seeing it",
        why="edge points of a round obstacle flicker in and out of the detection band; each miss "
            "made a later sighting the 'first', inside detect_distance, and the robot stopped for "
            "an obstacle it had seen 2.7 m away",
        seed_setting='sighting_grace=0 (or variant="seed")', notebooks=("04", "08"))
    goal_return: bool = departs(
        True, key="goal_return", what="a return point near the goal",
        seed="the return point is where the mode-2 probe meets the path past the obstacle (4.2.10)",
        ppbook="where at most detect_distance + mode2_segment_length of path is left past the "
               "obstacle and the probe meets none, any clear waypoint of the path's last "
               "detect_distance (the goal included)",
        why="with little path left past the obstacle the probe misses it and mode 2 circles "
            "until no_return_point",
        seed_setting='goal_return=False (or variant="seed")', notebooks=("04", "08"))
    rejoin_lookout: bool = departs(
        True, key="rejoin_lookout", what="rejoining in front of the next obstacle",
        seed="the robot rejoins the path at the return point whatever lies ahead (4.2.10)",
        ppbook="where an obstruction is closer than detect_distance ahead of the return point, "
               "mode 2 goes on round it instead of rejoining",
        why="after such a rejoin mode 1 started 0.6 m from the next obstacle, inside the distance "
            "the seed's condition needs",
        seed_setting='rejoin_lookout=False (or variant="seed")', notebooks=("04", "08"))
    sudden_divert: bool = departs(
        True, key="sudden_divert", what="an obstacle first seen inside detect_distance",
        seed="the robot stops (/parada, 4.2.7)",
        ppbook="it diverts at once (mode 1) where the seed's condition holds at that range "
               "(range·tan α − b > 2·clearance, b from the beams that hit it), else stops",
        why="an obstacle appearing 0.7 m ahead, with room beside it, ended the mission",
        seed_setting='sudden_divert=False (or variant="seed")', notebooks=("04", "08"))
    clear_corner: bool = departs(
        True, key="mode1_clear_corner", what="where the mode-1 waypoint lies",
        seed="detect_distance along the middle of the widest front opening (4.2.9)",
        ppbook="as far along that direction as it takes to pass the obstacle's corner by "
               "clearance, when the corner lies near that line",
        why="for wide boxes the waypoint landed in front of the face and mode 2 found no opening",
        seed_setting='clear_corner=False (or variant="seed")', notebooks=("03", "04"))
    recovery: bool = departs(
        True, key="replanner_recovery", what="when the modes find no way on",
        seed="the mission ends (no opening, no return point: 4.2.9-4.2.10)",
        ppbook="with a map, re-plan once per stop (up to 3 times) with Lazy Theta* from the pose "
               "to the goal on the map with the scan's hits marked, cells within clearance of "
               "them blocked (the seed's 0.5 m box), and follow that path with the modes on "
               "(Follow-the-Gap's no_opening / no_return_point too); an obstruction met on that "
               "path re-plans again with it marked (up to 6 times) before mode 1 diverts",
        why="in doorways and between two obstacles the fixed-length mode-1/2 segments end where "
            "no opening is left although a route for the 0.5 m box exists (the robustness "
            "benchmark: 17 of 60 pairs of boxes in a row); on the recovery path the modes "
            "diverted from a box in a door the re-plan passed, away from the door, and re-planned "
            "back, until the recoveries ran out",
        seed_setting='recovery=False (or variant="seed")', notebooks=("08",))
    turn_in_place_deg: float = departs(
        90.0, key="turn_in_place", what="a new path that starts behind the robot",
        seed="the robot drives on at constant speed, turning as the law says (5.4: pure pursuit "
             "has no turn in place)",
        ppbook="where an appended path starts more than 90° off the heading, the robot turns in "
               "place towards it first (speed 0) when nothing lies within its circumscribed "
               "radius + monitor_margin",
        why="after a recovery re-plan pointing back, the robot circled at full speed and the "
            "collision monitor stopped it 0.2 m from a wall (13 of 360 placements of the "
            "robustness benchmark)",
        seed_setting='turn_in_place_deg=180 (or variant="seed")', notebooks=("08",))
    mode2_widen_deg: float = departs(
        45.0, key="mode2_widen", what="mode 2 when its lateral window holds no opening",
        seed="the lateral scan looks from straight ahead towards the obstacle's side; no "
             "opening there ends the avoidance (4.2.10)",
        ppbook="after a first mode-2 segment, the window is widened by 45° to the other side "
               "before the robot stops",
        why="heading into a box's far corner, the safety bubble closed the only opening, which "
            "lay just right of straight ahead (a wide window, b = 1 m, d = 3.3 m: no_opening "
            "beside the box)",
        seed_setting='mode2_widen_deg=0 (or variant="seed")', notebooks=("03", "04"))
    detect_margin: float = 0.1
    ignore_map_walls: bool = True
    lateral_window_deg: float = 90.0
    clearance: float = departs(
        0.25, key="gap_bubble", what="openings narrowed by a safety bubble",
        seed="the middle of the widest run of maximum readings (encuentra_max, 4.2.9)",
        ppbook="each blocking reading narrows the opening by the angle 0.25 m subtends "
               "(Follow-the-Gap's bubble)",
        why="a gap narrower than the robot is no gap", seed_setting="clearance=0",
        notebooks=("03", "04"))
    max_mode2_segments: int = departs(
        6, key="mode2_cap", what="the number of mode-2 segments",
        seed="mode 2 repeats until a return point is found (4.2.10)",
        ppbook="at most 6, then the mission ends with no_return_point",
        why="the seed's loop can go round for ever when the path is lost",
        seed_setting="max_mode2_segments=1000", notebooks=("04", "08"))
    adaptive_lookahead: bool = True
    lookahead_mode1: float = departs(
        0.5, key="mode_lookaheads", what="L in modes 1, 2, 3",
        seed="a larger L in modes 1 and 3, a smaller one in mode 2, no values given (5.7)",
        ppbook="0.5 / 0.25 / 0.5 m", why="the seed gives no numbers", notebooks=("04",))
    lookahead_mode2: float = 0.25
    lookahead_mode3: float = 0.5
    collision_monitor: bool = departs(
        True, key="collision_monitor", what="a last safety layer",
        seed="none: the replanner alone keeps the robot off obstacles",
        ppbook="Nav2-style collision monitor: stop before contact whatever the mode",
        why="no collision even where a mode's waypoint is badly placed",
        seed_setting="collision_monitor=False", notebooks=("04", "08"))
    monitor_time: float = 0.5
    monitor_margin: float = 0.03
    monitor_min_points: int = 3

    def rules(self) -> ReplannerParams:
        """The parameters the replanner applies: these, or with ``variant="seed"`` the seed's
        literal rules in place of ppbook's (class docstring)."""
        if self.variant != "seed":
            return self
        from dataclasses import replace

        return replace(self, sighting_grace=0.0, goal_return=False, rejoin_lookout=False,
                       sudden_divert=False, clear_corner=False, recovery=False, detection="seed",
                       turn_in_place_deg=180.0, mode2_widen_deg=0.0)

    def __post_init__(self):
        require_positive(self, "front_window_deg", "mode2_segment_length", "detect_distance",
                         "detect_tolerance", "lateral_window_deg", "lookahead_mode1",
                         "lookahead_mode2", "lookahead_mode3", "monitor_time")
        for name in ("detect_margin", "clearance", "monitor_margin", "sighting_grace"):
            value = getattr(self, name)
            require(isinstance(value, (int, float)) and not isinstance(value, bool)
                    and math.isfinite(value) and value >= 0,
                    f"{name} must be a finite number >= 0 [m], got {value!r}")
        require(self.front_window_deg <= 180,
                f"front_window_deg must be at most 180, got {self.front_window_deg!r}")
        require(isinstance(self.turn_in_place_deg, (int, float))
                and not isinstance(self.turn_in_place_deg, bool)
                and 0 <= self.turn_in_place_deg <= 180,
                f"turn_in_place_deg must be a bearing 0..180 [deg] (180: never turn in place), "
                f"got {self.turn_in_place_deg!r}")
        require(isinstance(self.mode2_widen_deg, (int, float))
                and not isinstance(self.mode2_widen_deg, bool)
                and 0 <= self.mode2_widen_deg <= 180,
                f"mode2_widen_deg must be an angle 0..180 [deg] (0: never widen), "
                f"got {self.mode2_widen_deg!r}")
        require(self.lateral_window_deg <= 180,
                f"lateral_window_deg must be at most 180, got {self.lateral_window_deg!r}")
        require(self.strategy in STRATEGIES,
                f"strategy must be one of {STRATEGIES}, got {self.strategy!r}")
        require(self.variant in VARIANTS,
                f"variant must be one of {VARIANTS}, got {self.variant!r}")
        require(self.detection in DETECTION_RULES,
                f"detection must be one of {DETECTION_RULES}, got {self.detection!r}")
        for name in ("max_mode2_segments", "monitor_min_points"):
            value = getattr(self, name)
            require(isinstance(value, int) and not isinstance(value, bool) and value >= 1,
                    f"{name} must be a whole number >= 1, got {value!r}")


@dataclass
class Update:
    """What one replanner tick changed (the seed's topics the controller listens to).

    Attributes
    ----------
    append : np.ndarray (k, 2) or None
        Local waypoints to append (``/waypoints_local`` grows).
    follow : (first, last) or None
        The span of local indices the controller must track from now on.
    lookahead : float or None
        L override (None: the normal L).
    mode : int
    replan : bool
        ``/replan``.
    return_index : int
        ``/waypoint_return_index`` (-1 until a return point is known).
    stop : str or None
        A stop reason (``/parada``), one of :data:`REPLANNER_STOPS`.
    speed_scale : float or None
        A factor on the cruise speed (Follow-the-Gap's speed by gap depth; 0 while turning in
        place); None: 1.
    """

    append: np.ndarray | None = None
    follow: tuple | None = None
    lookahead: float | None = None
    mode: int = 0
    replan: bool = False
    return_index: int = -1
    stop: str | None = None
    speed_scale: float | None = None


def widest_opening(open_beams) -> int | None:
    """Index (into the window) of the middle of the longest run of True, or None: the seed's
    ``encuentra_max`` (which looks for the longest run of maximal readings). Ties: the first run.

    Parameters
    ----------
    open_beams : array_like of bool (n,)
        Which beams of the window are open (:func:`open_beams`), in window order.

    >>> widest_opening([False, True, True, True, False, True])
    2
    """
    o = np.asarray(open_beams, dtype=bool)
    if not o.any():
        return None
    edges = np.flatnonzero(np.diff(np.concatenate([[0], o.view(np.int8), [0]])))
    starts, ends = edges[::2], edges[1::2]
    k = int(np.argmax(ends - starts))
    return int((starts[k] + ends[k] - 1) // 2)


def open_beams(ranges, angles, reach: float, clearance: float) -> np.ndarray:
    """Beams (n,) that see past ``reach`` [m], each blocking reading closing the beams within the
    angle ``clearance`` [m] subtends at its range (Follow-the-Gap's bubble). NaN readings (no
    valid return) block.

    Parameters
    ----------
    ranges : array_like (n,)
        Readings [m] of the window's beams (``inf``: no hit, ``nan``: closer than ``range_min``).
    angles : array_like (n,)
        Their bearings [rad] in the robot frame.
    reach : float
        Distance [m] a beam must see past to be open.
    clearance : float
        Half-width [m] kept free around each blocking reading; a reading closer than
        ``clearance`` (or NaN, taken as range 0) closes every beam. 0 disables the bubble.
    """
    r = np.asarray(ranges, dtype=float)
    a = np.asarray(angles, dtype=float)
    blocked = ~(r >= reach)                                  # NaN blocks too
    free = ~blocked
    if clearance <= 0 or not blocked.any():
        return free
    rb = np.where(np.isfinite(r[blocked]), r[blocked], 0.0)
    half = np.where(rb > clearance, np.arcsin(np.minimum(1.0, clearance / np.maximum(rb, 1e-9))),
                    math.pi)
    diff = np.abs((a[:, None] - a[blocked][None, :] + math.pi) % (2 * math.pi) - math.pi)
    return free & ~np.any(diff < half[None, :], axis=1)


class PathWatch:
    """What both replanning strategies share: the path ahead, the robot's progress along it, and
    which scan points obstruct it (SenseAndAvoid's detection, module docstring).

    Parameters
    ----------
    path : array (N, 2)
        The original local waypoints [m].
    params : ReplannerParams
    tolerance : float
        Distance [m] at which a new global waypoint counts as reached (seed
        ``tolerancia_wp_replan``).
    interpolation : InterpolationParams
        How new global waypoints are densified (the seed's ``interpolar()``).
    robot : RobotParams
    lidar : LidarParams
    lookahead : float
        The normal L [m].
    opening_finder : callable, optional
        ``finder(open_beams) -> index or None`` in place of :func:`widest_opening` (the
        ``strategy="modes"`` replanner's; the other strategies refuse one).
    """

    #: whether the strategy picks openings with :func:`widest_opening` (``opening_finder``)
    uses_openings = False

    def __init__(self, path, params: ReplannerParams, *, tolerance, interpolation, robot, lidar,
                 lookahead, opening_finder=None):
        from dataclasses import asdict

        from .lidar import beam_angles

        params = params.rules()
        require(opening_finder is None or callable(opening_finder),
                f"opening_finder must be a function open_beams -> index or None, got "
                f"{type(opening_finder).__name__}")
        require(opening_finder is None or type(self).uses_openings,
                f"opening_finder is used by strategy='modes' only; strategy={params.strategy!r} "
                f"does not look for the widest opening")
        self.opening_finder = opening_finder
        self.p = params
        self.tolerance = float(tolerance)
        self.interp = asdict(interpolation)
        self.lookahead = float(lookahead)
        self.range_max = float(lidar.range_max)
        self.angles = beam_angles(lidar.lidar_beams)
        self.cos, self.sin = np.cos(self.angles), np.sin(self.angles)
        self.front = np.abs(self.angles) <= math.pi / 2 + 1e-9
        self._every = np.ones(len(self.angles), dtype=bool)
        self._no_labels = np.zeros(len(self.angles), dtype=np.uint8)
        self._beams = np.ascontiguousarray(np.c_[self.cos, self.sin, self.front.astype(float)])
        self._rows = np.empty((len(self.angles), 5))      # _sense's output rows, reused
        self._sensed_rows = 0                              # how many the last _sense wrote
        self.half_width = 0.5 * robot.footprint_width
        self.goal = np.asarray(path, dtype=float)[-1].copy()
        self._gx, self._gy = float(self.goal[0]), float(self.goal[1])
        _kernels()                         # imported (and the compile note shown) now
        self._watch(path)
        spacing = self.spacing
        if params.detection == "seed":
            self.radius = params.detect_tolerance
            if params.detect_tolerance < 0.5 * spacing:
                warnings.warn(
                    f"detect_tolerance {params.detect_tolerance} m is below half the waypoint "
                    f"spacing ({0.5 * spacing:.3f} m): an obstacle can slip between waypoints "
                    f"unseen; raise it or use detection='footprint'", ReplannerWarning,
                    stacklevel=4)
        else:
            self.radius = self.half_width + params.detect_margin
        self.wall_reach = min(self.radius, self.half_width + params.monitor_margin)
        self.turn_radius = (math.hypot(0.5 * robot.footprint_length, 0.5 * robot.footprint_width)
                            + params.monitor_margin)
        self.turn = None                   # the turn in place under way: aim, last yaw, ticks
        self.n_local = len(self.path)
        self.mode, self.return_index = 0, -1
        self.events: list[dict] = []

    def step(self, t: float, pose, ranges, labels=None) -> Update:
        """One tick: ``pose`` (x, y, yaw) the robot believes it has, ``ranges`` the scan and, if
        known, ``labels`` (what each beam hit: :attr:`ppbook.lidar.Lidar.labels`). The strategy
        decides (:meth:`_decide`) except while the robot turns in place towards a new path
        (``ReplannerParams.turn_in_place_deg``)."""
        if self.turn is not None:
            upd = self._turning(pose, ranges)
            if upd is not None:
                return upd
        upd = self._decide(t, pose, ranges, labels)
        if upd.append is not None and upd.stop is None:
            self._start_turn(t, pose, ranges, upd)
        return upd

    def _decide(self, t, pose, ranges, labels) -> Update:
        """The strategy's decision for one tick; the path watch alone changes nothing."""
        return self._update()

    # ------------------------------------------------------------------ turning in place
    def _start_turn(self, t, pose, ranges, upd, pts=None):
        """Turn in place first where the path ``upd`` appends (or ``pts``, the path a rejoin
        follows) starts more than ``turn_in_place_deg`` off the heading (its point one L away)
        and nothing lies within the circumscribed radius + ``monitor_margin``: ``upd`` gets
        speed 0."""
        if self.p.turn_in_place_deg >= 180:
            return
        pts = upd.append if pts is None else pts
        x, y, yaw = pose
        far = np.flatnonzero(np.hypot(pts[:, 0] - x, pts[:, 1] - y)
                             >= (upd.lookahead or self.lookahead))
        aim = pts[far[0]] if len(far) else pts[-1]
        off = _bearing(pose, aim)
        if abs(off) <= math.radians(self.p.turn_in_place_deg) or not self._free_to_turn(ranges):
            return
        self.turn = {"aim": aim, "yaw": yaw, "ticks": 0}
        self.record(t, "turn", angle_deg=math.degrees(off), x=aim[0], y=aim[1],
                    detail=f"the new path starts {abs(math.degrees(off)):.0f}° off the heading: "
                           f"turning in place")
        upd.speed_scale = 0.0

    def _turning(self, pose, ranges):
        """The update of a tick of the turn in place (speed 0), or None once it ends (aligned
        within :data:`TURN_ALIGNED_DEG`, the yaw stalled, too long, or something came within
        the turning radius)."""
        turn = self.turn
        moved = abs(math.remainder(pose[2] - turn["yaw"], 2 * math.pi))
        turn["yaw"] = pose[2]
        turn["ticks"] += 1
        if (abs(_bearing(pose, turn["aim"])) <= math.radians(TURN_ALIGNED_DEG)
                or (turn["ticks"] > TURN_SETTLE_TICKS and moved < TURN_STALL)
                or turn["ticks"] > TURN_MAX_TICKS or not self._free_to_turn(ranges)):
            self.turn = None
            return None
        upd = self._update()
        upd.speed_scale = 0.0
        return upd

    def _free_to_turn(self, ranges) -> bool:
        """Whether no reading lies within the circumscribed radius + ``monitor_margin`` (NaN, a
        return closer than the lidar's minimum range, counts as near)."""
        r = np.asarray(ranges, dtype=float)
        return not bool(np.any(np.isnan(r) | (r < self.turn_radius)))

    def _watch(self, path):
        """Watch ``path`` from its start (its blocks indexed for :mod:`ppbook._detect`)."""
        self.path = np.ascontiguousarray(path, dtype=float)
        self._block = _kernels().block_size(len(self.path))
        self._boxes = _kernels().block_boxes(self.path, self._block)
        self._px, self._py = self.path[:, 0].tolist(), self.path[:, 1].tolist()
        self.last = len(self.path) - 1
        self.spacing = (float(np.median(np.hypot(*np.diff(self.path, axis=0).T)))
                        if self.last else 0.0)
        self.progress = 0

    # ------------------------------------------------------------------ helpers
    def record(self, t, event, **info):
        """Append one row to :attr:`events` (the loop records the collision monitor's stop too)."""
        row = {"t": t, "event": event, "mode": self.mode, "angle_deg": math.nan,
               "window_center_deg": math.nan, "window_half_deg": math.nan,
               "x": math.nan, "y": math.nan, "return_index": self.return_index, "detail": ""}
        row.update(info)
        self.events.append(row)

    def _update(self, **kw) -> Update:
        return Update(mode=self.mode, replan=self.mode > 0, return_index=self.return_index, **kw)

    def _points(self, ranges, pose, mask=None):
        """World points (k, 2), their ranges and beam indices, of valid finite readings."""
        r = _scan_array(ranges, self.cos.shape)
        keep = self._every if mask is None else _scan_array(mask, r.shape, bool, "mask")
        x, y, yaw = pose
        pts, ri, idx = _kernels().world_points(r, keep, float(x), float(y), math.cos(yaw),
                                               math.sin(yaw), self.cos, self.sin)
        return (pts, ri, idx) if len(idx) else _NO_POINTS

    def _obstructed(self, points, first):
        """For each point the nearest original waypoint index (>= ``first``) it obstructs, or -1."""
        if len(points) == 0:
            return np.empty(0, dtype=int)
        return _kernels().obstructed(np.ascontiguousarray(points, dtype=float), self.path,
                                     self._boxes, self._block, self.radius, int(first))

    def _advance_progress(self, x, y):
        """Nearest original waypoint, searched forward from the last one (monotone progress)."""
        px, py, k = self._px, self._py, self.progress
        d = math.hypot(px[k] - x, py[k] - y)
        while k < self.last:
            d2 = math.hypot(px[k + 1] - x, py[k + 1] - y)
            if d2 > d:
                break
            k, d = k + 1, d2
        self.progress = k

    def _stop(self, t, reason, detail=""):
        self.record(t, "stop", detail=f"{reason}: {detail}" if detail else reason)
        return self._update(stop=reason)

    def _sense(self, ranges, pose, labels):
        """This tick's detection: (obstruction, goal covered).

        The points detection looks at: the front 180°; with ``ignore_map_walls`` and known
        labels, hits on the map's walls only where they lie within the collision monitor's reach
        of the path ahead (half the robot's width + ``monitor_margin``), where the monitor would
        stop the robot (the planner kept the path off every other wall). The obstruction is
        (range [m], point, waypoint) of the nearest point obstructing the path ahead, or None;
        goal covered, whether a point lies within the detection radius of the goal (False
        without an obstruction). One compiled call (:func:`ppbook._detect.detect`);
        :meth:`_sensed` gives the points."""
        k = _kernels()
        r = _scan_array(ranges, self.cos.shape)
        walls = labels is not None and self.p.ignore_map_walls
        lab = _scan_array(labels, r.shape, np.uint8, "labels") if walls else self._no_labels
        x, y, yaw = pose
        out = self._rows
        m, near, covered = k.detect(r, lab, walls, self._beams, float(x), float(y), math.cos(yaw),
                                    math.sin(yaw), self.path, self._boxes, self._block,
                                    self.radius, self.wall_reach, self.progress, self._gx,
                                    self._gy, out)
        self._sensed_rows = m
        if near < 0:
            return None, False
        return (float(out[near, k.RANGE]), out[near, k.X:k.Y + 1].copy(),
                int(out[near, k.WAYPOINT])), bool(covered)

    def _sensed(self):
        """(points (k, 2), ranges (k,), beams (k,)) the last :meth:`_sense` looked at."""
        k = _kernels()
        rows = self._rows[:self._sensed_rows]
        return rows[:, k.X:k.Y + 1].copy(), rows[:, k.RANGE].copy(), rows[:, k.BEAM].astype(np.int64)


class Replanner(PathWatch):
    """The seed's SenseAndAvoid + ``replanificar`` (modes 1-3, module docstring).

    Parameters
    ----------
    path, params, **kwargs
        As :class:`PathWatch`.
    gridmap : GridMap, optional
        The mission's map, for the recovery re-plan (``ReplannerParams.recovery``); none, none.
    """

    uses_openings = True

    def __init__(self, path, params: ReplannerParams, *, gridmap=None, **kwargs):
        super().__init__(path, params, **kwargs)
        self.recovery = None
        if gridmap is not None and self.p.recovery:
            from .costmap import footprint_from_radius
            from .reroute import MarkedMap

            c = self.p.clearance
            self.recovery = MarkedMap(gridmap, c + gridmap.resolution, 1.0,
                                      footprint_from_radius(c), self.interp)
        self.recoveries = 0
        self.refreshes = 0                 # re-plans for obstructions on a recovery path
        self.offset = 0                    # local index of self.path[0] (a recovery moves it)
        self._tick = None                  # (pose, ranges, labels) of the tick being decided
        self.return_radius = max(self.tolerance, 0.5 * self.spacing + 1e-9)
        self.sighted = None                # (t, range) of the first sighting of the obstruction
        self.last_seen = (0.0, 0.0)        # where the robot was when it last saw it
        self.side = 0                      # +1 obstacle on the left of the diversion, -1 right
        self.wp1 = self.wp2 = None
        self.cut = 0                       # first obstructed original waypoint
        self.segments = 0
        self.avoided = 0

    def _update(self, **kw) -> Update:
        return Update(lookahead=self._lookahead(), mode=self.mode, replan=self.mode > 0,
                      return_index=self.return_index, **kw)

    def _lookahead(self):
        if self.mode == 0 or not self.p.adaptive_lookahead:
            return None
        return (self.p.lookahead_mode1, self.p.lookahead_mode2, self.p.lookahead_mode3)[self.mode - 1]

    def _opening(self, ranges, center_deg, half_deg, reach):
        """Direction [rad, robot frame] of the middle of the widest opening, or None."""
        from .lidar import window_indices

        win = window_indices(center_deg, half_deg, len(ranges))
        free = open_beams(np.asarray(ranges, dtype=float)[win], self.angles[win], reach,
                          self.p.clearance)
        k = widest_opening(free) if self.opening_finder is None else self._found(free)
        return (None, None) if k is None else (float(self.angles[win[k]]), int(win[k]))

    def _found(self, free):
        """The user's ``opening_finder`` on ``free`` (a list of bool), checked: an index of the
        window or None."""
        k = self.opening_finder([bool(b) for b in free])
        if k is None:
            return None
        require(isinstance(k, (int, np.integer)) and not isinstance(k, bool)
                and 0 <= k < len(free),
                f"opening_finder returned {k!r} for a window of {len(free)} beams: it must "
                f"return an index 0..{len(free) - 1} or None")
        return int(k)

    def _segment(self, a, b):
        from .interpolation import interpolate

        return np.asarray(interpolate(np.array([a, b]), **self.interp), dtype=float)

    def _new_span(self, a, b) -> Update:
        pts = self._segment(a, b)
        first = self.n_local
        self.n_local += len(pts)
        return self._update(append=pts, follow=(first, self.n_local - 1))

    def _reached(self, pose, target, lookahead):
        x, y, yaw = pose
        ex, ey = target[0] - x, target[1] - y
        d = math.hypot(ex, ey)
        passed = math.cos(yaw) * ex + math.sin(yaw) * ey < 0.0 and d < lookahead
        return d <= self.tolerance or passed

    def _decide(self, t, pose, ranges, labels) -> Update:
        """Modes 0-3 for one tick (module docstring)."""
        self._tick = (pose, ranges, labels)
        if self.mode == 0:
            return self._detect(t, pose, ranges, labels)
        L = self._lookahead() or self.lookahead
        if not self._reached(pose, self.wp2, L):
            return self._update()
        if self.mode == 3:
            self.progress = self.return_index
            ahead = self._ahead_of_rejoin(pose, ranges, labels) if self.p.rejoin_lookout else None
            if ahead is not None:
                update = self._go_round(t, pose, ranges, labels, ahead)
                if update.stop is None:
                    return update
                del self.events[-2:]       # no way on round: rejoin, a new sighting after all
                self.record(t, "lookout", x=ahead[1][0], y=ahead[1][1],
                            detail=f"obstruction {ahead[0]:.2f} m past the return point, no way "
                                   f"on round: rejoining")
            self.mode = 0
            self.sighted = KNOWN          # an obstacle already in view is not a sudden one
            self.last_seen = (pose[0], pose[1])
            self.avoided += 1
            self.record(t, "rejoined", x=self.wp2[0], y=self.wp2[1])
            upd = self._update(follow=(self.offset + self.return_index, self.offset + self.last))
            self._start_turn(t, pose, ranges, upd, self.path[self.return_index:])
            return upd
        return self._go_round(t, pose, ranges, labels)

    def _stop(self, t, reason, detail=""):
        """Stop, or with the recovery (class docstring) re-plan where the modes found no way on."""
        if (self.recovery is None or reason not in RECOVERABLE or self._tick is None
                or self.recoveries >= MAX_RECOVERIES):
            return super()._stop(t, reason, detail)
        self.recoveries += 1
        upd, how = self._replan(t, f"recovery {self.recoveries} ({reason}: {detail})")
        if upd is None:
            self.recoveries -= 1
            return super()._stop(t, reason, f"{detail}; recovery re-plan: {how}")
        return upd

    def _replan(self, t, why):
        """(Update, how): the recovery's re-plan from the pose to the goal with this tick's hits
        marked (not the map's own walls), the new path watched from its start and the modes
        reset; (None, why not) where no route is found."""
        pose, ranges, labels = self._tick
        known = None if labels is None else np.asarray(labels) != 1
        hits, _, _ = self._points(ranges, pose, known)
        self.recovery.mark(hits)
        pts, how = self.recovery.route((pose[0], pose[1]), self.goal)
        if pts is None:
            return None, how
        first = self.n_local
        self.n_local += len(pts)
        self._watch(pts)
        self.offset = first
        self.mode, self.return_index, self.segments = 0, -1, 0
        self.sighted = KNOWN               # what is in view now was seen before
        self.last_seen = (pose[0], pose[1])
        self.record(t, "replanned", x=pose[0], y=pose[1], detail=f"{why}: {how}")
        return self._update(append=pts, follow=(first, self.n_local - 1)), how

    def _ahead_of_rejoin(self, pose, ranges, labels):
        """(range, point, waypoint) of an obstruction on the path past the return point that a
        mode 1 from there could not go round within the seed's condition
        (:meth:`_condition_margin`), or None (the rejoin lookout)."""
        seen, _ = self._sense(ranges, pose, labels)
        if seen is None or seen[0] >= self.p.detect_distance:
            return None
        ok = self._condition_margin(pose, ranges, seen) > 2 * self.p.clearance
        return None if ok else seen

    def _condition_margin(self, pose, ranges, seen):
        """The seed's free space e = range·tan α − b [m] (4.2.8) for the obstruction ``seen``
        (range, point, waypoint): b is the obstacle's reach across the path on its narrower
        side, from the run of scan beams that hit it; the condition is e > 2·clearance. ``seen``
        is the last :meth:`_sense`'s."""
        rng, point, j = seen
        points, _, beams = self._sensed()
        beam = int(beams[int(np.argmin(np.hypot(*(points - point).T)))])
        rr = np.asarray(ranges, dtype=float)
        n, run = len(rr), [beam]
        for step in (1, -1):
            k = beam
            for _ in range(n // 2):
                q = (k + step) % n
                if not (np.isfinite(rr[q]) and abs(rr[q] - rr[k]) < 0.1):
                    break
                run.append(q)
                k = q
        cluster, _, _ = self._points(rr, pose, np.isin(np.arange(n), run))
        a = self.path[max(j - 1, 0)]
        b = self.path[min(j + 1, self.last)]
        tx, ty = (b - a) / max(float(np.hypot(*(b - a))), 1e-9)
        lat = tx * (cluster[:, 1] - self.path[j, 1]) - ty * (cluster[:, 0] - self.path[j, 0])
        reach = min(max(float(lat.max()), 0.0), max(float(-lat.min()), 0.0))
        return rng * math.tan(math.radians(self.p.front_window_deg)) - reach

    def _detect(self, t, pose, ranges, labels):
        x, y, yaw = pose
        self._advance_progress(x, y)
        seen, covered = self._sense(ranges, pose, labels)
        if seen is None:
            if (self.sighted is not None and math.hypot(x - self.last_seen[0], y - self.last_seen[1])
                    >= self.p.sighting_grace):
                self.sighted = None
            return self._update()
        self.last_seen = (x, y)
        rng, obstruction, j = seen
        if covered:
            return self._stop(t, "goal_blocked", "an obstacle covers the goal")
        if self.sighted is KNOWN:
            self.sighted = (t, rng)
        elif self.sighted is None:
            self.sighted = (t, rng)
            self.record(t, "sighted", x=obstruction[0], y=obstruction[1],
                        detail=f"range {rng:.2f} m, waypoint {j}")
            if rng <= self.p.detect_distance:
                margin = (self._condition_margin(pose, ranges, seen)
                          if self.p.sudden_divert else -math.inf)
                if margin <= 2 * self.p.clearance:
                    return self._stop(t, "stopped_obstacle",
                                      f"first seen {rng:.2f} m away, inside detect_distance"
                                      + ("" if margin == -math.inf else
                                         f", and e = {margin:.2f} m is within 2·clearance"))
        if rng > self.p.detect_distance:
            return self._update()
        if self.recoveries and self.refreshes < MAX_REFRESHES:
            # on a recovery path the obstruction is a part of an obstacle the re-plan had not
            # seen (it kept clearance from every hit): re-plan with it marked
            self.refreshes += 1
            upd, _ = self._replan(t, f"on the recovery path, an obstruction {rng:.2f} m ahead "
                                     f"(re-plan {self.refreshes})")
            if upd is not None:
                return upd
        # mode 1: divert toward the middle of the widest front opening
        self.cut = j
        all_points, _, _ = self._points(ranges, pose)
        if not self._clear_after(all_points).any():
            return self._stop(t, "goal_blocked", "no waypoint past the obstruction is clear of it")
        d = self.p.detect_distance
        theta, _ = self._opening(ranges, 0.0, self.p.front_window_deg, d + self.p.clearance)
        if theta is None:
            return self._stop(t, "no_opening", "no opening in the front window")
        self.wp1 = np.array([x, y])
        u = np.array([math.cos(yaw + theta), math.sin(yaw + theta)])
        length = self._corner_length(all_points, self.wp1, u) if self.p.clear_corner else d
        self.wp2 = self.wp1 + length * u
        u, o = self.wp2 - self.wp1, obstruction - self.wp1
        self.side = 1 if u[0] * o[1] - u[1] * o[0] > 0 else -1
        self.mode, self.segments, self.return_index = 1, 0, -1
        self.record(t, "mode1", angle_deg=math.degrees(theta), x=self.wp2[0], y=self.wp2[1],
                    window_center_deg=0.0, window_half_deg=self.p.front_window_deg,
                    detail=f"obstacle on the {'left' if self.side > 0 else 'right'}, "
                           f"seen at {rng:.2f} m")
        return self._new_span(self.wp1, self.wp2)

    def _corner_length(self, points, origin, u):
        """Length [m] of the mode-1 segment from ``origin`` along ``u``: ``detect_distance``, or
        longer so that its end passes by ``clearance`` every scan point lying within
        half the robot's width + ``clearance`` of the line (the obstacle's corner), but never
        closer than ``clearance`` to a point on the line itself."""
        d, c = self.p.detect_distance, self.p.clearance
        if len(points) == 0:
            return d
        rel = points - origin
        along = rel @ u
        across = np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])
        near = (across <= self.half_width + c) & (along > 0) & (along <= d + 2 * c + self.half_width)
        if not near.any():
            return d
        on_line = (across <= self.half_width + self.p.detect_margin) & (along > 0)
        limit = float(along[on_line].min()) - c if on_line.any() else self.range_max
        return max(d, min(float(along[near].max()) + c, limit))

    def _go_round(self, t, pose, ranges, labels=None, ahead=None):
        """On reaching a mode-1/2 waypoint: mode 3 if the probe meets the path (or, with
        ``goal_return``, the path's last stretch is in reach), else mode 2. ``ahead``: the
        obstruction the rejoin lookout found past the return point, to go round next."""
        p = self.p
        x, y, yaw = pose
        if ahead is not None:
            rng, obstruction, j = ahead
            self.cut = j
            u = (math.cos(yaw), math.sin(yaw))
            o = (obstruction[0] - x, obstruction[1] - y)
            self.side = 1 if u[0] * o[1] - u[1] * o[0] > 0 else -1
            self.record(t, "lookout", x=obstruction[0], y=obstruction[1],
                        detail=f"obstruction {rng:.2f} m past the return point: going on round")
        seg = p.mode2_segment_length
        center = half = 0.5 * p.lateral_window_deg
        theta, beam = self._opening(ranges, self.side * center, half, seg + p.clearance)
        if theta is None and p.mode2_widen_deg > 0 and self.segments > 0:
            center, half = half - 0.5 * p.mode2_widen_deg, half + 0.5 * p.mode2_widen_deg
            theta, beam = self._opening(ranges, self.side * center, half, seg + p.clearance)
        if theta is None and not p.goal_return:
            return self._stop(t, "no_opening", "no opening in the lateral scan")
        start = self.wp2
        points, _, _ = self._points(ranges, pose)
        if not self._clear_after(points).any():
            return self._stop(t, "goal_blocked", "no waypoint past the obstruction is clear of it")
        heading = None if theta is None else yaw + theta
        back = None if theta is None else self._return_point(pose, ranges, start, heading, beam)
        if back is None and p.goal_return:
            back = self._last_stretch_point(pose, ranges, start)
        if back is not None:
            self.return_index = back
            self.wp1, self.wp2 = start, self.path[back].copy()
            self.mode = 3
            self.record(t, "mode3", angle_deg=math.nan if theta is None else math.degrees(theta),
                        x=self.wp2[0], y=self.wp2[1], return_index=back,
                        window_center_deg=self.side * center, window_half_deg=half)
            return self._new_span(start, self.wp2)
        if theta is None:
            return self._stop(t, "no_opening", "no opening in the lateral scan and no clear "
                                               "waypoint of the last stretch in reach")
        self.segments += 1
        if self.segments > p.max_mode2_segments:
            return self._stop(t, "no_return_point",
                              f"{p.max_mode2_segments} mode-2 segments without meeting the path")
        self.wp1, self.wp2 = start, start + seg * np.array([math.cos(heading), math.sin(heading)])
        self.mode = 2
        self.record(t, "mode2", angle_deg=math.degrees(theta), x=self.wp2[0], y=self.wp2[1],
                    window_center_deg=self.side * center, window_half_deg=half,
                    detail=f"segment {self.segments}")
        return self._new_span(start, self.wp2)

    def _last_stretch_point(self, pose, ranges, start):
        """The goal return, where at most ``detect_distance + mode2_segment_length`` of path is
        left past the obstruction: the first waypoint of the path's last ``detect_distance`` past
        the obstruction, ``clearance`` from every
        scan point and reached by a segment as clear, within the lidar's range; None if none."""
        points, _, _ = self._points(ranges, pose)
        past = max(self._past(points), self.progress)
        spacing = max(self.spacing, 1e-9)
        if (self.last - past) * spacing > self.p.detect_distance + self.p.mode2_segment_length:
            return None                    # path enough past the obstacle: mode 2 goes on
        first = max(past, self.last - int(math.ceil(self.p.detect_distance / spacing)))
        if first > self.last:
            return None
        cand = self.path[first:]
        clear = self._clear_after(points)[first - self._past(points):]
        rel = cand - start
        near = np.hypot(rel[:, 0], rel[:, 1]) <= self.range_max
        for k in np.flatnonzero(clear & near):
            if _segment_clearance(start, cand[k], points) >= self.p.clearance:
                return first + int(k)
        return None

    def _past(self, points) -> int:
        """First original waypoint index past this obstacle's obstruction: the end of the run of
        obstructed indices that starts at the cut, gaps shorter than twice ``clearance`` bridged
        (a second obstacle further on is a run of its own, avoided after rejoining)."""
        hit = np.unique(self._obstructed(points, self.cut))
        hit = hit[hit >= 0]
        if len(hit) == 0:
            return self.cut + 1
        gap = max(1, int(math.ceil(2 * self.p.clearance / max(self.spacing, 1e-9))))
        breaks = np.flatnonzero(np.diff(hit) > gap)
        return int(hit[breaks[0]] if len(breaks) else hit[-1]) + 1

    def _clear_after(self, points) -> np.ndarray:
        """Mask over ``path[past:]``: waypoints at least ``clearance`` from every scan point."""
        past = self._past(points)
        cand = self.path[past:]
        if len(points) == 0 or len(cand) == 0:
            return np.ones(len(cand), dtype=bool)
        return _kernels().clear_of(cand, np.ascontiguousarray(points, dtype=float),
                                   float(self.p.clearance))

    def _return_point(self, pose, ranges, start, heading, beam):
        """Original waypoint index where the probe from ``start`` along ``heading`` meets the path
        past the obstruction, the waypoint and the segment to it ``clearance`` away from every
        scan point; None if there is none."""
        reading = float(ranges[beam])
        length = min(reading, self.range_max) if np.isfinite(reading) else self.range_max
        points, _, _ = self._points(ranges, pose)
        past = max(self._past(points), self.progress)
        clear = self._clear_after(points)[max(0, past - self._past(points)):]
        cand = self.path[past:]
        if len(cand) == 0:
            return None
        u = np.array([math.cos(heading), math.sin(heading)])
        rel = cand - start
        along = rel @ u
        across = np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])
        idx = np.flatnonzero((along >= 0) & (along <= length) & (across <= self.return_radius)
                            & clear)
        for k in idx[np.argsort(along[idx])]:
            if _segment_clearance(start, cand[k], points) >= self.p.clearance:
                return past + int(k)
        return None


#: what :meth:`PathWatch._points` returns for a scan with no valid reading (read-only)
_NO_POINTS = (np.empty((0, 2)), np.empty(0), np.empty(0, dtype=int))
for _a in _NO_POINTS:
    _a.flags.writeable = False


def _kernels():
    """:mod:`ppbook._detect`, imported on first use (it imports numba) with the compile note
    when its kernels are not cached yet."""
    global _DETECT
    if _DETECT is None:
        from . import _detect
        from .kernels import note_if_compiling

        note_if_compiling(_detect.detect, _detect.monitor_triggered)
        _DETECT = _detect
    return _DETECT


_DETECT = None


def _scan_array(values, shape, dtype=float, what="a scan") -> np.ndarray:
    """``values`` (a scan, its labels, a mask over its beams) as a contiguous ``dtype`` array of
    ``shape`` (one value per beam), or a clear error."""
    a = np.ascontiguousarray(values, dtype=dtype)
    if a.shape != shape:
        raise ParameterError(f"{what} must have one value per beam ({shape[0]}), got shape "
                             f"{a.shape}: scan with the lidar the replanner was built for")
    return a


def _bearing(pose, point) -> float:
    """Bearing [rad] of ``point`` (x, y) from a robot at ``pose`` (x, y, yaw), in [-pi, pi]."""
    return math.remainder(math.atan2(point[1] - pose[1], point[0] - pose[0]) - pose[2],
                          2 * math.pi)


def _segment_clearance(a, b, points) -> float:
    """Smallest distance [m] from ``points`` (k, 2) to the segment a-b (inf without points)."""
    if len(points) == 0:
        return math.inf
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ab = b - a
    den = float(ab @ ab)
    u = np.clip(((points - a) @ ab) / den, 0.0, 1.0) if den > 0 else np.zeros(len(points))
    return float(np.hypot(*(a + u[:, None] * ab - points).T).min())


class CollisionMonitor:
    """The last safety layer (as Nav2's Collision Monitor's ``stop`` polygon): the footprint grown
    by ``monitor_margin`` and stretched ``v·monitor_time`` ahead; ``monitor_min_points`` scan
    points inside it stop the robot, whatever the replanner's mode. A reading with no valid return
    (NaN, closer than the lidar's minimum range) counts as a point at the minimum range.
    """

    def __init__(self, params: ReplannerParams, robot, lidar):
        from .lidar import beam_angles

        a = beam_angles(lidar.lidar_beams)
        self.cos, self.sin = np.cos(a), np.sin(a)
        self.range_min = float(lidar.range_min)
        self.hx = 0.5 * robot.footprint_length + params.monitor_margin
        self.hy = 0.5 * robot.footprint_width + params.monitor_margin
        self.time = params.monitor_time
        self.min_points = params.monitor_min_points
        _kernels()                         # imported (and the compile note shown) now

    def triggered(self, ranges, v: float) -> bool:
        """Whether the zone for forward speed ``v`` [m/s] holds enough scan points (compiled:
        :func:`ppbook._detect.monitor_triggered`)."""
        return _kernels().monitor_triggered(_scan_array(ranges, self.cos.shape), self.cos,
                                            self.sin, self.range_min, self.hx, self.hy,
                                            max(v, 0.0) * self.time, self.min_points)


__all__ = ["ReplannerParams", "PathWatch", "Replanner", "Update", "CollisionMonitor", "widest_opening",
           "open_beams", "REPLANNER_STOPS", "MODE_NAMES", "ReplannerWarning", "MAX_RECOVERIES"]
