"""Costmap explorer: sliders over costmap_2d's inflation settings (seed section 3.1, Fig. 3.3)."""

from __future__ import annotations

import functools

from ..costmap import (SEED_COST_SCALING_FACTOR, SEED_FOOTPRINT_HALF_SIDE, SEED_FOOTPRINT_PADDING,
                       SEED_INFLATION_RADIUS, inflate, square_footprint)
from ..plots.maps import plot_costmap_and_profile, update_costmap_and_profile
from ._common import explorer, float_slider, kept_view


def costmap_explorer(gridmap=None, *, inflation_radius=SEED_INFLATION_RADIUS,
                     cost_scaling_factor=SEED_COST_SCALING_FACTOR, half_side=SEED_FOOTPRINT_HALF_SIDE,
                     footprint_padding=SEED_FOOTPRINT_PADDING, height=None):
    """Sliders for inflation_radius [m], cost_scaling_factor [1/m], the square footprint's
    half side [m] and footprint_padding [m]; redraws :func:`ppbook.inflate` of ``gridmap``.

    Each redraw is ``inflate(gridmap, r, k, footprint=square_footprint(h), footprint_padding=p)``
    (kept per setting, so a setting seen before is only re-plotted) shown in one
    :func:`ppbook.plots.maps.plot_costmap_and_profile` figure, kept and updated in place
    (:func:`~ppbook.plots.maps.update_costmap_and_profile`, :func:`~ppbook.widgets._common.kept_view`). Defaults are the seed's
    settings; ``gridmap`` defaults to the built-in "default" map.

    Parameters
    ----------
    gridmap : GridMap, optional
        The map (the built-in "default" when None).
    inflation_radius : float
        costmap_2d ``inflation_radius`` [m].
    cost_scaling_factor : float
        costmap_2d ``cost_scaling_factor`` [1/m].
    half_side : float
        Half side of the square footprint [m].
    footprint_padding : float
        ``footprint_padding`` [m].
    height : str
        CSS minimum height of the explorer's figure area.

    Returns
    -------
    ipywidgets.VBox
        With ``.refresh()`` and ``.controls``.
    """
    if gridmap is None:
        from ..maps import load_map

        gridmap = load_map("default")

    @functools.lru_cache(maxsize=64)
    def costmap(inflation_radius, cost_scaling_factor, half_side, footprint_padding):
        """The costmap of one setting, computed once (a slider moved back is a re-plot)."""
        return inflate(gridmap, inflation_radius, cost_scaling_factor,
                       footprint=square_footprint(half_side), footprint_padding=footprint_padding)

    def plot(fig, shown):
        left, right = plot_costmap_and_profile(shown, fig=fig).axes[:2]
        return [*left.images, left.title, *left.spines.values(), right]   # what a move changes

    def update(fig, shown):
        update_costmap_and_profile(fig, shown)
        return fig.moving

    show = kept_view(plot, update, figsize=(11.0, 4.8), layout="constrained")

    def draw(inflation_radius, cost_scaling_factor, half_side, footprint_padding):
        return show(costmap(inflation_radius, cost_scaling_factor, half_side, footprint_padding))

    controls = {
        "inflation_radius": float_slider(inflation_radius, 0.0, 4.0, 0.05, "inflation_radius [m]"),
        "cost_scaling_factor": float_slider(cost_scaling_factor, 0.1, 10.0, 0.1,
                                            "cost_scaling_factor [1/m]"),
        "half_side": float_slider(half_side, 0.05, 0.8, 0.01, "footprint half side [m]"),
        "footprint_padding": float_slider(footprint_padding, 0.0, 0.2, 0.01, "padding [m]"),
    }
    return explorer(draw, controls, height=height)
