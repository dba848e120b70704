"""The slider factory and explorer frame every widget of ppbook uses (written once here)."""

from __future__ import annotations

import ipywidgets as W


def float_slider(value, min, max, step, description, *, readout_format=".2f", **kwargs):
    """A FloatSlider that fires only on release (``continuous_update=False``), for simulations."""
    return W.FloatSlider(value=value, min=min, max=max, step=step, description=description,
                         continuous_update=False, readout_format=readout_format,
                         style={"description_width": "initial"}, **kwargs)


def int_slider(value, min, max, step, description, **kwargs):
    """An IntSlider that fires only on release (``continuous_update=False``)."""
    return W.IntSlider(value=value, min=min, max=max, step=step, description=description,
                       continuous_update=False, style={"description_width": "initial"}, **kwargs)


def explorer(draw, controls: dict, *, height="520px"):
    """Lay out ``controls`` above a fixed-height Output where ``draw(**values)`` redraws.

    Parameters
    ----------
    draw : callable
        ``draw(**values)`` computes (one ppbook call) and plots (one plot call); it must create
        its own figure. It is called once immediately with the controls' initial values.
    controls : dict
        Keyword -> ipywidget with a ``value``.
    height : str
        CSS height of the output area, so the page does not jump while redrawing.

    Returns
    -------
    ipywidgets.VBox
        With ``.refresh(raise_errors=False)`` that redraws (pytest calls it), ``.controls`` and
        ``.last_error`` (the exception of the latest redraw, or None).
    """
    import matplotlib.pyplot as plt

    out = W.Output(layout=W.Layout(height=height))

    def refresh(*_, raise_errors=False):
        """Redraw with the controls' current values; with ``raise_errors`` re-raise a failure."""
        error = None
        with out:
            out.clear_output(wait=True)
            try:
                draw(**{k: w.value for k, w in controls.items()})
                plt.show()
            except Exception as exc:  # shown in the Output widget, as ipywidgets would
                error = exc
                raise
            finally:
                box.last_error = error
        if error is not None and raise_errors:
            raise error

    box = W.VBox([W.HBox(list(controls.values()), layout=W.Layout(flex_flow="row wrap")), out])
    box.refresh = refresh
    box.controls = controls
    box.last_error = None
    for w in controls.values():
        w.observe(refresh, names="value")
    refresh(raise_errors=True)  # the first draw fails the cell, so CI sees it
    return box
