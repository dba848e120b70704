"""Figures of planned paths: lattice plans over their grid, planners compared, the expansion
trace step by step, and world plans over a map or costmap (the seed's Fig. 3.4 and 3.5)."""

from __future__ import annotations

import numpy as np

from ._common import axes_for, legend_outside

# colours off the costmap's white-yellow-red-purple-black scale, so a path never hides in it
PLANNER_STYLE = {
    "astar": dict(color="tab:cyan", label="A* (8-neighbour)", ls="--"),
    "theta_star": dict(color="tab:green", label="Theta*", ls="-."),
    "lazy_theta_star": dict(color="tab:blue", label="Lazy Theta*", ls="-"),
    "visibility_graph": dict(color="magenta", label="exact optimum", ls=":"),
}


def plot_blocked(blocked, ax=None):
    """Draw a boolean grid on its corner lattice: cell (x, y) = [x, x+1] x [y, y+1], blocked black.

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    ax = axes_for(ax)
    grid = np.asarray(blocked, bool)
    rows, cols = grid.shape
    image = ax.imshow(grid, origin="lower", extent=(0, cols, 0, rows), cmap="gray_r", vmin=0, vmax=1.6,
                      interpolation="nearest")
    ax.set_xlim(0, cols)
    ax.set_ylim(0, rows)
    ax.set_xlabel("x [cells]")
    ax.set_ylabel("y [cells]")
    return image


def plot_grid_plan(grid_plan, ax=None, blocked=None, *, label=None, markers=True, **line_kwargs):
    """Draw a :class:`~ppbook.planning.GridPlan` path (over ``blocked`` when given).

    Parameters
    ----------
    grid_plan : GridPlan
        The lattice path.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    blocked : array_like of bool, optional
        The grid drawn underneath.
    label : str, optional
        Legend label (algorithm and length when None).
    markers : bool
        Mark the path's vertices.
    **line_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot` (which rejects unknown names).

    Returns
    -------
    list of matplotlib artists (the line and the start/goal markers)
    """
    ax = axes_for(ax)
    if blocked is not None:
        plot_blocked(blocked, ax)
    style = dict(PLANNER_STYLE.get(grid_plan.algorithm, dict(color="tab:blue", label=grid_plan.algorithm)))
    style.update(line_kwargs)
    style["label"] = label or f"{style['label']}: {grid_plan.length:.2f}"
    path = grid_plan.path
    style.setdefault("lw", 2)
    artists = ax.plot(path[:, 0], path[:, 1], marker="o" if markers else None, ms=3, **style)
    artists += ax.plot(*path[0], "o", color="limegreen", ms=8, mec="k", zorder=5)
    artists += ax.plot(*path[-1], "*", color="gold", ms=13, mec="k", zorder=5)
    return artists


def compare_grid_plans(plans, blocked=None, ax=None, *, title=None):
    """Several lattice plans over one grid with a legend (e.g. A*, Theta*, Lazy Theta*, optimum).

    ``plans`` is an iterable of GridPlan, or a dict label -> GridPlan.

    Parameters
    ----------
    plans : iterable of GridPlan or dict
        The plans (label -> GridPlan for custom labels).
    blocked : array_like of bool, optional
        The grid drawn underneath.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    title : str, optional
        Axes title (a default from the data when None; "" for none).
    """
    ax = axes_for(ax)
    if blocked is not None:
        plot_blocked(blocked, ax)
    items = plans.items() if isinstance(plans, dict) else ((None, p) for p in plans)
    artists = []
    drawn = []
    for label, p in items:
        same = next((name for name, q in drawn if q.path.shape == p.path.shape
                     and np.allclose(q.path, p.path)), None)
        text = label or f"{PLANNER_STYLE.get(p.algorithm, {}).get('label', p.algorithm)}: {p.length:.2f}"
        if same:
            text += f" (same path as {same})"
        artists += plot_grid_plan(p, ax, label=text, markers=False, lw=1.2 if same else 2)
        drawn.append((text.split(":")[0], p))
    legend_outside(ax)
    if title:
        ax.set_title(title)
    return artists


def plot_expansion_trace(grid_plan, blocked=None, ax=None, *, upto=None, parents=True, cmap="viridis"):
    """The search step by step: expanded vertices coloured by expansion order.

    Needs ``plan_grid(..., trace=True)``. ``upto`` shows only the first ``upto`` expansions (a
    snapshot of the search in progress); ``parents`` draws each expanded vertex's parent link at
    expansion time (the any-angle "shortcuts" of Theta* and Lazy Theta*).

    Parameters
    ----------
    grid_plan : GridPlan
        Planned with ``trace=True``.
    blocked : array_like of bool, optional
        The grid drawn underneath.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    upto : int, optional
        Show the first ``upto`` expansions only.
    parents : bool
        Draw each expanded vertex's parent link.
    cmap : str
        Colour map of the expansion order.
    """
    from ..errors import ParameterError, require

    require(grid_plan.expansion_order is not None,
            "this GridPlan has no trace; plan with plan_grid(..., trace=True)", ParameterError)
    ax = axes_for(ax)
    if blocked is not None:
        plot_blocked(blocked, ax)
    order = grid_plan.expansion_order
    par = grid_plan.expansion_parents
    n = len(order) if upto is None else max(1, min(int(upto), len(order)))
    artists = []
    if parents:
        from matplotlib.collections import LineCollection

        links = LineCollection(np.stack([par[:n], order[:n]], axis=1).astype(float), colors="0.6",
                               linewidths=0.6, zorder=2)
        artists.append(ax.add_collection(links))
    scatter = ax.scatter(order[:n, 0], order[:n, 1], c=np.arange(n), cmap=cmap, s=14, zorder=3,
                         vmin=0, vmax=max(len(order) - 1, 1))
    artists.append(scatter)
    ax.figure.colorbar(scatter, ax=ax, label="expansion order", shrink=0.8)
    if n == len(order):
        artists += plot_grid_plan(grid_plan, ax, markers=False)
    ax.set_title(_trace_title(grid_plan, n))
    return artists


def _trace_title(grid_plan, n):
    name = PLANNER_STYLE.get(grid_plan.algorithm, {}).get("label", grid_plan.algorithm)
    return f"{name}: {n} of {len(grid_plan.expansion_order)} expansions"


def update_expansion_trace(artists, grid_plan, upto):
    """Show the first ``upto`` expansions on the (parent links, vertices) that
    :func:`plot_expansion_trace` returned for the same plan before the search's end
    (``upto`` below the expansion count: no path drawn); returns the changed artists.

    Parameters
    ----------
    artists : list
        The first two artists :func:`plot_expansion_trace` returned (``parents=True``).
    grid_plan : GridPlan
        The plan they show.
    upto : int
        How many expansions to show, below ``len(grid_plan.expansion_order)``.
    """
    links, scatter = artists[:2]
    order, par = grid_plan.expansion_order, grid_plan.expansion_parents
    n = max(1, min(int(upto), len(order) - 1))
    links.set_segments(np.stack([par[:n], order[:n]], axis=1).astype(float))
    scatter.set_offsets(order[:n])
    scatter.set_array(np.arange(n))
    scatter.axes.set_title(_trace_title(grid_plan, n))
    return [links, scatter, scatter.axes.title]


def plot_plan(world_plan, ax=None, *, show_map=True, label=None, color=None, legend=True, lw=1.8,
              linestyle="-"):
    """A world :class:`~ppbook.planning.Plan` over its map or costmap (with a colour bar), the
    global waypoints as dots, as in the seed's RViz figure 3.4 (axes in metres).

    The path is drawn in its planner's colour (blue for Lazy Theta*), off the costmap's
    yellow-red scale (the seed's RViz drew it red on a grey map).

    Parameters
    ----------
    world_plan : Plan
        From :func:`ppbook.plan`.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    show_map : bool
        Draw the plan's map or costmap underneath.
    label : str, optional
        Legend label (algorithm, length and waypoint count when None).
    color : str, optional
        Line colour (the planner's colour when None).
    legend : bool
        Draw the legend (below the axes).
    lw : float
        Line width [pt].
    linestyle : str or tuple
        Matplotlib line style.

    Returns
    -------
    list of matplotlib artists
    """
    from .maps import plot_costmap, plot_gridmap

    ax = axes_for(ax, figsize=(7.0, 7.0), layout="constrained")
    source = world_plan.source
    if show_map and source is not None:
        if hasattr(source, "cost"):
            plot_costmap(source, ax, colorbar=True)
        else:
            plot_gridmap(source, ax)
    w = world_plan.waypoints
    default_color, default_label = _plan_style(world_plan)
    color, label = color or default_color, label or default_label
    artists = ax.plot(w[:, 0], w[:, 1], linestyle=linestyle, color=color, lw=lw, label=label)
    artists += ax.plot(w[:, 0], w[:, 1], "o", color=color, ms=3.5, mec="k", mew=0.4)
    artists += ax.plot(*w[0], "o", color="limegreen", ms=9, mec="k", zorder=5, label="start")
    artists += ax.plot(*w[-1], "*", color="gold", ms=14, mec="k", zorder=5, label="goal")
    if legend:
        legend_outside(ax, where="below")
    return artists


def _plan_style(world_plan):
    """(colour, legend label) of a plan: its planner's colour, name, length and waypoint count."""
    style = PLANNER_STYLE.get(world_plan.algorithm, {})
    return (style.get("color", "tab:blue"), f"{style.get('label', world_plan.algorithm)}: "
            f"{world_plan.length:.2f} m, {len(world_plan.waypoints)} waypoints")


def update_plan(ax, world_plan):
    """Show another plan on axes drawn by :func:`plot_plan` (its defaults, same map size),
    changing only the lines, the legend and, when the plan's costmap differs, the image and
    its title; returns the axes' figure.

    Parameters
    ----------
    ax : matplotlib Axes
        Axes :func:`plot_plan` drew on.
    world_plan : Plan
        The plan to show.
    """
    from .maps import _costmap_title

    path, dots, start, goal = ax.lines[-4:]
    w = world_plan.waypoints
    color, label = _plan_style(world_plan)
    for line, points in ((path, w), (dots, w), (start, w[:1]), (goal, w[-1:])):
        line.set_data(points[:, 0], points[:, 1])
    path.set_color(color)
    dots.set_color(color)
    dots.set_markeredgecolor("k")
    path.set_label(label)
    source = world_plan.source
    if hasattr(source, "cost") and ax.images:          # a costmap: its settings may differ
        ax.images[0].set_data(source.cost)
        ax.set_title(_costmap_title(source))
    if ax.get_legend() is not None:
        ax.get_legend().remove()
        legend_outside(ax, where="below")
    return ax.figure


def compare_plans(plans, ax=None, *, title=None):
    """Several world plans on one map (the first plan's map is drawn). A plan whose waypoints
    equal an earlier one's is drawn thin and dashed on top and labelled "same path as ...",
    so it is not hidden under it.

    Parameters
    ----------
    plans : sequence of Plan
        World plans on the same map.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    title : str, optional
        Axes title (a default from the data when None; "" for none).
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(8.5, 8.0), layout="constrained")
    ax = axes_for(ax)
    artists, drawn = [], []
    for i, p in enumerate(plans):
        name = PLANNER_STYLE.get(p.algorithm, {}).get("label", p.algorithm)
        same = next((n for n, q in drawn if q.waypoints.shape == p.waypoints.shape
                     and np.allclose(q.waypoints, p.waypoints)), None)
        label = f"{name}: {p.length:.2f} m, {len(p.waypoints)} waypoints"
        if same:
            label += f" (same path as {same})"
        artists += plot_plan(p, ax, show_map=(i == 0), legend=False, label=label,
                             lw=1.0 if same else 2.2, linestyle=(0, (4, 3)) if same else "-")
        drawn.append((name, p))
    handles, labels = ax.get_legend_handles_labels()
    keep = {}
    for h, lab in zip(handles, labels):
        keep.setdefault(lab, h)
    # anchored a fixed 0.55 in under the axes (below the x label), not a fraction of a tall axes
    from matplotlib.transforms import ScaledTranslation

    below = ax.transAxes + ScaledTranslation(0.0, -0.55, ax.figure.dpi_scale_trans)
    legend_outside(ax, where="below", handles=list(keep.values()), labels=list(keep), ncol=1,
                   bbox_to_anchor=(0.5, 0.0), bbox_transform=below)
    if title:
        ax.set_title(title)
    return artists
