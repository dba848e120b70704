"""Helpers shared by every plotting module (written once here)."""

from __future__ import annotations


def axes_for(ax=None, *, figsize=(6.0, 6.0), equal=True, layout=None):
    """Return ``ax``, or a new figure's axes of ``figsize`` [in] when ``ax`` is None.

    ``equal`` sets an equal aspect ratio, as every map figure needs. ``layout`` is the new
    figure's layout engine: None (default margins, one render) or "constrained" for a figure
    with a legend outside the axes or a colour bar.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=figsize, layout=layout)
    if equal:
        ax.set_aspect("equal")
    return ax


def legend_outside(ax, *, where="right", **kwargs):
    """A legend beside the axes (``where="right"``) or below them (``"below"``), off the data.

    A figure without a layout engine gets the constrained one, so the legend is inside the saved
    image (with or without a tight bounding box). Returns the Legend.
    """
    fig = ax.figure
    if fig.get_layout_engine() is None and len(fig.axes) == 1:
        fig.set_layout_engine("constrained")   # (a colour bar already placed would not survive it)
    options = dict(fontsize="small", framealpha=0.9)
    if where == "below":
        options.update(loc="upper center", bbox_to_anchor=(0.5, -0.17), ncol=2)
    else:
        options.update(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    options.update(kwargs)
    return ax.legend(**options)
