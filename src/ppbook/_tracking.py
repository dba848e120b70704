"""The numba kernel behind :func:`ppbook.simulate` for a run without the lidar: the whole 20 Hz
loop of a target-based controller (pure pursuit, lateral PID, Regulated Pure Pursuit) compiled.

:func:`segment_distances` is the metrics' exact distance from each logged position to the
path's candidate segments (:meth:`ppbook.metrics.PathProjector.project`), the numpy arithmetic
of old, per point.

Private module: import it only inside functions (it imports numba). :func:`track` does, per tick,
what :func:`ppbook.sim._loop` does with :class:`ppbook.controllers.PurePursuit`,
:class:`~ppbook.controllers.LateralPID` or :class:`~ppbook.controllers.RegulatedPurePursuit` and
their waypoint supplies: the same arithmetic in the same order, with :func:`hypot` CPython's
``math.hypot`` (libm's differs in the last bit on one call in 170), so the runs are equal bit
for bit. The Python classes stay the definition (and serve the replanner, which edits the path
every tick); ``tests/test_run_cost.py`` compares the two. The world's checks and the early stop
do not change the trajectory of a run without the lidar, so :mod:`ppbook.sim` applies them to
the recorded poses afterwards. Every function here is ``@njit(cache=True)`` and lives in this one
file (numba's cache does not see a change in another file's function).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# the waypoint supplies and controllers (kinds[TARGET], kinds[CONTROLLER])
SEED, SEQUENTIAL, CONTINUOUS = 0, 1, 2
PURE_PURSUIT, LATERAL_PID, REGULATED = 0, 1, 2
# kinds (int64): what runs; flags are 0 / 1
TARGET, CONTROLLER, TEXTBOOK, END_ADAPTIVE, RELEASE, VELOCITY_SCALED, TICKS, DELAY = range(8)
# settings (float64)
(LOOKAHEAD, GOAL_TOL, WAYPOINT_TOL, SPEED, DT, ALPHA, MAX_V, MAX_W, NOISE_LIN, NOISE_ANG, KP, KI,
 KD, LOOK_TIME, MIN_LOOK, MAX_LOOK, MIN_RADIUS, MIN_SPEED, APPROACH, APPROACH_SPEED, ROT_ANGLE,
 ROT_RATE, ROT_MAX, ROT_STEP) = range(24)
# columns of the log (ppbook.sim.COLUMNS)
WIDTH = 21


@njit(cache=True)
def _square(x):
    """x² as an exact pair (rounded, error): Veltkamp-Dekker."""
    p = x * x
    c = 134217729.0 * x
    hi = c - (c - x)
    lo = x - hi
    return p, ((hi * hi - p) + hi * lo + lo * hi) + lo * lo


@njit(cache=True)
def hypot(x, y):
    """CPython's ``math.hypot(x, y)`` (``vector_norm`` of Modules/mathmodule.c: lossless scaling,
    exact squares, compensated sum, a corrected square root), bit for bit."""
    a, b = abs(x), abs(y)
    if math.isinf(a) or math.isinf(b):
        return math.inf
    if math.isnan(a) or math.isnan(b):
        return math.nan
    m = a if a > b else b
    if m == 0.0:
        return m
    _, e = math.frexp(m)
    if e < -1021:                       # subnormal: never a distance of the loop
        return math.hypot(a, b)
    scale = math.ldexp(1.0, -e)
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for v in (a, b):
        hi, lo = _square(v * scale)
        s = csum + hi
        frac2 += (csum - s) + hi
        csum = s
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _square(h)
    s = csum - hi
    frac2 += (csum - s) - hi
    csum = s
    frac1 -= lo
    h += (csum - 1.0 + (frac1 + frac2)) / (2.0 * h)
    return h / scale


@njit(cache=True)
def _seed_target(px, py, last, i, holding, x, y, yaw, lookahead, tolerance, release):
    """:meth:`ppbook.controllers.SeedTarget.update`: (index, holding, at_end)."""
    if holding:
        ex, ey = px[i] - x, py[i] - y
        if hypot(ex, ey) <= tolerance:
            holding = False
        elif release and i < last and math.cos(yaw) * ex + math.sin(yaw) * ey < 0.0:
            holding = False
            i += 1
    if not holding:
        while i < last and hypot(px[i] - x, py[i] - y) < lookahead:
            i += 1
        holding = True
    return i, holding, i == last and hypot(px[i] - x, py[i] - y) < lookahead


@njit(cache=True)
def _nearest(px, py, last, x, y):
    """:meth:`ppbook.controllers.ContinuousTarget._nearest` on the span 0..last."""
    best, k, uk = math.inf, 0, 0.0
    for j in range(last):
        ax, ay = px[j], py[j]
        bx, by = px[j + 1] - ax, py[j + 1] - ay
        ab2 = bx * bx + by * by
        u = ((x - ax) * bx + (y - ay) * by) / ab2 if ab2 != 0.0 else 0.0
        u = min(1.0, max(0.0, u))
        d = hypot(ax + u * bx - x, ay + u * by - y)
        if d < best:
            best, k, uk = d, j, u
    return k, uk


@njit(cache=True)
def _continuous_target(px, py, cum, last, seg, u, cseg, cu, x, y, lookahead):
    """:meth:`ppbook.controllers.ContinuousTarget.update` after its first search:
    (seg, u, cseg, cu, remaining, index, tx, ty, at_end)."""
    j, d, k = seg, math.inf, seg
    while True:
        ax, ay = px[j], py[j]
        bx, by = px[j + 1] - ax, py[j + 1] - ay
        ab2 = bx * bx + by * by
        if ab2 == 0.0:
            uj = 0.0
        else:
            uj = ((x - ax) * bx + (y - ay) * by) / ab2
            uj = uj if uj > 0.0 else 0.0
            uj = uj if uj < 1.0 else 1.0
        dj = hypot(ax + uj * bx - x, ay + uj * by - y)
        if dj > d:
            break
        k, u, d = j, uj, dj
        if j + 1 >= last:
            break
        j += 1
    seg = k
    remaining = cum[last] - (cum[k] + u * (cum[k + 1] - cum[k]))
    if k > cseg or (k == cseg and u > cu):
        cseg, cu = k, u
    k, v = cseg, cu
    r2 = lookahead * lookahead
    while True:
        ax, ay = px[k], py[k]
        bx, by = px[k + 1] - ax, py[k + 1] - ay
        sx, sy = ax + v * bx - x, ay + v * by - y
        if sx * sx + sy * sy >= r2:
            break
        a = bx * bx + by * by
        if a > 0.0:
            b = sx * bx + sy * by
            c = sx * sx + sy * sy - r2
            t = (-b + math.sqrt(b * b - a * c)) / a
            if v + t <= 1.0:
                v += t
                break
        if k + 1 == last:
            v = 1.0
            break
        k, v = k + 1, 0.0
    tx = px[k] + v * (px[k + 1] - px[k])
    ty = py[k] + v * (py[k + 1] - py[k])
    at_end = k + 1 == last and v == 1.0 and hypot(tx - x, ty - y) < lookahead
    return seg, u, k, v, remaining, (k + 1 if v > 0.0 else k), tx, ty, at_end


@njit(cache=True)
def _arc_step(x, y, yaw, v, w, dt):
    """:func:`ppbook.robot.arc_step`."""
    dyaw = w * dt
    new_yaw = yaw + dyaw
    if abs(dyaw) < 1e-9:
        return x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), new_yaw
    r = v / w
    return (x + r * (math.sin(new_yaw) - math.sin(yaw)),
            y - r * (math.cos(new_yaw) - math.cos(yaw)), new_yaw)


@njit(cache=True)
def track(px, py, cum, schedule, kinds, prm, noise, start, out):
    """Run the loop from ``start`` (x, y, yaw) for at most ``kinds[TICKS]`` ticks into ``out``
    (ticks, :data:`WIDTH`), one row a tick as :func:`ppbook.sim._loop` records it; returns
    (rows, goal reached). ``px, py`` the local waypoints [m], ``cum`` their arc length [m]
    (``ContinuousTarget.cum``), ``schedule`` the curvature-adaptive L per waypoint (empty: none),
    ``noise`` (ticks, 2) the odometry noise draws (empty: none)."""
    target, controller = kinds[TARGET], kinds[CONTROLLER]
    textbook, end_adaptive, release = kinds[TEXTBOOK] == 1, kinds[END_ADAPTIVE] == 1, kinds[RELEASE] == 1
    n_max, delay = kinds[TICKS], kinds[DELAY]
    lookahead, goal_tol, speed, dt = prm[LOOKAHEAD], prm[GOAL_TOL], prm[SPEED], prm[DT]
    alpha, vmax, wmax = prm[ALPHA], prm[MAX_V], prm[MAX_W]
    noisy = len(noise) > 0
    last = len(px) - 1
    gx, gy = px[last], py[last]
    # what the log shows of the controller (the _Tracker's first values)
    t_index, t_x, t_y, t_dy, t_look = 0, gx, gy, 0.0, lookahead
    # the waypoint supply
    i, holding, at_end, tx, ty = 0, False, False, px[0], py[0]
    seg, u, cseg, cu, searched, remaining = 0, 0.0, 0, 0.0, False, cum[last]
    integral, previous, has_previous, v_last, w_last = 0.0, 0.0, False, 0.0, 0.0
    qv, qw, qpos = np.zeros(max(delay, 1)), np.zeros(max(delay, 1)), 0
    x, y, yaw = start[0], start[1], start[2]
    ox, oy, oyaw = x, y, yaw
    va = wa = 0.0
    stopped = False
    rows = 0
    for k in range(n_max):
        v = w = 0.0
        if not stopped:
            if hypot(gx - ox, gy - oy) <= goal_tol:
                stopped = True
            else:
                # the lookahead the target search uses
                if controller == REGULATED:
                    if kinds[VELOCITY_SCALED] == 1:
                        L0 = min(prm[MAX_LOOK], max(prm[MIN_LOOK], abs(v_last) * prm[LOOK_TIME]))
                    else:
                        L0 = lookahead
                elif len(schedule) > 0:
                    L0 = schedule[i]
                else:
                    L0 = lookahead
                if controller == LATERAL_PID:
                    t_look = L0
                # the waypoint supply's update at the believed pose
                if target == SEED:
                    i, holding, at_end = _seed_target(px, py, last, i, holding, ox, oy, oyaw, L0,
                                                      prm[WAYPOINT_TOL], release)
                    tx, ty = px[i], py[i]
                elif target == SEQUENTIAL:
                    if i < last and hypot(px[i] - ox, py[i] - oy) < L0:
                        i += 1
                    tx, ty = px[i], py[i]
                    at_end = i == last and hypot(px[i] - ox, py[i] - oy) < L0
                elif last == 0:
                    i, tx, ty, remaining = 0, px[0], py[0], 0.0
                    at_end = hypot(tx - ox, ty - oy) < L0
                else:
                    if not searched:
                        seg, u = _nearest(px, py, last, ox, oy)
                        cseg, cu, searched = seg, u, True
                    seg, u, cseg, cu, remaining, i, tx, ty, at_end = _continuous_target(
                        px, py, cum, last, seg, u, cseg, cu, ox, oy, L0)
                t_index, t_x, t_y = i, tx, ty
                c, s = math.cos(oyaw), math.sin(oyaw)
                ex, ey = tx - ox, ty - oy
                dx, dy = c * ex + s * ey, -s * ex + c * ey
                t_dy = dy
                if controller == PURE_PURSUIT:
                    L = L0
                    if end_adaptive and at_end:
                        L = min(L0, max(hypot(tx - ox, ty - oy), goal_tol, 1e-3))
                    t_look = L
                    v = speed
                    w = ((speed if textbook else 1.0) * (2.0 * 1.0 / (L * L))) * dy
                elif controller == LATERAL_PID:
                    integral += dy * dt
                    derivative = (dy - previous) / dt if has_previous else 0.0
                    previous, has_previous = dy, True
                    v = speed
                    w = prm[KP] * dy + prm[KI] * integral + prm[KD] * derivative
                else:
                    t_look = L0
                    if abs(math.atan2(dy, dx)) > prm[ROT_ANGLE]:
                        want = math.copysign(min(prm[ROT_RATE], prm[ROT_MAX]), dy)
                        w = min(max(want, w_last - prm[ROT_STEP]), w_last + prm[ROT_STEP])
                        v_last, w_last = 0.0, w
                    else:
                        d = math.sqrt(dx * dx + dy * dy)
                        curvature = 2.0 * dy / (d * d) if d > 1e-6 else 0.0
                        v = speed
                        if curvature != 0.0:
                            radius = 1.0 / abs(curvature)
                            if radius < prm[MIN_RADIUS]:
                                v = speed * radius / prm[MIN_RADIUS]
                        v = max(v, prm[MIN_SPEED])
                        if prm[APPROACH] > 0 and remaining < prm[APPROACH]:
                            to_end = hypot(px[last] - ox, py[last] - oy)
                            v = min(v, max(v * to_end / prm[APPROACH], prm[APPROACH_SPEED]))
                        v = min(v, speed)
                        w = v * curvature
                        v_last, w_last = v, w
        sat = False
        if stopped:
            v = w = 0.0
        else:
            if v > vmax:
                v, sat = vmax, True
            elif v < -vmax:
                v, sat = -vmax, True
            if w > wmax:
                w, sat = wmax, True
            elif w < -wmax:
                w, sat = -wmax, True
        if delay:
            va_cmd, wa_cmd = qv[qpos], qw[qpos]
            qv[qpos], qw[qpos] = v, w
            qpos = (qpos + 1) % delay
        else:
            va_cmd, wa_cmd = v, w
        va += alpha * (va_cmd - va)
        wa += alpha * (wa_cmd - wa)
        row = out[k]
        row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7] = k * dt, x, y, yaw, v, w, va, wa
        row[8], row[9], row[10], row[11], row[12] = t_index, t_x, t_y, t_dy, t_look
        row[13], row[14], row[15], row[16], row[17] = 0.0, 0.0, -1.0, stopped, sat
        row[18], row[19], row[20] = ox, oy, oyaw
        rows = k + 1
        if stopped and abs(va) < 1e-3 and abs(wa) < 1e-3:
            resting = True
            for q in range(delay):
                if qv[q] != 0.0 or qw[q] != 0.0:
                    resting = False
            if resting:
                break
        nx, ny, nyaw = _arc_step(x, y, yaw, va, wa, dt)
        if noisy:
            ds = va * dt
            ds_m = ds * (1.0 + prm[NOISE_LIN] * noise[k, 0])
            dyaw_m = wa * dt + prm[NOISE_ANG] * abs(ds) * noise[k, 1]
            ox, oy, oyaw = _arc_step(ox, oy, oyaw, ds_m / dt, dyaw_m / dt, dt)
        else:
            ox, oy, oyaw = nx, ny, nyaw
        x, y, yaw = nx, ny, nyaw
    return rows, stopped


@njit(cache=True)
def segment_distances(p, q, segment, idx):
    """Distance (m,) [m] from each point ``p`` (m, 2) to the polyline ``q`` (n >= 2, 2) over its
    candidate segments: those of the samples ``idx`` (m, k) (``segment``: each sample's segment)
    and their neighbours, clipped to the polyline; the arithmetic and its order of numpy's
    ``PathProjector.project`` before (libm's hypot, as ``np.hypot``)."""
    m, k = idx.shape
    last = len(q) - 2
    out = np.empty(m)
    for i in range(m):
        best = math.inf
        for j in range(k):
            for o in (-1, 0, 1):
                s = min(max(segment[idx[i, j]] + o, 0), last)
                ax, ay = q[s, 0], q[s, 1]
                bx, by = q[s + 1, 0] - ax, q[s + 1, 1] - ay
                l2 = bx * bx + by * by
                apx, apy = p[i, 0] - ax, p[i, 1] - ay
                t = (apx * bx + apy * by) / (l2 if l2 > 0 else 1.0)
                t = min(max(t, 0.0), 1.0)
                d = math.hypot(apx - t * bx, apy - t * by)
                if d < best:
                    best = d
        out[i] = best
    return out
