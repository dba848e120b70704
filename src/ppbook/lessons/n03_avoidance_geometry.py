"""Notebook 03: the seed's avoidance condition (sections 4.2.5-4.2.9, figure 4.6), derived,
drawn and tested against simulation.

The seed bounds the replanner's working range with one inequality: the free space beside the
obstacle at the detection distance, seen through the edge of the front window,

    e = d·tan(alpha) − b  >  bounding box (0.5 m)

(d: robot to the obstruction when it is detected, b: that point to the obstacle's edge, alpha:
half the front window). This module holds the notebook's claims (:data:`CLAIMS`, declared
before any measurement) and its studies:

* the geometry of figure 4.6 (:func:`avoidance_geometry`) and the design readings
  (:func:`design_reading`: d > 1 m for b = 0.5 m; b < 0.8 m at d = 1.3 m; the YAML footprint's
  1 m square);
* ppbook's second prediction from what mode 1 computes (:func:`window_condition`);
* simulated cases (:func:`simulate_case`, memoised: the same case is simulated once per
  process), each with the replanner's rules named explicitly (``variant="seed"``: the seed's
  rules where ppbook's ``replanner_variant`` departure changes them; ``"ppbook"``: ppbook's
  default; the safety bubble, collision monitor and mode-2 cap are ppbook's under both);
* the studies behind the verdicts, the same in fast and full mode: the designed grid of centred
  cubes (:func:`designed_grid`), the design distance d = 1.3 m (:func:`design_sweep`), a random
  held-out family inside the condition (:func:`random_family`), the front-window sweep of the
  seed's 4.2.7 trade-off (:func:`alpha_sweep`) and the knife-edge check (:func:`knife_edge`);
* :func:`findings`, the notebook's findings table.

>>> g = avoidance_geometry(1.3, 0.5, 45.0)
>>> round(g.e, 3), g.feasible, round(g.min_detect_distance, 3), round(g.max_edge_distance, 3)
(0.8, True, 1.0, 0.8)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import require
from ..interpolation import InterpolationParams
from ..sim import OBSTACLE_STOPS
from . import Claim, Proportion, at_least, findings_table, is_true, straight_path

#: the seed's bounding box around the Burger [m] (section 4.2.6): a 0.5 m x 0.5 m square
BOUNDING_BOX = 0.5
#: the square the seed's YAML footprint describes [m]: vertices (±0.5, ±0.5) are 1 m apart
YAML_BOUNDING_BOX = 1.0
#: the seed's front-window half-width [deg] (``ang_ini`` 45°, ``ang_fin`` 315°)
SEED_ALPHA_DEG = 45.0
#: the seed's detection distance [m] and the obstacle edge distance of its example [m] (4.2.8)
SEED_D, SEED_B = 1.3, 0.5
#: distance [m] from the start to the obstacle's front face (beyond the lidar's 3.5 m)
FACE_X = 4.0
#: free path [m] behind the obstacle's back face before the goal (room for the return point)
RUN_OUT = 4.0
#: the outcome classes of a simulated case, in plotting order
OUTCOMES = ("avoided", "stopped", "collided", "other")
#: the replanner's rules a study runs with: the seed's (``replanner_variant``), or ppbook's default
VARIANTS = ("seed", "ppbook")
#: replanner stop reasons that count as "stopped" (the robot halted before the obstacle)
_STOPPED = OBSTACLE_STOPS

# The data behind the verdicts, fixed (equal in fast and full mode). No grid point lies on the
# seed's boundary, and the grids are symmetric about it: e − 0.5 m takes the values ±0.1, ±0.3,
# ... m on the designed grid and ±0.05, ±0.15, ... m on the design sweep, so neither side's
# nearest cells are closer to the line than the other's.
#: designed grid: b [m] (path to the nearer edge) and d [m] of centred cubes, alpha = 45°
GRID_B = tuple(round(0.1 + 0.2 * k, 2) for k in range(7))
GRID_D = tuple(round(0.5 + 0.2 * k, 2) for k in range(10))
#: the design distance's sweep of b [m] at d = 1.3 m
DESIGN_B = tuple(round(0.05 + 0.1 * k, 2) for k in range(13))
#: the front-window sweep: half-widths [deg] (45 is the seed's, 180 the whole scan) and b [m]
ALPHA_SWEEP_DEG = (15.0, 25.0, 35.0, 45.0, 60.0, 90.0, 135.0, 180.0)
ALPHA_SWEEP_B = (0.25, 0.5, 0.75)
#: the random held-out family: size and numpy seed; cases drawn on a 1 mm / 1° grid
FAMILY_N, FAMILY_SEED = 40, 3
#: a case closer than this to the seed's boundary (|e − bbox|, [m]) counts as near it
NEAR_BOUNDARY = 0.01
#: the knife-edge check moves b and d by this much [m] (the shown values' last digit)
NUDGE = 0.001

_WORKING_RANGE = "funciona en todos los casos dentro del rango de funcionamiento"
_RULES_SEED = ("variant='seed' (the seed's sighting and return rules; ppbook's 0.25 m bubble "
               "and collision monitor stay)")
_RULES_PPBOOK = "variant='ppbook' (ppbook's default rules)"


def _twin(key, statement, rule, *, section, quote, scenarios, measure, departures=()):
    """A seed claim tested with the seed's rules, and the same measure under ppbook's rules."""
    return (Claim(key, statement, rule, source="seed", section=section, quote=quote,
                  scenarios=f"{scenarios}; {_RULES_SEED}", measure=measure, departures=departures),
            Claim(f"{key}_ppbook", f"with ppbook's default replanner rules: {statement}", rule,
                  scenarios=f"{scenarios}; {_RULES_PPBOOK}", measure=measure,
                  departures=("replanner_variant", *departures)))


#: notebook 03's claims, declared before any measurement (thresholds are data)
CLAIMS = (
    Claim("d_min", "with α = 45° and b = 0.5 m the condition d·tan α − b > 0.5 m becomes "
          "d > 1 m; with a tolerance the seed uses d = 1.3 m", is_true(), source="seed",
          section="4.2.8", quote="d > 1 metro [...] se ha añadido una cierta tolerancia",
          scenarios="algebra", measure="d_min = (b + 0.5 m)/tan α and e at d = 1.3 m"),
    *_twin("design_point", "mode 1's criterion works in every case within the working range: at "
           "the seed's d = 1.3 m and α = 45° the condition admits b < 0.8 m, and every such box "
           "is gone round", at_least(1.0, partly=0.75, unit="%"), section="4.2.9",
           quote=_WORKING_RANGE, scenarios="centred cubes, b = 0.05-1.25 m every 0.1 m, "
           "d = 1.3 m, α = 45°", measure="share of the boxes with b < 0.8 m avoided"),
    Claim("design_point_no_bubble", "mode 1's criterion works in every case within the working "
          "range: at the seed's d = 1.3 m and α = 45° the condition admits b < 0.8 m, and every "
          "such box is gone round", at_least(1.0, partly=0.75, unit="%"), source="seed",
          section="4.2.9", quote=_WORKING_RANGE, scenarios="centred cubes, b = 0.05-1.25 m every "
          "0.1 m, d = 1.3 m, α = 45°; variant='seed' with clearance=0 (the seed's own opening "
          "rule, encuentra_max: no safety bubble; ppbook's collision monitor stays)",
          measure="share of the boxes with b < 0.8 m avoided", departures=("collision_monitor",)),
    *_twin("inside_grid", "mode 1's criterion works in every case within the working range "
           "(e > 0.5 m): every such box is gone round", at_least(1.0, partly=0.75, unit="%"),
           section="4.2.9", quote=_WORKING_RANGE,
           scenarios=f"designed grid: centred cubes, {len(GRID_B)} b x {len(GRID_D)} d (b = "
                     f"{GRID_B[0]:g}-{GRID_B[-1]:g} m, d = {GRID_D[0]:g}-{GRID_D[-1]:g} m every "
                     f"0.2 m), α = 45°",
           measure="share of the grid cells with e > 0.5 m avoided"),
    *_twin("inside_random", "mode 1's criterion works in every case within the working range "
           "(e > 0.5 m): every such box is gone round", at_least(0.9, partly=0.7, unit="%"),
           section="4.2.9",
           quote=_WORKING_RANGE, scenarios=f"held-out family: {FAMILY_N} random boxes with "
           "e > 0.5 m (α 30-60°, off-centre up to ±0.3 m, depth 0.2-1.5 m, numpy seed "
           f"{FAMILY_SEED})", measure="share avoided, with its Wilson 95 % interval"),
    Claim("narrow_window", "a window that is too narrow cannot go round the obstacle (it needs "
          "enough opening)", is_true(), source="seed", section="4.2.7",
          quote="necesita una apertura suficiente para rodear el obstáculo",
          scenarios=f"d = 1.3 m, b = {', '.join(map(str, ALPHA_SWEEP_B))} m, α from 15° to "
                    f"180°; {_RULES_SEED}",
          measure="for every b, the sweep's narrowest window (15°) does not go round while "
                  "some wider one does (so the width, not the box, decides)"),
    Claim("wide_deviates", "the window's angle sets how far the robot deviates from the path: "
          "a wider window deviates further", at_least(0.8, partly=0.5), source="seed",
          section="4.2.7", quote="este ángulo representa cuánto se desviará respecto de la "
          "trayectoria inicial", scenarios=f"the α sweep; {_RULES_SEED}",
          measure="Spearman rank correlation of α and the largest deviation from the path, "
                  "over the avoided runs"),
    Claim("wide_loses_path", "with the whole scan (up to 360°) the robot could lose the obstacle "
          "and the path and diverge completely, its return impossible", at_least(1, unit="runs"),
          source="seed", section="4.2.7", quote="podría perder el obstáculo y la trayectoria y "
          "divergir completamente, imposibilitando su retorno",
          scenarios=f"the α sweep's windows of 90°-180° half-width; {_RULES_SEED}",
          measure="runs that never rejoin the path"),
    Claim("yaml_footprint", "the seed's YAML footprint (vertices at ±0.5 m) is a 1 m square, not "
          "the 0.5 m box of its text; read with it, the condition needs d > 1.5 m for b = 0.5 m, "
          "which the seed's d = 1.3 m does not meet", is_true(), scenarios="algebra",
          measure="d_min with a 1 m box, and the largest b it admits at d = 1.3 m"),
    Claim("conservative", "the seed's condition is a margin, not a limit: a sizeable share of "
          "the cases outside it is avoided too", at_least(0.25, partly=0.05, unit="%"),
          scenarios=f"designed grid; {_RULES_SEED}",
          measure="share of the grid cells with e ≤ 0.5 m avoided", departures=("gap_bubble",)),
    Claim("window_grid", "ppbook's window condition (a beam clears the corner by the 0.25 m "
          "bubble, and the mode-1 waypoint ends beside the box) predicts the simulated outcome",
          at_least(0.95, partly=0.8, unit="%"), scenarios=f"designed grid; {_RULES_PPBOOK}",
          measure="share of the grid cells it predicts (avoided or not)",
          departures=("gap_bubble",)),
    Claim("window_random", "ppbook's window condition predicts the simulated outcome",
          at_least(0.9, partly=0.7, unit="%"), scenarios=f"held-out family; {_RULES_PPBOOK}",
          measure="share of the cases it predicts, with its Wilson 95 % interval",
          departures=("gap_bubble",)),
    Claim("knife_edge", "the outcomes that decide the seed's claims are not on a knife edge: "
          "moving b and d by 1 mm changes none of the failures inside the condition", is_true(),
          scenarios="the failures with e > 0.5 m of the grid, the design sweep and the family, "
                    "both rule sets", measure="failures whose outcome changes at (b ± 1 mm, "
                                              "d ∓ 1 mm)"),
    Claim("no_collision", "no case of any study touches the obstacle (where avoidance fails the "
          "replanner or the collision monitor stops the robot)", is_true(),
          scenarios="every case above, both rule sets", measure="collisions",
          departures=("collision_monitor",)),
)

_CLAIM = {c.key: c for c in CLAIMS}


# --------------------------------------------------------------------------- figure 4.6


def min_detect_distance(b, alpha, bbox=BOUNDING_BOX):
    """Smallest d [m] with d·tan(alpha) − b > bbox: d > (b + bbox) / tan(alpha) (seed 4.2.8).

    Parameters
    ----------
    b : float or array
        Obstruction point to the obstacle's edge [m].
    alpha : float or array
        Front-window half-width [rad].
    bbox : float
        Bounding box [m] (the seed's 0.5).

    >>> round(float(min_detect_distance(0.5, math.pi / 4)), 6)
    1.0
    """
    return (np.asarray(b, dtype=float) + bbox) / np.tan(np.asarray(alpha, dtype=float))


def max_edge_distance(d, alpha, bbox=BOUNDING_BOX):
    """Largest b [m] the condition admits at detection distance d: b < d·tan(alpha) − bbox.

    Parameters
    ----------
    d : float or array
        Detection distance [m].
    alpha : float or array
        Front-window half-width [rad].
    bbox : float
        Bounding box [m].

    >>> round(float(max_edge_distance(1.3, math.pi / 4)), 6)
    0.8
    """
    return np.asarray(d, dtype=float) * np.tan(np.asarray(alpha, dtype=float)) - bbox


def min_window(b, d, bbox=BOUNDING_BOX):
    """Narrowest front-window half-width [rad] the condition admits: atan((b + bbox) / d).

    Parameters
    ----------
    b, d : float or array
        Edge distance and detection distance [m].
    bbox : float
        Bounding box [m].
    """
    return np.arctan2(np.asarray(b, dtype=float) + bbox, np.asarray(d, dtype=float))


def margin(d, b, alpha):
    """The seed's free space e = d·tan(alpha) − b [m] beside the obstacle
    (:func:`ppbook.world.avoidance_margin`), extended to windows of 90° or more, whose edge
    never meets the obstacle's line (e infinite). Vectorised.

    Parameters
    ----------
    d, b : float or array
        Detection distance and edge distance [m].
    alpha : float or array
        Front-window half-width [rad].
    """
    from ..world import avoidance_margin

    alpha = np.asarray(alpha, dtype=float)
    wide = alpha >= 0.5 * math.pi
    e = avoidance_margin(d, b, np.where(wide, 0.0, alpha))
    return np.where(wide, np.inf, e)


def mode1_opening(d, b, alpha, clearance=0.25):
    """The open bearings (low, high) [rad] of mode 1's front window, and the bearing of their
    middle, for a box whose front face is d [m] ahead and reaches b [m] across the path
    (vectorised; NaN where the window is closed).

    The corner is seen at the bearing atan(b/d) and the range sqrt(d² + b²);
    :func:`ppbook.replanner.open_beams` closes the beams within the angle ``clearance`` [m]
    subtends there (the Follow-the-Gap bubble), so the beams from atan(b/d) + asin(clearance/r)
    up to ``alpha`` are open, and mode 1 heads for their middle.

    Parameters
    ----------
    d, b : float or array
        Detection distance and edge distance [m].
    alpha : float or array
        Front-window half-width [rad].
    clearance : float
        The replanner's clearance bubble [m].
    """
    d = np.asarray(d, dtype=float)
    b = np.asarray(b, dtype=float)
    r = np.hypot(d, b)
    low = np.arctan2(b, d) + np.arcsin(np.minimum(1.0, clearance / np.maximum(r, 1e-9)))
    high = np.broadcast_to(np.asarray(alpha, dtype=float), low.shape)
    closed = low >= high
    low, high = np.where(closed, np.nan, low), np.where(closed, np.nan, high)
    return low, high, 0.5 * (low + high)


def window_condition(d, b, alpha, clearance=0.25):
    """ppbook's prediction of a successful avoidance (vectorised), from what mode 1 computes:

    1. the front window has an opening: atan(b/d) + asin(clearance / sqrt(d² + b²)) < alpha
       (:func:`mode1_opening`), and
    2. the mode-1 waypoint, d along the middle of that opening, ends beside the obstacle, not in
       front of it: d·sin(theta_mid) > b (otherwise mode 2's lateral scan toward the obstacle sees
       only its face and finds no opening).

    The seed's e = d·tan(alpha) − b measures the space at the window's *edge*; the robot goes to
    the opening's *middle*, at lateral d·sin(theta_mid) < d·tan(alpha).

    Parameters
    ----------
    d, b : float or array
        Detection distance and edge distance [m].
    alpha : float or array
        Front-window half-width [rad].
    clearance : float
        The replanner's ``clearance`` [m] (half the seed's bounding box by default).

    >>> bool(window_condition(1.3, 0.5, math.pi / 4)), bool(window_condition(0.9, 0.8, math.pi / 4))
    (True, False)
    """
    _, _, mid = mode1_opening(d, b, alpha, clearance)
    with np.errstate(invalid="ignore"):
        return np.isfinite(mid) & (np.asarray(d, dtype=float) * np.sin(np.nan_to_num(mid))
                                   > np.asarray(b, dtype=float))


@dataclass(frozen=True)
class AvoidanceGeometry:
    """Figure 4.6 for one set of numbers.

    Attributes
    ----------
    d : float
        Detection distance [m].
    b : float
        Obstruction point to the obstacle's edge [m].
    alpha : float
        Front-window half-width [rad].
    bbox : float
        The robot's bounding box [m] (0.5 in the seed).
    clearance : float
        The replanner's clearance bubble [m] (ppbook's mode 1, :func:`mode1_opening`).
    """

    d: float
    b: float
    alpha: float
    bbox: float = BOUNDING_BOX
    clearance: float = 0.25

    @property
    def e(self) -> float:
        """Free space [m] between the obstacle's edge and the window edge at distance d."""
        return float(margin(self.d, self.b, self.alpha))

    @property
    def feasible(self) -> bool:
        """The seed's condition e > bbox."""
        return self.e > self.bbox

    @property
    def min_detect_distance(self) -> float:
        """The smallest d [m] for which the condition holds with this b, alpha and bbox."""
        return float(min_detect_distance(self.b, self.alpha, self.bbox))

    @property
    def max_edge_distance(self) -> float:
        """The largest b [m] the condition admits with this d, alpha and bbox."""
        return float(max_edge_distance(self.d, self.alpha, self.bbox))

    @property
    def opening(self) -> tuple:
        """Open bearings (low, high) [rad] of ppbook's mode-1 window (NaN when closed)."""
        low, high, _ = mode1_opening(self.d, self.b, self.alpha, self.clearance)
        return float(low), float(high)

    @property
    def waypoint(self) -> tuple:
        """Where ppbook's mode 1 sends the robot: d along the middle of the opening (x, y) [m]
        (NaN when the window is closed)."""
        _, _, mid = mode1_opening(self.d, self.b, self.alpha, self.clearance)
        return float(self.d * np.cos(mid)), float(self.d * np.sin(mid))

    @property
    def window_feasible(self) -> bool:
        """ppbook's prediction (:func:`window_condition`)."""
        return bool(window_condition(self.d, self.b, self.alpha, self.clearance))

    def plot(self, ax=None):
        """Draw figure 4.6 (:func:`ppbook.plots.avoidance.plot_geometry`). Returns the Axes.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; default a new figure.
        """
        from ..plots.avoidance import plot_geometry

        return plot_geometry(self, ax=ax)


