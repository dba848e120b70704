"""Figures of the replanner (seed section 4.2): obstacles, the avoidance (figure 4.12), a scan and
its windows (figures 4.8-4.11), the local-waypoint vector (figure 4.17) and the controller
response with the mode transitions (figure 7.2.2).
"""

from __future__ import annotations

import math

import numpy as np

from ._common import axes_for, legend_outside
from .maps import plot_gridmap

OBSTACLE_COLOR = "saddlebrown"
ORIGINAL_COLOR = "tab:blue"
REPLANNED_COLOR = "tab:green"
ROBOT_COLOR = "gold"
CUT_COLOR = "tab:red"
RETURN_COLOR = "tab:purple"
#: background colour of each replanner mode in time plots (0: none)
MODE_COLORS = {1: "#fde0c5", 2: "#d4ecd4", 3: "#dcd6f0"}


def draw_obstacles(ax, obstacles, *, t=None, label="obstacle (not in the map)"):
    """Draw Box / Cylinder obstacles; those not yet present at ``t`` [s] with a dashed outline.

    Returns the list of patches.

    Parameters
    ----------
    ax : matplotlib Axes
        Axes to draw on.
    obstacles : iterable of ppbook.world.Box or ppbook.world.Cylinder
        The obstacles.
    t : float, optional
        Time [s] that decides which obstacles are present; None draws them all filled.
    label : str or None
        Legend label of the first patch (None: no legend entry).
    """
    from matplotlib.patches import Circle, Polygon

    from ..world import Box

    patches = []
    for k, ob in enumerate(obstacles):
        present = t is None or ob.present(t)
        style = dict(facecolor=OBSTACLE_COLOR if present else "none", edgecolor=OBSTACLE_COLOR,
                     alpha=0.75 if present else 1.0, ls="-" if present else "--", lw=1.2,
                     zorder=3, label=label if k == 0 else None)
        patch = (Polygon(ob.corners(), closed=True, **style) if isinstance(ob, Box)
                 else Circle(ob.center, ob.radius, **style))
        ax.add_patch(patch)
        patches.append(patch)
    return patches


def _event_points(run):
    """The kinds (k,) and (x, y) points (k, 2) [m] of ``run.events``, as numpy arrays."""
    ev = run.events
    if ev is None or not len(ev):
        return np.array([], dtype=object), np.empty((0, 2))
    return ev["event"].to_numpy(dtype=object), ev[["x", "y"]].to_numpy(dtype=float)


def zoom_to(ax, points, margin=0.8):
    """Limit ``ax`` to the bounding box of ``points`` (k, 2) [m] plus ``margin`` [m].

    Parameters
    ----------
    ax : matplotlib Axes
        Axes whose limits are set.
    points : array_like (k, 2)
        Points [m] to keep in view.
    margin : float
        Space [m] added on every side.
    """
    p = np.asarray(points, dtype=float)
    lo, hi = p.min(axis=0) - margin, p.max(axis=0) + margin
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])


