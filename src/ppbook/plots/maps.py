"""Figures of occupancy grids and costmaps (RViz's map and costmap displays, seed Fig. 3.2)."""

from __future__ import annotations

import numpy as np

from ._common import axes_for

_UNKNOWN_GREY = 205 / 255


def _finish(ax, gridmap, title):
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if title is None:
        title = gridmap.name
    if title:
        ax.set_title(title)


def plot_gridmap(gridmap, ax=None, *, title=None, **imshow_kwargs):
    """Draw an occupancy grid in world coordinates [m] (row 0 at the bottom).

    Free cells are white, occupied black, unknown (-1) grey 205 as in map_server images;
    scale values 1..99 are shades of grey.

    Parameters
    ----------
    gridmap : GridMap
        The occupancy grid.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    title : str, optional
        Axes title (a default from the data when None; "" for none).
    **imshow_kwargs
        Passed to :meth:`matplotlib.axes.Axes.imshow` (which rejects unknown names).

    Returns
    -------
    matplotlib.image.AxesImage
    """
    occ = np.asarray(gridmap.occupancy).astype(float)
    shade = 1.0 - np.clip(occ, 0.0, 100.0) / 100.0
    shade[occ == -1] = _UNKNOWN_GREY
    ax = axes_for(ax)
    kwargs = dict(cmap="gray", vmin=0.0, vmax=1.0, interpolation="nearest")
    kwargs.update(imshow_kwargs)
    image = ax.imshow(shade, origin="lower", extent=gridmap.extent, **kwargs)
    _finish(ax, gridmap, title)
    return image


def costmap_colormap():
    """A 256-entry colormap for costmap_2d values: 0 white, 1..252 yellow -> red, 253 purple
    (inscribed), 254 black (lethal), 255 grey (unknown)."""
    import matplotlib as mpl
    from matplotlib.colors import ListedColormap

    colours = np.ones((256, 4))
    colours[1:253] = mpl.colormaps["YlOrRd"](np.linspace(0.05, 0.95, 252))
    colours[253] = (0.45, 0.1, 0.6, 1.0)
    colours[254] = (0.0, 0.0, 0.0, 1.0)
    colours[255] = (_UNKNOWN_GREY, _UNKNOWN_GREY, _UNKNOWN_GREY, 1.0)
    return ListedColormap(colours, name="costmap_2d")


def plot_costmap(costmap, ax=None, *, title=None, colorbar=True, **imshow_kwargs):
    """Draw a costmap's costs (0..255) in world coordinates [m], as RViz's costmap display,
    with a colour bar (``colorbar=False`` to leave it out).

    Parameters
    ----------
    costmap : Costmap
        The costmap to draw.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    title : str, optional
        Axes title (a default from the data when None; "" for none).
    colorbar : bool
        Add a colour bar of the costs.
    **imshow_kwargs
        Passed to :meth:`matplotlib.axes.Axes.imshow` (which rejects unknown names).

    Returns
    -------
    matplotlib.image.AxesImage
    """
    ax = axes_for(ax)
    kwargs = dict(cmap=costmap_colormap(), vmin=-0.5, vmax=255.5, interpolation="nearest")
    kwargs.update(imshow_kwargs)
    image = ax.imshow(costmap.cost, origin="lower", extent=costmap.gridmap.extent, **kwargs)
    if title is None:
        title = _costmap_title(costmap)
    _finish(ax, costmap.gridmap, title)
    if colorbar:
        import matplotlib as mpl
        from matplotlib.colors import ListedColormap, Normalize

        # the bar shows the inflated costs; the three special values are named in its label
        scale = ListedColormap(costmap_colormap()(np.arange(253)))
        bar = ax.figure.colorbar(mpl.cm.ScalarMappable(Normalize(-0.5, 252.5), scale), ax=ax,
                                 fraction=0.046, pad=0.03)
        bar.set_ticks([0, 50, 100, 150, 200, 252])
        bar.set_label("cost 0..252 (purple 253 inscribed,\nblack 254 lethal, grey 255 unknown)",
                      fontsize="small")
    return image