def avoidance_geometry(d=SEED_D, b=SEED_B, alpha_deg=SEED_ALPHA_DEG, bbox=BOUNDING_BOX,
                       clearance=0.25) -> AvoidanceGeometry:
    """Figure 4.6's quantities (seed section 4.2.8) as an :class:`AvoidanceGeometry`.

    Parameters
    ----------
    d : float
        Detection distance [m], > 0.
    b : float
        Obstruction point to the obstacle's edge [m], >= 0.
    alpha_deg : float
        Front-window half-width [deg], strictly between 0 and 90 (figure 4.6's window edge
        must meet the obstacle's line).
    bbox : float
        Bounding box [m] (the seed's 0.5).
    clearance : float
        ppbook's clearance bubble [m] for the mode-1 opening and waypoint.
    """
    for name, value in (("d", d), ("b", b), ("bbox", bbox), ("clearance", clearance)):
        require(isinstance(value, (int, float)) and math.isfinite(value) and value >= 0,
                f"{name} must be a finite number >= 0 [m], got {value!r}")
    require(d > 0, f"d must be positive [m], got {d!r}")
    require(isinstance(alpha_deg, (int, float)) and 0 < alpha_deg < 90,
            f"alpha_deg must be strictly between 0 and 90 [deg], got {alpha_deg!r}")
    return AvoidanceGeometry(float(d), float(b), math.radians(alpha_deg), float(bbox),
                             float(clearance))


