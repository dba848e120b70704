"""Metrics of a simulated run (cross-track error, clearance, effort, the replanner's outcome).

Everything here is vectorised over the whole log. Collisions and clearance are the world's
(:class:`ppbook.world.World`: walls and obstacles, one definition).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .geometry import polyline_length

#: |w| below this [rad/s] is treated as zero when counting sign reversals
W_ZERO = 0.01


class PathProjection(NamedTuple):
    """Points projected once onto a polyline, for every metric that needs it
    (:func:`project_onto_path`)."""

    distance: np.ndarray
    """Exact distance (m,) [m] from each point to the polyline (the cross-track error)."""
    progress: np.ndarray
    """Arc length (m,) [m] of each point's nearest path sample (1 cm apart)."""
    offset: np.ndarray
    """Signed distance (m,) [m] to that sample, positive on the path's left."""


def _samples(q, spacing):
    """The polyline ``q`` (n, 2) sampled every ``spacing`` [m] or less, zero-length segments
    skipped: points (S, 2), segment index into ``q`` (S,), arc length (S,), unit tangent (S, 2)."""
    d = np.diff(q, axis=0)
    seg = np.hypot(d[:, 0], d[:, 1])
    keep = np.flatnonzero(seg > 0)
    if len(keep) == 0:
        return q[:1], np.zeros(1, dtype=int), np.zeros(1), np.array([[1.0, 0.0]])
    a, d, seg = q[:-1][keep], d[keep], seg[keep]
    pieces = np.maximum(1, np.ceil(seg / spacing).astype(int))
    which = np.repeat(np.arange(len(seg)), pieces)
    frac = (np.arange(len(which)) - np.repeat(np.cumsum(pieces) - pieces, pieces)) / np.repeat(
        pieces, pieces)
    points = a[which] + frac[:, None] * d[which]
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = cum[which] + frac * seg[which]
    tangent = d[which] / seg[which, None]
    return (np.vstack([points, q[-1:]]), np.append(keep[which], keep[-1]), np.append(s, cum[-1]),
            np.vstack([tangent, tangent[-1:]]))


class PathProjector:
    """A polyline sampled every ``spacing`` [m] and put in a k-d tree once; :meth:`project`
    (and :meth:`progress`) then project any number of point batches onto it.

    Parameters
    ----------
    path : array_like (n, 2)
        The polyline [m]; one point is a point.
    spacing : float
        Step [m] of the samples along the path.
    """

    def __init__(self, path, spacing: float = 0.01):
        from scipy.spatial import cKDTree

        self.path = np.asarray(path, dtype=float)
        self.samples, self.segment, self.arc, self.tangent = _samples(self.path, spacing)
        self.tree = cKDTree(self.samples)

    @classmethod
    def of(cls, path, spacing: float = 0.01) -> PathProjector:
        """The projector of ``path`` (n, 2) [m], built once for the last 16 paths asked for
        (by content: the runs of a sweep share their path's).

        Parameters
        ----------
        path : array_like (n, 2)
            The polyline [m].
        spacing : float
            Step [m] of the samples along the path.
        """
        q = np.asarray(path, dtype=float)
        return kept(_PROJECTORS, (q.tobytes(), q.shape, float(spacing)),
                    lambda: cls(q.copy(), spacing))

    def progress(self, points, neighbours: int = 4) -> np.ndarray:
        """Arc length (m,) [m] of each point's nearest sample: the ``progress`` of :meth:`project`
        (the same query, so a tie between two samples is broken the same way).

        Parameters
        ----------
        points : array_like (m, 2) or (2,)
            Points [m].
        neighbours : int
            As in :meth:`project`.
        """
        p = np.atleast_2d(np.asarray(points, dtype=float))
        k = min(neighbours, len(self.samples))
        _, idx = self.tree.query(p, k=k)
        return self.arc[idx.reshape(len(p), k)[:, 0]]

    def project(self, points, neighbours: int = 4) -> PathProjection:
        """``points`` (m, 2) projected: see :func:`project_onto_path` (the exact distances to
        the candidate segments compiled: :func:`ppbook._tracking.segment_distances`).

        Parameters
        ----------
        points : array_like (m, 2) or (2,)
            Points [m].
        neighbours : int
            Samples per point whose segments are measured exactly.
        """
        p = np.atleast_2d(np.asarray(points, dtype=float))
        q, samples, tangent = self.path, self.samples, self.tangent
        k = min(neighbours, len(samples))
        dist, idx = self.tree.query(p, k=k)
        dist, idx = dist.reshape(len(p), k), idx.reshape(len(p), k)
        near, dnear = idx[:, 0], dist[:, 0]
        off = p - samples[near]
        side = np.sign(tangent[near, 0] * off[:, 1] - tangent[near, 1] * off[:, 0])
        offset = np.where(side == 0, 1.0, side) * dnear
        if len(q) == 1:
            return PathProjection(np.hypot(*(p - q[0]).T), self.arc[near], offset)
        from . import _tracking
        from .kernels import note_if_compiling

        note_if_compiling(_tracking.segment_distances)
        distance = _tracking.segment_distances(np.ascontiguousarray(p), np.ascontiguousarray(q),
                                               self.segment.astype(np.int64),
                                               np.ascontiguousarray(idx, dtype=np.int64))
        return PathProjection(distance, self.arc[near], offset)


