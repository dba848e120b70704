"""The notebooks' inline figures drawn faster, pixel for pixel the same.

In a Jupyter kernel a figure a cell makes is drawn twice: at the end of the cell pyplot
redraws every changed figure (``draw_idle``, a full Agg render whose pixels nobody reads), then
the inline backend prints it to PNG with a tight bounding box (laid out, measured, rendered
again, written by Pillow). :func:`inline_figures` keeps that sequence and its results but
(1) lays the changed figures out without rendering them before pyplot's redraw (what the
redraw leaves behind for the print, minus the unread pixels), and (2) prints them on
:class:`ppbook.widgets._agg.PngCanvas`: Agg with text layouts and glyphs kept between
figures, and a PNG writer without Pillow's row filters (the same pixels, size and dpi).
"""

from __future__ import annotations

import sys

INLINE_BACKENDS = ("inline", "module://matplotlib_inline.backend_inline")
"""The names of the matplotlib backend :func:`inline_figures` works with."""

PNG_BACKEND = "module://ppbook.widgets._agg"
"""The backend module the inline figures are printed with (its canvas: ``PngCanvas``)."""


def inline_figures():
    """Draw this notebook's inline figures with ppbook's canvas (see the module docstring).

    Call it once in a notebook's first cell; it does nothing outside a Jupyter kernel, with
    another backend than the inline one, or with figure formats other than plain PNG (e.g.
    ``%config InlineBackend.figure_formats = ['svg']`` set before). The figures' pixels are
    those matplotlib's inline backend shows (tests/test_plots_inline.py compares them).

    Returns
    -------
    bool
        Whether the kernel's figures are now drawn by ppbook's canvas.
    """
    import functools

    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is None or _backend() not in INLINE_BACKENDS:
        return False
    from IPython.core.pylabtools import print_figure
    from matplotlib.figure import Figure
    from matplotlib_inline import backend_inline  # noqa: F401 (loads the backend: its callbacks)
    from matplotlib_inline.config import InlineBackend

    config = InlineBackend.instance()
    if set(config.figure_formats) != {"png"}:
        return False
    shell.display_formatter.formatters["image/png"].for_type(
        Figure, functools.partial(print_figure, fmt="png", base64=True,
                                  **{**config.print_figure_kwargs, "backend": PNG_BACKEND}))
    events = shell.events
    if _lay_out_changed_figures not in events.callbacks["post_execute"]:
        # first, before pyplot's redraw and the inline backend's print (order kept)
        later = list(events.callbacks["post_execute"])
        for callback in later:
            events.unregister("post_execute", callback)
        events.register("post_execute", _lay_out_changed_figures)
        for callback in later:
            events.register("post_execute", callback)
    return True


def _backend():
    """The name of matplotlib's backend, without resolving it."""
    import matplotlib

    try:
        return matplotlib.get_backend(auto_select=False)
    except TypeError:                            # matplotlib < 3.10
        return matplotlib.rcParams._get("backend")


def _lay_out_changed_figures():
    """At the end of a cell, before pyplot redraws the changed figures with Agg: lay them out
    with drawing disabled, as the redraw would (the same renderer and the same steps, minus
    the pixels, which the inline backend does not use: it renders the figure again to print
    it). The figures are then no longer stale, so pyplot does not render them."""
    import matplotlib
    from matplotlib._pylab_helpers import Gcf
    from matplotlib.backend_bases import FigureCanvasBase
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not matplotlib.is_interactive() or _backend() not in INLINE_BACKENDS:
        return
    for manager in Gcf.get_all_fig_managers():
        canvas = manager.canvas
        if (canvas.figure.stale and isinstance(canvas, FigureCanvasAgg)
                and type(canvas).draw_idle is FigureCanvasBase.draw_idle
                and not canvas._is_idle_drawing):
            canvas.figure.draw_without_rendering()