def condition_table(d=(0.8, 1.0, 1.3, 1.6), b=SEED_B, alpha_deg=SEED_ALPHA_DEG, bbox=BOUNDING_BOX,
                    clearance=0.25):
    """Both predictions for a few detection distances ``d`` [m] (and ``b`` [m], scalars or arrays
    broadcast together), vectorised: e [m], the seed's verdict, ppbook's mode-1 opening [deg], the
    waypoint's lateral position [m] and ppbook's verdict. Returns a DataFrame.

    Parameters
    ----------
    d, b : float or sequence
        Detection distances and edge distances [m], broadcast together.
    alpha_deg : float
        Front-window half-width [deg].
    bbox : float
        Bounding box [m] of the seed's condition.
    clearance : float
        ppbook's clearance bubble [m].
    """
    import pandas as pd

    d, b = np.broadcast_arrays(np.asarray(d, dtype=float), np.asarray(b, dtype=float))
    alpha = math.radians(alpha_deg)
    low, high, mid = mode1_opening(d, b, alpha, clearance)
    e = margin(d, b, alpha)
    return pd.DataFrame({"d [m]": d, "b [m]": b, "e [m]": e, f"seed: e > {bbox:g} m": e > bbox,
                         "opening from [deg]": np.degrees(low),
                         "opening to [deg]": np.degrees(high),
                         "waypoint y [m]": d * np.sin(mid),
                         "ppbook: window condition": window_condition(d, b, alpha, clearance)})


