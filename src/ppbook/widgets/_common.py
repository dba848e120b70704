"""The slider factory and explorer frame every widget of ppbook uses (written once here)."""

from __future__ import annotations

import io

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


def figure_png(fig) -> bytes:
    """A matplotlib figure rendered to PNG bytes (one render: the figures use constrained layout)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def explorer(draw, controls: dict, *, height="520px"):
    """Lay out ``controls`` above a fixed-height area where ``draw(**values)`` redraws.

    The figures ``draw`` creates are rendered to PNG into ``ipywidgets.Image`` widgets (and
    closed); text it prints goes to an Output widget below them. Figures are not captured
    through an Output widget on purpose: nbclient (and so ``nbconvert --execute``) stalls until
    its cell timeout when a large image is routed into an Output widget.

    Parameters
    ----------
    draw : callable
        ``draw(**values)`` computes (one ppbook call) and plots (one plot call), creating its
        own figure(s). It is called once immediately with the controls' initial values, and an
        exception there fails the cell (so CI sees it).
    controls : dict
        Keyword -> ipywidget with a ``value``.
    height : str
        CSS minimum height of the figure area, so the page does not jump while redrawing.

    Returns
    -------
    ipywidgets.VBox
        With ``.refresh(raise_errors=False)`` that redraws (pytest calls it), ``.controls``,
        ``.figures`` (the Image widgets, one per figure of the latest draw) and ``.last_error``
        (the exception of the latest redraw, or None).
    """
    import matplotlib.pyplot as plt

    figures = W.VBox(layout=W.Layout(min_height=height))
    messages = W.Output()

    def refresh(*_, raise_errors=False):
        """Redraw with the controls' current values; with ``raise_errors`` re-raise a failure."""
        error = None
        before = set(plt.get_fignums())
        with messages:
            messages.clear_output()
            try:
                draw(**{k: w.value for k, w in controls.items()})
            except Exception as exc:  # the traceback is shown in the Output widget
                error = exc
                raise
            finally:
                box.last_error = error
                new = [plt.figure(n) for n in plt.get_fignums() if n not in before]
                pngs = [figure_png(fig) for fig in new] if error is None else []
                for fig in new:
                    plt.close(fig)
                images = list(figures.children[:len(pngs)])
                images += [W.Image(format="png") for _ in range(len(pngs) - len(images))]
                for image, png in zip(images, pngs):
                    image.value = png
                figures.children = images
        if error is not None and raise_errors:
            raise error

    box = W.VBox([W.HBox(list(controls.values()), layout=W.Layout(flex_flow="row wrap")),
                  figures, messages])
    box.refresh = refresh
    box.controls = controls
    box.figures = figures
    box.last_error = None
    for w in controls.values():
        w.observe(refresh, names="value")
    refresh(raise_errors=True)
    return box
