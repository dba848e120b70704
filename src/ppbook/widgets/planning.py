"""Explorer of the planners: algorithm, cost weight and start/goal on a map or costmap.

The callback is one compute call (:func:`ppbook.planning.plan`, kept per setting, so a setting
seen before is only re-plotted) plus its ``.plot()``;
:func:`compare_planners` is the table the notebook shows beside it.
"""

from __future__ import annotations

import functools

from ..costmap import SEED_COST_SCALING_FACTOR, SEED_INFLATION_RADIUS
from ..errors import PPBookError
from ..planning import ALGORITHMS, compare_planners, plan, plan_grid, plan_inflated
from ..plots.paths import plot_expansion_trace, plot_plan, update_expansion_trace, update_plan
from ._common import dropdown, explorer, float_slider, int_slider, kept_figure, kept_view

__all__ = ["planner_explorer", "compare_planners", "trace_explorer", "inflation_planner_explorer"]


def planner_explorer(costmap_or_gridmap, start, goal, *, algorithm="lazy_theta_star", cost_weight=1.0,
                     height=None):
    """Dropdown for the algorithm, a cost_weight slider and start/goal sliders [m].

    ``cost_weight`` starts at 1 (a cost-aware search, as the seed's costlazythetastar), inside
    the slider's 0–20, so it can be moved both ways; 0 is the plain search. A start or goal
    moved into a blocked cell prints the planner's message instead of a figure.
    Returns the explorer VBox (``.refresh()`` redraws, ``.controls`` holds the widgets).

    Parameters
    ----------
    costmap_or_gridmap : Costmap or GridMap
        The map to plan on.
    start, goal : (x, y)
        Start and goal (lattice corners for grids, world points [m] for maps).
    algorithm : {"astar", "theta_star", "lazy_theta_star"}
        The search.
    cost_weight : float
        Weight of the cell costs (:func:`ppbook.plan`); 0 = shortest path.
    height : str
        CSS minimum height of the explorer's figure area.
    """
    gridmap = getattr(costmap_or_gridmap, "gridmap", costmap_or_gridmap)
    left, right, bottom, top = gridmap.extent
    step = gridmap.resolution
    controls = {
        "algorithm": dropdown(ALGORITHMS, algorithm, "algorithm"),
        "cost_weight": float_slider(cost_weight, 0.0, 20.0, 0.5, "cost_weight [-]",
                                    readout_format=".1f"),
        "start_x": float_slider(start[0], left, right, step, "start x [m]"),
        "start_y": float_slider(start[1], bottom, top, step, "start y [m]"),
        "goal_x": float_slider(goal[0], left, right, step, "goal x [m]"),
        "goal_y": float_slider(goal[1], bottom, top, step, "goal y [m]"),
    }

    @functools.lru_cache(maxsize=128)
    def planned(algorithm, cost_weight, start_x, start_y, goal_x, goal_y):
        """The plan of one setting, or the planner's error, computed once."""
        try:
            return plan(costmap_or_gridmap, (start_x, start_y), (goal_x, goal_y), algorithm,
                        cost_weight=cost_weight)
        except PPBookError as error:
            return error

    show = _plan_view()

    def draw(algorithm, cost_weight, start_x, start_y, goal_x, goal_y):
        result = planned(algorithm, cost_weight, start_x, start_y, goal_x, goal_y)
        if isinstance(result, PPBookError):
            print(f"{type(result).__name__}: {result}")
            return None
        return show(result)

    return explorer(draw, controls, height=height)


def _plan_view():
    """``show(plan) -> Figure``: the plan drawn once on a kept figure, then updated in place."""

    def moving(ax):               # what a move can change; the rest is drawn once
        return [*ax.images, ax.title, *ax.spines.values(), *ax.lines[-4:], ax.get_legend()]

    def plot(fig, world_plan):
        ax = fig.add_subplot()
        plot_plan(world_plan, ax)
        return moving(ax)

    def update(fig, world_plan):
        update_plan(fig.axes[0], world_plan)
        return moving(fig.axes[0])

    return kept_view(plot, update, figsize=(7.0, 7.0), layout="constrained")