def design_reading(d=SEED_D, b=SEED_B, alpha_deg=SEED_ALPHA_DEG):
    """The seed's design read both ways, for the 0.5 m box of its text and the 1 m square of its
    YAML footprint: the smallest d for ``b``, the largest b at ``d``, the narrowest window and e.
    Returns a DataFrame (one row per box).

    Parameters
    ----------
    d : float
        Detection distance [m] (the seed's 1.3).
    b : float
        Edge distance [m] (the seed's 0.5).
    alpha_deg : float
        Front-window half-width [deg] (the seed's 45).
    """
    import pandas as pd

    alpha = math.radians(alpha_deg)
    rows = []
    for label, box in (("text (4.2.6): 0.5 m square", BOUNDING_BOX),
                       ("YAML footprint (±0.5 m vertices): 1 m square", YAML_BOUNDING_BOX)):
        e = float(margin(d, b, alpha))
        rows.append({"bounding box": label, "box [m]": box,
                     f"smallest d for b = {b:g} m [m]": float(min_detect_distance(b, alpha, box)),
                     f"largest b at d = {d:g} m [m]": float(max_edge_distance(d, alpha, box)),
                     f"narrowest α at b = {b:g}, d = {d:g} m [deg]": math.degrees(
                         float(min_window(b, d, box))),
                     f"e − box at the design point [m]": e - box,
                     "design point inside": e > box})
    return pd.DataFrame(rows).set_index("bounding box")


# --------------------------------------------------------------------------- one simulated case


def case_obstacle(b, *, offset=0.0, depth=None, face_x=FACE_X):
    """The study's obstacle: a box whose front face is ``face_x`` [m] ahead of the start, reaching
    ``b`` [m] across the path on its nearer side.

    The box is centred ``offset`` [m] to the left of the path (negative: right), so its half-width
    is ``b + |offset|``; ``depth`` [m] along the path defaults to its width (a cube, as the seed's
    Gazebo boxes).

    Parameters
    ----------
    b : float
        Distance [m] from the path to the box's nearer edge.
    offset : float
        Lateral shift [m] of the centre, positive to the left.
    depth : float, optional
        Depth [m] along the path; default the width.
    face_x : float
        Distance [m] from the start to the front face.
    """
    from ..world import Box

    half = float(b) + abs(float(offset))
    depth = 2.0 * half if depth is None else float(depth)
    return Box((face_x + 0.5 * depth, float(offset)), (depth, 2.0 * half))


def case_path(obstacle, *, run_out=RUN_OUT, points_per_m=InterpolationParams.points_per_m):
    """A straight path [m] from the origin along +x to ``run_out`` past ``obstacle``'s back
    (:func:`ppbook.lessons.straight_path`).

    Parameters
    ----------
    obstacle : Box
        The case's box (:func:`case_obstacle`).
    run_out : float
        Free path [m] behind the box.
    points_per_m : float
        Waypoint density (the seed's ``escala_npoints``).
    """
    back = obstacle.center[0] + 0.5 * obstacle.size[0]
    return straight_path(back + run_out, points_per_m)


def _check_variant(variant):
    require(variant in VARIANTS, f"variant must be one of {VARIANTS} (the replanner's rules), "
                                 f"got {variant!r}")


def simulate_case(b, d, *, offset=0.0, depth=None, alpha_deg=SEED_ALPHA_DEG, variant="seed",
                  params=None):
    """Simulate one case: ``pp.simulate(path, obstacles=[box], replan=True, detect_distance=d,
    front_window_deg=alpha_deg, variant=variant, **params)`` on an open plane. Returns the Run.

    Parameters
    ----------
    b : float
        Distance [m] from the path to the box's nearer edge (:func:`case_obstacle`).
    d : float
        Detection distance [m] (``detect_distance``).
    offset : float
        Lateral shift [m] of the box centre, positive to the left.
    depth : float, optional
        Box depth [m] along the path; default a cube.
    alpha_deg : float
        Front-window half-width [deg] (``front_window_deg``, at most 180).
    variant : {"seed", "ppbook"}
        The replanner's rules (``ReplannerParams.variant``), named explicitly by every study.
    params : dict, optional
        Further simulation parameters by name (unknown names are refused by ``simulate``).
    """
    from ..sim import simulate

    _check_variant(variant)
    ob = case_obstacle(b, offset=offset, depth=depth)
    return simulate(case_path(ob), obstacles=[ob], replan=True, detect_distance=float(d),
                    front_window_deg=float(alpha_deg), **{"variant": variant, **dict(params or {})})


def outcome(run) -> str:
    """One of :data:`OUTCOMES`: ``"avoided"`` (goal reached after going round the obstacle, no
    contact), ``"stopped"`` (a replanner or safety stop), ``"collided"``, ``"other"`` (time
    limit, left the map, goal without an avoidance).

    Parameters
    ----------
    run : Run
        A simulated case.
    """
    m = run.metrics
    if m["collided"]:
        return "collided"
    if m["reached_goal"] and m["obstacles_avoided"] >= 1:
        return "avoided"
    if m["stop_reason"] in _STOPPED:
        return "stopped"
    return "other"


def case_record(run) -> dict:
    """What a study keeps of one run: outcome, stop reason, the mode and the replanner's words at
    the stop, the mode-1 bearing [deg], clearance [m], deviation [m], time [s], rejoined.

    Parameters
    ----------
    run : Run
        A simulated case.
    """
    m, ev = run.metrics, run.events
    stops = ev[ev["event"] == "stop"] if len(ev) else ev
    mode1 = ev[ev["event"] == "mode1"] if len(ev) else ev
    return {"outcome": outcome(run), "stop_reason": m["stop_reason"],
            "stop_mode": int(stops["mode"].iloc[-1]) if len(stops) else -1,
            "stop_detail": str(stops["detail"].iloc[-1]) if len(stops) else "",
            "mode1_deg": float(mode1["angle_deg"].iloc[0]) if len(mode1) else math.nan,
            "min_clearance": float(m["min_clearance"]),
            "max_deviation": float(m["max_deviation_original"]),
            "time_to_goal": float(m["time_to_goal"]),
            "rejoined": bool(len(ev) and (ev["event"] == "rejoined").any())}


def _record(b, d, offset, depth, alpha_deg, variant, clearance):
    """One case's :func:`case_record` (a worker's task of :func:`records`)."""
    params = None if clearance is None else {"clearance": clearance}
    return case_record(simulate_case(b, d, offset=offset, depth=depth, alpha_deg=alpha_deg,
                                     variant=variant, params=params))


def _case_key(b, d, offset=0.0, depth=None, alpha_deg=SEED_ALPHA_DEG, variant="seed",
              clearance=None) -> tuple:
    _check_variant(variant)
    return (round(float(b), 9), round(float(d), 9), round(float(offset), 9),
            None if depth is None or not math.isfinite(depth) else round(float(depth), 9),
            round(float(alpha_deg), 9), variant,
            None if clearance is None else round(float(clearance), 9))


_RECORDS: dict = {}


