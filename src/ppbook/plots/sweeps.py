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


def plot_runs_side_by_side(runs: dict, *, title=None, ncols=None, width=9.4):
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
    width : float
        Figure width [in] (9.4 in at 100 dpi, with the saved padding, fits JupyterLab's 968 px output area); each
        panel is as tall as it is wide.

    Returns
    -------
    matplotlib Figure
    """
    import matplotlib.pyplot as plt

    n = len(runs)
    ncols = ncols or n
    nrows = int(np.ceil(n / ncols))
    # every panel shows the box around all the runs' paths (0.3 m margin), so its height
    # follows the paths' aspect and no blank band is left above or below the data
    pts = np.vstack([np.vstack([np.asarray(r.path), r.log[["x", "y"]].to_numpy()])
                     for r in runs.values()])
    lo, hi = pts.min(axis=0) - 0.3, pts.max(axis=0) + 0.3
    side = width / ncols
    aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])
    # "compressed": the equal-aspect panels close up, with the title and the legend beside them
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, nrows * (side * aspect + 0.5) + 0.45),
                             layout="compressed", squeeze=False)
    for ax, (label, run) in zip(axes.flat, runs.items()):
        run.plot(ax=ax, title=label, legend=None)
        ax.title.set_fontsize(9)
        ax.tick_params(labelsize=8)
        ax.xaxis.label.set_fontsize(9)
        ax.yaxis.label.set_fontsize(9)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
    handles, labels = axes.flat[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncol=len(handles), fontsize=8,
                   frameon=False)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


#: the hatched colours of heat-map cells that are not a plain result (never the best colour)
FAILED_STYLE = {"facecolor": "#d0d0d0", "hatch": "xx", "edgecolor": "#7a7a7a"}
CHATTER_STYLE = {"facecolor": "#f4c6a0", "hatch": "///", "edgecolor": "#b35900"}


def plot_heatmap_panels(panels: dict, *, scale=1000.0, vmax=None, value_label="RMS [mm]",
                        title=None, fmt="{:.0f}", width=9.4):
    """Heat maps side by side, one per panel, sharing one colour scale; cells marked "loop",
    "miss", "stall" or "error" are drawn grey and cross-hatched, "chatter" orange and hatched,
    so a failed run never wears the best colour.

    Parameters
    ----------
    panels : dict
        Panel title -> (values, marks): two DataFrames of the same shape (rows and columns the
        two parameters, :func:`ppbook.sweeps.pivot`), the marks strings ("" for a plain cell).
    scale : float
        Factor applied to the values for display (1000: m -> mm).
    vmax : float, optional
        Colour-scale ceiling (display units); default the largest plain value.
    value_label : str
        The colour bar's label, with its unit.
    title : str, optional
        The figure's title.
    fmt : str
        Format of the number in a plain cell.
    width : float
        Figure width [in] (9.4 in at 100 dpi, with the saved padding, fits JupyterLab's 968 px output area).

    Returns
    -------
    matplotlib Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch, Rectangle

    n = len(panels)
    first = next(iter(panels.values()))[0]
    rows = first.shape[0]
    fig, axes = plt.subplots(1, n, figsize=(width, 1.2 + 0.3 * rows), layout="constrained",
                             sharey=True, squeeze=False)
    plain = [v.to_numpy(dtype=float)[m.to_numpy() == ""] * scale for v, m in panels.values()]
    plain = np.concatenate(plain) if plain else np.array([])
    plain = plain[np.isfinite(plain)]
    top = vmax if vmax is not None else (float(plain.max()) if plain.size else 1.0)
    image = None
    for ax, (label, (values, marks)) in zip(axes[0], panels.items()):
        v = values.to_numpy(dtype=float) * scale
        mk = marks.reindex(index=values.index, columns=values.columns).fillna("").to_numpy()
        shown = np.where(mk == "", v, np.nan)
        image = ax.imshow(shown, origin="lower", aspect="auto", cmap="viridis_r", vmin=0.0,
                          vmax=top)
        for i in range(v.shape[0]):
            for j in range(v.shape[1]):
                mark = mk[i, j]
                if mark:
                    style = CHATTER_STYLE if mark == "chatter" else FAILED_STYLE
                    ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, lw=0, **style))
                    text = fmt.format(v[i, j]) if mark == "chatter" else mark
                    colour = "black"
                else:
                    text = fmt.format(v[i, j]) if np.isfinite(v[i, j]) else "-"
                    colour = "black" if v[i, j] < 0.5 * top else "white"
                ax.text(j, i, text, ha="center", va="center", fontsize=8, color=colour)
        ax.set_xticks(range(values.shape[1]), [f"{c:g}" for c in values.columns], fontsize=8)
        ax.set_yticks(range(values.shape[0]), [f"{r:g}" for r in values.index], fontsize=8)
        ax.set_xlabel(_axis_label(values.columns.name), fontsize=9)
        ax.set_title(label, fontsize=9)
    axes[0][0].set_ylabel(_axis_label(first.index.name), fontsize=9)
    bar = fig.colorbar(image, ax=list(axes[0]), label=value_label, extend="max", shrink=0.9)
    bar.ax.tick_params(labelsize=8)
    handles = [Patch(label="failed: loop / miss / stall", **FAILED_STYLE),
               Patch(label=f"chatters (value: RMS)", **CHATTER_STYLE)]
    fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
