"""The slider factory and explorer frame every widget of ppbook uses (written once here).

Layout, as a student sees it in JupyterLab at 1400×1000: the controls sit in a grid above the
figure (two columns of 440 px wide sliders with a 180 px label, so a long label such as
``cost_scaling_factor [1/m]`` still leaves a ~200 px track), the figure below at its own pixel
size (never stretched to the output width), capped to :data:`MAX_WIDTH` × :data:`MAX_HEIGHT`
CSS pixels so controls and figure fit a 1000 px-high window. The figure area keeps the
largest height it has had, so a redraw never makes the page jump.
"""

from __future__ import annotations

import contextlib
import html
import io

import ipywidgets as W

CONTROL_WIDTH = "440px"
"""Minimum width of one control in the controls grid (label + track + readout)."""
DESCRIPTION_WIDTH = "180px"
"""Width of every control's label: long enough for ``cost_scaling_factor [1/m]``."""
MAX_WIDTH = 920
"""Largest figure width [CSS px]: JupyterLab's output area at 1400 px with the side bar open."""
MAX_HEIGHT = 640
"""Largest figure height [CSS px]: with the controls it fits a 1000 px-high window."""
PIXEL_RATIO = 1
"""PNG pixels per CSS pixel (2 for HiDPI screens: sharper, about 3x slower to render)."""


def _style(kwargs):
    kwargs.setdefault("style", {"description_width": DESCRIPTION_WIDTH})
    kwargs.setdefault("layout", W.Layout(width="auto", min_width=CONTROL_WIDTH))
    return kwargs


def float_slider(value, min, max, step, description, *, readout_format=".2f", **kwargs):
    """A FloatSlider that fires only on release (``continuous_update=False``), for simulations.

    ``description`` carries the unit in brackets, e.g. ``"L [m]"``.
    """
    return W.FloatSlider(value=value, min=min, max=max, step=step, description=description,
                         continuous_update=False, readout_format=readout_format,
                         **_style(kwargs))


def int_slider(value, min, max, step, description, **kwargs):
    """An IntSlider that fires only on release (``continuous_update=False``)."""
    return W.IntSlider(value=value, min=min, max=max, step=step, description=description,
                       continuous_update=False, **_style(kwargs))


def dropdown(options, value, description, **kwargs):
    """A Dropdown laid out like the sliders (same label width)."""
    return W.Dropdown(options=list(options), value=value, description=description,
                      **_style(kwargs))


def figure_png(fig, *, max_width=MAX_WIDTH, max_height=MAX_HEIGHT, pixel_ratio=PIXEL_RATIO,
               margin=6):
    """A figure rendered to PNG at its displayed size: (png bytes, css width, css height) [px].

    The figure is drawn at its own dpi, or smaller so that it fits ``max_width`` ×
    ``max_height`` CSS pixels; the PNG has ``pixel_ratio`` image pixels per CSS pixel, so the
    browser never enlarges it (crisp). Blank bands (rows or columns of the figure's background
    colour, e.g. around an equal-aspect map in a square figure) are cut off the rendered pixels,
    leaving ``margin`` CSS px: no blank bands, and no second render as a tight bounding box
    would need. PNG with fast zlib level 1 (:func:`._agg.png_bytes`), since it only travels to the
    browser.
    """
    import numpy as np
    from matplotlib.colors import to_rgba
    from PIL import Image

    width_in, height_in = fig.get_size_inches()
    css_dpi = min(getattr(fig, "_css_dpi", fig.dpi), max_width / width_in, max_height / height_in)
    fig._css_dpi = css_dpi        # a kept figure rendered again keeps its size
    fig.set_dpi(css_dpi * pixel_ratio)
    canvas = _render(fig)
    rgba = np.asarray(canvas.buffer_rgba())
    background = np.round(255 * np.asarray(to_rgba(fig.get_facecolor()))).astype(np.uint8)
    ink = rgba.view(np.uint32)[..., 0] != background.view(np.uint32)[0]  # one compare a pixel
    rows, cols = np.flatnonzero(ink.any(axis=1)), np.flatnonzero(ink.any(axis=0))
    height, width = ink.shape
    box = (0, 0, width, height)
    if rows.size:
        pad = int(margin * pixel_ratio)
        box = (max(cols[0] - pad, 0), max(rows[0] - pad, 0),
               min(cols[-1] + 1 + pad, width), min(rows[-1] + 1 + pad, height))
    if background[3] < 255:  # a transparent figure: show it on white, as the notebook does
        image = Image.frombuffer("RGBA", (width, height), rgba, "raw", "RGBA", 0, 1).crop(box)
        rgb = np.asarray(Image.alpha_composite(Image.new("RGBA", image.size, "white"),
                                               image).convert("RGB"))
    else:
        rgb = rgba[box[1]:box[3], box[0]:box[2], :3]
    from ._agg import png_bytes

    return (png_bytes(rgb), int(round((box[2] - box[0]) / pixel_ratio)),
            int(round((box[3] - box[1]) / pixel_ratio)))


