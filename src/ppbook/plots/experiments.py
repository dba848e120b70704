"""Figures of notebook 08 (the seed's map experiments, chapters 6 and 7): runs side by side on
equal axes with one legend holding every entry, sized for JupyterLab's 968 px output area.
Plots draw; they never simulate (the runs come from :mod:`ppbook.lessons.n08_map_experiments`).
"""

from __future__ import annotations

import numpy as np

from ._common import SettledConstrainedLayout

#: widest figure [in] at dpi 100 that fits JupyterLab's output area (968 px) with the inline
#: backend's tight bounding box
MAX_WIDTH_IN = 9.4


def _extent(run, margin=0.8):
    """The region of the avoidance: obstacles and appended paths (the whole run without them)."""
    pts = [np.atleast_2d(ob.center) for ob in run.obstacles] + list(run.appended)
    if not pts:
        pts = [np.asarray(run.path), run.log[["x", "y"]].to_numpy()]
    p = np.vstack(pts)
    return p.min(axis=0) - margin, p.max(axis=0) + margin


def _shared_legend(fig, axes, ncols=4):
    handles = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="outside lower center", ncols=ncols,
               fontsize="small", frameon=False)


def plot_runs(runs, titles, *, ncols=None, width=MAX_WIDTH_IN, same_limits=True,
              max_panel_height=4.6):
    """Runs side by side (figure 4.12 each) on equal axes around the avoidance (obstacles and
    replanned paths), one legend below with every entry any panel has; the size follows the
    panels' aspect, so no blank bands. Returns the Axes.

    Parameters
    ----------
    runs : sequence of Run
        Runs simulated with ``replan=True`` (or without obstacles).
    titles : sequence of str
        One title per panel.
    ncols : int, optional
        Panels per row (default: all in one row, at most 3).
    width : float
        Figure width [in] (9.6 in = 960 px at dpi 100).
    same_limits : bool
        Every panel shows the union of the runs' extents (the same scale for a comparison).
    max_panel_height : float
        Tallest panel [in]; a taller region makes the figure narrower instead.
    """
    import matplotlib.pyplot as plt

    from .replanner import plot_avoidance

    n = len(runs)
    ncols = min(n, 3) if ncols is None else ncols
    nrows = -(-n // ncols)
    boxes = [_extent(r) for r in runs]
    if same_limits:
        lo = np.min([b[0] for b in boxes], axis=0)
        hi = np.max([b[1] for b in boxes], axis=0)
        boxes = [(lo, hi)] * n
    aspect = max((hi[1] - lo[1]) / (hi[0] - lo[0]) for lo, hi in boxes)
    frame = 0.75                                           # axis labels and ticks [in]
    panel_w = width / ncols - frame
    panel_h = min(panel_w * aspect, max_panel_height)
    width = min(width, ncols * (panel_h / aspect + frame))  # tall panels: no blank bands
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, (panel_h + 0.75) * nrows + 0.55),
                             layout=SettledConstrainedLayout(), squeeze=False)
    flat = axes.ravel()
    for ax, r, title, (lo, hi) in zip(flat, runs, titles, boxes):
        plot_avoidance(r, ax=ax, legend=False, zoom=False, title=title)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.title.set_fontsize("medium")
    for ax in flat[n:]:
        ax.set_visible(False)
    _shared_legend(fig, flat[:n])
    return flat[:n]


def plot_strategies(comp, name, schedule="own"):
    """Experiment ``name`` with each strategy of a comparison, side by side on equal axes.

    Parameters
    ----------
    comp : ppbook.lessons.n08_map_experiments.Comparison
    name : str
        An experiment of the comparison.
    schedule : str
        The speed schedule (``"own"`` or ``"one speed"``).
    """
    runs = [comp.runs[(name, s, schedule)] for s in comp.strategies]
    def when(t):
        return f"{t:.1f} s" if np.isfinite(t) else "not finished"

    titles = [f"{s}: {r.metrics['stop_reason']}, {when(r.metrics['time_to_goal'])}, "
              f"{r.metrics['path_length_driven']:.1f} m driven" for s, r in zip(comp.strategies, runs)]
    return plot_runs(runs, titles)


def plot_segment_runs(segments, lengths=None):
    """The runs of the mode-2 segment-length study side by side (at most 3 per row), titled with
    the length and how each ended. Returns the Axes.

    Parameters
    ----------
    segments : pandas.DataFrame
        :func:`ppbook.lessons.n08_map_experiments.segment_length_study` (runs in ``.attrs``).
    lengths : sequence of float, optional
        Which lengths [m] to draw; default all.
    """
    runs = segments.attrs["runs"]
    lengths = sorted(runs) if lengths is None else list(lengths)
    ncols = 2 if len(lengths) == 4 else min(3, len(lengths))
    return plot_runs([runs[L] for L in lengths],
                     [f"segment {L:g} m: {runs[L].metrics['stop_reason']}" for L in lengths],
                     ncols=ncols)


def plot_time_gap(gap, ax=None):
    """Bars of the time gap between two strategies per experiment, with each strategy's own
    speed rule and at one speed (:meth:`Comparison.time_gap`). Returns the Axes.

    Parameters
    ----------
    gap : pandas.DataFrame
        :meth:`ppbook.lessons.n08_map_experiments.Comparison.time_gap`.
    ax : matplotlib Axes, optional
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(MAX_WIDTH_IN, 3.4), layout="constrained")
    own, one = gap.columns[0], gap.columns[1]
    x = np.arange(len(gap))
    ax.bar(x - 0.2, gap[own].astype(float), 0.4, label="each strategy's own speed rule",
           color="tab:orange")
    ax.bar(x + 0.2, gap[one].astype(float), 0.4, label="one speed throughout", color="tab:blue")
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set_xticks(x, [n.replace("_", " ") for n in gap.index])
    ax.set_ylabel("time gap, " + own.split(",")[0] + " [s]")
    ax.figure.legend(loc="outside upper center", ncols=2, fontsize="small", frameon=False)
    return ax


__all__ = ["plot_runs", "plot_strategies", "plot_segment_runs", "plot_time_gap"]