def plot_avoidance(run, ax=None, *, show_map=True, legend=True, zoom=True, title=None):
    """Figure 4.12 from a Run: original path, replanned segments (dashed) and their global
    waypoints, the cut point (obstruction), the return point, the robot's trajectory.

    ``zoom`` limits the axes to the paths, the robot and the obstacles (plus 0.8 m).
    Returns the Axes.

    Parameters
    ----------
    run : ppbook.sim.Run
        A run simulated with ``replan=True``.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    show_map : bool
        Draw the run's GridMap underneath (when it has one).
    legend : bool
        Draw the legend (outside the axes, on the right).
    zoom : bool
        Limit the axes to the paths, the robot and the obstacles.
    title : str, optional
        Axes title (a default from the run's metrics when None; "" for none).
    """
    ax = axes_for(ax, figsize=(8.5, 5.5))
    if show_map and run.gridmap is not None:
        plot_gridmap(run.gridmap, ax=ax, zorder=0)
    draw_obstacles(ax, run.obstacles)
    path = np.asarray(run.path)
    ax.plot(path[:, 0], path[:, 1], "-", color=ORIGINAL_COLOR, lw=1.5, label="original path")
    for k, seg in enumerate(run.appended):
        ax.plot(seg[:, 0], seg[:, 1], "--", color=REPLANNED_COLOR, lw=1.8, zorder=5,
                label="replanned path" if k == 0 else None)
    kinds, at = _event_points(run)          # numpy, not pandas: a redraw in an explorer
    replanning = np.isin(kinds, ["mode1", "mode2", "mode3"])
    if replanning.any():
        ax.plot(*at[replanning].T, "s", color=REPLANNED_COLOR, ms=6, mec="k", mew=0.5,
                label="replanning waypoints", zorder=5)
    if (kinds == "sighted").any():
        ax.plot(*at[kinds == "sighted"].T, "X", color=CUT_COLOR, ms=9, mec="k", mew=0.5,
                label="path meets the obstacle", zorder=6)
    if (kinds == "mode3").any():
        ax.plot(*at[kinds == "mode3"].T, "o", color=RETURN_COLOR, ms=9, mec="k", mew=0.5,
                label="return point", zorder=6)
    log = run.log
    x, y = log["x"].to_numpy(), log["y"].to_numpy()
    ax.plot(x, y, "-", color=ROBOT_COLOR, lw=3.0, label="robot", zorder=4)
    ax.plot(x[-1], y[-1], "o", color="k", ms=4, zorder=7)
    if zoom:
        pts = [path, log[["x", "y"]].to_numpy(), *run.appended]
        pts += [np.atleast_2d(ob.center) for ob in run.obstacles]
        zoom_to(ax, np.vstack(pts))
    m = run.metrics
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title if title is not None else
                 f"{m['stop_reason']}: {m['obstacles_avoided']} avoided, min clearance "
                 f"{m['min_clearance']:.2f} m")
    if legend:
        legend_outside(ax, frameon=False)
    return ax


def decision_scan(run, event: str, k: int = 0) -> dict:
    """What the replanner saw and chose at the ``k``-th ``event`` of ``run.events`` (``"mode1"``,
    ``"mode2"``, ``"mode3"``), recomputed from the logged scan with the replanner's own rule
    (:func:`ppbook.replanner.open_beams`), for :func:`plot_decision`.

    Returns a dict: ``pose`` (x, y, yaw), ``bearings_deg`` and ``ranges`` of the window's beams
    (robot frame, counter-clockwise from straight ahead), ``reach`` [m] a beam must see past,
    ``open_raw`` (beams past reach, the seed's rule) and ``open`` (with the bubble), ``chosen_deg``,
    ``target`` (the new waypoint), and for mode 3 ``probe`` (start, end) and ``return_point``.

    Parameters
    ----------
    run : ppbook.sim.Run
        A run simulated with ``replan=True``.
    event : {"mode1", "mode2", "mode3"}
        The kind of decision.
    k : int
        Which of the run's events of that kind (0: the first).
    """
    from ..errors import require
    from ..lidar import beam_angles, window_indices
    from ..replanner import open_beams

    require_scans(run)
    require(event in ("mode1", "mode2", "mode3"), f"event must be mode1, mode2 or mode3, got {event!r}")
    ev = run.events
    rows = ev[ev["event"] == event]
    require(len(rows) > k, f"the run has {len(rows)} {event!r} events; pick k < {len(rows)}")
    e = rows.iloc[k]
    tick = tick_at(run, float(e["t"]))
    row = run.log.iloc[tick]
    pose = (float(row["x"]), float(row["y"]), float(row["yaw"]))
    rp = run.params.replanner
    ranges = run.scans[tick].astype(float)
    win = window_indices(float(e["window_center_deg"]), float(e["window_half_deg"]), len(ranges))
    angles = beam_angles(len(ranges))[win]
    reach = (rp.detect_distance if event == "mode1" else rp.mode2_segment_length) + rp.clearance
    out = {"t": float(e["t"]), "event": event, "pose": pose, "bearings_deg": np.degrees(angles),
           "ranges": ranges[win], "reach": reach,
           "open_raw": open_beams(ranges[win], angles, reach, 0.0),
           "open": open_beams(ranges[win], angles, reach, rp.clearance),
           "chosen_deg": float(e["angle_deg"]), "target": (float(e["x"]), float(e["y"])),
           "window": (float(e["window_center_deg"]), float(e["window_half_deg"])),
           "range_max": float(run.params.lidar.range_max)}
    if event == "mode3":
        earlier = ev[(ev["event"].isin(["mode1", "mode2"])) & (ev["t"] < e["t"])]
        start = (float(earlier["x"].iloc[-1]), float(earlier["y"].iloc[-1]))
        beam = int(np.argmin(np.abs(angles - math.radians(out["chosen_deg"]))))
        reading = float(ranges[win][beam])
        length = min(reading, out["range_max"]) if np.isfinite(reading) else out["range_max"]
        heading = pose[2] + math.radians(out["chosen_deg"])
        out["probe"] = (start, (start[0] + length * math.cos(heading),
                                start[1] + length * math.sin(heading)))
        out["return_point"] = out["target"]
    return out


