"""Explorer of the seed's map experiments (notebook 08, seed chapters 6 and 7).

The callback is one ppbook compute call (:func:`ppbook.experiments.variant` then
``Experiment.run``) plus one plot call (:func:`ppbook.plots.replanner.plot_avoidance`); the same
calls run in a plain notebook cell and in pytest.
"""

from __future__ import annotations

import ipywidgets as W

from ._common import explorer, float_slider


def experiment_explorer(name="default_obstacle", *, s=7.0, size=0.5, lateral=0.0,
                        strategy="modes", segment_length=1.0, height="560px"):
    """Experiment ``name`` with its first obstacle at arc length ``s`` [m] along the plan, a
    ``size`` [m] square, ``lateral`` [m] to the left, the strategy and the mode-2 segment length
    [m] as controls -> the run (figure 4.12) titled with its outcome.

    Parameters
    ----------
    name : str
        A named experiment with an obstacle (:func:`ppbook.experiments.list_experiments`).
    s, size, lateral : float
        Initial obstacle placement [m] (:func:`ppbook.experiments.variant`).
    strategy : {"modes", "costmap"}
        Initial strategy.
    segment_length : float
        Initial ``mode2_segment_length`` [m].
    height : str
        CSS minimum height of the figure area.
    """
    from ..experiments import variant
    from ..plots.replanner import plot_avoidance

    def draw(s, size, lateral, strategy, segment_length):
        run = variant(name, s=s, size=size, lateral=lateral).run(
            strategy=strategy, mode2_segment_length=segment_length)
        m = run.metrics
        plot_avoidance(run, title=f"{name}, {strategy}: {m['stop_reason']}, "
                                  f"{m['obstacles_avoided']} avoided, {m['time_to_goal']:.1f} s")

    controls = {
        "s": float_slider(s, 2.0, 11.0, 0.1, "obstacle along the path [m]"),
        "size": float_slider(size, 0.1, 1.2, 0.05, "obstacle size [m]"),
        "lateral": float_slider(lateral, -0.5, 0.5, 0.05, "obstacle across the path [m]"),
        "strategy": W.Dropdown(options=["modes", "costmap"], value=strategy, description="strategy"),
        "segment_length": float_slider(segment_length, 0.25, 3.0, 0.05, "mode-2 segment [m]"),
    }
    return explorer(draw, controls, height=height)


__all__ = ["experiment_explorer"]