def records(cases) -> list:
    """:func:`case_record` of each case ``(b, d, offset, depth, alpha_deg, variant, clearance)``:
    memoised per process, read back from the study cache (:func:`ppbook.sweeps.default_cache_dir`,
    keyed by the case and ppbook's source), the rest simulated in parallel on the shared pool.

    Parameters
    ----------
    cases : list of tuple
        Case keys, as :func:`simulated` builds them.

    Returns
    -------
    list of dict
    """
    from ..sweeps import compute, default_cache_dir, study_key

    missing = list(dict.fromkeys(k for k in cases if k not in _RECORDS))
    if missing:
        root = default_cache_dir()
        tasks = [(k, study_key(_record, k), {"case": repr(k)}) for k in missing]
        results, _ = compute(_record, tasks, cache_dir=None if root is None else root / "cases")
        _RECORDS.update((k, {name: math.nan if isinstance(v, float) and math.isnan(v) else v
                             for name, v in r.items()})     # NaN read back is math.nan again,
                        for k, r in zip(missing, results))  # as case_record writes it
    return [dict(_RECORDS[k]) for k in cases]


def simulated(b, d, *, offset=0.0, depth=None, alpha_deg=SEED_ALPHA_DEG, variant="seed",
              clearance=None) -> dict:
    """:func:`case_record` of :func:`simulate_case`, computed once (a case shared by two
    studies, asked for in fast and full mode or by another process, is simulated once:
    :func:`records`).

    Parameters
    ----------
    b, d, offset : float
        As :func:`simulate_case` [m].
    depth : float, optional
        Box depth [m]; default a cube.
    alpha_deg : float
        Front-window half-width [deg].
    variant : {"seed", "ppbook"}
        The replanner's rules.
    clearance : float, optional
        The replanner's safety bubble [m]; default ``ReplannerParams.clearance`` (0.25 m); 0 is
        the seed's ``encuentra_max`` (no bubble).
    """
    return records([_case_key(b, d, offset, depth, alpha_deg, variant, clearance)])[0]


# --------------------------------------------------------------------------- a study of cases


def _reason(row, bbox, clearance) -> str:
    """Why the seed's condition and the simulation disagree on one case, computed from its run
    and its numbers ("" when they agree)."""
    if row["agrees"]:
        return ""
    corner = math.degrees(math.atan2(row["b"], row["d"]))
    bubble = math.degrees(math.asin(min(1.0, clearance / math.hypot(row["d"], row["b"]))))
    low = corner + bubble
    if low >= row["alpha_deg"]:
        window = (f"window closed: corner at {corner:.1f}° + bubble {bubble:.1f}° = {low:.1f}° "
                  f"≥ α = {row['alpha_deg']:.0f}°")
    else:
        mid = math.radians(0.5 * (low + row["alpha_deg"]))
        lateral = row["d"] * math.sin(mid)
        side = ("behind the robot" if mid > 0.5 * math.pi else
                "beside the box" if lateral > row["b"] else "in front of its face")
        window = (f"opening {low:.1f}°-{row['alpha_deg']:.0f}° (corner {corner:.1f}° + bubble "
                  f"{bubble:.1f}°), mode-1 waypoint {lateral:.3f} m across vs b = {row['b']:.3f} m "
                  f"({side})")
    if math.isfinite(row["mode1_deg"]):
        window += (f"; the run's mode 1 turned {abs(row['mode1_deg']):.0f}° to the "
                   f"{'right' if row['mode1_deg'] < 0 else 'left'}")
    e = f"e = {row['e']:.3f} m" if math.isfinite(row["e"]) else "e infinite (α ≥ 90°)"
    if row["avoided"]:
        return (f"avoided although {e} ≤ {bbox:g} m: {window}; closest approach "
                f"{row['min_clearance']:.3f} m (robot centre to the box)")
    stop = (f"{row['stop_reason']} in mode {row['stop_mode']} ({row['stop_detail']})"
            if row["stop_mode"] >= 0 else f"{row['outcome']} ({row['stop_reason']})")
    return f"{stop} although {e} > {bbox:g} m: {window}"


def _kind(row) -> str:
    """A short class of the disagreement, for counting ("" when the case agrees)."""
    if row["agrees"]:
        return ""
    if row["avoided"]:
        return "avoided outside the condition"
    detail = str(row["stop_detail"]).removeprefix(f"{row['stop_reason']}: ")
    where = f" ({detail}, in mode {row['stop_mode']})" if row["stop_mode"] >= 0 else ""
    return f"not avoided inside the condition: {row['stop_reason']}{where}"


@dataclass(frozen=True, eq=False)
class CaseStudy:
    """Simulated cases against the seed's condition and ppbook's window condition.

    Attributes
    ----------
    name : str
        Which study (``"grid"``, ``"design"``, ``"family"``, ``"alpha"``).
    variant : str
        The replanner's rules the cases ran with.
    table : pandas.DataFrame
        One row per case, at full precision: ``b, d, offset`` [m], ``depth`` [m] (NaN: a cube),
        ``alpha_deg``, ``e`` [m], ``inside`` (the seed's e > bbox), ``window`` (the window
        condition), ``near_boundary`` (|e − bbox| < :data:`NEAR_BOUNDARY`), the
        :func:`case_record` columns, ``avoided``, ``collided``, ``agrees`` (the seed's prediction
        right), ``window_agrees``, ``kind`` and ``reason`` (computed from the run).
    bbox : float
        Bounding box [m] of the seed's condition.
    clearance : float
        The replanner's clearance [m] used by :func:`window_condition`.
    """

    name: str
    variant: str
    table: object
    bbox: float = BOUNDING_BOX
    clearance: float = 0.25

    @property
    def inside(self):
        """The cases inside the seed's condition."""
        return self.table[self.table["inside"]]

    @property
    def inside_avoided(self) -> Proportion:
        """Avoided cases among those inside the condition (a :class:`Proportion`)."""
        t = self.inside
        return Proportion(int(t["avoided"].sum()), max(len(t), 1))

    @property
    def outside_avoided(self) -> Proportion:
        """Avoided cases among those outside the condition (e ≤ bbox)."""
        t = self.table[~self.table["inside"]]
        return Proportion(int(t["avoided"].sum()), max(len(t), 1))

    @property
    def agreement(self) -> Proportion:
        """Cases whose outcome (avoided or not) the seed's condition predicts."""
        return Proportion(int(self.table["agrees"].sum()), len(self.table))

    @property
    def window_agreement(self) -> Proportion:
        """Cases whose outcome ppbook's window condition predicts."""
        return Proportion(int(self.table["window_agrees"].sum()), len(self.table))

    @property
    def failures(self):
        """Cases inside the seed's condition that were not avoided."""
        return self.table[self.table["inside"] & ~self.table["avoided"]]

    @property
    def disagreements(self):
        """The cases where the seed's condition is wrong, with the computed reason."""
        return self.table[~self.table["agrees"]]

    @property
    def window_disagreements(self):
        """The cases where ppbook's window condition is wrong."""
        return self.table[~self.table["window_agrees"]]

    def confusion(self):
        """Counts: rows the seed's prediction (inside / outside), columns the simulated outcome."""
        import pandas as pd

        t = self.table
        pred = np.where(t["inside"], f"e > {self.bbox:g} m (inside)",
                        f"e ≤ {self.bbox:g} m (outside)")
        return pd.crosstab(pd.Series(pred, name="seed's condition"),
                           pd.Categorical(t["outcome"], categories=OUTCOMES, ordered=True),
                           dropna=False).rename_axis(columns="simulated")

    def reasons(self):
        """How often each kind of disagreement occurs (a Series)."""
        return self.disagreements["kind"].value_counts().rename("cases")

    def near_boundary(self) -> dict:
        """Cases within :data:`NEAR_BOUNDARY` of the seed's boundary, and the inside cases'
        avoided share with them left out (a dict)."""
        t = self.table
        far = t[~t["near_boundary"] & t["inside"]]
        return {"cases": len(t), "near the boundary": int(t["near_boundary"].sum()),
                "inside avoided": self.inside_avoided,
                "inside avoided, near ones left out": Proportion(int(far["avoided"].sum()),
                                                                 max(len(far), 1))}


