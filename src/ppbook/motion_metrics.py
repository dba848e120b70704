"""Motion metrics the parameter studies need (seed sections 5.5, 5.9, 5.10; notebook 06).

Each function takes plain arrays of a run's log and answers one question the seed asked by
watching videos: does the robot oscillate (ω sign reversals per metre, overshoot across the
path), loop around a missed waypoint (figure 5.10's "movimientos circulares"), stall without
progress along the path (5.5, "estancamiento"), or roll past the goal after the stop (5.9)?
:func:`motion_metrics` gathers them for :func:`ppbook.metrics.run_metrics`.

>>> import numpy as np
>>> t = np.arange(0, 10, 0.05)
>>> loops_per_target(np.zeros(len(t), int), 1.0 * t)       # yaw turns 10 rad on one target
1
"""

from __future__ import annotations

import math

import numpy as np

#: progress along the path below this [m] counts as no progress (stagnation)
PROGRESS_EPS = 0.02
#: a stall at least this long [s] sets ``stagnated``
STAGNATION_S = 5.0
#: |signed error| below this [m] is treated as on the path when splitting lobes (overshoot)
LOBE_DEADBAND = 0.002


def path_projection(points, path):
    """Arc length [m] of each point's nearest path sample and its signed offset [m] (left +).

    The path is densified to 1 cm; the sign is that of the cross product of the local tangent
    with the point's offset (positive on the path's left, as the robot frame's y). The
    ``progress`` and ``offset`` of :func:`ppbook.metrics.project_onto_path`.

    Parameters
    ----------
    points : array (N, 2) or (2,)
        Positions (x, y) [m], e.g. the log's robot positions.
    path : array (M, 2)
        The path's waypoints (x, y) [m], joined by straight segments.

    Returns
    -------
    s : array (N,)
        Arc length [m] along ``path`` of each point's nearest path sample.
    offset : array (N,)
        Signed distance [m] to that sample (left of the path +).
    """
    from .metrics import project_onto_path

    projection = project_onto_path(points, path)
    return projection.progress, projection.offset


def reversals_per_metre(reversals: int, driven: float) -> float:
    """ω sign reversals per metre driven [1/m] (0 when nothing was driven).

    Parameters
    ----------
    reversals : int
        Sign reversals of the commanded ω (:func:`ppbook.metrics.sign_reversals`).
    driven : float
        Distance driven [m].

    >>> reversals_per_metre(6, 3.0)
    2.0
    """
    return float(reversals) / driven if driven > 0 else 0.0


def overshoot(signed_error, deadband: float = LOBE_DEADBAND) -> float:
    """Largest excursion [m] past the path after crossing it: the peak |e| of every lobe of the
    signed cross-track error but the first.

    The error is split into lobes at its sign changes (samples with |e| < ``deadband`` belong
    to no lobe). The first lobe is the approach (or the corner cut); each later lobe exists only
    because the robot crossed the path and swung to the other side, which is what an
    oscillating or under-damped tracker does. 0 when the robot never crossed the path.

    Parameters
    ----------
    signed_error : array (N,)
        Signed cross-track error [m] per tick (left of the path +; :func:`path_projection`).
    deadband : float
        |e| [m] below which a sample counts as on the path (:data:`LOBE_DEADBAND`).

    >>> e = [0.0, 0.05, 0.1, 0.05, -0.02, -0.04, -0.01, 0.008, 0.0]
    >>> overshoot(e)
    0.04
    """
    e = np.asarray(signed_error, dtype=float)
    e = e[np.abs(e) >= deadband]
    if len(e) < 2:
        return 0.0
    starts = np.flatnonzero(np.sign(e[1:]) != np.sign(e[:-1])) + 1
    if len(starts) == 0:
        return 0.0
    return float(np.max(np.abs(e[starts[0]:])))


def loops_per_target(target_index, yaw) -> int:
    """Full turns of the heading while one target is held (figure 5.10's circles) [count].

    For each stretch of consecutive ticks with the same ``target_index``, the heading's net
    turn (unwrapped ``yaw`` [rad], last minus first) is divided by 2π and rounded down; the
    stretches' counts are summed. Tracking a path turns the heading by the path's own bends,
    which a held target spans only when it is less than one turn, so a count > 0 means the
    robot circled a waypoint it could not reach.

    Parameters
    ----------
    target_index : array (N,) of int
        Index of the held target per tick (the log's ``target_index``).
    yaw : array (N,)
        Heading [rad] per tick (wrapped or not; it is unwrapped here).
    """
    idx = np.asarray(target_index)
    if len(idx) == 0:
        return 0
    psi = np.unwrap(np.asarray(yaw, dtype=float))
    cut = np.flatnonzero(idx[1:] != idx[:-1]) + 1
    first = np.concatenate([[0], cut])
    last = np.concatenate([cut - 1, [len(idx) - 1]])
    turns = np.abs(psi[last] - psi[first]) / (2.0 * math.pi)
    return int(np.sum(np.floor(turns + 1e-9)))