class _LayoutCache:
    """Axes positions a layout engine found for an explorer's figures, reused on redraws.

    A redraw makes a new figure of the same structure (same size, same axes); constrained
    layout would measure every label again (about half of a two-panel figure's render). The
    first figure is laid out by its engine; later figures with the same size and number of
    axes get its positions and no engine, so each redraw is one plain render.
    """

    def __init__(self):
        self.positions = {}

    @staticmethod
    def _key(fig):
        return tuple(fig.get_size_inches().round(3)), len(fig.axes)

    def apply(self, index, fig):
        saved = self.positions.get(index)
        if saved is None or fig.get_layout_engine() is None or saved[0] != self._key(fig):
            return
        fig.set_layout_engine("none")
        for ax, position in zip(fig.axes, saved[1]):
            ax.set_position(position, which="both")

    def remember(self, index, fig):
        if index not in self.positions and fig.get_layout_engine() is not None:
            self.positions[index] = (self._key(fig),
                                     [ax.get_position(original=True) for ax in fig.axes])


def kept_figure(**kwargs):
    """A Figure an explorer keeps and updates in place between redraws (``draw`` returns it).

    It lives outside pyplot, so it never shows itself at the end of a cell and is never closed
    by :func:`explorer`; a redraw then changes only the artists that moved (no new figure, axes,
    ticks or layout). Its attribute ``moving`` lists the artists a redraw may change (an Axes
    there is redrawn whole, with its ticks: for axes whose limits move): the rest is rendered
    once and reused (blitting, :func:`figure_png`) while the limits of every other axes stay
    the same; empty, every render is full. ``kwargs`` go to :class:`matplotlib.figure.Figure`.
    """
    from matplotlib.figure import Figure

    fig = Figure(**kwargs)
    fig.moving = []
    return fig


def kept_view(plot, update, **figure_kwargs):
    """``show(*args) -> Figure``: ``plot(fig, *args)`` on a :func:`kept_figure` the first time,
    ``update(fig, *args)`` on the same figure later (written once for every explorer).

    Both return the artists a later redraw may change (the figure's ``moving``, see
    :func:`kept_figure`). ``figure_kwargs`` go to :func:`kept_figure`.
    """
    view = {}

    def show(*args):
        if "fig" not in view:
            view["fig"] = fig = kept_figure(**figure_kwargs)
            fig.moving = list(plot(fig, *args))
        else:
            fig = view["fig"]
            fig.moving = list(update(fig, *args))
        return fig

    return show


def replotted_view(plot, **figure_kwargs):
    """``show(*args) -> Figure``: ``plot(ax, *args)`` on one kept axes, for plots whose artists
    vary from call to call (so no update in place).

    Between calls the axes lose what the last call drew (its lines, patches, images, texts,
    legend; the data limits and the colour cycle restart), but keep their figure, ticks,
    spines and layout: no new figure or axes, and text measured once. ``figure_kwargs`` go to
    :func:`kept_figure`.
    """
    view = {}

    def show(*args):
        if "ax" not in view:
            view["ax"] = kept_figure(**figure_kwargs).add_subplot()
        else:
            _clear_data(view["ax"])
        plot(view["ax"], *args)
        return view["ax"].figure

    return show


