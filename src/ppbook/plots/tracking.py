"""Figures of tracking error along a path: what a change of L does (notebook 00's explorer)."""

from __future__ import annotations

import numpy as np

from ._common import legend_outside
from .maps import plot_gridmap
from .runs import GLOBAL_COLOR, LOCAL_COLOR

#: colours of the reference run and of the run compared
REFERENCE_COLOUR, COMPARED_COLOUR = "0.45", "tab:orange"


def plot_lookahead_view(view, axes=None):
    """Left: the map, the path and both runs, zoomed on the path. Right: the cross-track error
    [mm] of each run against the distance along the path [m], so a change of L shows however
    small it looks on the map.

    Parameters
    ----------
    view : LookaheadView
        From :func:`ppbook.lessons.n00_overview.lookahead_view`.
    axes : two matplotlib Axes, optional
        Default: a new figure 9.4 x 4.2 in.

    Returns
    -------
    numpy array of the two Axes
    """
    import matplotlib.pyplot as plt

    ref, *rest = list(view.runs)
    compared = rest[0] if rest else ref
    first = view.runs[ref]
    path = np.asarray(first.path)
    lo, hi = path.min(axis=0) - 0.6, path.max(axis=0) + 0.6
    if axes is None:
        # the map panel as wide as its equal-aspect extent needs (no blank band beside it)
        aspect = float(np.clip((hi[0] - lo[0]) / (hi[1] - lo[1]), 0.3, 1.5))
        left = 0.7 + 3.0 * aspect                                    # [in], with the y labels
        _, axes = plt.subplots(1, 2, figsize=(9.4, 4.2), layout="constrained",
                               width_ratios=(left, 9.4 - left))
    axes = np.asarray(axes)
    ax = axes[0]
    if first.gridmap is not None:
        plot_gridmap(first.gridmap, ax=ax, zorder=0)
    ax.plot(path[:, 0], path[:, 1], "-", color=LOCAL_COLOR, lw=1, label="local waypoints")
    if first.waypoints is not None:
        ax.plot(first.waypoints[:, 0], first.waypoints[:, 1], "o", color=GLOBAL_COLOR, ms=3)
    for L, colour in ((ref, REFERENCE_COLOUR), (compared, COMPARED_COLOUR)):
        log = view.runs[L].log
        ax.plot(log["x"], log["y"], "-", color=colour, lw=1.6 if L == compared else 1.2)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="x [m]", ylabel="y [m]",
           title="path and odometry")
    ax.set_aspect("equal")
    ax = axes[1]
    for L, colour in ((ref, REFERENCE_COLOUR), (compared, COMPARED_COLOUR)):
        s, e = view.along[L], view.error[L]
        order = np.argsort(s, kind="stable")
        rms = 1000 * float(np.sqrt(np.mean(e ** 2)))
        m = view.runs[L].metrics
        when = f"{m['time_to_goal']:.1f} s" if m["reached_goal"] else m["stop_reason"]
        ax.plot(s[order], 1000 * e[order], color=colour, lw=1.6 if L == compared else 1.2,
                label=f"L = {L:.2f} m: RMS {rms:.1f} mm, {when}")
    ax.set(xlabel="distance along the path [m]", ylabel="cross-track error [mm]",
           title="error along the path")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    legend_outside(ax, where="below", ncol=1)
    return axes
