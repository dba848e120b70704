"""Explorers of the interpolator: the seed's three-point cases, and density against lookahead L.

Each callback is one compute call (:func:`ppbook.lessons.n02_interpolation_monotonicity.compare_triple`,
:func:`ppbook.lessons.n02_interpolation_monotonicity.lookahead_density`) plus its ``.plot()``, drawn on one kept axes (:func:`ppbook.widgets._common.replotted_view`).
"""

from __future__ import annotations

import ipywidgets as W

from ..interpolation import InterpolationParams
from ..lessons.n02_interpolation_monotonicity import (compare_triple, lookahead_density, preset_of,
                                                      triple_presets)
from ..plots.interpolation import DENSITY_FIGSIZE, TRIPLE_FIGSIZE
from ._common import CONTROL_WIDTH, dropdown, explorer, float_slider, replotted_view


#: the dropdown's entry while the points match no example
CUSTOM = "(your points)"


def triple_explorer(preset="increasing x", *, height=None):
    """Sliders for three points P1..P3 (and an example per case): the seed's case and spline.

    Choosing an example moves the sliders; moving a slider redraws, and the dropdown follows
    the points (it names the example they match, or shows :data:`CUSTOM`). Returns the explorer
    VBox (``.refresh()`` redraws, ``.controls`` holds the sliders, ``.preset`` the dropdown).

    Parameters
    ----------
    preset : str
        Initial example (a key of :func:`ppbook.lessons.n02_interpolation_monotonicity.triple_presets`).
    height : str
        CSS minimum height of the explorer's figure area.
    """
    presets = triple_presets()
    start = presets[preset]
    controls = {}
    for k, (x, y) in enumerate(start):
        controls[f"x{k}"] = float_slider(x, -1.0, 3.0, 0.05, f"P{k + 1} x [m]")
        controls[f"y{k}"] = float_slider(y, -1.0, 3.0, 0.05, f"P{k + 1} y [m]")
    choice = dropdown([*presets, CUSTOM], preset, "example",
                      layout=W.Layout(width=CONTROL_WIDTH))

    state = {"moving": False, "following": False}  # a preset moving the sliders / the dropdown following

    def follow(points):
        name = preset_of(points, presets) or CUSTOM
        if choice.value != name:
            state["following"] = True
            try:
                choice.value = name
            finally:
                state["following"] = False

    def draw(x0, y0, x1, y1, x2, y2):
        if state["moving"]:
            return
        points = ((x0, y0), (x1, y1), (x2, y2))
        follow(points)
        c = compare_triple(*points)
        print(f"seed case: {c.case}")
        return show(c, None if choice.value == CUSTOM else choice.value)

    show = replotted_view(lambda ax, c, name: c.plot(ax, name=name), figsize=TRIPLE_FIGSIZE)
    box = explorer(draw, controls, height=height)

    def apply(change):
        if state["following"] or change["new"] == CUSTOM:
            return
        state["moving"] = True
        try:
            for k, (x, y) in enumerate(presets[change["new"]]):
                controls[f"x{k}"].value, controls[f"y{k}"].value = x, y
        finally:
            state["moving"] = False
        box.refresh()

    choice.observe(apply, names="value")
    box.children = (choice, *box.children)  # a row of its own, above the x | y pairs
    box.preset = choice
    return box


def density_explorer(waypoints, *, method="seed", height=None):
    """Sliders for points_per_m, the lookahead L and the place on the path: points per L.

    Parameters
    ----------
    waypoints : array (N, 2)
        Global waypoints [m] (e.g. ``plan.waypoints``).
    method : str
        Interpolation method.
    height : str
        CSS minimum height of the explorer's figure area.
    """
    default = InterpolationParams().points_per_m
    controls = {
        "points_per_m": float_slider(default, 5.0, 120.0, 5.0, "points_per_m [1/m]",
                                     readout_format=".0f"),
        "lookahead": float_slider(0.2, 0.05, 1.0, 0.01, "L [m]"),
        "at": float_slider(0.5, 0.0, 1.0, 0.01, "place on path [fraction]"),
    }

    show = replotted_view(lambda ax, check: check.plot(ax), figsize=DENSITY_FIGSIZE)

    def draw(points_per_m, lookahead, at):
        return show(lookahead_density(waypoints, points_per_m, lookahead, method=method, at=at))

    return explorer(draw, controls, height=height)
