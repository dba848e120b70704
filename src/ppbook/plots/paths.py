"""Figures of planned paths: lattice plans over their grid, planners compared, the expansion
trace step by step, and world plans over a map or costmap (the seed's Fig. 3.4 and 3.5)."""

from __future__ import annotations

import numpy as np

from ._common import axes_for

PLANNER_STYLE = {
    "astar": dict(color="tab:blue", label="A* (8-neighbour)", ls="--"),
    "theta_star": dict(color="tab:green", label="Theta*", ls="-."),
    "lazy_theta_star": dict(color="tab:red", label="Lazy Theta*", ls="-"),
    "visibility_graph": dict(color="black", label="exact optimum", ls=":"),
}


def plot_blocked(blocked, ax=None):
    """Draw a boolean grid on its corner lattice: cell (x, y) = [x, x+1] x [y, y+1], blocked black."""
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

    Returns
    -------
    list of matplotlib artists (the line and the start/goal markers)
    """
    ax = axes_for(ax)
    if blocked is not None:
        plot_blocked(blocked, ax)
    style = dict(PLANNER_STYLE.get(grid_plan.algorithm, dict(color="tab:red", label=grid_plan.algorithm)))
    style.update(line_kwargs)
    style["label"] = label or f"{style['label']}: {grid_plan.length:.2f}"
    path = grid_plan.path
    artists = ax.plot(path[:, 0], path[:, 1], lw=2, marker="o" if markers else None, ms=3, **style)
    artists += ax.plot(*path[0], "o", color="limegreen", ms=8, mec="k", zorder=5)
    artists += ax.plot(*path[-1], "*", color="gold", ms=13, mec="k", zorder=5)
    return artists


def compare_grid_plans(plans, blocked=None, ax=None, *, title=None):
    """Several lattice plans over one grid with a legend (e.g. A*, Theta*, Lazy Theta*, optimum).

    ``plans`` is an iterable of GridPlan, or a dict label -> GridPlan.
    """
    ax = axes_for(ax)
    if blocked is not None:
        plot_blocked(blocked, ax)
    items = plans.items() if isinstance(plans, dict) else ((None, p) for p in plans)
    artists = []
    for label, p in items:
        artists += plot_grid_plan(p, ax, label=label, markers=False)
    ax.legend(loc="upper left", fontsize="small", framealpha=0.9)
    if title:
        ax.set_title(title)
    return artists


def plot_expansion_trace(grid_plan, blocked=None, ax=None, *, upto=None, parents=True, cmap="viridis"):
    """The search step by step: expanded vertices coloured by expansion order.

    Needs ``plan_grid(..., trace=True)``. ``upto`` shows only the first ``upto`` expansions (a
    snapshot of the search in progress); ``parents`` draws each expanded vertex's parent link at
    expansion time (the any-angle "shortcuts" of Theta* and Lazy Theta*).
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
    ax.set_title(f"{PLANNER_STYLE.get(grid_plan.algorithm, {}).get('label', grid_plan.algorithm)}: "
                 f"{n} of {len(order)} expansions")
    return artists


def plot_plan(world_plan, ax=None, *, show_map=True, label=None, color="red"):
    """A world :class:`~ppbook.planning.Plan` over its map or costmap, the global waypoints in red
    as in the seed's RViz figure 3.4 (axes in metres).

    Returns
    -------
    list of matplotlib artists
    """
    from .maps import plot_costmap, plot_gridmap

    ax = axes_for(ax)
    source = world_plan.source
    if show_map and source is not None:
        if hasattr(source, "cost"):
            plot_costmap(source, ax)
        else:
            plot_gridmap(source, ax)
    w = world_plan.waypoints
    label = label or f"{PLANNER_STYLE.get(world_plan.algorithm, {}).get('label', world_plan.algorithm)}: " \
                     f"{world_plan.length:.2f} m, {len(w)} waypoints"
    artists = ax.plot(w[:, 0], w[:, 1], "-", color=color, lw=1.5, label=label)
    artists += ax.plot(w[:, 0], w[:, 1], "o", color=color, ms=4)
    artists += ax.plot(*w[0], "o", color="limegreen", ms=9, mec="k", zorder=5)
    artists += ax.plot(*w[-1], "*", color="gold", ms=14, mec="k", zorder=5)
    ax.legend(loc="upper left", fontsize="small", framealpha=0.9)
    return artists


def compare_plans(plans, ax=None, *, title=None):
    """Several world plans on one map (the first plan's map is drawn)."""
    ax = axes_for(ax)
    colors = {"astar": "tab:blue", "theta_star": "tab:green", "lazy_theta_star": "red"}
    artists = []
    for i, p in enumerate(plans):
        artists += plot_plan(p, ax, show_map=(i == 0), color=colors.get(p.algorithm, f"C{i}"))
    if title:
        ax.set_title(title)
    return artists
