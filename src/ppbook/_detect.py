"""The numba kernels behind the replanner's per-tick detection (SenseAndAvoid, seed section 4.2.3)
and the collision monitor: scan to world points, each point's nearest waypoint within a reach,
and the obstruction nearest the robot, in one call a tick.

Private module: import it only inside functions (it imports numba). The arithmetic is the numpy
arithmetic of :class:`ppbook.replanner.PathWatch` before, in the same order, so every point and
every decision is equal bit for bit: a world point is ``x + c·lx − s·ly``, ``y + s·lx + c·ly``
with ``lx = r·cos(beam)``; a waypoint is within ``reach`` of a point when
``dx² + dy² < reach²`` (the squares summed, compared strictly: ``scipy.spatial.cKDTree``'s
``distance_upper_bound`` rule, which the replanner used); the goal is covered when libm's
``hypot`` (as ``np.hypot``) is at most the radius. The nearest waypoint is searched in blocks of
the path (:func:`block_boxes`): a block whose bounding box, grown by the reach, does not hold the
point holds no waypoint within reach of it. Of waypoints at exactly equal distance the lowest
index wins (the KD-tree took the one it visited first). Every function here is
``@njit(cache=True)`` and lives in this one file (numba's cache does not see a change in another
file's function); ``ppbook warmup``'s ``simulation`` stage compiles them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: waypoints per block of :func:`block_boxes` (at least; √N for a path of N waypoints)
MIN_BLOCK = 16


def block_size(n: int) -> int:
    """Waypoints per block for a path of ``n`` waypoints: √n, at least :data:`MIN_BLOCK`."""
    return max(MIN_BLOCK, int(math.isqrt(max(n, 1))))


@njit(cache=True)
def block_boxes(path, size):
    """Bounding boxes (b, 4) [m] (x min, x max, y min, y max) of the blocks of ``size``
    consecutive waypoints of ``path`` (n, 2)."""
    px, py = path[:, 0], path[:, 1]
    n = len(px)
    nb = (n + size - 1) // size
    out = np.empty((nb, 4))
    for b in range(nb):
        lo, hi = b * size, min((b + 1) * size, n)
        x0 = x1 = px[lo]
        y0 = y1 = py[lo]
        for j in range(lo + 1, hi):
            x0, x1 = min(x0, px[j]), max(x1, px[j])
            y0, y1 = min(y0, py[j]), max(y1, py[j])
        out[b, 0], out[b, 1], out[b, 2], out[b, 3] = x0, x1, y0, y1
    return out


@njit(cache=True)
def world_points(ranges, keep, x, y, c, s, cosb, sinb):
    """(points (k, 2) [m], ranges (k,) [m], beams (k,)) of the finite readings where ``keep``,
    in beam order, seen from (x, y) with heading cosine ``c`` and sine ``s``; ``cosb``, ``sinb``
    the beams' bearings' cosines and sines in the robot frame."""
    n = len(ranges)
    k = 0
    for i in range(n):
        if keep[i] and math.isfinite(ranges[i]):
            k += 1
    pts = np.empty((k, 2))
    r = np.empty(k)
    beams = np.empty(k, dtype=np.int64)
    k = 0
    for i in range(n):
        ri = ranges[i]
        if keep[i] and math.isfinite(ri):
            lx, ly = ri * cosb[i], ri * sinb[i]
            pts[k, 0] = x + c * lx - s * ly
            pts[k, 1] = y + s * lx + c * ly
            r[k] = ri
            beams[k] = i
            k += 1
    return pts, r, beams


@njit(cache=True)
def _nearest(qx, qy, px, py, boxes, size, reach):
    """(index, squared distance [m²]) of the waypoint nearest (qx, qy) with ``dx² + dy² <
    reach²``, or (-1, reach²)."""
    best = reach * reach
    slack = reach * (1.0 + 1e-9) + 1e-12       # the boxes only cull: grown a little more
    found = -1
    n = len(px)
    for b in range(boxes.shape[0]):
        if (qx < boxes[b, 0] - slack or qx > boxes[b, 1] + slack
                or qy < boxes[b, 2] - slack or qy > boxes[b, 3] + slack):
            continue
        for j in range(b * size, min((b + 1) * size, n)):
            dx, dy = qx - px[j], qy - py[j]
            d2 = dx * dx + dy * dy
            if d2 < best:
                best, found = d2, j
    return found, best


@njit(cache=True)
def obstructed(points, path, boxes, size, reach, first):
    """For each point (k, 2) the nearest waypoint of ``path`` (N, 2)'s index if it lies within
    ``reach`` [m] and is at least ``first``, else -1
    (:meth:`ppbook.replanner.PathWatch._obstructed`)."""
    px, py = path[:, 0], path[:, 1]
    k = points.shape[0]
    out = np.empty(k, dtype=np.int64)
    for i in range(k):
        j, _ = _nearest(points[i, 0], points[i, 1], px, py, boxes, size, reach)
        out[i] = j if j >= first else -1
    return out


#: columns of :func:`detect`'s output rows: the point (x, y) [m], its range [m], its beam, the
#: waypoint it obstructs (-1: none)
X, Y, RANGE, BEAM, WAYPOINT = range(5)


@njit(cache=True)
def detect(ranges, labels, walls, beams, x, y, c, s, path, boxes, size, radius, wall_reach,
           progress, gx, gy, out):
    """One tick of detection (:meth:`ppbook.replanner.PathWatch._sense`).

    ``beams`` (n, 3): each beam's bearing's cosine and sine in the robot frame and whether it
    looks to the front (1.0) or not (0.0); ``path`` (N, 2) the waypoints [m]. The points of the
    front's finite readings seen from (x, y), heading cosine ``c`` and sine ``s``; with
    ``walls``, none where ``labels`` is 0 and those on the map's walls (label 1) only within
    ``wall_reach`` [m] of a waypoint at or past ``progress``. Writes them into the rows of ``out``
    (n, 5; columns :data:`X` ... :data:`WAYPOINT`, the waypoint within ``radius`` at or past
    ``progress``, or -1) in beam order and returns (how many, the row of the obstructing point
    nearest the robot or -1, whether a point lies within ``radius`` of the goal (gx, gy), told
    only when one obstructs).
    """
    n = len(ranges)
    px, py = path[:, 0], path[:, 1]
    w2 = wall_reach * wall_reach
    m = 0
    near = -1
    for i in range(n):
        ri = ranges[i]
        if not (beams[i, 2] != 0.0 and math.isfinite(ri)) or (walls and labels[i] == 0):
            continue
        lx, ly = ri * beams[i, 0], ri * beams[i, 1]
        qx = x + c * lx - s * ly
        qy = y + s * lx + c * ly
        j, d2 = _nearest(qx, qy, px, py, boxes, size, radius)
        if walls and labels[i] == 1 and not (j >= 0 and d2 < w2 and j >= progress):
            continue
        if j < progress:
            j = -1
        out[m, X], out[m, Y], out[m, RANGE], out[m, BEAM], out[m, WAYPOINT] = qx, qy, ri, i, j
        if j >= 0 and (near < 0 or ri < out[near, RANGE]):
            near = m
        m += 1
    covered = False
    if near >= 0:
        for k in range(m):
            if math.hypot(out[k, X] - gx, out[k, Y] - gy) <= radius:
                covered = True
                break
    return m, near, covered


@njit(cache=True)
def monitor_triggered(ranges, cosb, sinb, range_min, hx, hy, ahead, min_points):
    """Whether ``min_points`` scan points lie inside the collision monitor's zone: x in
    [−hx, hx + ahead], |y| <= hy [m] in the robot frame; a NaN reading counts as a point at
    ``range_min`` (:meth:`ppbook.replanner.CollisionMonitor.triggered`)."""
    reach = hx + ahead + hy
    near = 0
    for i in range(len(ranges)):
        if not ranges[i] > reach:
            near += 1
    if near < min_points:
        return False
    inside = 0
    for i in range(len(ranges)):
        ri = ranges[i]
        if ri > reach:
            continue
        if math.isnan(ri):
            ri = range_min
        px, py = ri * cosb[i], ri * sinb[i]
        if px >= -hx and px <= hx + ahead and abs(py) <= hy:
            inside += 1
    return inside >= min_points


@njit(cache=True)
def clear_of(cand, points, clearance):
    """Whether each waypoint of ``cand`` (m, 2) lies at least ``clearance`` [m] from every point
    (k >= 1, 2): ``sqrt(dx² + dy²) >= clearance`` for each point, what the distance to the
    nearest point (``cKDTree(points).query(cand)``) compared before gives; the points are taken
    in blocks of :data:`MIN_BLOCK` whose bounding boxes, grown by ``clearance``, cull them."""
    boxes = block_boxes(points, MIN_BLOCK)
    reach = clearance * (1.0 + 1e-9) + 1e-12
    out = np.ones(cand.shape[0], dtype=np.bool_)
    for i in range(cand.shape[0]):
        cx, cy = cand[i, 0], cand[i, 1]
        for b in range(boxes.shape[0]):
            if (cx < boxes[b, 0] - reach or cx > boxes[b, 1] + reach
                    or cy < boxes[b, 2] - reach or cy > boxes[b, 3] + reach):
                continue
            for j in range(b * MIN_BLOCK, min((b + 1) * MIN_BLOCK, points.shape[0])):
                dx, dy = cx - points[j, 0], cy - points[j, 1]
                if math.sqrt(dx * dx + dy * dy) < clearance:
                    out[i] = False
                    break
            if not out[i]:
                break
    return out