def _clear_data(ax):
    """Remove what was drawn on ``ax``, as a new axes would be (limits fitted afresh)."""
    import matplotlib as mpl

    drawn = [*ax.lines, *ax.patches, *ax.collections, *ax.images, *ax.texts, *ax.tables,
             *ax.artists]
    for artist in drawn + ([ax.get_legend()] if ax.get_legend() is not None else []):
        artist.remove()
    ax.containers.clear()
    ax.ignore_existing_data_limits = True
    ax.set_autoscale_on(True)
    ax.set_prop_cycle(None)
    ax.margins(*(mpl.rcParams[f"axes.{k}margin"] for k in "xy"))
    ax.set(title="", xlabel="", ylabel="")


def _background_key(fig, moving):
    """What a kept figure's background depends on: its pixel size and dpi, and the limits of
    every axes not redrawn whole (so moved limits redraw the background)."""
    from matplotlib.axes import Axes

    whole = {id(a) for a in moving if isinstance(a, Axes)}
    return (tuple(fig.bbox.size.round()) + (fig.dpi,),
            tuple(ax.get_xlim() + ax.get_ylim() for ax in fig.axes if id(ax) not in whole))


def _attached(artist, fig):
    """Whether ``artist`` is still drawn with ``fig`` (not removed since)."""
    from matplotlib.axes import Axes

    parent = fig if isinstance(artist, Axes) or artist.axes is None else artist.axes
    return artist in parent.get_children()


def _render(fig):
    """Render ``fig`` with Agg (text kept between renders, :mod:`._agg`); the canvas (RGBA
    buffer). A kept figure with ``moving``
    artists draws the rest once (kept as a background, :func:`_background_key`) and then only
    those, in their order."""
    from ._agg import TextCachingCanvas

    canvas = fig.canvas if isinstance(fig.canvas, TextCachingCanvas) else TextCachingCanvas(fig)
    moving = getattr(fig, "moving", None)
    if not moving:           # a kept figure keeps its canvas: text measured once is reused
        canvas.draw()
        return canvas
    key = _background_key(fig, moving)
    saved = getattr(fig, "_background", None)
    dropped = [a for a in getattr(fig, "_ppbook_moved", ()) if a not in moving]
    for artist in dropped:
        artist.set_animated(False)             # moved last time, maybe part of it now
    for artist in moving:
        artist.set_animated(True)              # not part of the background
    fig._ppbook_moved = list(moving)
    if saved is None or saved[0] != key or any(_attached(a, fig) for a in dropped):
        canvas.draw()
        fig._background = (key, canvas.copy_from_bbox(fig.bbox))
    else:
        canvas.restore_region(saved[1])
    renderer = canvas.get_renderer()
    for artist in sorted(moving, key=lambda a: a.get_zorder()):
        artist.draw(renderer)
    return canvas


def _show(image, png, width, height):
    """Put a PNG into an Image widget at ``width`` × ``height`` CSS px (layout only if changed)."""
    size = (f"{width}px", f"{height}px")
    if (image.layout.width, image.layout.height) != size:
        image.layout.width, image.layout.height = size
    image.value = png


