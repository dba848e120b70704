"""Plane geometry shared by every module: angles, world <-> robot frames, polar scan points.

Frames follow ROS REP 103: the robot frame has x forward and y to the left; yaw is measured
counter-clockwise from the world x axis. Each helper exists here once.
"""

from __future__ import annotations

import numpy as np


def wrap_angle(angle):
    """Wrap an angle or array of angles (rad) into [-pi, pi).

    Parameters
    ----------
    angle : float or array_like
        Angle(s) [rad].

    >>> float(wrap_angle(3 * np.pi / 2))
    -1.5707963267948966
    """
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def world_to_robot(points, pose):
    """Express world points (…, 2) [m] in the frame of a robot at ``pose`` = (x, y, yaw).

    Replaces the seed's ``TF_world_to_robot`` (section 5.4: waypoints into the robot frame).

    Parameters
    ----------
    points : array_like (N, 2)
        Points [m] (or grid units where stated).
    pose : (x, y, yaw)
        Robot pose [m, m, rad].

    >>> world_to_robot([0.0, 1.0], (1.0, 0.0, np.pi / 2)).round(12).tolist()
    [1.0, 1.0]
    """
    x, y, yaw = pose
    p = np.asarray(points, dtype=float)
    dx, dy = p[..., 0] - x, p[..., 1] - y
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=-1)


def robot_to_world(points, pose):
    """Express robot-frame points (…, 2) [m] in the world frame; inverse of :func:`world_to_robot`.

    Replaces the seed's ``TF_robot_to_world`` (section 4.2.3: lidar points into the map).

    Parameters
    ----------
    points : array_like (N, 2)
        Points [m] (or grid units where stated).
    pose : (x, y, yaw)
        Robot pose [m, m, rad].

    >>> robot_to_world([1.0, 0.0], (1.0, 0.0, np.pi / 2)).round(12).tolist()
    [1.0, 1.0]
    """
    x, y, yaw = pose
    p = np.asarray(points, dtype=float)
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([x + c * p[..., 0] - s * p[..., 1], y + s * p[..., 0] + c * p[..., 1]], axis=-1)


def polar_to_points(ranges, angles):
    """Robot-frame points (n, 2) [m] of polar readings; replaces ``laser_scan_point_to_world_coordinates``'s first half.

    Parameters
    ----------
    ranges : array_like
        Distances [m].
    angles : array_like
        Bearings [rad], same shape as ``ranges``.
    """
    r = np.asarray(ranges, dtype=float)
    a = np.asarray(angles, dtype=float)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)


def polyline_lengths(points):
    """Cumulative arc length (n,) [m] along a polyline (n, 2), starting at 0.

    Parameters
    ----------
    points : array_like (N, 2)
        Polyline vertices.
    """
    p = np.asarray(points, dtype=float)
    seg = np.hypot(*np.diff(p, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(seg)])


def polyline_length(points) -> float:
    """Total length [m] of a polyline (n, 2); 0 for a single point.

    Parameters
    ----------
    points : array_like (N, 2)
        Polyline vertices.

    >>> polyline_length([[0, 0], [3, 4], [3, 5]])
    6.0
    """
    return float(polyline_lengths(points)[-1])


def point_to_polyline_distance(points, polyline):
    """Distance (m,) [m] from each of ``points`` (m, 2) to the nearest point of ``polyline`` (n, 2).

    Vectorised over points and segments; the cross-track error of a run uses it.

    Parameters
    ----------
    points : array_like (N, 2)
        Points [m] (or grid units where stated).
    polyline : array_like (M, 2)
        Polyline vertices [m].

    >>> float(point_to_polyline_distance([[0.5, 0.3]], [[0, 0], [1, 0]])[0])
    0.3
    """
    p = np.atleast_2d(np.asarray(points, dtype=float))
    q = np.asarray(polyline, dtype=float)
    if len(q) == 1:
        return np.hypot(*(p - q[0]).T)
    a, b = q[:-1], q[1:]
    ab = b - a
    ab2 = np.einsum("ij,ij->i", ab, ab)
    ab2 = np.where(ab2 > 0, ab2, 1.0)
    ap = p[:, None, :] - a[None, :, :]
    t = np.clip(np.einsum("mij,ij->mi", ap, ab) / ab2, 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    return np.min(np.hypot(*(p[:, None, :] - closest).transpose(2, 0, 1)), axis=1)


def heading_changes(points):
    """Absolute heading change (n-2,) [rad] at each interior vertex of a polyline (n, 2).

    Parameters
    ----------
    points : array_like (N, 2)
        Polyline vertices [m], N >= 3.
    """
    p = np.asarray(points, dtype=float)
    d = np.diff(p, axis=0)
    heading = np.arctan2(d[:, 1], d[:, 0])
    return np.abs(wrap_angle(np.diff(heading)))


def path_curvature(path) -> np.ndarray:
    """Unsigned curvature [1/m] at each point of a polyline: the circle through each point and
    its neighbours (0 at the ends and on straight stretches).

    Parameters
    ----------
    path : array_like (N, 2)
        Points [m].

    >>> path_curvature([[1, 0], [0, 1], [-1, 0]]).round(6).tolist()
    [0.0, 1.0, 0.0]
    """
    p = np.asarray(path, dtype=float)
    k = np.zeros(len(p))
    if len(p) < 3:
        return k
    a, b, c = p[:-2], p[1:-1], p[2:]
    ab, bc, ca = (np.hypot(*(b - a).T), np.hypot(*(c - b).T), np.hypot(*(a - c).T))
    cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    denom = ab * bc * ca
    k[1:-1] = np.where(denom > 1e-12, 2.0 * cross / np.where(denom > 1e-12, denom, 1.0), 0.0)
    return k