_PROJECTORS: dict = {}


def kept(cache: dict, key, make, size: int = 16):
    """``cache[key]``, made by ``make()`` when missing; the cache keeps its last ``size`` entries
    (what the runs of a sweep share: their path's interpolation and projector).

    Parameters
    ----------
    cache : dict
        The cache (insertion order is age).
    key : hashable
        What the value depends on, whole.
    make : callable
        ``make()`` builds the value.
    size : int
        Entries kept.
    """
    value = cache.get(key)
    if value is None:
        while len(cache) >= size:
            del cache[next(iter(cache))]
        value = cache[key] = make()
    return value


def project_onto_path(points, path, *, spacing: float = 0.01, neighbours: int = 4) -> PathProjection:
    """Project points (m, 2) onto the polyline ``path`` (n, 2) with one k-d tree.

    The path is sampled every ``spacing`` [m]; the nearest sample gives the arc length and the
    signed offset, and the ``neighbours`` nearest samples propose segments whose exact
    point-to-segment distances (with those of their neighbour segments) give the distance, which
    matches :func:`ppbook.geometry.point_to_polyline_distance` (to rounding; the tests compare
    them) in O(m log n) instead of O(m·n).

    Parameters
    ----------
    points : array_like (m, 2) or (2,)
        Points [m], e.g. a run's logged (x, y).
    path : array_like (n, 2)
        The polyline [m]; one point gives the distance to that point.
    spacing : float
        Step [m] of the samples along the path.
    neighbours : int
        Samples per point whose segments are measured exactly.

    Returns
    -------
    PathProjection
        ``distance``, ``progress`` and ``offset`` [m], one of each per point.

    >>> r = project_onto_path([[0.5, 0.3]], [[0, 0], [1, 0]])
    >>> float(r.distance[0]), float(r.progress[0]), float(r.offset[0])
    (0.3, 0.5, 0.3)
    """
    return PathProjector.of(path, spacing).project(points, neighbours)


def cross_track(points, path, *, spacing: float = 0.01) -> np.ndarray:
    """Distance (m,) [m] from each point (m, 2) to the polyline ``path`` (n, 2): the
    ``distance`` of :func:`project_onto_path`.

    Parameters
    ----------
    points, path, spacing
        The points [m], the polyline [m] and the samples' step [m], as for
        :func:`project_onto_path`.

    >>> float(cross_track([[0.5, 0.3]], [[0, 0], [1, 0]])[0])
    0.3
    """
    return project_onto_path(points, path, spacing=spacing).distance