def _runs(mask):
    """(first, last) index pairs of the runs of True in ``mask``."""
    m = np.concatenate([[0], np.asarray(mask, dtype=np.int8), [0]])
    edges = np.flatnonzero(np.diff(m))
    return list(zip(edges[::2], edges[1::2] - 1))


def plot_decision(run, event: str, k: int = 0, axes=None, *, title=None):
    """Figures 4.8, 4.10, 4.11 for one decision: on the left the world (scan hits, the window
    searched, the chosen direction and the new waypoint; in mode 3 the probe and the return
    point), on the right the window's readings in the robot's own frame (bearing [deg, + left]
    against range), the reach a beam must see past, the openings without and with the
    Follow-the-Gap bubble, and the middle of the widest one. Returns the two Axes.

    Parameters
    ----------
    run : ppbook.sim.Run
        A run simulated with ``replan=True``.
    event : {"mode1", "mode2", "mode3"}
        The kind of decision.
    k : int
        Which of the run's events of that kind (0: the first); a ParameterError if it has fewer.
    axes : pair of matplotlib Axes, optional
        Axes for the world and the robot-frame panels; a new 9.4 in × 4.2 in figure when None.
    title : str, optional
        Figure title (a default naming the mode and time when None; "" for none).
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Wedge

    d = decision_scan(run, event, k)
    if axes is None:
        fig, axes = plt.subplots(1, 2, figsize=(9.4, 4.3), layout="constrained",
                                 gridspec_kw={"width_ratios": [1.0, 1.15]})
    world, polar = axes
    x, y, yaw = d["pose"]
    # ---- world frame
    k_tick = tick_at(run, d["t"])
    ranges = run.scans[k_tick].astype(float)
    from ..lidar import beam_angles

    a = yaw + beam_angles(len(ranges))
    hit = np.isfinite(ranges)
    draw_obstacles(world, run.obstacles, t=d["t"], label="obstacle")
    path = np.asarray(run.path)
    world.plot(path[:, 0], path[:, 1], "-", color=ORIGINAL_COLOR, lw=1.2, label="original path")
    world.plot(x + ranges[hit] * np.cos(a[hit]), y + ranges[hit] * np.sin(a[hit]), ".",
               color=CUT_COLOR, ms=2.5, label="scan hits", zorder=5)
    c, h = d["window"]
    world.add_patch(Wedge((x, y), d["reach"], math.degrees(yaw) + c - h, math.degrees(yaw) + c + h,
                          color="tab:orange", alpha=0.18, lw=0, label="window searched (to reach)"))
    tx, ty = d["target"]
    if event == "mode3":
        (sx, sy), (ex, ey) = d["probe"]
        world.plot([sx, ex], [sy, ey], ":", color=RETURN_COLOR, lw=1.6, label="probe", zorder=6)
        world.plot([sx, tx], [sy, ty], "--", color=REPLANNED_COLOR, lw=1.8, zorder=6,
                   label="segment to the return point")
        world.plot(tx, ty, "o", color=RETURN_COLOR, ms=9, mec="k", mew=0.5, zorder=7,
                   label="return point")
    else:
        world.annotate("", xy=(tx, ty), xytext=(x, y), zorder=7,
                       arrowprops=dict(arrowstyle="->", color="k", lw=1.5))
        world.plot(tx, ty, "s", color=REPLANNED_COLOR, ms=7, mec="k", mew=0.5, zorder=7,
                   label="new waypoint")
    world.plot(x, y, "o", color=ROBOT_COLOR, mec="k", ms=7, zorder=8, label="robot")
    pts = np.array([[x, y], [tx, ty]] + ([list(p) for p in d["probe"]] if "probe" in d else []))
    pts = np.vstack([pts, [np.asarray(ob.center) for ob in run.obstacles
                           if np.hypot(*(np.asarray(ob.center) - (x, y))) < 2.5]])
    zoom_to(world, pts, margin=0.6)
    world.set_aspect("equal")
    world.set_xlabel("x [m] (world)")
    world.set_ylabel("y [m] (world)")
    world.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), ncols=2, fontsize="small",
                 frameon=False)
    # ---- robot frame
    b, r = d["bearings_deg"], d["ranges"]
    shown = np.where(np.isfinite(r), r, d["range_max"])
    lo_b, hi_b = b.min() - 0.5, b.max() + 0.5
    for first, last in _runs(d["open_raw"]):
        polar.axvspan(b[first] - 0.5, b[last] + 0.5, color="#c8e6c9", lw=0, zorder=0)
    for first, last in _runs(d["open"]):
        polar.axvspan(b[first] - 0.5, b[last] + 0.5, ymin=0, ymax=0.06, color="tab:green", lw=0,
                      zorder=1)
    polar.plot([], [], "s", color="#c8e6c9", ms=9, label="beams past the reach (the seed's openings)")
    polar.plot([], [], "s", color="tab:green", ms=9, label="openings left by the bubble")
    polar.step(b, shown, where="mid", color="0.25", lw=1.0, label="range (no return: drawn at the max)")
    polar.axhline(d["reach"], color="tab:orange", lw=1.2, ls="--", label=f"reach {d['reach']:.2f} m")
    polar.axvline(d["chosen_deg"], color="k", lw=1.6, label=f"chosen bearing {d['chosen_deg']:+.0f}°")
    polar.set_xlim(hi_b, lo_b)               # + (left) on the left, as the robot sees it
    polar.set_ylim(0, d["range_max"] * 1.05)
    polar.set_xlabel("bearing [deg, robot frame, + = left]")
    polar.set_ylabel("range [m]")
    polar.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), ncols=2, fontsize="small",
                 frameon=False)
    fig = world.figure
    if title is None:
        mode = {"mode1": "mode 1: front window", "mode2": "mode 2: lateral scan",
                "mode3": "mode 3: the return point"}[event]
        title = f"{mode} at t = {d['t']:.2f} s (left: world frame; right: robot frame)"
    if title:
        fig.suptitle(title, fontsize="medium")
    return axes


def plot_avoidances(runs, titles, *, ncols=3, width=None, height=3.6):
    """Several runs' :func:`plot_avoidance` side by side (one shared legend below). Returns the
    axes. The figure is at most 9.4 in wide (JupyterLab's output area at 100 dpi).

    Parameters
    ----------
    runs : sequence of ppbook.sim.Run
        The runs, one panel each.
    titles : sequence of str
        One panel title per run.
    ncols : int
        Panels per row.
    width : float, optional
        Width [in] of one panel; default 9.4 in shared by the columns.
    height : float
        Height [in] of one panel (it shrinks to the panels' aspect ratio).
    """
    import matplotlib.pyplot as plt

    n = len(runs)
    width = 9.4 / min(n, ncols) if width is None else width
    nrows = -(-n // ncols)
    fig, axes = plt.subplots(nrows, min(n, ncols), figsize=(width * min(n, ncols), height * nrows),
                             layout="constrained", squeeze=False)
    for ax, run, title in zip(axes.ravel(), runs, titles):
        plot_avoidance(run, ax=ax, legend=False, title=title)
        ax.title.set_fontsize("small")
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    spans = [(a.get_ylim()[1] - a.get_ylim()[0]) / (a.get_xlim()[1] - a.get_xlim()[0])
             for a in axes.ravel()[:n]]
    fig.set_size_inches(width * min(n, ncols), min(height, max(1.6, width * max(spans) + 0.9)) * nrows + 0.7)
    entries = {}                   # every panel's entries, once each (not the first panel's only)
    for ax in axes.ravel()[:n]:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            entries.setdefault(label, handle)
    fig.legend(list(entries.values()), list(entries), loc="outside lower center", ncols=4,
               fontsize="small", frameon=False)
    return axes


def tick_at(run, t: float) -> int:
    """Row index of the log at time ``t`` [s] (the last tick at or before it).

    Parameters
    ----------
    run : ppbook.sim.Run
        The run whose log is searched.
    t : float
        Time [s]; clipped to the log's first and last rows.
    """
    return int(np.clip(np.searchsorted(run.log["t"].to_numpy(), t + 1e-9) - 1, 0, len(run.log) - 1))


def plot_scan(run, t: float, ax=None, *, window=None, opening_deg=None, legend=True, title=None):
    """The scan at time ``t`` [s] from the robot's pose: rays to the hits, the hits, an optional
    window ``(center_deg, half_width_deg)`` shaded and the chosen direction ``opening_deg``
    (figures 4.8-4.11). Returns the Axes.

    Parameters
    ----------
    run : ppbook.sim.Run
        A run simulated with ``replan=True``.
    t : float
        Time [s]; the scan of the last tick at or before it is drawn.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    window : (center_deg, half_width_deg), optional
        Scan window [deg, robot frame] to shade.
    opening_deg : float, optional
        Direction [deg, robot frame] of the chosen opening, drawn as an arrow.
    legend : bool
        Draw the legend (outside the axes, on the right).
    title : str, optional
        Axes title (time and mode when None; "" for none).
    """
    from matplotlib.patches import Wedge

    from ..lidar import beam_angles

    require_scans(run)
    ax = axes_for(ax, figsize=(8.5, 5.5))
    k = tick_at(run, t)
    row = run.log.iloc[k]
    x, y, yaw = float(row["x"]), float(row["y"]), float(row["yaw"])
    ranges = run.scans[k].astype(float)
    a = yaw + beam_angles(len(ranges))
    finite = np.isfinite(ranges)
    if run.gridmap is not None:
        plot_gridmap(run.gridmap, ax=ax, zorder=0)
    draw_obstacles(ax, run.obstacles, t=float(row["t"]))
    rmax = run.params.lidar.range_max
    reach = np.where(finite, ranges, rmax)
    segs = np.stack([np.column_stack([np.full_like(a, x), np.full_like(a, y)]),
                     np.column_stack([x + reach * np.cos(a), y + reach * np.sin(a)])], axis=1)
    from matplotlib.collections import LineCollection

    ax.add_collection(LineCollection(segs[finite], colors="tab:red", lw=0.4, alpha=0.35,
                                     label="beam with a return"))
    ax.add_collection(LineCollection(segs[~finite], colors="0.75", lw=0.4, alpha=0.35,
                                     label="beam without a return (inf)"))
    ax.plot(x + ranges[finite] * np.cos(a[finite]), y + ranges[finite] * np.sin(a[finite]), ".",
            color="tab:red", ms=2.5, label="hits", zorder=5)
    if window is not None:
        c, h = window
        ax.add_patch(Wedge((x, y), rmax, math.degrees(yaw) + c - h, math.degrees(yaw) + c + h,
                           color="tab:orange", alpha=0.15, label=f"scan window {c:+.0f}±{h:.0f}°"))
    if opening_deg is not None:
        d = yaw + math.radians(opening_deg)
        ax.annotate("", xy=(x + 1.3 * math.cos(d), y + 1.3 * math.sin(d)), xytext=(x, y),
                    arrowprops=dict(arrowstyle="->", color="k", lw=1.5))
        ax.plot([], [], "k-", label=f"middle of the widest opening ({opening_deg:+.0f}°)")
    path = np.asarray(run.path)
    ax.plot(path[:, 0], path[:, 1], "-", color=ORIGINAL_COLOR, lw=1.0, label="original path")
    ax.plot(x, y, "o", color=ROBOT_COLOR, mec="k", ms=7, zorder=6, label="robot")
    ax.set_xlim(x - rmax, x + rmax)
    ax.set_ylim(y - rmax, y + rmax)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title if title is not None else f"scan at t = {row['t']:.2f} s (mode {int(row['mode'])})")
    if legend:
        legend_outside(ax, frameon=False)
    return ax


def require_scans(run):
    """Raise a ParameterError unless ``run`` kept its scans.

    Parameters
    ----------
    run : ppbook.sim.Run
        The run to check.
    """
    from ..errors import require

    require(run.scans is not None, "this Run has no scans: simulate with replan=True")


def shade_modes(ax, run):
    """Shade the time axis of ``ax`` by replanner mode (1 orange, 2 green, 3 violet).

    Parameters
    ----------
    ax : matplotlib Axes
        Axes with time [s] on x.
    run : ppbook.sim.Run
        Gives the log's ``t`` and ``mode`` columns.
    """
    t = run.log["t"].to_numpy()
    mode = run.log["mode"].to_numpy()
    change = np.flatnonzero(np.diff(mode)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(t) - 1]])
    done = set()
    for s, e in zip(starts, ends):
        m = int(mode[s])
        if m in MODE_COLORS:
            ax.axvspan(t[s], t[e], color=MODE_COLORS[m], zorder=0, lw=0,
                       label=None if m in done else f"mode {m}")
            done.add(m)


def plot_modes_response(run, axes=None, *, title=None):
    """Figure 7.2.2: dy [m] and the commanded w [rad/s] against time with the replanner's modes
    shaded and its events marked. Returns the two Axes.

    Parameters
    ----------
    run : ppbook.sim.Run
        A run simulated with ``replan=True``.
    axes : pair of matplotlib Axes, optional
        Axes for dy and w; a new figure with two stacked axes when None.
    title : str, optional
        Title of the upper axes (a default when None; "" for none).
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(2, 1, sharex=True, figsize=(8.0, 4.6), layout="constrained")
    axes = np.asarray(axes)
    log = run.log
    for ax, col, color, unit in ((axes[0], "dy", "tab:blue", "dy [m]"),
                                 (axes[1], "w", "tab:red", "w [rad/s]")):
        shade_modes(ax, run)
        ax.plot(log["t"], log[col], color=color, lw=1.2)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_ylabel(unit)
    for _, ev in (run.events.iterrows() if len(run.events) else []):
        if ev["event"] in ("mode1", "mode2", "mode3", "rejoined", "replanned"):
            axes[1].axvline(ev["t"], color="0.3", lw=0.6, ls=":")
    axes[1].set_xlabel("t [s]")
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:
        axes[0].legend(handles, labels, loc="upper left", bbox_to_anchor=(1.0, 1.0),
                       fontsize="small", frameon=False)
    axes[0].set_title(title if title is not None else "controller response in replanning")
    return axes


def plot_waypoint_vector(run, ax=None, *, title=None):
    """Figure 4.17: the local-waypoint vector's life: which index the target is on at each
    time, the original span and each appended segment as bands, the return index marked.
    Returns the Axes.

    Parameters
    ----------
    run : ppbook.sim.Run
        The run (with or without replanning).
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    title : str, optional
        Axes title (a default when None; "" for none).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(9.0, 3.6), layout="constrained")
    n = len(run.path)
    ax.axhspan(0, n - 1, color="#e3edf7", lw=0, label=f"original waypoints 0..{n - 1}")
    for k, (a, b) in enumerate(run.segments):
        ax.axhspan(a, b, color="#dcefdc", lw=0, label="appended by the replanner" if k == 0 else None)
        ax.text(0.01, 0.5 * (a + b), f"{a}..{b}", va="center", fontsize="small",
                transform=ax.get_yaxis_transform())
    shade = run.log
    ax.plot(shade["t"], shade["target_index"], "-", color="k", lw=1.2, label="target index")
    ret = shade["return_index"].to_numpy()
    if (ret >= 0).any():
        r = int(ret[ret >= 0][0])
        ax.axhline(r, color=RETURN_COLOR, ls="--", lw=1.0, label=f"return index {r}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("local waypoint index")
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize="small", frameon=False)
    ax.set_title(title if title is not None else "the /waypoints_local vector (figure 4.17)")
    return ax