def run_cases(name, b, d, *, offset=0.0, depth=np.nan, alpha_deg=SEED_ALPHA_DEG, variant="seed",
              bbox=BOUNDING_BOX, clearance=None) -> CaseStudy:
    """Simulate the cases (b, d, offset, depth, alpha_deg broadcast together) with the replanner's
    ``variant`` rules and compare each outcome with both predictions. Returns a :class:`CaseStudy`.

    Parameters
    ----------
    name : str
        The study's name.
    b, d : array
        Edge distances and detection distances [m].
    offset : float or array
        Lateral shift [m] of each box centre.
    depth : float or array
        Box depths [m]; NaN: a cube.
    alpha_deg : float or array
        Front-window half-widths [deg].
    variant : {"seed", "ppbook"}
        The replanner's rules.
    bbox : float
        Bounding box [m] of the seed's condition.
    clearance : float, optional
        The replanner's safety bubble [m] (:func:`simulated`); default ppbook's 0.25 m.
    """
    import pandas as pd

    from ..replanner import ReplannerParams

    _check_variant(variant)
    b, d, off, depth, alpha_deg = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (
        b, d, offset, depth, alpha_deg)))
    bubble = clearance
    clearance = float(ReplannerParams.clearance if clearance is None else clearance)
    alpha = np.radians(alpha_deg)
    e = margin(d, b, alpha)
    table = pd.DataFrame({"b": b, "d": d, "offset": off, "depth": depth, "alpha_deg": alpha_deg,
                          "e": e, "inside": e > bbox,
                          "window": window_condition(d, b, alpha, clearance),
                          "near_boundary": np.abs(e - bbox) < NEAR_BOUNDARY})
    rows = records([_case_key(bk, dk, ok, None if np.isnan(hk) else hk, ak, variant, bubble)
                    for bk, dk, ok, hk, ak in zip(b, d, off, depth, alpha_deg)])
    table = pd.concat([table, pd.DataFrame(rows, index=table.index)], axis=1)
    table["avoided"] = table["outcome"] == "avoided"
    table["collided"] = table["outcome"] == "collided"
    table["agrees"] = table["inside"] == table["avoided"]
    table["window_agrees"] = table["window"] == table["avoided"]
    table["kind"] = table.apply(_kind, axis=1)
    table["reason"] = table.apply(_reason, axis=1, args=(bbox, clearance))
    return CaseStudy(name, variant, table, float(bbox), clearance)


def designed_grid(variant="seed") -> CaseStudy:
    """The designed grid: centred cubes, b in :data:`GRID_B` x d in :data:`GRID_D`, α = 45°.

    Parameters
    ----------
    variant : {"seed", "ppbook"}
        The replanner's rules.
    """
    B, D = np.meshgrid(GRID_B, GRID_D)
    return run_cases("grid", B.ravel(), D.ravel(), variant=variant)


def design_sweep(variant="seed", d=SEED_D, clearance=None) -> CaseStudy:
    """The seed's design distance: centred cubes, b in :data:`DESIGN_B`, d = 1.3 m, α = 45°.

    Parameters
    ----------
    variant : {"seed", "ppbook"}
        The replanner's rules.
    d : float
        Detection distance [m].
    clearance : float, optional
        The replanner's safety bubble [m]; default ppbook's 0.25 m (0: the seed's rule).
    """
    return run_cases("design", np.array(DESIGN_B), d, variant=variant, clearance=clearance)


def family_cases(n=FAMILY_N, seed=FAMILY_SEED, *, bbox=BOUNDING_BOX):
    """``n`` random cases inside the seed's condition, drawn on a 1 mm and 1° grid (so the values
    shown are the values simulated): b 0.05-1.25 m, d up to 2.5 m, α 30-60°, off-centre up to
    ±0.3 m, depth 0.2-1.5 m, kept when e > bbox. Returns a DataFrame (b, d, offset, depth,
    alpha_deg).

    Parameters
    ----------
    n : int
        Number of cases.
    seed : int
        numpy Generator seed.
    bbox : float
        Bounding box [m] of the condition the cases satisfy.
    """
    import pandas as pd

    require(isinstance(n, (int, np.integer)) and n >= 1,
            f"n must be a whole number >= 1, got {n!r}")
    rng = np.random.default_rng(seed)
    rows = []
    while len(rows) < n:
        b, d = rng.integers(50, 1251) / 1000, rng.integers(500, 2501) / 1000
        alpha = float(rng.integers(30, 61))
        off = rng.integers(-300, 301) / 1000
        depth = rng.integers(200, 1501) / 1000
        if float(margin(d, b, math.radians(alpha))) > bbox:
            rows.append((b, d, off, depth, alpha))
    return pd.DataFrame(rows, columns=["b", "d", "offset", "depth", "alpha_deg"])


def random_family(variant="seed", n=FAMILY_N, seed=FAMILY_SEED) -> CaseStudy:
    """The random held-out family (:func:`family_cases`) simulated.

    Parameters
    ----------
    variant : {"seed", "ppbook"}
        The replanner's rules.
    n : int
        Number of cases (the same in fast and full mode).
    seed : int
        numpy Generator seed.
    """
    c = family_cases(n, seed)
    return run_cases("family", c["b"], c["d"], offset=c["offset"], depth=c["depth"],
                     alpha_deg=c["alpha_deg"], variant=variant)


def alpha_sweep(variant="seed", d=SEED_D) -> CaseStudy:
    """The seed's 4.2.7 trade-off: centred cubes b in :data:`ALPHA_SWEEP_B` at d = 1.3 m, front
    windows of half-width :data:`ALPHA_SWEEP_DEG` (15° to the whole scan).

    Parameters
    ----------
    variant : {"seed", "ppbook"}
        The replanner's rules.
    d : float
        Detection distance [m].
    """
    A, B = np.meshgrid(ALPHA_SWEEP_DEG, ALPHA_SWEEP_B)
    return run_cases("alpha", B.ravel(), d, alpha_deg=A.ravel(), variant=variant)


def alpha_summary(study: CaseStudy):
    """Per b of an :func:`alpha_sweep`: the narrowest window the condition admits, the narrowest
    that avoids, whether the sweep's narrowest window fails while some wider one goes round, and
    the deviation at each α. A DataFrame.

    Parameters
    ----------
    study : CaseStudy
        :func:`alpha_sweep`.
    """
    import pandas as pd

    rows = []
    for b, g in study.table.groupby("b"):
        g = g.sort_values("alpha_deg")
        ok = g[g["avoided"]]
        first = float(ok["alpha_deg"].min()) if len(ok) else math.nan
        row = {"b [m]": b, "condition's narrowest α [deg]": math.degrees(float(min_window(
                   b, float(g["d"].iloc[0]), study.bbox))),
               "narrowest α avoided [deg]": first,
               "narrowest swept α fails, a wider one avoids": bool(
                   len(ok) > 0 and not g["avoided"].iloc[0])}
        for _, r in g.iterrows():
            row[f"deviation at {r['alpha_deg']:.0f}° [m]"] = (r["max_deviation"] if r["avoided"]
                                                              else math.nan)
        rows.append(row)
    return pd.DataFrame(rows).set_index("b [m]")


