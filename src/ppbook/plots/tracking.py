"""Figures of tracking error along a path: what a change of L does (notebook 00's explorer)."""

from __future__ import annotations

import numpy as np

from ._common import legend_outside
from .maps import plot_gridmap
from .runs import GLOBAL_COLOR, LOCAL_COLOR

#: colours of the reference run and of the run compared
REFERENCE_COLOUR, COMPARED_COLOUR = "0.45", "tab:orange"


#: size of :func:`plot_lookahead_view`'s figure [in]
FIGSIZE = (9.4, 4.2)


def lookahead_view_axes(view, fig):
    """The two axes of :func:`plot_lookahead_view` on ``fig`` (of :data:`FIGSIZE`): the map
    panel as wide as the path's equal-aspect extent needs (no blank band beside it).

    Parameters
    ----------
    view : LookaheadView
    fig : matplotlib Figure
    """
    lo, hi = _extent(view)
    aspect = float(np.clip((hi[0] - lo[0]) / (hi[1] - lo[1]), 0.3, 1.5))
    left = 0.7 + 3.0 * aspect                                    # [in], with the y labels
    return fig.subplots(1, 2, width_ratios=(left, fig.get_size_inches()[0] - left))


def _extent(view):
    """Lower-left and upper-right corner [m] of the map panel: the path with 0.6 m around it."""
    path = np.asarray(view.runs[next(iter(view.runs))].path)
    return path.min(axis=0) - 0.6, path.max(axis=0) + 0.6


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

    first = view.runs[next(iter(view.runs))]
    path = np.asarray(first.path)
    lo, hi = _extent(view)
    if axes is None:
        axes = lookahead_view_axes(view, plt.figure(figsize=FIGSIZE, layout="constrained"))
    axes = np.asarray(axes)
    ax = axes[0]
    if first.gridmap is not None:
        plot_gridmap(first.gridmap, ax=ax, zorder=0)
    ax.plot(path[:, 0], path[:, 1], "-", color=LOCAL_COLOR, lw=1, label="local waypoints")
    if first.waypoints is not None:
        ax.plot(first.waypoints[:, 0], first.waypoints[:, 1], "o", color=GLOBAL_COLOR, ms=3)
    for L, colour, lw in _styles(view):
        log = view.runs[L].log
        ax.plot(log["x"], log["y"], "-", color=colour, lw=lw)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="x [m]", ylabel="y [m]",
           title="path and odometry")
    ax.set_aspect("equal")
    ax = axes[1]
    for (s, e, label), (_, colour, lw) in zip(_error_curves(view), _styles(view)):
        ax.plot(s, e, color=colour, lw=lw, label=label)
    ax.set(xlabel="distance along the path [m]", ylabel="cross-track error [mm]",
           title="error along the path")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    legend_outside(ax, where="below", ncol=1)
    return axes


def _styles(view):
    """(L, colour, line width) of the reference run and of the run compared (the reference
    twice when the view has one run)."""
    ref, *rest = list(view.runs)
    compared = rest[0] if rest else ref
    return ((ref, REFERENCE_COLOUR, 1.6 if ref == compared else 1.2),
            (compared, COMPARED_COLOUR, 1.6))


def _error_curves(view):
    """Per run of :func:`_styles`: (distance along the path [m], error [mm], legend label)."""
    out = []
    for L, _, _ in _styles(view):
        s, e = view.along[L], view.error[L]
        order = np.argsort(s, kind="stable")
        rms = 1000 * float(np.sqrt(np.mean(e ** 2)))
        m = view.runs[L].metrics
        when = f"{m['time_to_goal']:.1f} s" if m["reached_goal"] else m["stop_reason"]
        out.append((s[order], 1000 * e[order], f"L = {L:.2f} m: RMS {rms:.1f} mm, {when}"))
    return out


def update_lookahead_view(axes, view):
    """Show another :class:`~ppbook.lessons.n00_overview.LookaheadView` of the same plan on axes
    drawn by :func:`plot_lookahead_view`, changing only the two runs, their error curves, the
    legend and the error's limits.

    Returns the artists that changed: the runs on the map and the whole error axes (its limits
    and legend move with the runs).

    Parameters
    ----------
    axes : two matplotlib Axes
        From :func:`plot_lookahead_view`.
    view : LookaheadView
        The same plan at other L or speed.
    """
    ax_map, ax_err = axes
    runs = ax_map.lines[-2:]
    for line, (L, _, lw) in zip(runs, _styles(view)):
        log = view.runs[L].log
        line.set_data(log["x"].to_numpy(), log["y"].to_numpy())
        line.set_linewidth(lw)
    legend = ax_err.get_legend()
    for line, text, handle, (s, e, label), (_, _, lw) in zip(
            ax_err.lines, legend.get_texts(), legend.legend_handles, _error_curves(view),
            _styles(view)):
        line.set_data(s, e)
        line.set_linewidth(lw)
        handle.set_linewidth(lw)
        line.set_label(label)
        text.set_text(label)
    ax_err.relim()
    ax_err.set_autoscale_on(True)
    ax_err.autoscale_view()
    ax_err.set_ylim(bottom=0)
    return [*runs, ax_err]
