"""Helpers shared by every plotting module (written once here)."""

from __future__ import annotations

from matplotlib.layout_engine import ConstrainedLayoutEngine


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


def _overhang(fig):
    """How far [px] the axes' labels, ticks, titles and legends reach past the figure's (left,
    bottom, right, top) edges, after a draw; zeros when all is inside."""
    renderer = fig._get_renderer()
    edges = fig.bbox
    over = [0.0, 0.0, 0.0, 0.0]
    for ax in fig.axes:
        box = ax.get_tightbbox(renderer)
        if box is None:
            continue
        for k, reach in enumerate((edges.x0 - box.x0, edges.y0 - box.y0, box.x1 - edges.x1,
                                   box.y1 - edges.y1)):
            over[k] = max(over[k], reach)
    return over


def settled_layout(fig):
    """Give ``fig`` a :class:`SettledConstrainedLayout` (keeping a constrained layout's pads),
    unless it has another kind of layout engine. Returns the figure."""
    engine = fig.get_layout_engine()
    if engine is None or (type(engine) is ConstrainedLayoutEngine):
        params = engine.get() if engine is not None else {}
        fig.set_layout_engine(SettledConstrainedLayout(**params))
    return fig


class SettledConstrainedLayout(ConstrainedLayoutEngine):
    """Constrained layout that leaves no axis label, tick label, title or legend outside the figure.

    An equal-aspect axes with a legend beside it gets fewer y ticks when it is narrower, so
    matplotlib's two layout passes can end on margins measured for the narrower tick labels,
    clipping the y label at the figure's left edge. This engine lays the figure out again with
    the overhang and its pad added to the margin on that side (at most three times, while it
    helps).
    """

    def execute(self, fig):
        """Lay ``fig`` out (see the class docstring)."""
        out = super().execute(fig)
        over = _overhang(fig)
        for _ in range(3):
            if max(over) <= TOLERANCE_PX:
                break
            params = self.get()
            rect = params["rect"]
            size = list(fig.bbox.size) * 2                  # [px] of (left, bottom, right, top)
            pads = [params["w_pad"] * fig.dpi, params["h_pad"] * fig.dpi] * 2
            left, bottom, right, top = ((v + pad) / n if v > TOLERANCE_PX else 0.0
                                        for v, pad, n in zip(over, pads, size))
            self.set(rect=(rect[0] + left, rect[1] + bottom, rect[2] - left - right,
                           rect[3] - bottom - top))
            out = super().execute(fig)
            before, over = over, _overhang(fig)
            if max(over) >= max(before):    # a margin does not help (e.g. a legend too wide)
                self.set(rect=rect)
                return super().execute(fig)
        return out


TOLERANCE_PX = 1.0
"""Overhang [px] :class:`SettledConstrainedLayout` leaves alone (a text box's empty fringe)."""


def legend_outside(ax, *, where="right", **kwargs):
    """A legend beside the axes (``where="right"``) or below them (``"below"``), off the data.

    A figure without a layout engine, or with the constrained one, gets
    :class:`SettledConstrainedLayout`, so the legend, the tick labels and the axis labels are
    inside the saved image (with or without a tight bounding box). Returns the Legend.
    """
    fig = ax.figure
    if fig.get_layout_engine() is not None or len(fig.axes) == 1:
        settled_layout(fig)   # (a colour bar already placed would not survive a new engine)
    options = dict(fontsize="small", framealpha=0.9)
    if where == "below":
        options.update(loc="upper center", bbox_to_anchor=(0.5, -0.17), ncol=2)
    else:
        options.update(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    options.update(kwargs)
    return ax.legend(**options)
