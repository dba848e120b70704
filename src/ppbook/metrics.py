"""Metrics of a simulated run (cross-track error, clearance, effort) and the collision model.

Everything here is vectorised over the whole log, except :meth:`Clearance.collides`, which the
loop calls once per tick and which answers in O(1) away from obstacles.
"""

from __future__ import annotations

import math

import numpy as np

from .geometry import polyline_length

#: occupancy values >= this count as obstacles (costmap_2d's lethal_cost_threshold, as the planner)
OCCUPIED = 100
#: |w| below this [rad/s] is treated as zero when counting sign reversals
W_ZERO = 0.01


def cross_track(points, path, *, spacing: float = 0.02) -> np.ndarray:
    """Distance (m,) [m] from each point (m, 2) to the polyline ``path`` (n, 2).

    A cKDTree on the path densified to ``spacing`` [m] proposes the 4 nearest samples; the
    exact point-to-segment distance is then taken over their segments and the neighbours of
    those, so the result equals :func:`ppbook.geometry.point_to_polyline_distance` in
    O(m log n) instead of O(m·n).

    >>> float(cross_track([[0.5, 0.3]], [[0, 0], [1, 0]])[0])
    0.3
    """
    from scipy.spatial import cKDTree

    p = np.atleast_2d(np.asarray(points, dtype=float))
    q = np.asarray(path, dtype=float)
    if len(q) == 1:
        return np.hypot(*(p - q[0]).T)
    a, b = q[:-1], q[1:]
    seg_len = np.hypot(*(b - a).T)
    pieces = np.maximum(1, np.ceil(seg_len / spacing).astype(int))
    seg_of = np.repeat(np.arange(len(a)), pieces)
    frac = (np.arange(len(seg_of)) - np.repeat(np.cumsum(pieces) - pieces, pieces)) / np.repeat(
        pieces, pieces)
    samples = np.vstack([a[seg_of] + frac[:, None] * (b - a)[seg_of], q[-1:]])
    seg_of = np.append(seg_of, len(a) - 1)
    k = min(4, len(samples))
    _, idx = cKDTree(samples).query(p, k=k)
    idx = idx.reshape(len(p), k)
    cand = seg_of[idx]
    cand = np.concatenate([cand - 1, cand, cand + 1], axis=1).clip(0, len(a) - 1)
    sa, sb = a[cand], b[cand]                              # (m, 3k, 2)
    ab = sb - sa
    ab2 = np.einsum("mkj,mkj->mk", ab, ab)
    ap = p[:, None, :] - sa
    t = np.clip(np.einsum("mkj,mkj->mk", ap, ab) / np.where(ab2 > 0, ab2, 1.0), 0.0, 1.0)
    d = np.hypot(*(ap - t[..., None] * ab).transpose(2, 0, 1))
    return d.min(axis=1)