def explorer(draw, controls: dict, *, height=None, pixel_ratio=PIXEL_RATIO):
    """Lay out ``controls`` in a grid above the area where ``draw(**values)`` redraws.

    The figures ``draw`` creates are rendered to PNG into ``ipywidgets.Image`` widgets at their
    own pixel size (and closed); text it prints goes to a text widget under them (replaced in
    one update, so it never blinks); a traceback goes to an Output widget. Figures are not
    captured through an Output widget on purpose: nbclient (and so ``nbconvert --execute``)
    stalls until its cell timeout when a large image is routed into an Output widget.

    Parameters
    ----------
    draw : callable
        ``draw(**values)`` computes (one ppbook call) and plots (one plot call), creating its
        own figure(s), or returns the :func:`kept_figure` (or a list of them) it updated in
        place. It is called once immediately with the controls' initial values, and an
        exception there fails the cell (so CI sees it).
    controls : dict
        Keyword -> ipywidget with a ``value``.
    height : str, optional
        CSS minimum height of the figure area; default the first figure's height. The area
        then keeps the largest height it has had, so redraws never make the page jump.
    pixel_ratio : int
        PNG pixels per CSS pixel (see :data:`PIXEL_RATIO`).

    Returns
    -------
    ipywidgets.VBox
        With ``.refresh(raise_errors=False)`` that redraws (pytest calls it), ``.controls``,
        ``.figures`` (the Image widgets, one per figure of the latest draw) and ``.last_error``
        (the exception of the latest redraw, or None).
    """
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    figures = W.Box(layout=W.Layout(display="flex", flex_flow="row wrap", align_items="flex-start",
                                    justify_content="flex-start",
                                    min_height=height or "0px"))
    text = W.HTML(layout=W.Layout(margin="0px"))
    messages = W.Output()
    state = {"error_shown": False, "tallest": 0}
    layouts = _LayoutCache()

    def refresh(*_, raise_errors=False):
        """Redraw with the controls' current values; with ``raise_errors`` re-raise a failure."""
        error, kept = None, []
        printed = io.StringIO()
        before = set(plt.get_fignums())
        with messages:
            if state["error_shown"]:
                messages.clear_output()
                state["error_shown"] = False
            try:
                with contextlib.redirect_stdout(printed):
                    result = draw(**{k: w.value for k, w in controls.items()})
                kept = [f for f in (result if isinstance(result, (list, tuple)) else [result])
                        if isinstance(f, Figure)]
            except Exception as exc:  # the traceback is shown in the Output widget
                error = exc
                state["error_shown"] = True
                raise
            finally:
                box.last_error = error
                new = [plt.figure(n) for n in plt.get_fignums() if n not in before]
                shown = kept + [f for f in new if f not in kept]
                pngs = []
                for index, fig in enumerate(shown if error is None else []):
                    if fig in kept:
                        pngs.append(figure_png(fig, pixel_ratio=pixel_ratio))
                        if not isinstance(fig.get_layout_engine(), (type(None), PlaceHolderLayoutEngine)):
                            fig.set_layout_engine("none")   # laid out once: later renders are plain
                        continue
                    layouts.apply(index, fig)
                    pngs.append(figure_png(fig, pixel_ratio=pixel_ratio))
                    layouts.remember(index, fig)
                for fig in new:
                    plt.close(fig)
                images = list(figures.children[:len(pngs)])
                images += [W.Image(format="png", layout=W.Layout(object_fit="contain",
                                                                  max_width="none", flex="none"))
                           for _ in range(len(pngs) - len(images))]
                for image, (png, width, height_px) in zip(images, pngs):
                    _show(image, png, width, height_px)
                if len(images) != len(figures.children):
                    figures.children = images
                tallest = max((h for _, _, h in pngs), default=0)
                if height is None and tallest > state["tallest"]:
                    state["tallest"] = tallest
                    figures.layout.min_height = f"{tallest}px"
                out = printed.getvalue().rstrip()
                value = (f"<pre style='margin:2px 0;font-size:12px;line-height:1.3'>"
                         f"{html.escape(out)}</pre>") if out else ""
                if text.value != value:
                    text.value = value
        if error is not None and raise_errors:
            raise error

    grid = W.GridBox(list(controls.values()), layout=W.Layout(
        grid_template_columns=f"repeat(auto-fill, minmax({CONTROL_WIDTH}, 1fr))",
        grid_gap="0px 16px", width="100%"))
    box = W.VBox([grid, figures, text, messages])
    box.refresh = refresh
    box.controls = controls
    box.figures = figures
    box.last_error = None
    for w in controls.values():
        w.observe(refresh, names="value")
    refresh(raise_errors=True)
    return box
