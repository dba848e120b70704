"""The overview's explorer: one whole mission re-simulated for a lookahead, a law and a target rule."""

from __future__ import annotations

import ipywidgets as W

from ..sim import simulate
from ._common import explorer, float_slider

__all__ = ["mission_explorer"]


def mission_explorer(path, *, gridmap=None, lookahead=0.2, law="seed", target="seed",
                     height="560px"):
    """Sliders for L [m] and dropdowns for the law and the target rule over :func:`ppbook.simulate`.

    Each redraw is ``simulate(path, gridmap=gridmap, lookahead=L, law=law, target=target)``
    followed by ``Run.plot()``, titled with the run's metrics.

    Parameters
    ----------
    path : Plan or np.ndarray (N, 2)
        What :func:`ppbook.simulate` follows (a Plan is interpolated with the defaults).
    gridmap : GridMap, optional
        Drawn under the run, and used for clearance and collisions.
    """
    controls = {
        "lookahead": float_slider(lookahead, 0.1, 1.5, 0.05, "L [m]"),
        "law": W.Dropdown(options=["seed", "textbook"], value=law, description="law"),
        "target": W.Dropdown(options=["seed", "continuous", "sequential"], value=target,
                             description="target"),
    }

    def draw(lookahead, law, target):
        run = simulate(path, gridmap=gridmap, lookahead=lookahead, law=law, target=target)
        m = run.metrics
        run.plot(title=f"L = {lookahead:.2f} m, {law} law, {target} target: "
                       f"{m['time_to_goal']:.1f} s, RMS {1e3 * m['rms_cross_track']:.0f} mm")

    return explorer(draw, controls, height=height)