def trace_explorer(blocked, start, goal, *, algorithm="lazy_theta_star", height=None):
    """Replay a search step by step: a slider over the expansion count, a dropdown for the algorithm.

    Each redraw is :func:`ppbook.plots.paths.plot_expansion_trace` of the first ``step``
    expansions of ``plan_grid(blocked, start, goal, algorithm, trace=True)`` (searched once per
    algorithm: moving the step slider only re-plots).

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).
    start, goal : (x, y) integers
        Lattice corners.
    algorithm : {"astar", "theta_star", "lazy_theta_star"}
        The search.
    height : str
        CSS minimum height of the explorer's figure area.
    """
    total = plan_grid(blocked, start, goal, "astar").expansions
    controls = {
        "algorithm": dropdown(ALGORITHMS, algorithm, "algorithm"),
        "step": int_slider(max(1, total // 3), 1, total, 1, "expansions [count]"),
    }

    @functools.lru_cache(maxsize=len(ALGORITHMS))
    def traced(algorithm):
        """The whole search of one algorithm, run once (a step is a snapshot of it)."""
        return plan_grid(blocked, start, goal, algorithm, trace=True)

    kept = {}                          # algorithm -> (figure, its trace artists)

    def draw(algorithm, step):
        result = traced(algorithm)
        if step >= len(result.expansion_order):   # the end: the path too, on a new figure
            plot_expansion_trace(result, blocked, upto=step)
            return None
        if algorithm not in kept:
            ax = kept_figure(figsize=(6.0, 6.0)).add_subplot()
            kept[algorithm] = (ax.figure, plot_expansion_trace(result, blocked, ax, upto=step))
        fig, artists = kept[algorithm]
        fig.moving = update_expansion_trace(artists, result, step)   # the rest is drawn once
        return fig

    return explorer(draw, controls, height=height)


def inflation_planner_explorer(gridmap, start, goal, *, inflation_radius=SEED_INFLATION_RADIUS,
                               cost_scaling_factor=SEED_COST_SCALING_FACTOR, cost_weight=5.0,
                               height=None):
    """Sliders for inflation_radius [m], cost_scaling_factor [1/m] and the cost weight; each
    redraw is :func:`ppbook.planning.plan_inflated` (the seed's ±0.5 m footprint) and its
    ``.plot()``, with the path's length and clearance in the title.

    With the cost weight at 0 the inflation sliders cannot move the path (only cost >= 253
    blocks); above 0 they do. Returns the explorer VBox (``.refresh()``, ``.controls``).

    Parameters
    ----------
    gridmap : GridMap
        The map to inflate and plan on.
    start, goal : (x, y)
        Start and goal (lattice corners for grids, world points [m] for maps).
    inflation_radius : float
        costmap_2d ``inflation_radius`` [m].
    cost_scaling_factor : float
        costmap_2d ``cost_scaling_factor`` [1/m].
    cost_weight : float
        Weight of the cell costs (:func:`ppbook.plan`); 0 = shortest path.
    height : str
        CSS minimum height of the explorer's figure area.
    """
    controls = {
        "inflation_radius": float_slider(inflation_radius, 0.6, 4.0, 0.1, "inflation_radius [m]"),
        "cost_scaling_factor": float_slider(cost_scaling_factor, 0.2, 10.0, 0.2,
                                            "cost_scaling_factor [1/m]", readout_format=".1f"),
        "cost_weight": float_slider(cost_weight, 0.0, 20.0, 0.5, "cost weight", readout_format=".1f"),
    }

    @functools.lru_cache(maxsize=128)
    def planned(inflation_radius, cost_scaling_factor, cost_weight):
        """The plan of one setting, computed once (a slider moved back is a re-plot)."""
        return plan_inflated(gridmap, start, goal, inflation_radius=inflation_radius,
                             cost_scaling_factor=cost_scaling_factor, cost_weight=cost_weight)

    show = _plan_view()

    def draw(inflation_radius, cost_scaling_factor, cost_weight):
        return show(planned(inflation_radius, cost_scaling_factor, cost_weight))

    return explorer(draw, controls, height=height)