def longest_stall(t, progress, moving=None, eps: float = PROGRESS_EPS) -> float:
    """Longest time [s] during which the best progress along the path grew by less than ``eps``.

    ``progress`` [m] is the arc length of the robot's projection on the path; its running
    maximum is used, so driving back and forth does not count as progress. ``moving`` (bool per
    tick, e.g. not stopped) restricts the count to controlled ticks. The seed's 5.5: with L
    large against the waypoints ahead the robot "se queda atascado" (progress stops).

    Parameters
    ----------
    t : array (N,)
        Time [s] per tick.
    progress : array (N,)
        Arc length [m] of the robot's projection on the path per tick (:func:`path_projection`).
    moving : array (N,) of bool, optional
        Ticks to count (e.g. before the stop signal); default all.
    eps : float
        Smallest gain of the best progress [m] that ends a stall (:data:`PROGRESS_EPS`).

    >>> t = np.arange(0, 10.0, 1.0)
    >>> longest_stall(t, [0, 1, 2, 2, 2, 2, 2.01, 3, 4, 5])   # stalled from t = 2 s to 7 s
    5.0
    """
    t = np.asarray(t, dtype=float)
    best = np.maximum.accumulate(np.asarray(progress, dtype=float))
    if moving is not None:
        keep = np.asarray(moving, dtype=bool)
        t, best = t[keep], best[keep]
    if len(t) < 2:
        return 0.0
    longest, anchor = 0.0, 0
    rises = (np.flatnonzero(np.diff(best) > 0) + 1).tolist()
    t, best = t.tolist(), best.tolist()          # Python floats: the same IEEE sums, faster
    # anchor: first tick of the current stall; a stall ends when progress exceeds anchor + eps
    for k in rises:
        if best[k] - best[anchor] >= eps:
            longest = max(longest, t[k] - t[anchor])
            anchor = k
    return float(max(longest, t[-1] - t[anchor]))


def past_goal(xy_final, path) -> float:
    """Signed distance [m] of the final position beyond the goal, along the path's last
    direction (> 0: the robot rolled past the goal; the seed's 5.9 "distancia extra").

    Parameters
    ----------
    xy_final : (x, y)
        The robot's final position [m].
    path : array (M, 2)
        The path's waypoints (x, y) [m]; its last point is the goal.

    >>> past_goal([2.1, 0.02], [[0, 0], [2, 0]])
    0.1
    """
    q = np.asarray(path, dtype=float)
    d = np.diff(q, axis=0)
    seg = np.hypot(d[:, 0], d[:, 1])
    k = np.flatnonzero(seg > 0)[-1]
    u = d[k] / seg[k]
    return round(float(np.dot(np.asarray(xy_final, dtype=float) - q[-1], u)), 12)


def motion_metrics(log, path, *, projection=None) -> dict:
    """The studies' metrics of one run (keys below); :func:`ppbook.metrics.run_metrics` adds them.

    w_reversals_per_m [1/m] (ω sign reversals per metre driven), overshoot [m]
    (:func:`overshoot`), loops (:func:`loops_per_target`), stagnation_time [s]
    (:func:`longest_stall` over controlled ticks), stagnated (stagnation_time >=
    :data:`STAGNATION_S`), stop_travel [m] (distance driven after the stop signal, 0 when it
    never came), past_goal [m] (:func:`past_goal`).

    Parameters
    ----------
    log : pandas.DataFrame or mapping of column name -> array
        A run's log (:attr:`ppbook.Run.log`) or its columns: ``t`` [s], ``x``, ``y`` [m],
        ``yaw`` [rad], ``w`` [rad/s], ``stop`` and ``target_index``.
    path : array (M, 2)
        The local path's waypoints (x, y) [m] the run tracked.
    projection : ppbook.metrics.PathProjection, optional
        The log's (x, y) already projected onto ``path`` (:func:`ppbook.metrics.project_onto_path`;
        :func:`ppbook.metrics.run_metrics` shares its own); computed here when None.

    Returns
    -------
    dict
        The metrics named above.
    """
    from .geometry import polyline_length
    from .metrics import project_onto_path, sign_reversals

    xy = np.column_stack([np.asarray(log["x"], dtype=float), np.asarray(log["y"], dtype=float)])
    stop = np.asarray(log["stop"], dtype=bool)
    t = np.asarray(log["t"], dtype=float)
    reversals = sign_reversals(np.asarray(log["w"], dtype=float)[~stop])
    if projection is None:
        projection = project_onto_path(xy, path)
    progress, signed = projection.progress, projection.offset
    stall = longest_stall(t, progress, ~stop)
    if stop.any():
        after = xy[int(np.argmax(stop)):]
        travel = float(np.sum(np.hypot(*np.diff(after, axis=0).T))) if len(after) > 1 else 0.0
    else:
        travel = 0.0
    return {
        "w_reversals_per_m": reversals_per_metre(reversals, polyline_length(xy)),
        "overshoot": overshoot(signed[~stop]),
        "loops": loops_per_target(np.asarray(log["target_index"])[~stop],
                                  np.asarray(log["yaw"], dtype=float)[~stop]),
        "stagnation_time": stall,
        "stagnated": bool(stall >= STAGNATION_S),
        "stop_travel": travel,
        "past_goal": past_goal(xy[-1], path),
    }
