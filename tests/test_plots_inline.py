"""The notebooks' inline figures (``ppbook.plots.inline_figures``) are the PNGs matplotlib's
inline backend makes: the same pixels, size, dpi and text, with the tight bounding box crop."""

from __future__ import annotations

import io

import matplotlib.pyplot as plt
import numpy as np
import pytest


def _decoded(png):
    """(mode, size, dpi, text chunks, pixels) of a PNG, read by Pillow."""
    from PIL import Image

    image = Image.open(io.BytesIO(png))
    text = {k: v for k, v in image.info.items() if k not in ("dpi",)}
    return image.mode, image.size, image.info.get("dpi"), text, np.asarray(image)


def _assert_same_png(ours, theirs):
    a, b = _decoded(ours), _decoded(theirs)
    assert a[:4] == b[:4]
    assert np.array_equal(a[4], b[4])


def _text_figure():
    """Mathtext, rotated, non-Latin and unhinted text on a transparent figure, a title above."""
    fig, ax = plt.subplots(figsize=(4.2, 3.1), layout="constrained")
    fig.patch.set_alpha(0.0)
    ax.plot([0, 1, 2], [0, 1, 0.5], label=r"$\kappa = 2y/L^2$")
    ax.text(0.3, 0.4, "ω reversals per metre: 1/7", rotation=30)
    ax.text(1.2, 0.2, "not antialiased", antialiased=False)
    ax.set(xlabel="x [m]", ylabel="y [m]", title="a title, 0.25 m/s")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig


def _ppbook_figures():
    import ppbook as pp
    from ppbook.lessons import n00_overview as n00
    from ppbook.plots.maps import plot_costmap
    from ppbook.widgets.replanner import draw_replanner

    gridmap = pp.load_map("default")
    plan = n00.mission(gridmap)
    run = pp.simulate(plan, gridmap=gridmap)
    yield "run.plot, legend outside", lambda: run.plot(legend="outside")
    yield "run.plot_response (two panels)", lambda: run.plot_response()
    yield "plot_costmap (an image)", lambda: plot_costmap(pp.seed_costmap(gridmap))
    yield "draw_replanner (settled constrained layout)", lambda: draw_replanner()
    yield "text of every kind", _text_figure


def _kernel_sequence(make, *, ours):
    """What a kernel does to a new figure at the end of a cell: pyplot's redraw (ours: laid out
    without rendering), then the inline backend's tight PNG (ours: on ppbook's canvas)."""
    from IPython.core.pylabtools import print_figure

    from ppbook.plots import inline

    make()
    fig = plt.gcf()
    try:
        if ours:
            fig.draw_without_rendering()
            return print_figure(fig, "png", bbox_inches="tight", backend=inline.PNG_BACKEND)
        fig.canvas.draw()
        return print_figure(fig, "png", bbox_inches="tight")
    finally:
        plt.close(fig)


@pytest.mark.parametrize("name", [name for name, _ in _ppbook_figures()])
def test_inline_figures_are_the_pngs_of_matplotlibs_inline_backend(name):
    """Each representative figure: the same PNG pixels (RGBA), size, dpi and text as Agg's
    redraw and tight print through Pillow; twice, the second from the text caches."""
    make = dict(_ppbook_figures())[name]
    theirs = _kernel_sequence(make, ours=False)
    for _ in range(2):
        _assert_same_png(_kernel_sequence(make, ours=True), theirs)


def test_the_png_canvas_writes_what_pillow_writes():
    """savefig on the PNG canvas: the pixels, dpi and metadata of Agg + Pillow, at two dpis,
    with a tight box; Pillow's own options (``pil_kwargs``) still go to Pillow. (Fresh figures
    each time: a constrained layout run again from its own result moves an axes by 0.1 px.)"""
    from ppbook.plots.inline import PNG_BACKEND

    for options in ({}, {"dpi": 137, "metadata": {"Title": "Ärger, 5 m"}},
                    {"bbox_inches": "tight"}, {"pil_kwargs": {"compress_level": 1}}):
        saved = []
        for backend in (None, PNG_BACKEND):
            fig = _text_figure()
            saved.append(io.BytesIO())
            fig.savefig(saved[-1], format="png", backend=backend, **options)
            plt.close(fig)
        _assert_same_png(saved[1].getvalue(), saved[0].getvalue())


def test_png_bytes_round_trips_rgb_and_rgba():
    """Unfiltered rows of 3 or 4 channels come back from Pillow as written, with the dpi."""
    from PIL import Image

    from ppbook.widgets._agg import png_bytes

    rng = np.random.default_rng(3)
    for channels, mode in ((3, "RGB"), (4, "RGBA")):
        pixels = rng.integers(0, 256, (7, 11, channels), dtype=np.uint8)
        image = Image.open(io.BytesIO(png_bytes(pixels, level=6, dpi=72, text={"a": "b"})))
        assert image.mode == mode and image.info["a"] == "b"
        assert np.allclose(image.info["dpi"], 72, atol=0.01)
        assert np.array_equal(np.asarray(image), pixels)


_CELLS = [
    "import matplotlib.pyplot as plt\n"
    "def figure():\n"
    "    fig, ax = plt.subplots(figsize=(4, 3), layout='constrained')\n"
    "    ax.plot([0, 1], [0, 1], label=r'$\\kappa$ ω')\n"
    "    ax.legend(loc='upper left', bbox_to_anchor=(1.02, 1.0))\n"
    "    ax.set(title='a title', xlabel='x [m]')\n"
    "figure()",
    "from ppbook.plots import inline, inline_figures\n"
    "from ppbook.widgets import _agg\n"
    "print(inline_figures(), inline_figures())",
    "figure()",
    "callbacks = get_ipython().events.callbacks['post_execute']\n"
    "print(callbacks.index(inline._lay_out_changed_figures) == 0,"
    " callbacks.count(inline._lay_out_changed_figures) == 1, bool(_agg._layouts))",
]


@pytest.mark.notebook
def test_inline_figures_in_a_kernel(monkeypatch):
    """In a kernel with the inline backend: the hook takes (once, first of the end-of-cell
    callbacks), and a figure shown after it is the PNG shown before it, pixel for pixel, printed
    by ppbook's canvas."""
    import base64

    import nbformat
    from nbclient import NotebookClient

    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in _CELLS])
    NotebookClient(nb, timeout=120, kernel_name="python3").execute()

    def png(cell):
        (out,) = [o for o in cell.outputs if "image/png" in o.get("data", {})]
        return base64.b64decode(out["data"]["image/png"])

    def printed(cell):
        return "".join(o.get("text", "") for o in cell.outputs if o.get("name") == "stdout")

    assert printed(nb.cells[1]).split() == ["True", "True"]
    assert printed(nb.cells[3]).split() == ["True", "True", "True"]
    _assert_same_png(png(nb.cells[2]), png(nb.cells[0]))


def test_a_checks_figure_is_agg_and_pillows_png():
    """A graded exercise's figure, shown inside its HTML: the PNG Agg + Pillow write at 80 dpi."""
    import base64
    import re

    from ppbook.exercises._grader import CheckResult

    shown = CheckResult("x", True, "passed", "passed", figure=_text_figure())._repr_html_()
    (encoded,) = re.findall(r"data:image/png;base64,([^']+)'", shown)
    theirs = io.BytesIO()
    fig = _text_figure()
    fig.savefig(theirs, format="png", dpi=80)
    plt.close("all")
    _assert_same_png(base64.b64decode(encoded), theirs.getvalue())
