"""The LDS-01 lidar of the Burger (seed section 4.2.1) and the scan <-> world conversions.

A scan is ``ranges[360]``: beam ``i`` points ``i`` degrees counter-clockwise from the robot's x
axis; a reading beyond ``range_max`` (3.5 m) is ``inf``; a return closer than ``range_min``
(0.12 m) is not valid and reads ``nan``. :func:`scan` casts every beam against the static map
(a compiled grid walk, numba) and against the obstacles present at time t (exact ray-box and
ray-circle intersections), then adds optional Gaussian noise.

The seed's functions under their ppbook names:

==========================================  =================================
seed (section 4.2.12)                       ppbook
==========================================  =================================
``indice_a_angulo``                         :func:`beam_angles`
``laser_scan_vector_to_world_coordinates``  :func:`scan_to_world`
``laser_scan_point_to_world_coordinates``   :func:`scan_point_to_world`
``ordenar_vector_scan_frontal``             :func:`window_indices`
==========================================  =================================

>>> import ppbook as pp
>>> r = scan((0.0, 0.0, 0.0), obstacles=[pp.Box((1.0, 0.0), (0.2, 2.0))])
>>> round(float(r[0]), 6), bool(np.isinf(r[180]))
(0.9, True)
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from .errors import is_finite_number, require, require_non_negative, require_positive


@dataclass(frozen=True)
class LidarParams:
    """The LDS-01 as the seed uses it (ROBOTIS e-manual; seed section 4.2.1).

    Parameters
    ----------
    lidar_beams : int
        Readings per scan, evenly spaced over 360° (360: 1° apart).
    range_min, range_max : float
        Valid range [m] (0.12, 3.5): beyond ``range_max`` a reading is ``inf``, closer than
        ``range_min`` it is ``nan`` (no valid return).
    range_noise : float
        Standard deviation [m] of Gaussian noise added to each finite reading (0: exact).
    lidar_seed : int
        Seed of the noise generator.
    """

    lidar_beams: int = 360
    range_min: float = 0.12
    range_max: float = 3.5
    range_noise: float = 0.0
    lidar_seed: int = 0

    def __post_init__(self):
        require(isinstance(self.lidar_beams, int) and not isinstance(self.lidar_beams, bool)
                and 4 <= self.lidar_beams <= 3600,
                f"lidar_beams must be a whole number in 4..3600, got {self.lidar_beams!r}")
        require_positive(self, "range_max")
        require_non_negative(self, "range_min", "range_noise")
        require(self.range_min < self.range_max,
                f"range_min ({self.range_min}) must be below range_max ({self.range_max})")
        require(isinstance(self.lidar_seed, int) and not isinstance(self.lidar_seed, bool),
                f"lidar_seed must be a whole number, got {self.lidar_seed!r}")


def beam_angles(n: int = 360) -> np.ndarray:
    """Angle (n,) [rad] of each beam index in the robot frame, in [-pi, pi): the seed's
    ``indice_a_angulo`` (index i -> i degrees counter-clockwise, wrapped).

    Parameters
    ----------
    n : int
        Beams per scan (the LDS-01: 360, 1° apart).

    >>> np.degrees(beam_angles(4)).tolist()
    [0.0, 90.0, -180.0, -90.0]
    """
    from .geometry import wrap_angle

    return wrap_angle(np.arange(n) * (2.0 * math.pi / n))


def window_indices(center_deg: float, half_width_deg: float, n: int = 360) -> np.ndarray:
    """Beam indices of the window ``center ± half_width`` [deg], ordered counter-clockwise.

    The seed's ``ordenar_vector_scan_frontal``: the front window ang_ini = 45, ang_fin = 315
    is indices 315..359 then 0..45, so that a run of readings across 0° stays contiguous.

    Parameters
    ----------
    center_deg : float
        Window centre [deg] counter-clockwise from the robot's x axis (0: straight ahead),
        rounded to the nearest beam.
    half_width_deg : float
        Half-width [deg]; beams within it either side of the centre are included.
    n : int
        Beams per scan.

    >>> window_indices(0, 2, 360).tolist()
    [358, 359, 0, 1, 2]
    """
    step = 360.0 / n
    k = int(math.floor(half_width_deg / step + 1e-9))
    c = int(round(center_deg / step))
    return (c + np.arange(-k, k + 1)) % n


def scan_point_to_world(r, angle, pose) -> np.ndarray:
    """World point(s) [m] of polar reading(s) (r [m], angle [rad]) taken at ``pose``: the seed's
    ``laser_scan_point_to_world_coordinates``.

    Parameters
    ----------
    r : float or array_like
        Range(s) [m].
    angle : float or array_like
        Bearing(s) [rad] in the robot frame, same shape as ``r``.
    pose : (x, y, yaw)
        Robot pose [m, m, rad] at the scan.
    """
    from .geometry import polar_to_points, robot_to_world

    return robot_to_world(polar_to_points(r, angle), pose)


def scan_to_world(ranges, pose) -> tuple[np.ndarray, np.ndarray]:
    """World points (k, 2) of a scan's valid finite readings and their beam indices (k,): the
    seed's ``laser_scan_vector_to_world_coordinates`` (``obstaculos_x``, ``obstaculos_y``).

    Parameters
    ----------
    ranges : array_like (n,)
        One scan [m]; beam i at :func:`beam_angles` ``(n)[i]``; ``inf`` and ``nan`` are dropped.
    pose : (x, y, yaw)
        Robot pose [m, m, rad] at the scan.
    """
    r = np.asarray(ranges, dtype=float)
    idx = np.flatnonzero(np.isfinite(r))
    return scan_point_to_world(r[idx], beam_angles(len(r))[idx], pose), idx


def _kernel():
    """The compiled raycaster (built on first use; numba is imported only then)."""
    global _SCAN
    if _SCAN is None:
        from numba import njit

        global _beam_span
        _beam_span = njit(cache=True)(_beam_span)
        _SCAN = njit(cache=True, fastmath=False)(_scan_py)
        from .kernels import note_if_compiling

        note_if_compiling(_SCAN)
    return _SCAN


_SCAN = None


def _beam_span(ex, ey, dist, radius, yaw, n):
    """Beam indices (first, last; last - first < n, wrapped mod n) that may meet a circle of
    ``radius`` [m] whose centre is (ex, ey) [m] from the sensor, ``dist`` [m] away: its angular
    extent seen from the sensor, widened by a beam either side; every beam when the sensor is
    inside the circle."""
    step = 2.0 * math.pi / n
    if dist <= radius * (1.0 + 1e-9) + 1e-12:
        return 0, n - 1
    half = math.asin(radius / dist)
    bearing = math.atan2(ey, ex) - yaw
    first = int(math.floor((bearing - half) / step)) - 1
    last = int(math.ceil((bearing + half) / step)) + 1
    if last - first + 1 >= n:
        return 0, n - 1
    return first, last


def _scan_py(x, y, yaw, occupied, skip, res, ox, oy, oyaw, boxes, circles, n, rmin, rmax, out,
             kind):
    """Ray cast ``n`` beams from (x, y, yaw); writes the hit distance [m] into ``out`` (inf beyond
    ``rmax`` or without a hit, nan closer than ``rmin``) and what was hit into ``kind`` (0 none,
    1 a wall of the map, 2 an obstacle).

    ``occupied`` is a uint8 grid (1 = wall) in map order; ``skip`` [cells] is how far a ray may
    jump from each cell without meeting a wall (the distance transform less √2, see
    :class:`Lidar`); ``boxes`` rows (cx, cy, hx, hy, yaw), ``circles`` rows (cx, cy, r). Between
    jumps the grid walk is Amanatides & Woo's: it visits every cell a ray crosses, in order, so
    the first occupied one is the exact hit. Each obstacle is then tested only on the beams
    that may meet its bounding circle (:func:`_beam_span`), and not at all when it lies wholly
    beyond ``rmax``; per beam the nearest hit wins (the map's wall, then the boxes and the
    circles in their order, on a tie). A beam's direction is computed once, when first needed
    (without a map, only on the beams an obstacle may meet).
    """
    rows, cols = occupied.shape
    co, so = math.cos(oyaw), math.sin(oyaw)
    gx, gy = co * (x - ox) + so * (y - oy), -so * (x - ox) + co * (y - oy)   # metres, map frame
    dirs = np.empty((n, 2))
    known = np.zeros(n, dtype=np.bool_)          # whether dirs[i] is computed
    for i in range(n):
        best = math.inf
        what = 0
        # --- static map
        if rows > 0:
            a = yaw + i * (2.0 * math.pi / n)
            dxw, dyw = math.cos(a), math.sin(a)
            dirs[i, 0], dirs[i, 1] = dxw, dyw
            known[i] = True
            dx, dy = co * dxw + so * dyw, -so * dxw + co * dyw
            cx, cy = gx / res, gy / res                          # cells
            col, row = int(math.floor(cx)), int(math.floor(cy))
            step_c = 1 if dx > 0 else -1
            step_r = 1 if dy > 0 else -1
            inf = math.inf
            t_dc = abs(1.0 / dx) if dx != 0.0 else inf
            t_dr = abs(1.0 / dy) if dy != 0.0 else inf
            if dx > 0:
                t_c = (col + 1 - cx) * t_dc
            elif dx < 0:
                t_c = (cx - col) * t_dc
            else:
                t_c = inf
            if dy > 0:
                t_r = (row + 1 - cy) * t_dr
            elif dy < 0:
                t_r = (cy - row) * t_dr
            else:
                t_r = inf
            t = 0.0
            tmax = rmax / res
            while t <= tmax:
                if 0 <= row < rows and 0 <= col < cols:
                    if occupied[row, col]:
                        best = t * res
                        what = 1
                        break
                    jump = skip[row, col]
                    if jump > 1.0:                                # free space: leap, then re-walk
                        t += jump
                        px, py = cx + t * dx, cy + t * dy
                        col, row = int(math.floor(px)), int(math.floor(py))
                        if dx > 0:
                            t_c = t + (col + 1 - px) * t_dc
                        elif dx < 0:
                            t_c = t + (px - col) * t_dc
                        if dy > 0:
                            t_r = t + (row + 1 - py) * t_dr
                        elif dy < 0:
                            t_r = t + (py - row) * t_dr
                        continue
                elif ((col < 0 and step_c < 0) or (col >= cols and step_c > 0)
                      or (row < 0 and step_r < 0) or (row >= rows and step_r > 0)):
                    break                                         # left the map for good
                if t_c < t_r:
                    t = t_c
                    t_c += t_dc
                    col += step_c
                else:
                    t = t_r
                    t_r += t_dr
                    row += step_r
        out[i] = best
        kind[i] = what
    # --- boxes (slab test in the box frame)
    for b in range(boxes.shape[0]):
        bx, by, hx, hy, byaw = boxes[b, 0], boxes[b, 1], boxes[b, 2], boxes[b, 3], boxes[b, 4]
        ex, ey = bx - x, by - y
        dist, radius = math.sqrt(ex * ex + ey * ey), math.sqrt(hx * hx + hy * hy)
        if dist - radius > rmax * (1.0 + 1e-9) + 1e-9:           # wholly out of range
            continue
        cb, sb = math.cos(byaw), math.sin(byaw)
        px, py = cb * (x - bx) + sb * (y - by), -sb * (x - bx) + cb * (y - by)
        first, last = _beam_span(ex, ey, dist, radius, yaw, n)
        for j in range(first, last + 1):
            i = j % n
            if not known[i]:
                a = yaw + i * (2.0 * math.pi / n)
                dirs[i, 0], dirs[i, 1] = math.cos(a), math.sin(a)
                known[i] = True
            dxw, dyw = dirs[i, 0], dirs[i, 1]
            ux, uy = cb * dxw + sb * dyw, -sb * dxw + cb * dyw
            t0, t1 = -math.inf, math.inf
            hit = True
            if ux == 0.0:
                hit = abs(px) <= hx
            else:
                ta, tb = (-hx - px) / ux, (hx - px) / ux
                t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
            if uy == 0.0:
                hit = hit and abs(py) <= hy
            else:
                ta, tb = (-hy - py) / uy, (hy - py) / uy
                t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
            if hit and t0 <= t1 and t1 >= 0.0:
                d = max(t0, 0.0)
                if d < out[i]:
                    out[i], kind[i] = d, 2
    # --- cylinders
    for c in range(circles.shape[0]):
        qx, qy = x - circles[c, 0], y - circles[c, 1]
        radius = circles[c, 2]
        dist = math.sqrt(qx * qx + qy * qy)
        if dist - radius > rmax * (1.0 + 1e-9) + 1e-9:
            continue
        first, last = _beam_span(-qx, -qy, dist, radius, yaw, n)
        for j in range(first, last + 1):
            i = j % n
            if not known[i]:
                a = yaw + i * (2.0 * math.pi / n)
                dirs[i, 0], dirs[i, 1] = math.cos(a), math.sin(a)
                known[i] = True
            b2 = qx * dirs[i, 0] + qy * dirs[i, 1]
            cc = qx * qx + qy * qy - radius * radius
            disc = b2 * b2 - cc
            if disc >= 0.0:
                root = math.sqrt(disc)
                t0, t1 = -b2 - root, -b2 + root
                if t1 >= 0.0:
                    d = max(t0, 0.0)
                    if d < out[i]:
                        out[i], kind[i] = d, 2
    for i in range(n):
        best = out[i]
        if best > rmax:
            out[i], kind[i] = math.inf, 0
        elif best < rmin:
            out[i] = math.nan


_EMPTY_GRID = np.zeros((0, 0), dtype=np.uint8)
_EMPTY_SKIP = np.zeros((0, 0), dtype=float)


def obstacle_arrays(obstacles, t: float = math.inf):
    """(boxes (k, 5), circles (m, 3)) float arrays of the obstacles present at ``t`` [s].

    Box rows are (cx, cy, half-length, half-width, yaw) [m, m, m, m, rad], circle rows
    (cx, cy, radius) [m].

    Parameters
    ----------
    obstacles : iterable of ppbook.world.Box or ppbook.world.Cylinder
        The obstacles; those not yet appeared at ``t`` are left out.
    t : float
        Time [s]; the default ``inf`` keeps every obstacle.
    """
    from .world import Box

    boxes = [(*o.center, 0.5 * o.size[0], 0.5 * o.size[1], o.yaw)
             for o in obstacles if isinstance(o, Box) and o.present(t)]
    circles = [(*o.center, o.radius) for o in obstacles if not isinstance(o, Box) and o.present(t)]
    return (np.array(boxes, dtype=float).reshape(-1, 5),
            np.array(circles, dtype=float).reshape(-1, 3))


class Lidar:
    """A lidar in one world: the static grid prepared once, then :meth:`scan` per tick.

    After each scan :attr:`labels` (n,) uint8 says what each beam hit: 0 nothing, 1 a wall of the
    map, 2 an obstacle unknown to the planner (what a perfect look-up of the hit in the map tells).
    Free space is crossed in leaps: from a cell whose centre is D cells from the nearest wall
    centre, no wall is nearer than D − √2 cells to any point of the cell, so a ray jumps that far
    and walks cell by cell only near walls.

    Parameters
    ----------
    world : ppbook.world.World or None
        Walls and obstacles; None is an empty plane.
    params : LidarParams, optional
    compiled : bool
        False runs the same kernel as plain Python (slow; tests compare the two).
    """

    def __init__(self, world=None, params: LidarParams | None = None, *, compiled: bool = True):
        self.params = params if params is not None else LidarParams()
        self.world = world
        st = world.static if world is not None else None
        if st is not None:
            self.grid, self.skip = st.ray_grids()
            self.res, self.ox, self.oy, self.oyaw = st.res, st.ox, st.oy, st.oyaw
        else:
            self.grid, self.skip = _EMPTY_GRID, _EMPTY_SKIP
            self.res, self.ox, self.oy, self.oyaw = 1.0, 0.0, 0.0, 0.0
        self.obstacles = world.obstacles if world is not None else ()
        self._kernel = _kernel() if compiled else _scan_py
        self._rng = np.random.default_rng(self.params.lidar_seed)
        self._arrays = {}
        # the distinct appearance times: how many have passed tells which obstacles are present
        self._appear = sorted({o.appear_at for o in self.obstacles if o.appear_at is not None})
        self.labels = np.zeros(self.params.lidar_beams, dtype=np.uint8)

    def _present(self, t):
        """(boxes, circles) arrays of the obstacles present at ``t`` [s], built once per set."""
        key = bisect.bisect_right(self._appear, t)
        arrays = self._arrays.get(key)
        if arrays is None:
            arrays = self._arrays[key] = obstacle_arrays(self.obstacles, t)
        return arrays

    def scan(self, pose, t: float = math.inf) -> np.ndarray:
        """Ranges (n,) [m] seen from ``pose`` = (x, y, yaw) at time ``t`` [s]."""
        p = self.params
        boxes, circles = self._present(t)
        out = np.empty(p.lidar_beams)
        self.labels = np.empty(p.lidar_beams, dtype=np.uint8)
        self._kernel(float(pose[0]), float(pose[1]), float(pose[2]), self.grid, self.skip,
                     self.res, self.ox, self.oy, self.oyaw, boxes, circles, p.lidar_beams,
                     p.range_min, p.range_max, out, self.labels)
        if p.range_noise > 0:
            finite = np.isfinite(out)
            out[finite] += p.range_noise * self._rng.standard_normal(int(finite.sum()))
            out[out > p.range_max] = np.inf
            out[out < p.range_min] = np.nan
        return out


def scan(pose, gridmap=None, obstacles=(), t: float = math.inf, params: LidarParams | None = None,
         **fields) -> np.ndarray:
    """One LDS-01 scan (n,) [m] from ``pose`` on ``gridmap`` with ``obstacles`` present at ``t``.

    ``fields`` override :class:`LidarParams` by name (e.g. ``range_noise=0.01``). For many scans
    in one world build a :class:`Lidar` once (the loop does).

    Parameters
    ----------
    pose : (x, y, yaw)
        Robot pose [m, m, rad].
    gridmap : ppbook.GridMap or None
        Static map whose walls the beams hit; None is an empty plane.
    obstacles : iterable of ppbook.world.Box or ppbook.world.Cylinder
        Obstacles unknown to the planner.
    t : float
        Time [s]: obstacles with ``appear_at`` later than ``t`` are absent; ``inf`` keeps all.
    params : LidarParams, optional
        The lidar; default :class:`LidarParams` ().
    **fields
        :class:`LidarParams` fields to override (``lidar_beams``, ``range_min``, ...).
    """
    from dataclasses import fields as dataclass_fields, replace

    from .errors import check_keywords
    from .world import World

    check_keywords(fields, [f.name for f in dataclass_fields(LidarParams)], "scan")
    params = replace(params or LidarParams(), **fields) if fields else params
    require(len(tuple(pose)) == 3 and all(is_finite_number(c) for c in pose),
            f"pose must be three finite numbers (x, y, yaw), got {pose!r}")
    return Lidar(World(gridmap, obstacles), params).scan(pose, t)


__all__ = ["LidarParams", "Lidar", "scan", "beam_angles", "window_indices", "scan_to_world",
           "scan_point_to_world", "obstacle_arrays"]
