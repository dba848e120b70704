"""Explorer of the seed's map experiments (notebook 08, seed chapters 6 and 7).

The callback is :func:`explore_experiment`: one ppbook compute call
(:func:`ppbook.lessons.n08_map_experiments.moved` then ``run``) plus one plot call
(:func:`ppbook.plots.replanner.plot_avoidance`); the same function runs in a plain notebook cell
and in pytest. The explorer draws it on one kept axes
(:func:`ppbook.widgets._common.replotted_view`); each run is simulated once per process
(:func:`ppbook.lessons.n08_map_experiments.run` keeps them).
"""

from __future__ import annotations

from ._common import dropdown, explorer, float_slider, replotted_view

#: size of :func:`explore_experiment`'s figure [in] (:func:`ppbook.plots.replanner.plot_avoidance`'s)
FIGSIZE = (8.5, 5.5)


def explore_experiment(name="default_obstacle", s=None, size=None, lateral=0.0,
                       strategy="modes", segment_length=1.0, ax=None):
    """Scenario ``name`` with its first obstacle moved to arc length ``s`` [m], a ``size`` [m]
    square ``lateral`` [m] to the left, run with ``strategy`` and ``mode2_segment_length``
    [m] -> the run drawn (figure 4.12), titled with its outcome. Returns the Run.

    Parameters
    ----------
    name : str
        A registered scenario with an obstacle.
    s, size : float, optional
        Arc length [m] along the plan and side [m] of the box (None: as named).
    lateral : float
        Shift [m] to the left of the path.
    strategy : str
        The replanning strategy (:data:`ppbook.lessons.n08_map_experiments.STRATEGIES`).
    segment_length : float
        ``mode2_segment_length`` [m] (used by the modes).
    ax : matplotlib Axes, optional
        Where to draw; default a new 8.5 x 5.5 in figure.
    """
    from ..lessons import n08_map_experiments as n08
    from ..plots.replanner import plot_avoidance

    extra = {"mode2_segment_length": float(segment_length)} if strategy == "modes" else {}
    r = n08.run(n08.moved(name, s=s, size=size, lateral=lateral), strategy, **extra)
    m = r.metrics
    plot_avoidance(r, ax=ax, title=f"{strategy}: {m['stop_reason']}, {m['obstacles_avoided']} "
                                   f"rejoin(s), {m['time_to_goal']:.1f} s")
    return r


def experiment_explorer(name="default_obstacle", *, s=7.0, size=0.5, lateral=0.0,
                        strategy="modes", segment_length=1.0, height="560px"):
    """Sliders for :func:`explore_experiment`: the box's arc length, side and shift, the
    strategy and the mode-2 segment length.

    Parameters
    ----------
    name : str
        A registered scenario with an obstacle.
    s, size, lateral : float
        Initial box placement [m].
    strategy : str
        Initial strategy.
    segment_length : float
        Initial ``mode2_segment_length`` [m].
    height : str
        CSS minimum height of the figure area.
    """
    from ..lessons.n08_map_experiments import STRATEGIES

    show = replotted_view(lambda ax, *values: explore_experiment(name, *values, ax=ax),
                          figsize=FIGSIZE, layout="constrained")

    def draw(s, size, lateral, strategy, segment_length):
        return show(s, size, lateral, strategy, segment_length)

    controls = {
        "s": float_slider(s, 2.0, 11.0, 0.1, "box at s [m]"),
        "size": float_slider(size, 0.1, 1.2, 0.05, "box side [m]"),
        "lateral": float_slider(lateral, -0.5, 0.5, 0.05, "box to the left [m]"),
        "strategy": dropdown(STRATEGIES, strategy, "strategy"),
        "segment_length": float_slider(segment_length, 0.25, 3.0, 0.05, "mode-2 segment [m]"),
    }
    return explorer(draw, controls, height=height)


__all__ = ["experiment_explorer", "explore_experiment"]
