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


def _events(run, kind):
    ev = run.events
    return ev[ev["event"] == kind] if ev is not None and len(ev) else ev.iloc[0:0]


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
    wp = run.events[run.events["event"].isin(["mode1", "mode2", "mode3"])] if len(run.events) else None
    if wp is not None and len(wp):
        ax.plot(wp["x"], wp["y"], "s", color=REPLANNED_COLOR, ms=6, mec="k", mew=0.5,
                label="replanning waypoints", zorder=5)
    cut = _events(run, "sighted")
    if len(cut):
        ax.plot(cut["x"], cut["y"], "X", color=CUT_COLOR, ms=9, mec="k", mew=0.5,
                label="path meets the obstacle", zorder=6)
    back = _events(run, "mode3")
    if len(back):
        ax.plot(back["x"], back["y"], "o", color=RETURN_COLOR, ms=9, mec="k", mew=0.5,
                label="return point", zorder=6)
    log = run.log
    ax.plot(log["x"], log["y"], "-", color=ROBOT_COLOR, lw=3.0, label="robot", zorder=4)
    ax.plot(log["x"].iloc[-1], log["y"].iloc[-1], "o", color="k", ms=4, zorder=7)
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


def plot_decision(run, event: str, k: int = 0, ax=None, **kwargs):
    """:func:`plot_scan` at the ``k``-th ``event`` (``"mode1"``, ``"mode2"``, ``"mode3"``) of
    ``run.events``, with the window searched and the opening chosen (figures 4.8, 4.10, 4.11).

    Parameters
    ----------
    run : ppbook.sim.Run
        A run simulated with ``replan=True``.
    event : {"mode1", "mode2", "mode3"}
        The kind of decision.
    k : int
        Which of the run's events of that kind (0: the first); a ParameterError if it has fewer.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    **kwargs
        Passed to :func:`plot_scan` (``legend``, ``title``).
    """
    from ..errors import require

    rows = run.events[run.events["event"] == event]
    require(len(rows) > k, f"the run has {len(rows)} {event!r} events; pick k < {len(rows)}")
    e = rows.iloc[k]
    return plot_scan(run, float(e["t"]), ax=ax, window=(e["window_center_deg"], e["window_half_deg"]),
                     opening_deg=float(e["angle_deg"]), **kwargs)


def plot_avoidances(runs, titles, *, ncols=3, width=4.2, height=3.6):
    """Several runs' :func:`plot_avoidance` side by side (one shared legend). Returns the axes.

    Parameters
    ----------
    runs : sequence of ppbook.sim.Run
        The runs, one panel each.
    titles : sequence of str
        One panel title per run.
    ncols : int
        Panels per row.
    width, height : float
        Size [in] of one panel (the height shrinks to the panels' aspect ratio).
    """
    import matplotlib.pyplot as plt

    n = len(runs)
    nrows = -(-n // ncols)
    fig, axes = plt.subplots(nrows, min(n, ncols), figsize=(width * min(n, ncols), height * nrows),
                             layout="constrained", squeeze=False)
    for ax, run, title in zip(axes.ravel(), runs, titles):
        plot_avoidance(run, ax=ax, legend=False, title=title)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    spans = [(a.get_ylim()[1] - a.get_ylim()[0]) / (a.get_xlim()[1] - a.get_xlim()[0])
             for a in axes.ravel()[:n]]
    fig.set_size_inches(width * min(n, ncols), min(height, max(1.6, width * max(spans) + 0.9)) * nrows + 0.7)
    handles, labels = axes.ravel()[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=4, fontsize="small", frameon=False)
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
        _, ax = plt.subplots(figsize=(8.0, 3.8), layout="constrained")
    n = len(run.path)
    ax.axhspan(0, n - 1, color="#e3edf7", lw=0, label=f"original waypoints 0..{n - 1}")
    for k, (a, b) in enumerate(run.segments):
        ax.axhspan(a, b, color="#dcefdc", lw=0, label="appended by the replanner" if k == 0 else None)
        ax.text(run.log["t"].iloc[-1], 0.5 * (a + b), f" {a}..{b}", va="center", fontsize="x-small")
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