def plot_cost_profile(costmap, ax=None, *, max_distance=None):
    """Cost against distance to the nearest lethal cell [m] for the costmap's settings.

    Marks the inscribed, circumscribed and inflation radii.

    Parameters
    ----------
    costmap : Costmap
        Its settings give the profile.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    max_distance : float, optional
        Right end of the distance axis [m].

    Returns
    -------
    list of matplotlib artists
    """
    ax = axes_for(ax, figsize=(6.0, 3.5), equal=False)
    distance, cost = _cost_profile(costmap, max_distance)
    artists = ax.step(distance, cost, where="mid", label="cost at a cell centre")
    for (r, label), style in zip(_profile_radii(costmap), (":", "--", "-.")):
        artists.append(ax.axvline(r, color="0.4", linestyle=style, label=label))
    ax.set_xlabel("distance to the nearest lethal cell [m]")
    ax.set_ylabel("cost")
    ax.set_ylim(-5, 260)
    ax.legend(fontsize="small")
    return artists


def _cost_profile(costmap, max_distance=None):
    """(distance [m], cost) at the cell centres of the costmap's settings, to ``max_distance``."""
    from ..costmap import cell_inflation_radius, inflation_cost

    res = costmap.resolution
    reach = max_distance if max_distance is not None else 1.2 * max(costmap.inflation_radius, res)
    cells = np.arange(0, int(np.ceil(reach / res)) + 1, dtype=float)
    cost = inflation_cost(cells, res, costmap.inscribed_radius, costmap.cost_scaling_factor)
    return cells * res, np.where(cells > cell_inflation_radius(costmap.inflation_radius, res), 0, cost)


def _profile_radii(costmap):
    """The (radius [m], legend label) the profile marks: inscribed, circumscribed, inflation."""
    return [(r, f"{name} {r:.3f} m") for r, name in
            ((costmap.inscribed_radius, "inscribed"), (costmap.circumscribed_radius, "circumscribed"),
             (costmap.inflation_radius, "inflation radius"))]


def _costmap_title(costmap):
    return (f"costmap: r_inscribed {costmap.inscribed_radius:.3f} m, "
            f"inflation {costmap.inflation_radius:g} m, k {costmap.cost_scaling_factor:g}")


def plot_costmap_and_profile(costmap, *, figsize=(11.0, 4.8), fig=None):
    """The costmap explorer's figure: the costmap (left) and its cost profile (right).

    Parameters
    ----------
    costmap : Costmap
        The costmap to draw.
    figsize : (float, float)
        Figure size [in] of a new figure.
    fig : matplotlib Figure, optional
        An empty figure to draw into (the explorer's kept figure); a new pyplot figure when None.

    Returns
    -------
    matplotlib.figure.Figure
        Redraw it for another costmap with :func:`update_costmap_and_profile`.
    """
    import matplotlib.pyplot as plt

    options = dict(gridspec_kw={"width_ratios": [1.1, 1.0]})
    if fig is None:
        fig, (left, right) = plt.subplots(1, 2, figsize=figsize, layout="constrained", **options)
    else:
        left, right = fig.subplots(1, 2, **options)
    plot_costmap(costmap, ax=left)
    plot_cost_profile(costmap, ax=right)
    return fig


def update_costmap_and_profile(fig, costmap):
    """Show another costmap in a :func:`plot_costmap_and_profile` figure, changing only its
    image, title, profile line, radius markers and legend (same map size); returns ``fig``.

    Parameters
    ----------
    fig : matplotlib Figure
        From :func:`plot_costmap_and_profile`.
    costmap : Costmap
        The costmap to show (on the same map as the figure's).
    """
    left, right = fig.axes[:2]
    left.images[0].set_data(costmap.cost)
    left.set_title(_costmap_title(costmap))
    step, *markers = right.lines
    step.set_data(*_cost_profile(costmap))
    legend = right.get_legend()
    for line, text, (r, label) in zip(markers, legend.get_texts()[1:], _profile_radii(costmap)):
        line.set_xdata([r, r])
        text.set_text(label)
    right.relim()
    right.autoscale_view(scaley=False)
    return fig
