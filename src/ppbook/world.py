"""The world the robot drives in: a GridMap plus obstacles the planner does not know.

The seed's Gazebo world had the map's walls (known to the planner through the costmap) and
boxes dropped in front of the robot during a run (unknown to it; sections 4.2, 6 and 7).
:class:`Box` and :class:`Cylinder` are those obstacles, each optionally appearing at a time.
:class:`World` answers the two questions the loop and the metrics ask, against both kinds at
once: does the footprint touch an obstacle (:meth:`World.collides`), and how far is a point from
the nearest one (:meth:`World.clearance`, the one definition of clearance in ppbook: exact
Euclidean distance to an occupied cell's square or to an obstacle's outline, 0 inside).

A map's static part (occupied cells, distance transform, KD-tree) is built once per GridMap
and shared by every World on it (:func:`static_map`), so many runs on one map pay it once.

>>> import ppbook as pp
>>> w = pp.World(obstacles=[pp.Box((1.0, 0.0), (0.2, 0.2))])
>>> w.collides(0.9, 0.0, 0.0), w.collides(0.5, 0.0, 0.0)
(True, False)
>>> float(w.clearance([[0.5, 0.0]])[0])
0.4
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError, finite_numbers, is_finite_number, require

#: occupancy values >= this count as obstacles (costmap_2d's lethal_cost_threshold, as the planner)
OCCUPIED = 100
#: slack [m] of :meth:`World.collides`' culling of far obstacles (chosen again every half of it)
NEAR_MARGIN = 0.5


def _point(value, name) -> tuple[float, float]:
    return finite_numbers(value, 2, f"{name} must be two finite numbers (x, y) [m], got {value!r}")


def _appear_at(value):
    if value is None:
        return None
    require(is_finite_number(value) and float(value) >= 0,
            f"appear_at must be None (present from the start) or a time >= 0 [s], got {value!r}")
    return float(value)


@dataclass(frozen=True)
class Box:
    """A rectangular obstacle unknown to the planner (the seed's Gazebo boxes).

    Parameters
    ----------
    center : (x, y)
        Centre [m] in the world frame.
    size : (w, h)
        Side lengths [m] along the box's own x and y axes (before ``yaw``).
    yaw : float
        Rotation [rad] counter-clockwise.
    appear_at : float or None
        Time [s] at which it appears; None: present from the start.
    """

    center: tuple
    size: tuple
    yaw: float = 0.0
    appear_at: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "center", _point(self.center, "Box center"))
        size = _point(self.size, "Box size")
        require(size[0] > 0 and size[1] > 0, f"Box size must be positive (w, h) [m], got {self.size!r}")
        object.__setattr__(self, "size", size)
        require(is_finite_number(self.yaw), f"Box yaw must be a finite angle [rad], got {self.yaw!r}")
        object.__setattr__(self, "yaw", float(self.yaw))
        object.__setattr__(self, "appear_at", _appear_at(self.appear_at))

    def present(self, t: float) -> bool:
        """Whether the obstacle exists at time ``t`` [s]."""
        return self.appear_at is None or t >= self.appear_at

    @property
    def bounding_radius(self) -> float:
        """Radius [m] of the circle around the box."""
        return 0.5 * math.hypot(*self.size)

    def _local(self, points):
        p = np.atleast_2d(np.asarray(points, dtype=float)) - self.center
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return np.column_stack([c * p[:, 0] + s * p[:, 1], -s * p[:, 0] + c * p[:, 1]])

    def distance(self, points) -> np.ndarray:
        """Distance (m,) [m] from world points (m, 2) to the box, 0 inside."""
        q = np.abs(self._local(points)) - 0.5 * np.asarray(self.size)
        q = np.maximum(q, 0.0)
        return np.hypot(q[:, 0], q[:, 1])

    def corners(self) -> np.ndarray:
        """World corners (4, 2) [m], counter-clockwise."""
        from .geometry import robot_to_world

        hx, hy = 0.5 * self.size[0], 0.5 * self.size[1]
        return robot_to_world([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]], (*self.center, self.yaw))


@dataclass(frozen=True)
class Cylinder:
    """A round obstacle unknown to the planner.

    Parameters
    ----------
    center : (x, y)
        Centre [m].
    radius : float
        [m], > 0.
    appear_at : float or None
        Time [s] at which it appears; None: present from the start.
    """

    center: tuple
    radius: float
    appear_at: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "center", _point(self.center, "Cylinder center"))
        require(is_finite_number(self.radius) and float(self.radius) > 0,
                f"Cylinder radius must be a positive number [m], got {self.radius!r}")
        object.__setattr__(self, "radius", float(self.radius))
        object.__setattr__(self, "appear_at", _appear_at(self.appear_at))

    def present(self, t: float) -> bool:
        """Whether the obstacle exists at time ``t`` [s]."""
        return self.appear_at is None or t >= self.appear_at

    @property
    def bounding_radius(self) -> float:
        return self.radius

    def distance(self, points) -> np.ndarray:
        """Distance (m,) [m] from world points (m, 2) to the cylinder, 0 inside."""
        p = np.atleast_2d(np.asarray(points, dtype=float)) - self.center
        return np.maximum(np.hypot(p[:, 0], p[:, 1]) - self.radius, 0.0)


OBSTACLE_TYPES = (Box, Cylinder)


def check_obstacles(obstacles) -> tuple:
    """``obstacles`` as a tuple of Box / Cylinder, or a ParameterError naming the bad item.

    Parameters
    ----------
    obstacles : Box, Cylinder, iterable of them, or None
        One obstacle, several, or None (no obstacles).
    """
    if obstacles is None:
        return ()
    if isinstance(obstacles, OBSTACLE_TYPES):
        return (obstacles,)
    try:
        items = tuple(obstacles)
    except TypeError:
        raise ParameterError(f"obstacles must be a list of pp.Box / pp.Cylinder, got "
                             f"{obstacles!r}") from None
    for k, ob in enumerate(items):
        require(isinstance(ob, OBSTACLE_TYPES),
                f"obstacles[{k}] is {ob!r}; each obstacle must be a pp.Box(center, size) or a "
                f"pp.Cylinder(center, radius)")
    return items


def avoidance_margin(d, b, alpha):
    """The seed's free space beside an obstacle, e = d·tan(alpha) − b [m] (section 4.2.8, fig. 4.6).

    Parameters
    ----------
    d : float or array
        Distance [m] from the robot to the obstruction point when it is detected.
    b : float or array
        Distance [m] from the obstruction point on the path to the obstacle's edge (a box's corner).
    alpha : float or array
        Half-width [rad] of the front scan window (the seed's 45° = pi/4).

    The seed requires e > bounding box (0.5 m); with alpha = 45° and b = 0.5 m that is d > 1 m,
    and it uses d = 1.3 m.

    >>> round(float(avoidance_margin(1.3, 0.5, math.pi / 4)), 6)
    0.8
    """
    return np.asarray(d, dtype=float) * np.tan(np.asarray(alpha, dtype=float)) - np.asarray(b, dtype=float)


# --------------------------------------------------------------------------- the static part


class StaticMap:
    """A GridMap's obstacle geometry, built once (use :func:`static_map`).

    Attributes
    ----------
    occupied : np.ndarray of bool (rows, cols)
        Cells with occupancy >= :data:`OCCUPIED`.
    free_cells : np.ndarray of float (rows, cols)
        Distance in cells from each cell centre to the nearest occupied cell centre (inf on a map
        without obstacles); the lidar uses it to skip free space.
    """

    def __init__(self, gridmap):
        from scipy import ndimage

        self.gridmap = gridmap
        self.res = float(gridmap.resolution)
        ox, oy, oyaw = gridmap.origin
        self.ox, self.oy, self.oyaw = float(ox), float(oy), float(oyaw)
        self.c, self.s = math.cos(oyaw), math.sin(oyaw)
        self.occupied = np.asarray(gridmap.occupancy) >= OCCUPIED
        self.rows, self.cols = self.occupied.shape
        self.any = bool(self.occupied.any())
        self.free_cells = (ndimage.distance_transform_edt(~self.occupied) if self.any
                           else np.full(self.occupied.shape, np.inf))
        self._edt_m = (self.free_cells * self.res).tolist()
        self._distance = None
        self._rays = None

    def ray_grids(self):
        """(walls uint8, leap [cells]) for the lidar's ray walk, built once: a ray in a cell may
        leap the cell centre's distance to the nearest wall centre less √2 without meeting a wall."""
        if self._rays is None:
            free = np.where(np.isfinite(self.free_cells), self.free_cells, 1e9)
            self._rays = (np.ascontiguousarray(self.occupied, dtype=np.uint8),
                          np.ascontiguousarray(np.maximum(free - math.sqrt(2.0), 0.0)))
        return self._rays

    def to_grid(self, x, y):
        """World point -> metres in the map frame (origin at the lower-left cell corner)."""
        dx, dy = x - self.ox, y - self.oy
        return self.c * dx + self.s * dy, -self.s * dx + self.c * dy

    def inside(self, x, y) -> bool:
        gx, gy = self.to_grid(x, y)
        return 0.0 <= gx < self.cols * self.res and 0.0 <= gy < self.rows * self.res

    def distances(self, points) -> np.ndarray:
        """Clearance (m,) [m]: :class:`ppbook.costmap.ObstacleDistance` (built on first use)."""
        if self._distance is None:
            from .costmap import ObstacleDistance

            self._distance = ObstacleDistance(self.gridmap, occupied=OCCUPIED)
        return self._distance(points)

    def suspects(self, x, y, footprint) -> np.ndarray:
        """Bool (n,): the points (x, y) (n,) [m] where :meth:`inside` may be False or
        :meth:`collides` may be True for ``footprint`` (off or near the map's edge, or nearer a
        wall than the cell-distance shortcut of :meth:`collides` allows, less a cell's margin)."""
        dx, dy = x - self.ox, y - self.oy
        gx, gy = self.c * dx + self.s * dy, -self.s * dx + self.c * dy
        m = 1e-9 + 2.0 * self.res
        width, height = self.cols * self.res, self.rows * self.res
        out = ~((gx >= m) & (gx < width - m) & (gy >= m) & (gy < height - m))
        if self.any:
            col = np.clip((gx // self.res).astype(int), 0, self.cols - 1)
            row = np.clip((gy // self.res).astype(int), 0, self.rows - 1)
            near = footprint.radius + self.res * math.sqrt(2.0) + 2.0 * self.res
            out |= self.free_cells[row, col] * self.res <= near
        return out

    def collides(self, x, y, yaw, footprint) -> bool:
        """Whether ``footprint`` at (x, y, yaw) overlaps an occupied cell (touching counts)."""
        if not self.any:
            return False
        res = self.res
        gx, gy = self.to_grid(x, y)
        col, row = int(gx // res), int(gy // res)
        if (0 <= row < self.rows and 0 <= col < self.cols
                and self._edt_m[row][col] > footprint.radius + res * math.sqrt(2.0)):
            return False
        reach = int(math.ceil(footprint.radius / res)) + 1
        r0, r1 = max(0, row - reach), min(self.rows, row + reach + 1)
        c0, c1 = max(0, col - reach), min(self.cols, col + reach + 1)
        rr, cc = np.nonzero(self.occupied[r0:r1, c0:c1])
        if len(rr) == 0:
            return False
        qx = (cc + c0 + 0.5) * res - gx
        qy = (rr + r0 + 0.5) * res - gy
        return footprint.touches_squares(qx, qy, 0.5 * res, yaw - self.oyaw)


_STATIC = weakref.WeakKeyDictionary()


def static_map(gridmap) -> StaticMap:
    """The :class:`StaticMap` of ``gridmap``, built on the first call and cached with the map.

    Parameters
    ----------
    gridmap : GridMap
        The static map (the cache holds it weakly: identity, not contents, is the key).
    """
    cached = _STATIC.get(gridmap)
    if cached is None:
        cached = _STATIC[gridmap] = StaticMap(gridmap)
    return cached


# --------------------------------------------------------------------------- the footprint


class Footprint:
    """The robot's collision shape: the Burger's rectangle or its circumscribed circle."""

    def __init__(self, robot):
        self.model = robot.footprint_model
        self.hx, self.hy = 0.5 * robot.footprint_length, 0.5 * robot.footprint_width
        self.radius = robot.circumscribed_radius

    def touches_squares(self, qx, qy, h, yaw) -> bool:
        """Whether squares of half-side ``h`` centred at (qx, qy) (robot-centred, unrotated frame)
        touch the footprint rotated by ``yaw`` (separating-axis test)."""
        if self.model == "circle":
            ex = np.maximum(np.abs(qx) - h, 0.0)
            ey = np.maximum(np.abs(qy) - h, 0.0)
            return bool(np.any(ex * ex + ey * ey <= self.radius ** 2))
        u = (math.cos(yaw), math.sin(yaw))
        v = (-u[1], u[0])
        sep = np.zeros(len(qx), dtype=bool)
        for n in ((1.0, 0.0), (0.0, 1.0), u, v):
            rect = self.hx * abs(u[0] * n[0] + u[1] * n[1]) + self.hy * abs(v[0] * n[0] + v[1] * n[1])
            sq = h * (abs(n[0]) + abs(n[1]))
            sep |= np.abs(qx * n[0] + qy * n[1]) > rect + sq
        return bool(np.any(~sep))

    def touches(self, obstacle, x, y, yaw) -> bool:
        """Whether the footprint at (x, y, yaw) touches ``obstacle`` (Box or Cylinder)."""
        cx, cy = obstacle.center
        if math.hypot(cx - x, cy - y) > self.radius + obstacle.bounding_radius:
            return False
        if isinstance(obstacle, Cylinder):
            c, s = math.cos(yaw), math.sin(yaw)
            lx, ly = c * (cx - x) + s * (cy - y), -s * (cx - x) + c * (cy - y)
            if self.model == "circle":
                return math.hypot(lx, ly) <= self.radius + obstacle.radius
            ex, ey = max(abs(lx) - self.hx, 0.0), max(abs(ly) - self.hy, 0.0)
            return ex * ex + ey * ey <= obstacle.radius ** 2
        if self.model == "circle":
            return float(obstacle.distance([[x, y]])[0]) <= self.radius
        # two rectangles: separating axes are the four edge normals
        bx, by = 0.5 * obstacle.size[0], 0.5 * obstacle.size[1]
        dx, dy = cx - x, cy - y
        axes_r = ((math.cos(yaw), math.sin(yaw)), (-math.sin(yaw), math.cos(yaw)))
        axes_b = ((math.cos(obstacle.yaw), math.sin(obstacle.yaw)),
                  (-math.sin(obstacle.yaw), math.cos(obstacle.yaw)))
        for n in (*axes_r, *axes_b):
            ra = (self.hx * abs(n[0] * axes_r[0][0] + n[1] * axes_r[0][1])
                  + self.hy * abs(n[0] * axes_r[1][0] + n[1] * axes_r[1][1]))
            rb = (bx * abs(n[0] * axes_b[0][0] + n[1] * axes_b[0][1])
                  + by * abs(n[0] * axes_b[1][0] + n[1] * axes_b[1][1]))
            if abs(dx * n[0] + dy * n[1]) > ra + rb:
                return False
        return True


# --------------------------------------------------------------------------- the world


class World:
    """A GridMap (optional) plus obstacles unknown to the planner, with one collision check and
    one clearance definition against both.

    Parameters
    ----------
    gridmap : GridMap, optional
        The static map (walls the planner knows); None is an open plane.
    obstacles : sequence of Box / Cylinder
        Obstacles the planner does not know, each present from its ``appear_at`` on.
    robot : RobotParams, optional
        Gives the footprint; default the Burger.
    """

    def __init__(self, gridmap=None, obstacles=(), robot=None):
        """Check the obstacles and prepare the map's geometry once.

        Parameters
        ----------
        gridmap, obstacles, robot
            As in the class docstring.
        """
        from .robot import RobotParams

        self.gridmap = gridmap
        self.obstacles = check_obstacles(obstacles)
        self.robot = robot if robot is not None else RobotParams()
        self.footprint = Footprint(self.robot)
        self.static = static_map(gridmap) if gridmap is not None else None
        ob = self.obstacles
        self._centres = np.array([o.center for o in ob], dtype=float).reshape(-1, 2)
        self._reach = np.array([self.footprint.radius + o.bounding_radius for o in ob])
        self._anchor, self._near = None, ()

    def present(self, t: float) -> tuple:
        """The obstacles that exist at time ``t`` [s]."""
        return tuple(ob for ob in self.obstacles if ob.present(t))

    def inside(self, x, y) -> bool:
        """Whether (x, y) [m] lies on the map (always True without a map)."""
        return self.static is None or self.static.inside(x, y)

    def collides(self, x, y, yaw, t: float = math.inf) -> bool:
        """Whether the footprint at (x, y, yaw) touches a wall or an obstacle present at ``t`` [s]."""
        if self.static is not None and self.static.collides(x, y, yaw, self.footprint):
            return True
        if not self.obstacles:
            return False
        near = self._nearby(x, y)
        return bool(near) and any(self.footprint.touches(ob, x, y, yaw) for ob in near
                                  if ob.present(t))

    def first_hit(self, x, y, yaw, t):
        """The first of the poses (x, y, yaw) (n,) [m, m, rad] at times ``t`` (n,) [s] at which
        the loop's checks end a run, as (index, ``"left_map"`` or ``"collision"``), or None.

        The answer of :meth:`inside` and :meth:`collides` called pose after pose: both are
        called only at the poses a vectorised test cannot clear (near a wall cell, an obstacle
        or the map's edge; the test keeps a margin, so it clears no pose they would stop).
        """
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        suspect = np.zeros(len(x), dtype=bool)
        if self.static is not None:
            suspect |= self.static.suspects(x, y, self.footprint)
        if self.obstacles:
            d = np.hypot(x[:, None] - self._centres[:, 0], y[:, None] - self._centres[:, 1])
            suspect |= np.any(d <= self._reach + 1e-9, axis=1)
        for k in np.flatnonzero(suspect).tolist():
            xk, yk = float(x[k]), float(y[k])
            if not self.inside(xk, yk):
                return k, "left_map"
            if self.collides(xk, yk, float(yaw[k]), float(t[k])):
                return k, "collision"
        return None

    def _nearby(self, x, y) -> tuple:
        """The obstacles whose bounding circle may reach the footprint at (x, y), in their order.

        They are those within the footprint's and their own bounding radii plus
        :data:`NEAR_MARGIN` of an anchor point, chosen again (vectorised) once (x, y) is more
        than half that margin from it: the robot moves millimetres a tick, so most ticks test
        no obstacle at all, and no obstacle the exact test could find touching is left out.
        """
        a = self._anchor
        if a is None or math.hypot(x - a[0], y - a[1]) > 0.5 * NEAR_MARGIN:
            self._anchor = (x, y)
            d = np.hypot(self._centres[:, 0] - x, self._centres[:, 1] - y)
            self._near = tuple(self.obstacles[k] for k in
                               np.flatnonzero(d <= self._reach + NEAR_MARGIN))
        return self._near

    def clearance(self, points, t=None) -> np.ndarray:
        """Distance (m,) [m] from world points (m, 2) to the nearest wall cell or obstacle.

        ``t`` (scalar or (m,) times [s]) counts only the obstacles present then; None counts all.
        +inf in an empty world.
        """
        p = np.atleast_2d(np.asarray(points, dtype=float))
        d = self.static.distances(p) if self.static is not None else np.full(len(p), np.inf)
        if self.obstacles:
            tt = np.broadcast_to(np.inf if t is None else np.asarray(t, dtype=float), (len(p),))
            for ob in self.obstacles:
                dob = ob.distance(p)
                if ob.appear_at is not None:
                    dob = np.where(tt >= ob.appear_at, dob, np.inf)
                d = np.minimum(d, dob)
        return d


__all__ = ["Box", "Cylinder", "World", "StaticMap", "static_map", "avoidance_margin",
           "check_obstacles", "OCCUPIED"]