def knife_edge(studies, nudge=NUDGE):
    """Re-simulate every failure inside the seed's condition at (b + nudge, d − nudge) and
    (b − nudge, d + nudge) and say whether its outcome changes. Returns a DataFrame.

    Parameters
    ----------
    studies : iterable of CaseStudy
        The studies whose failures are checked.
    nudge : float
        The step [m] (the last digit of the shown values).
    """
    import pandas as pd

    rows = []
    for s in studies:
        for _, r in s.failures.iterrows():
            depth = None if np.isnan(r["depth"]) else r["depth"]
            moved = [simulated(r["b"] + sb * nudge, r["d"] - sb * nudge, offset=r["offset"],
                               depth=depth, alpha_deg=r["alpha_deg"], variant=s.variant)["outcome"]
                     for sb in (1, -1)]
            rows.append({"study": s.name, "rules": s.variant, "b [m]": r["b"], "d [m]": r["d"],
                         "α [deg]": r["alpha_deg"], "outcome": r["outcome"],
                         f"at b+{nudge * 1e3:.0f} mm, d−{nudge * 1e3:.0f} mm": moved[0],
                         f"at b−{nudge * 1e3:.0f} mm, d+{nudge * 1e3:.0f} mm": moved[1],
                         "changes": any(m != r["outcome"] for m in moved)})
    return pd.DataFrame(rows, columns=["study", "rules", "b [m]", "d [m]", "α [deg]", "outcome",
                                       f"at b+{nudge * 1e3:.0f} mm, d−{nudge * 1e3:.0f} mm",
                                       f"at b−{nudge * 1e3:.0f} mm, d+{nudge * 1e3:.0f} mm",
                                       "changes"])


@dataclass(frozen=True, eq=False)
class Studies:
    """Every study of notebook 03 under one rule set (:func:`run_studies`).

    Attributes
    ----------
    variant : str
    grid, design, family, alpha : CaseStudy
    """

    variant: str
    grid: CaseStudy
    design: CaseStudy
    family: CaseStudy
    alpha: CaseStudy

    def __iter__(self):
        return iter((self.grid, self.design, self.family, self.alpha))


def run_studies(variant="seed") -> Studies:
    """The designed grid, the design sweep, the random family and the α sweep under ``variant``.

    Parameters
    ----------
    variant : {"seed", "ppbook"}
        The replanner's rules.
    """
    return Studies(variant, designed_grid(variant), design_sweep(variant), random_family(variant),
                   alpha_sweep(variant))


def design_table(seed: Studies, ppbook: Studies):
    """The design sweep (d = 1.3 m) case by case: b [m], e [m], both predictions and the outcome
    and stop reason under each rule set. A DataFrame.

    Parameters
    ----------
    seed, ppbook : Studies
        :func:`run_studies` with ``"seed"`` and ``"ppbook"``.
    """
    import pandas as pd

    t = seed.design.table
    out = pd.DataFrame({"b [m]": t["b"], "e [m]": t["e"], "seed: e > 0.5 m": t["inside"],
                        "window condition": t["window"]})
    for s in (seed, ppbook):
        out[f"outcome ({s.variant})"] = s.design.table["outcome"]
        out[f"stop reason ({s.variant})"] = s.design.table["stop_reason"]
    return out


def near_boundary_table(seed: Studies, ppbook: Studies):
    """The random family's cases near the seed's boundary, and its inside share with and without
    them, for both rule sets (:meth:`CaseStudy.near_boundary`). A DataFrame of text.

    Parameters
    ----------
    seed, ppbook : Studies
        :func:`run_studies` with ``"seed"`` and ``"ppbook"``.
    """
    import pandas as pd

    return pd.DataFrame({f"rules: {s.variant}": {k: str(v) for k, v in
                                                 s.family.near_boundary().items()}
                         for s in (seed, ppbook)})


def summary_table(seed: Studies, ppbook: Studies):
    """The main measures side by side for both rule sets (shares with their Wilson intervals
    where the cases are random). A DataFrame.

    Parameters
    ----------
    seed, ppbook : Studies
        :func:`run_studies` with ``"seed"`` and ``"ppbook"``.
    """
    import pandas as pd

    def pct(p: Proportion, sampled=False):
        text = f"{p.successes}/{p.trials} = {100 * p.value:.0f} %"
        if sampled:
            lo, hi = p.interval
            text += f" ({100 * lo:.0f}-{100 * hi:.0f} %)"
        return text

    rows = {}
    for s in (seed, ppbook):
        design_in = s.design.table[s.design.table["b"] < max_edge_distance(SEED_D, math.pi / 4)]
        rows[f"rules: {s.variant}"] = {
            "d = 1.3 m: b < 0.8 m avoided": pct(Proportion(int(design_in["avoided"].sum()),
                                                           len(design_in))),
            "grid: inside avoided": pct(s.grid.inside_avoided),
            "grid: outside avoided": pct(s.grid.outside_avoided),
            "grid: seed's condition predicts": pct(s.grid.agreement),
            "grid: window condition predicts": pct(s.grid.window_agreement),
            "family: inside avoided (95 % CI)": pct(s.family.inside_avoided, True),
            "family: window condition predicts (95 % CI)": pct(s.family.window_agreement, True),
        }
    return pd.DataFrame(rows)


def wrapped(frame, precision=3):
    """A table whose long text cells wrap inside the output area (a pandas Styler, numbers to
    ``precision`` decimals, text left-aligned).

    Parameters
    ----------
    frame : pandas.DataFrame
        The table.
    precision : int
        Decimals of the numbers shown.
    """
    return (frame.style.format(precision=precision)
            .set_properties(**{"white-space": "normal", "text-align": "left",
                               "vertical-align": "top"}))


#: ppbook's departures from the seed that matter to notebook 03's cases
DEPARTURES = ("replanner_variant", "gap_bubble", "detection_rule", "mode2_segment_length",
              "mode2_cap", "collision_monitor", "speeds")


def departures(keys=DEPARTURES):
    """The rows of :func:`ppbook.lessons.departures_table` that matter here (those recorded),
    with the columns a student needs, wrapped to the output area.

    Parameters
    ----------
    keys : sequence of str
        Departure keys (:mod:`ppbook.departures`).
    """
    from . import departures_table

    table = departures_table()
    rows = [k for k in keys if k in table.index]
    return wrapped(table.loc[rows, ["rule", "the seed", "ppbook", "the seed's behaviour back"]])


# --------------------------------------------------------------------------- findings


def _share(df, column="avoided"):
    return float(df[column].mean()) if len(df) else math.nan


def _spearman(x, y) -> float:
    """Spearman's rank correlation (average ranks for ties); NaN with fewer than 3 points."""
    import pandas as pd

    if len(x) < 3:
        return math.nan
    rx, ry = pd.Series(x).rank().to_numpy(), pd.Series(y).rank().to_numpy()
    if rx.std() == 0 or ry.std() == 0:
        return math.nan
    return float(np.corrcoef(rx, ry)[0, 1])


