"""Explorer of notebook 00: what the lookahead L does to one mission, error magnified.

The callback is one compute call (:func:`ppbook.lessons.n00_overview.lookahead_view`) plus its
``.plot()``: the path and both runs on the map, and beside them the cross-track error against the
distance along the path, where a change of L shows however small it looks on the map. The figure
is kept and updated in place (:func:`ppbook.plots.tracking.update_lookahead_view`): the map is
drawn once.
"""

from __future__ import annotations

from ..controllers import PurePursuitParams
from ._common import explorer, float_slider, kept_view


def lookahead_explorer(plan, gridmap, *, lookahead=0.5, speed=PurePursuitParams.speed_normal,
                       cache=None, height=None):
    """Sliders for L [m] and speed [m/s]: the mission at that L beside the seed's L = 0.2 m.

    Parameters
    ----------
    plan : Plan
        The mission (e.g. :func:`ppbook.lessons.n00_overview.mission`).
    gridmap : GridMap
        The map, drawn under the runs and used for collisions.
    lookahead : float
        Initial L [m].
    speed : float
        Initial ``speed_normal`` [m/s] (both runs); the slider reaches 0.30 m/s, above the
        Burger's 0.22 m/s, where the command saturates.
    cache : dict, optional
        (L, speed) -> Run already simulated (shared with a plain cell's
        :func:`~ppbook.lessons.n00_overview.lookahead_view`); filled as the sliders move.
    height : str, optional
        CSS minimum height of the explorer's figure area.
    """
    from ..lessons.n00_overview import lookahead_view

    from ..plots.tracking import FIGSIZE, lookahead_view_axes, update_lookahead_view

    cache = {} if cache is None else cache   # (L, speed) -> Run: each run is simulated once

    def plot(fig, view):
        axes = view.plot(lookahead_view_axes(view, fig))
        return [*axes[0].lines[-2:], axes[1]]   # the runs on the map, the whole error panel

    def update(fig, view):
        return update_lookahead_view(fig.axes[:2], view)

    show = kept_view(plot, update, figsize=FIGSIZE, layout="constrained")

    def draw(lookahead, speed):
        return show(lookahead_view(plan, gridmap, lookahead, speed=speed, cache=cache))

    controls = {
        "lookahead": float_slider(lookahead, 0.05, 1.5, 0.01, "L [m]"),
        "speed": float_slider(speed, 0.05, 0.30, 0.01, "speed_normal [m/s]"),   # > 0.22 saturates
    }
    return explorer(draw, controls, height=height)


__all__ = ["lookahead_explorer"]
