"""Explorer of the replanner's modes (notebook 04): move and size the obstacle, change the scan
window, the mode-2 segment length, the adaptive L and the law, and see the avoidance (figure 4.12).

The callback is one :func:`ppbook.replan_studies.avoid` call plus one
:func:`ppbook.plots.replanner.plot_avoidance` call; the notebook calls the same two in a plain
cell and pytest calls :func:`replanner_explorer`'s ``refresh``.
"""

from __future__ import annotations

import ipywidgets as W

from ._common import explorer, float_slider


def replanner_explorer(*, x=4.0, offset=0.0, size=0.6, front_window_deg=45.0,
                       mode2_segment_length=1.0, adaptive=True, law="seed", height=None):
    """Sliders for the obstacle (x [m], lateral offset [m], side [m]), the front window
    (± [deg]), the mode-2 segment length [m], the adaptive L of 5.7 and the law.

    Seed sections 4.2.7-4.2.13 and 5.7. The keywords are the controls' starting values.

    Parameters
    ----------
    x : float
        Box centre along the straight path [m] (slider 2.0 to 6.5).
    offset : float
        Box centre to the left of the path [m] (slider -0.6 to 0.6).
    size : float
        Side of the square box [m] (slider 0.1 to 2.0).
    front_window_deg : float
        Half-width of the mode-1 front window [deg] (slider 15 to 90).
    mode2_segment_length : float
        Length of each mode-2 segment [m] (slider 0.25 to 3.0).
    adaptive : bool
        The adaptive L of section 5.7.
    law : {"seed", "textbook"}
        Control law.
    height : str, optional
        CSS minimum height of the figure area; default the first figure's height.
    """
    import matplotlib.pyplot as plt

    from ..plots.replanner import plot_avoidance
    from ..replan_studies import avoid, one_box

    def draw(x, offset, size, front_window_deg, mode2_segment_length, adaptive, law):
        run = avoid([one_box(size, x, offset)], front_window_deg=front_window_deg,
                    mode2_segment_length=mode2_segment_length, adaptive_lookahead=adaptive, law=law)
        fig, ax = plt.subplots(figsize=(7.6, 3.9), layout="constrained")
        plot_avoidance(run, ax=ax)
        modes = " → ".join(e for e in run.events["event"] if e != "sighted")
        print(f"{run.metrics['stop_reason']}: {modes}")

    controls = {
        "x": float_slider(x, 2.0, 6.5, 0.1, "obstacle x [m]", readout_format=".1f"),
        "offset": float_slider(offset, -0.6, 0.6, 0.05, "offset [m]"),
        "size": float_slider(size, 0.1, 2.0, 0.05, "side [m]"),
        "front_window_deg": float_slider(front_window_deg, 15.0, 90.0, 5.0, "window ± [deg]",
                                         readout_format=".0f"),
        "mode2_segment_length": float_slider(mode2_segment_length, 0.25, 3.0, 0.25,
                                             "mode-2 segment [m]"),
        "adaptive": W.Checkbox(value=adaptive, description="adaptive L (5.7)"),
        "law": W.Dropdown(options=["seed", "textbook"], value=law, description="law"),
    }
    return explorer(draw, controls, height=height)