class Clearance:
    """Obstacle geometry of a GridMap for collision checks and clearance (cells >= ``OCCUPIED``).

    The footprint is the Burger's rectangle (or its circumscribed circle, ``footprint_model``)
    centred on the pose. Unknown cells (-1) are not obstacles; leaving the map is reported
    separately (:meth:`inside`).
    """

    def __init__(self, gridmap, robot):
        from scipy import ndimage

        self.gridmap = gridmap
        self.res = float(gridmap.resolution)
        ox, oy, oyaw = gridmap.origin
        self.ox, self.oy, self.oyaw = float(ox), float(oy), float(oyaw)
        self.c, self.s = math.cos(oyaw), math.sin(oyaw)
        self.occupied = np.asarray(gridmap.occupancy) >= OCCUPIED
        self.rows, self.cols = self.occupied.shape
        self.any = bool(self.occupied.any())
        # distance [m] from each cell centre to the nearest occupied cell centre
        edt = (ndimage.distance_transform_edt(~self.occupied) * self.res if self.any
               else np.full(self.occupied.shape, np.inf))
        self.edt = edt.tolist()
        self.model = robot.footprint_model
        self.hx, self.hy = 0.5 * robot.footprint_length, 0.5 * robot.footprint_width
        self.radius = robot.circumscribed_radius
        self.margin = self.radius + self.res * math.sqrt(2.0)
        self.reach = int(math.ceil(self.radius / self.res)) + 1
        self._distance = None

    def _grid(self, x, y):
        dx, dy = x - self.ox, y - self.oy
        return self.c * dx + self.s * dy, -self.s * dx + self.c * dy   # metres in the map frame

    def inside(self, x, y) -> bool:
        """Whether world point (x, y) [m] lies on the map."""
        gx, gy = self._grid(x, y)
        return 0.0 <= gx < self.cols * self.res and 0.0 <= gy < self.rows * self.res

    def collides(self, x, y, yaw) -> bool:
        """Whether the footprint at (x, y, yaw) overlaps an occupied cell (touching counts)."""
        if not self.any:
            return False
        gx, gy = self._grid(x, y)
        col, row = int(gx // self.res), int(gy // self.res)
        if 0 <= row < self.rows and 0 <= col < self.cols and self.edt[row][col] > self.margin:
            return False
        r0, r1 = max(0, row - self.reach), min(self.rows, row + self.reach + 1)
        c0, c1 = max(0, col - self.reach), min(self.cols, col + self.reach + 1)
        rr, cc = np.nonzero(self.occupied[r0:r1, c0:c1])
        if len(rr) == 0:
            return False
        qx = (cc + c0 + 0.5) * self.res - gx
        qy = (rr + r0 + 0.5) * self.res - gy
        h = 0.5 * self.res
        if self.model == "circle":
            ex = np.maximum(np.abs(qx) - h, 0.0)
            ey = np.maximum(np.abs(qy) - h, 0.0)
            return bool(np.any(ex * ex + ey * ey <= self.radius ** 2))
        th = yaw - self.oyaw
        u = (math.cos(th), math.sin(th))
        v = (-u[1], u[0])
        sep = np.zeros(len(qx), dtype=bool)
        for n in ((1.0, 0.0), (0.0, 1.0), u, v):
            rect = self.hx * abs(u[0] * n[0] + u[1] * n[1]) + self.hy * abs(v[0] * n[0] + v[1] * n[1])
            sq = h * (abs(n[0]) + abs(n[1]))
            sep |= np.abs(qx * n[0] + qy * n[1]) > rect + sq
        return bool(np.any(~sep))

    def distances(self, points) -> np.ndarray:
        """Clearance (m,) [m] of world points: :class:`ppbook.costmap.ObstacleDistance`."""
        if self._distance is None:
            from .costmap import ObstacleDistance

            self._distance = ObstacleDistance(self.gridmap, occupied=OCCUPIED)
        return self._distance(points)


def sign_reversals(w, threshold: float = W_ZERO) -> int:
    """Number of sign changes of ``w`` [rad/s], ignoring samples with |w| < ``threshold``.

    >>> sign_reversals([0.5, -0.5, 0.0, -0.2, 0.3])
    2
    """
    w = np.asarray(w, dtype=float)
    s = np.sign(w[np.abs(w) >= threshold])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def run_metrics(log, path, stop_reason, *, dt, robot=None, clearance=None) -> dict:
    """The metrics dict of a run (keys below), all from the log in one vectorised pass.

    reached_goal (bool), collided (bool), stop_reason ("goal" | "time_limit" | "collision" |
    "left_map"), time_to_goal [s] (nan unless the goal was reached), rms_cross_track and
    max_cross_track [m] (true pose against the local path polyline, every tick), min_clearance
    [m] (robot centre to the nearest occupied cell; nan without a map), saturated_fraction
    (share of controlled ticks whose command was clipped), w_sign_reversals (of the commanded
    w, |w| >= 0.01 rad/s), path_length_driven [m], control_effort ∫w²dt [rad²/s],
    final_goal_distance [m], duration [s], ticks.
    """
    xy = log[["x", "y"]].to_numpy()
    ct = cross_track(xy, path)
    stop = log["stop"].to_numpy()
    controlled = ~stop
    w = log["w"].to_numpy()
    t = log["t"].to_numpy()
    goal = stop_reason == "goal"
    end = np.asarray(path, dtype=float)[-1]
    return {
        "reached_goal": bool(goal),
        "collided": stop_reason == "collision",
        "stop_reason": stop_reason,
        "time_to_goal": float(t[np.argmax(stop)]) if goal else math.nan,
        "rms_cross_track": float(np.sqrt(np.mean(ct ** 2))),
        "max_cross_track": float(ct.max()),
        "min_clearance": (float(clearance.distances(xy).min()) if clearance is not None
                          else math.nan),
        "saturated_fraction": (float(np.mean(log["saturated"].to_numpy()[controlled]))
                               if controlled.any() else 0.0),
        "w_sign_reversals": sign_reversals(w[controlled]),
        "path_length_driven": polyline_length(xy),
        "control_effort": float(np.sum(w ** 2) * dt),
        "final_goal_distance": float(np.hypot(*(xy[-1] - end))),
        "duration": float(t[-1]),
        "ticks": int(len(t)),
        **_motion_metrics(log, path),   # oscillation, loops, stagnation, past the goal (notebook 06)
    }


def _motion_metrics(log, path) -> dict:
    """The parameter studies' metrics (:func:`ppbook.motion_metrics.motion_metrics`)."""
    from .motion_metrics import motion_metrics

    return motion_metrics(log, path)
