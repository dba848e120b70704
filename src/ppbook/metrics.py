"""Metrics of a simulated run (cross-track error, clearance, effort, the replanner's outcome).

Everything here is vectorised over the whole log. Collisions and clearance are the world's
(:class:`ppbook.world.World`: walls and obstacles, one definition).
"""

from __future__ import annotations

import math

import numpy as np

from .geometry import polyline_length

#: |w| below this [rad/s] is treated as zero when counting sign reversals
W_ZERO = 0.01


def cross_track(points, path, *, spacing: float = 0.02) -> np.ndarray:
    """Distance (m,) [m] from each point (m, 2) to the polyline ``path`` (n, 2).

    A cKDTree on the path densified to ``spacing`` [m] proposes the 4 nearest samples; the
    exact point-to-segment distance is then taken over their segments and the neighbours of
    those, so the result equals :func:`ppbook.geometry.point_to_polyline_distance` in
    O(m log n) instead of O(m·n).

    Parameters
    ----------
    points : array_like (m, 2) or (2,)
        Points [m], e.g. a run's logged (x, y).
    path : array_like (n, 2)
        The polyline [m]; one point gives the distance to that point.
    spacing : float
        Densification step [m] of the k-d tree's samples along the path.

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


def run_metrics(log, path, stop_reason, *, dt, world=None, segments=None, events=None) -> dict:
    """The metrics dict of a run (keys below), all from the log in one vectorised pass.

    Parameters
    ----------
    log : pandas.DataFrame
        The run's log (:class:`ppbook.sim.Run`).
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
    events : pandas.DataFrame, optional
        The replanner's events (counts of diversions and rejoins).

    Keys: reached_goal (bool), collided (bool), stop_reason, time_to_goal [s] (nan unless the
    goal was reached), rms_cross_track and max_cross_track [m] (true pose against the commanded
    polylines, every tick), max_deviation_original [m] (against the original path only),
    min_clearance [m] (robot centre to the nearest wall cell or obstacle; nan without either),
    saturated_fraction (share of controlled ticks whose command was clipped), w_sign_reversals
    (of the commanded w, |w| >= 0.01 rad/s), path_length_driven [m], control_effort ∫w²dt
    [rad²/s], final_goal_distance [m], duration [s], ticks, replans (mode-1 diversions or re-plans),
    obstacles_avoided (rejoins of the original path).
    """
    xy = log[["x", "y"]].to_numpy()
    ct_original = cross_track(xy, path)
    ct = ct_original
    for seg in (segments or [])[1:]:
        ct = np.minimum(ct, cross_track(xy, seg))
    stop = log["stop"].to_numpy()
    controlled = ~stop
    w = log["w"].to_numpy()
    t = log["t"].to_numpy()
    goal = stop_reason == "goal"
    end = np.asarray(path, dtype=float)[-1]
    has_walls = world is not None and (world.static is not None or world.obstacles)
    kinds = events["event"].to_numpy() if events is not None and len(events) else np.array([])
    return {
        "reached_goal": bool(goal),
        "collided": stop_reason == "collision",
        "stop_reason": stop_reason,
        "time_to_goal": float(t[np.argmax(stop)]) if goal else math.nan,
        "rms_cross_track": float(np.sqrt(np.mean(ct ** 2))),
        "max_cross_track": float(ct.max()),
        "max_deviation_original": float(ct_original.max()),
        "min_clearance": float(world.clearance(xy, t).min()) if has_walls else math.nan,
        "saturated_fraction": (float(np.mean(log["saturated"].to_numpy()[controlled]))
                               if controlled.any() else 0.0),
        "w_sign_reversals": sign_reversals(w[controlled]),
        "path_length_driven": polyline_length(xy),
        "control_effort": float(np.sum(w ** 2) * dt),
        "final_goal_distance": float(np.hypot(*(xy[-1] - end))),
        "duration": float(t[-1]),
        "ticks": int(len(t)),
        "replans": int(np.count_nonzero((kinds == "mode1") | (kinds == "replanned"))),
        "obstacles_avoided": int(np.count_nonzero(kinds == "rejoined")),
        **_motion_metrics(log, path),   # oscillation, loops, stagnation, past the goal (notebook 06)
    }


def _motion_metrics(log, path) -> dict:
    """The parameter studies' metrics (:func:`ppbook.motion_metrics.motion_metrics`)."""
    from .motion_metrics import motion_metrics

    return motion_metrics(log, path)