def findings(seed: Studies | None = None, ppbook: Studies | None = None, edge=None,
             bare: CaseStudy | None = None):
    """Notebook 03's findings table, from its studies (computed when None; the same data in
    fast and full mode).

    Parameters
    ----------
    seed, ppbook : Studies, optional
        :func:`run_studies` under the seed's and ppbook's replanner rules.
    edge : pandas.DataFrame, optional
        :func:`knife_edge` of both rule sets' grid, design and family studies.
    bare : CaseStudy, optional
        :func:`design_sweep` with the seed's rules and ``clearance=0`` (no safety bubble).

    Returns
    -------
    FindingsTable
    """
    seed = run_studies("seed") if seed is None else seed
    ppbook = run_studies("ppbook") if ppbook is None else ppbook
    require(seed.variant == "seed" and ppbook.variant == "ppbook",
            f"findings takes the seed's studies first and ppbook's second, got {seed.variant!r} "
            f"and {ppbook.variant!r}")
    if edge is None:
        edge = knife_edge([*list(seed)[:3], *list(ppbook)[:3]])
    bare = design_sweep("seed", clearance=0.0) if bare is None else bare
    c = _CLAIM
    out = []

    g = avoidance_geometry()
    out.append(c["d_min"].test(abs(g.min_detect_distance - 1.0) < 1e-9 and g.feasible,
                               f"d_min = {g.min_detect_distance:.3f} m; e(1.3 m) = {g.e:.3f} m "
                               f"> 0.5 m"))
    b_max = g.max_edge_distance
    for key, t in (("design_point", seed.design.table),
                   ("design_point_ppbook", ppbook.design.table),
                   ("design_point_no_bubble", bare.table)):
        admitted = t[t["b"] < b_max]
        beyond = t[(t["b"] > b_max) & t["avoided"]]
        largest = f"{t.loc[t['avoided'], 'b'].max():.2f} m" if t["avoided"].any() else "none"
        stops = ", ".join(sorted(set(admitted.loc[~admitted["avoided"], "stop_reason"])))
        out.append(c[key].test(
            _share(admitted), f"{int(admitted['avoided'].sum())} of {len(admitted)} boxes with "
            f"b < {b_max:.2f} m avoided" + (f" (the others: {stops})" if stops else "")
            + f"; largest b avoided {largest}; "
            f"{len(beyond)} of {int((t['b'] > b_max).sum())} wider ones avoided too"))
    for s in (seed, ppbook):
        suffix = "" if s.variant == "seed" else "_ppbook"
        p = s.grid.inside_avoided
        out.append(c["inside_grid" + suffix].test(
            p.value, f"{p.successes} of {p.trials} cells avoided; the failures: "
            + (", ".join(f"b = {r.b:.2f}, d = {r.d:.2f} m ({r.stop_reason})"
                         for r in s.grid.failures.itertuples()) or "none")))
    for s in (seed, ppbook):
        suffix = "" if s.variant == "seed" else "_ppbook"
        near = s.family.near_boundary()
        out.append(c["inside_random" + suffix].test(
            s.family.inside_avoided, f"{near['near the boundary']} of {near['cases']} cases within "
            f"{100 * NEAR_BOUNDARY:.0f} cm of the boundary; without them "
            f"{near['inside avoided, near ones left out']}"))

    a = alpha_summary(seed.alpha)
    narrow_ok = bool(a["narrowest swept α fails, a wider one avoids"].all())
    out.append(c["narrow_window"].test(narrow_ok, "; ".join(
        f"b = {b:.2f} m: narrowest avoided {first:.0f}° (condition {cond:.1f}°)"
        for b, first, cond in zip(a.index, a["narrowest α avoided [deg]"],
                                  a["condition's narrowest α [deg]"]))))
    at = seed.alpha.table[seed.alpha.table["avoided"]]
    rho = _spearman(at["alpha_deg"], at["max_deviation"])
    out.append(c["wide_deviates"].test(
        rho if math.isfinite(rho) else -1.0,
        f"over {len(at)} avoided runs; deviation {at['max_deviation'].min():.2f}-"
        f"{at['max_deviation'].max():.2f} m" if len(at) else "no run avoided", fmt="{:.2f}"))
    wide = seed.alpha.table[seed.alpha.table["alpha_deg"] >= 90]
    lost = wide[~wide["rejoined"]]
    out.append(c["wide_loses_path"].test(
        len(lost), f"of {len(wide)} wide-window runs; largest deviation "
        f"{wide['max_deviation'].max():.2f} m" + (
            "; " + ", ".join(sorted(set(lost["stop_reason"]))) if len(lost) else ""),
        fmt="{:.0f}"))

    yaml_dmin = float(min_detect_distance(SEED_B, math.pi / 4, YAML_BOUNDING_BOX))
    yaml_bmax = float(max_edge_distance(SEED_D, math.pi / 4, YAML_BOUNDING_BOX))
    out.append(c["yaml_footprint"].test(
        abs(yaml_dmin - 1.5) < 1e-9 and SEED_D < yaml_dmin,
        f"d_min = {yaml_dmin:.2f} m for b = 0.5 m; at d = 1.3 m it admits b < {yaml_bmax:.2f} m"))

    p = seed.grid.outside_avoided
    out.append(c["conservative"].test(p.value, f"{p.successes} of {p.trials} cells avoided"))
    pg = ppbook.grid.window_agreement
    out.append(c["window_grid"].test(pg.value, f"{pg.successes} of {pg.trials} cells; the seed's "
                                               f"condition {ppbook.grid.agreement.successes} of "
                                               f"{ppbook.grid.agreement.trials}"))
    out.append(c["window_random"].test(ppbook.family.window_agreement,
                                       f"the seed's condition {ppbook.family.agreement}"))
    changed = int(edge["changes"].sum()) if len(edge) else 0
    out.append(c["knife_edge"].test(changed == 0, f"{changed} of {len(edge)} failures change"))
    collisions = {s.variant: sum(int(st.table["collided"].sum()) for st in s)
                  for s in (seed, ppbook)}
    cases = sum(len(st.table) for s in (seed, ppbook) for st in s)
    out.append(c["no_collision"].test(sum(collisions.values()) == 0,
                                      f"{collisions['seed']} (seed's rules) + "
                                      f"{collisions['ppbook']} "
                                      f"(ppbook's) collisions in {cases} cases"))
    return findings_table(out)


__all__ = ["alpha_summary", "alpha_sweep", "ALPHA_SWEEP_B", "ALPHA_SWEEP_DEG",
           "avoidance_geometry", "AvoidanceGeometry", "BOUNDING_BOX", "case_obstacle",
           "case_path", "case_record", "CaseStudy", "CLAIMS", "condition_table",
           "DEPARTURES", "departures", "DESIGN_B", "design_reading", "design_sweep",
           "design_table", "designed_grid", "family_cases", "FAMILY_N", "findings",
           "GRID_B", "GRID_D", "knife_edge", "margin", "max_edge_distance",
           "min_detect_distance", "min_window", "mode1_opening", "near_boundary_table",
           "outcome", "OUTCOMES", "random_family", "records", "run_cases", "run_studies",
           "simulate_case", "simulated", "Studies", "summary_table", "VARIANTS",
           "window_condition", "wrapped", "YAML_BOUNDING_BOX"]
