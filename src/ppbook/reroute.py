"""The strategy a user would try instead of the seed's modes: mark the lidar's hits into a copy of
the costmap and re-plan with Lazy Theta* from the current pose (``strategy="costmap"``).

Detection is the seed's (:class:`ppbook.replanner.PathWatch`: scan points on the path ahead).
When the obstruction is ``detect_distance`` away, every valid hit of the scan is marked as an
obstacle cell (the marks accumulate over the mission, as costmap_2d's obstacle layer does
without clearing), the map is re-inflated with the mission's costmap settings, and
:func:`ppbook.plan` plans from the robot to the goal; the new path is interpolated and
appended, and watched in turn (a new obstruction re-plans again). ``replan`` (and the slower
``speed_replan``) stays on until the robot has passed the obstruction by ``clearance`` plus half
a metre, so both strategies drive at the same speeds near obstacles.
"""

from __future__ import annotations

import math

import numpy as np

from .departures import departure
from .replanner import PathWatch

#: margin [m] past the obstruction after which the re-planned path counts as normal driving
RELEASE_AFTER = 0.5

departure(
    "costmap_cruise", what="the costmap strategy's return to cruise speed",
    seed="no costmap strategy: the seed's modes drive at velocidad_replan until the rejoin",
    ppbook="speed_replan until clearance + 0.5 m past the obstruction, then speed_normal",
    why="a re-planned path has no rejoin; this is ppbook's own rule",
    notebooks=("08",))


class MarkedMap:
    """A copy of a map whose cells the lidar's hits mark (the marks accumulate, as costmap_2d's
    obstacle layer without clearing), re-inflated and re-planned with Lazy Theta* on request.

    Parameters
    ----------
    gridmap : GridMap
        The map the planner knew.
    inflation_radius, cost_scaling_factor : float
        The inflation of every re-plan (:func:`ppbook.costmap.inflate`).
    footprint
        The footprint whose inscribed radius blocks cells (:func:`ppbook.costmap.inflate`).
    interpolation : dict
        How a re-plan is densified (:func:`ppbook.interpolation.interpolate`'s keywords).
    cost_weight : float
        The planner's cell-cost weight (:func:`ppbook.plan`).
    """

    def __init__(self, gridmap, inflation_radius, cost_scaling_factor, footprint, interpolation,
                 cost_weight=0.0):
        self.base = gridmap
        self.marks = np.zeros(gridmap.occupancy.shape, dtype=bool)
        self.inflation = (float(inflation_radius), float(cost_scaling_factor), footprint)
        self.interp = dict(interpolation)
        self.cost_weight = float(cost_weight)

    def mark(self, points):
        """Mark the cells of ``points`` (k, 2) [m] as obstacles (those off the map are ignored)."""
        if not len(points):
            return
        rows, cols = self.base.world_to_cell(points[:, 0], points[:, 1])
        rows, cols = np.atleast_1d(rows), np.atleast_1d(cols)
        inside = ((rows >= 0) & (rows < self.marks.shape[0]) & (cols >= 0)
                  & (cols < self.marks.shape[1]))
        self.marks[rows[inside], cols[inside]] = True

    def route(self, start, goal):
        """A new local path (k, 2) from ``start`` to ``goal`` on the marked map, or (None, reason).

        The search starts from ``start``, or, where the robot is already inside a blocked cell
        (it cut a corner into the inscribed radius), from the nearest free cell, the leg to it
        prepended. The plan is interpolated with the mission's method; where that curve leaves
        the marked map's free space (the seed's splines overshoot on a short leg), the plan's
        own straight legs are used, which the planner checked."""
        from .costmap import INSCRIBED, inflate
        from .errors import NoPathError, PlanningError
        from .interpolation import interpolate
        from .maps import GridMap
        from .planning import plan

        occ = self.base.occupancy.copy()
        occ[self.marks] = 100
        radius, scaling, footprint = self.inflation
        marked = inflate(GridMap(occ, self.base.resolution, self.base.origin), radius, scaling,
                         footprint=footprint)
        blocked = marked.cost >= INSCRIBED
        origin = self._free_start(blocked, start)
        try:
            found = plan(marked, origin, tuple(goal), cost_weight=self.cost_weight)
        except (NoPathError, PlanningError) as exc:
            return None, str(exc).split(";")[0]
        wps = found.waypoints if origin == tuple(start) else np.vstack([start, found.waypoints])
        pts = np.asarray(interpolate(wps, **{**self.interp, "costmap": marked}), float)
        bad = self._in_blocked(blocked, pts)
        bad[:self._lead_in(pts, start, origin)] = False     # the leg out of the blocked cell
        if bad.any():
            pts = np.asarray(interpolate(wps, **{**self.interp, "method": "linear"}), float)
            detail = " (straight legs: the interpolated curve left the free space)"
        else:
            detail = ""
        return pts, f"{len(found.waypoints)} waypoints, {found.length:.2f} m{detail}"

    def _cells(self, xy):
        rows, cols = self.base.world_to_cell(xy[:, 0], xy[:, 1])
        rows = np.clip(np.atleast_1d(rows), 0, self.marks.shape[0] - 1)
        cols = np.clip(np.atleast_1d(cols), 0, self.marks.shape[1] - 1)
        return rows, cols

    def _in_blocked(self, blocked, pts):
        rows, cols = self._cells(pts)
        return blocked[rows, cols]

    def _free_start(self, blocked, start):
        """``start``, or the centre of the nearest free cell when its own cell is blocked."""
        rows, cols = self._cells(np.asarray([start], dtype=float))
        if not blocked[rows[0], cols[0]]:
            return tuple(start)
        free = np.argwhere(~blocked)
        if not len(free):
            return tuple(start)
        k = int(np.argmin((free[:, 0] - rows[0]) ** 2 + (free[:, 1] - cols[0]) ** 2))
        x, y = self.base.cell_to_world(*free[k])
        return (float(x), float(y))

    def _lead_in(self, pts, start, origin):
        """How many of ``pts`` lie on the leg from ``start`` to the free ``origin``."""
        if origin == tuple(start):
            return 0
        leg = math.dist(start, origin)
        return int(np.searchsorted(np.hypot(pts[:, 0] - start[0], pts[:, 1] - start[1]) > leg, True))


