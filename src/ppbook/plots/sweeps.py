"""Figures of parameter sweeps (notebook 06): annotated heat maps and side-by-side runs."""

from __future__ import annotations

import numpy as np


def plot_heatmap(table, ax=None, *, value_label="RMS cross-track [mm]", scale=1000.0,
                 flags=None, title=None, vmax=None, cmap="viridis_r", fmt="{:.0f}"):
    """A 2-D sweep table as an annotated heat map with a colour bar.

    Parameters
    ----------
    table : pandas.DataFrame
        Rows and columns are the two parameters (``index.name``, ``columns.name`` label the
        axes), cells the metric (:func:`ppbook.sweeps.pivot`).
    ax : matplotlib Axes, optional
        Where to draw; default a new figure.
    value_label : str
        The colour bar's label, with its unit (display units, after ``scale``).
    scale : float
        Factor applied to the values for display (1000: m -> mm).
    flags : pandas.DataFrame of str, optional
        Same shape: a short mark per cell drawn under the number ("loop", "miss").
    vmax : float, optional
        Colour-scale ceiling (display units); larger values saturate the colour.
        Default: the 95th percentile of the finite values.
    title : str, optional
        The axes' title.
    cmap : str
        Matplotlib colour map (the colour scale starts at 0).
    fmt : str
        Format of the number written in each cell (display units), e.g. ``"{:.0f}"``.

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5.2, 4.0), layout="constrained")
    values = table.to_numpy(dtype=float) * scale
    finite = values[np.isfinite(values)]
    top = vmax if vmax is not None else (float(np.percentile(finite, 95)) if finite.size else 1.0)
    image = ax.imshow(values, origin="lower", aspect="auto", cmap=cmap, vmin=0.0, vmax=top)
    ax.figure.colorbar(image, ax=ax, label=value_label, extend="max")
    ax.set_xticks(range(table.shape[1]), [f"{c:g}" for c in table.columns])
    ax.set_yticks(range(table.shape[0]), [f"{r:g}" for r in table.index])
    ax.set_xlabel(_axis_label(table.columns.name))
    ax.set_ylabel(_axis_label(table.index.name))
    for i in range(values.shape[0]):
        for j in range(values.shape[1]):
            v = values[i, j]
            text = fmt.format(v) if np.isfinite(v) else "–"
            if flags is not None and flags.iat[i, j]:
                text += f"\n{flags.iat[i, j]}"
            dark = np.isfinite(v) and v < 0.5 * top
            ax.text(j, i, text, ha="center", va="center", fontsize=6.5,
                    color="black" if dark else "white")
    if title:
        ax.set_title(title, fontsize=9)
    return ax


_UNITS = {"lookahead": "L [m]", "waypoint_tolerance": "waypoint tolerance [m]",
          "points_per_m": "points per metre [1/m]", "speed_normal": "speed [m/s]"}


def _axis_label(name):
    return _UNITS.get(name, str(name))


def plot_runs_side_by_side(runs: dict, *, title=None, ncols=None):
    """One panel per run (the seed's grafica.py figure), titled by the dict's keys.

    Parameters
    ----------
    runs : dict
        Panel title -> Run (:meth:`ppbook.Run.plot` draws each; only the first panel keeps its
        legend).
    title : str, optional
        The figure's title.
    ncols : int, optional
        Panels per row; default all in one row.

    Returns
    -------
    matplotlib Figure
    """
    import matplotlib.pyplot as plt

    n = len(runs)
    ncols = ncols or n
    nrows = int(np.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols, 3.6 * nrows),
                             layout="constrained", squeeze=False)
    for ax, (label, run) in zip(axes.flat, runs.items()):
        run.plot(ax=ax, title=label)
        ax.title.set_fontsize(8)
        legend = ax.get_legend()
        if legend is not None and ax is not axes.flat[0]:
            legend.remove()
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