def sign_reversals(w, threshold: float = W_ZERO) -> int:
    """Number of sign changes of ``w`` [rad/s], ignoring samples with |w| < ``threshold``.

    Parameters
    ----------
    w : array_like (n,)
        Angular speed commands [rad/s], in time order.
    threshold : float
        |w| [rad/s] below which a sample counts as zero and is skipped (:data:`W_ZERO`).

    >>> sign_reversals([0.5, -0.5, 0.0, -0.2, 0.3])
    2
    """
    w = np.asarray(w, dtype=float)
    s = np.sign(w[np.abs(w) >= threshold])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def run_metrics(log, path, stop_reason, *, dt, world=None, segments=None, events=None,
                projection=None) -> dict:
    """The metrics dict of a run (keys below), all from the log's columns in one vectorised pass.

    Parameters
    ----------
    log : pandas.DataFrame or mapping of column name -> array
        The run's log (:class:`ppbook.sim.Run`), or its columns as arrays (what the loop
        records: no DataFrame is needed).
    path : array (N, 2)
        The original local waypoints; the goal is its last point.
    stop_reason : str
        Why the loop ended (:data:`ppbook.sim.STOP_REASONS`).
    dt : float
        Control period [s].
    world : ppbook.world.World, optional
        Gives ``min_clearance`` (walls and the obstacles present at each tick).
    segments : list of arrays, optional
        The polylines the controller was given (the original path and each appended segment);
        cross-track errors are measured to the nearest of them. Default: ``[path]``.
    events : pandas.DataFrame or mapping, optional
        The replanner's events, with an ``event`` column (counts of diversions and rejoins).
    projection : PathProjection, optional
        The log's (x, y) already projected onto ``path`` (:meth:`PathProjector.project`);
        computed here when None.

    Keys: reached_goal (bool), collided (bool), stop_reason, time_to_goal [s] (nan unless the
    goal was reached), rms_cross_track and max_cross_track [m] (true pose against the commanded
    polylines, every tick), max_deviation_original [m] (against the original path only),
    min_clearance [m] (robot centre to the nearest wall cell or obstacle; nan without either),
    saturated_fraction (share of controlled ticks whose command was clipped), w_sign_reversals
    (of the commanded w, |w| >= 0.01 rad/s), path_length_driven [m], control_effort ∫w²dt
    [rad²/s], final_goal_distance [m], duration [s], ticks, replans (mode-1 diversions or re-plans),
    obstacles_avoided (rejoins of the original path). The trajectory is projected onto ``path``
    once (:func:`project_onto_path`) for the cross-track errors and the motion metrics.
    """
    xy = np.column_stack([np.asarray(log["x"], dtype=float), np.asarray(log["y"], dtype=float)])
    if projection is None:
        projection = project_onto_path(xy, path)
    ct_original = projection.distance
    ct = ct_original
    for seg in (segments or [])[1:]:
        ct = _nearer(ct, xy, seg)
    stop = np.asarray(log["stop"], dtype=bool)
    controlled = ~stop
    w = np.asarray(log["w"], dtype=float)
    t = np.asarray(log["t"], dtype=float)
    goal = stop_reason == "goal"
    end = np.asarray(path, dtype=float)[-1]
    has_walls = world is not None and (world.static is not None or world.obstacles)
    kinds = np.asarray(events["event"]) if events is not None and len(events) else np.array([])
    return {
        "reached_goal": bool(goal),
        "collided": stop_reason == "collision",
        "stop_reason": stop_reason,
        "time_to_goal": float(t[np.argmax(stop)]) if goal else math.nan,
        "rms_cross_track": float(np.sqrt(np.mean(ct ** 2))),
        "max_cross_track": float(ct.max()),
        "max_deviation_original": float(ct_original.max()),
        "min_clearance": float(world.clearance(xy, t).min()) if has_walls else math.nan,
        "saturated_fraction": (float(np.mean(np.asarray(log["saturated"], dtype=bool)[controlled]))
                               if controlled.any() else 0.0),
        "w_sign_reversals": sign_reversals(w[controlled]),
        "path_length_driven": polyline_length(xy),
        "control_effort": float(np.sum(w ** 2) * dt),
        "final_goal_distance": float(np.hypot(*(xy[-1] - end))),
        "duration": float(t[-1]),
        "ticks": int(len(t)),
        "replans": int(np.count_nonzero((kinds == "mode1") | (kinds == "replanned"))),
        "obstacles_avoided": int(np.count_nonzero(kinds == "rejoined")),
        # oscillation, loops, stagnation, past the goal (notebook 06)
        **_motion_metrics(log, path, projection),
    }


def _nearer(ct, xy, segment) -> np.ndarray:
    """``np.minimum(ct, cross_track(xy, segment))``, the cross-track distance measured only for
    the points that ``segment``'s bounding box (a lower bound of the distance to it) leaves
    within ``ct`` [m] of it: the others keep ``ct`` (a point's distance does not depend on the
    other points of the batch)."""
    q = np.asarray(segment, dtype=float)
    lo, hi = q.min(axis=0), q.max(axis=0)
    gap = np.hypot(*np.maximum(np.maximum(lo - xy, xy - hi), 0.0).T)
    near = np.flatnonzero(gap <= ct + 1e-9)
    if not len(near):
        return ct
    ct = ct.copy()
    ct[near] = np.minimum(ct[near], cross_track(xy[near], q))
    return ct


def _motion_metrics(log, path, projection) -> dict:
    """The parameter studies' metrics (:func:`ppbook.motion_metrics.motion_metrics`)."""
    from .motion_metrics import motion_metrics

    return motion_metrics(log, path, projection=projection)