class CostmapReplanner(PathWatch):
    """Re-planning on a costmap marked with lidar hits (module docstring).

    Parameters
    ----------
    path, params, **kwargs
        As :class:`ppbook.replanner.PathWatch`.
    costmap : Costmap
        The mission's costmap: its map and inflation settings are re-used for every re-plan.
    cost_weight : float
        The planner's cell-cost weight (:func:`ppbook.plan`).
    """

    def __init__(self, path, params, *, costmap, cost_weight=0.0, **kwargs):
        super().__init__(path, params, **kwargs)
        self.costmap = costmap
        self.map = MarkedMap(costmap.gridmap, costmap.inflation_radius,
                             costmap.cost_scaling_factor, costmap.footprint, self.interp,
                             cost_weight)
        self.release = -1
        self.avoided = 0

    def _replan(self, points, start):
        """A new local path (k, 2) from ``start`` to the goal on the costmap with ``points``
        (k, 2; not those on the map's own walls) marked, or (None, reason):
        :meth:`MarkedMap.route`."""
        self.map.mark(points)
        return self.map.route(start, self.goal)

    def _decide(self, t, pose, ranges, labels):
        """Detect, and re-plan on an obstruction within ``detect_distance``, for one tick."""
        x, y, _ = pose
        self._advance_progress(x, y)
        if self.mode == 1 and self.progress >= self.release:
            self.mode = 0
            self.avoided += 1
            self.record(t, "rejoined", x=x, y=y, detail="past the obstruction")
        seen, covered = self._sense(ranges, pose, labels)
        if seen is None or seen[0] > self.p.detect_distance:
            return self._update()
        if covered:
            return self._stop(t, "goal_blocked", "an obstacle covers the goal")
        rng, obstruction, _ = seen
        self.record(t, "sighted", x=obstruction[0], y=obstruction[1], detail=f"range {rng:.2f} m")
        # mark what the map does not know: hits on its own walls are not re-marked
        known = None if labels is None else np.asarray(labels) != 1
        hits, _, _ = self._points(ranges, pose, known)
        pts, detail = self._replan(hits, (x, y))
        if pts is None:
            return self._stop(t, "no_path", detail)
        first = self.n_local
        self.n_local += len(pts)
        self._watch(pts)
        along = np.hypot(pts[:, 0] - obstruction[0], pts[:, 1] - obstruction[1])
        self.release = int(np.argmin(along)) + int(math.ceil(
            (self.p.clearance + RELEASE_AFTER) / max(self.spacing, 1e-9)))
        self.mode = 1
        self.record(t, "replanned", x=obstruction[0], y=obstruction[1], detail=detail)
        return self._update(append=pts, follow=(first, self.n_local - 1))

