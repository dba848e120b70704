"""Explorer of the replanner's modes (notebook 04): move and size the obstacle, change the scan
window, the mode-2 segment length, the adaptive L, the law and the replanner's rules (the seed's or
ppbook's), and see the avoidance (figure 4.12).

The callback is :func:`draw_replanner`: one :func:`ppbook.lessons.n04_replanner_modes.avoid`
call (kept per setting) plus one :func:`ppbook.plots.replanner.plot_avoidance` call, on one kept
axes in the explorer (:func:`ppbook.widgets._common.replotted_view`); the notebook calls it in a
plain cell and pytest calls it and :func:`replanner_explorer`'s ``refresh``.
"""

from __future__ import annotations

import functools

import ipywidgets as W

from ._common import explorer, float_slider, replotted_view


def draw_replanner(x=4.0, offset=0.0, size=0.6, front_window_deg=45.0, mode2_segment_length=1.0,
                   adaptive=True, law="seed", rules="ppbook", *, ax=None):
    """One run on the 8 m straight path with one square box, drawn as figure 4.12, and a line
    naming its outcome and modes. Returns the Run (each setting simulated once).

    Parameters
    ----------
    x : float
        Box centre along the path [m].
    offset : float
        Box centre to the left of the path [m].
    size : float
        Side of the square box [m].
    front_window_deg : float
        Half-width of the mode-1 front window [deg].
    mode2_segment_length : float
        Length of each mode-2 segment [m].
    adaptive : bool
        The adaptive L of section 5.7.
    law : {"seed", "textbook"}
        Control law.
    rules : {"ppbook", "seed"}
        The replanner's rules (:data:`ppbook.lessons.n04_replanner_modes.RULES`).
    ax : matplotlib Axes, optional
        Where to draw; default a new 9.0 x 3.9 in figure.
    """
    import matplotlib.pyplot as plt

    from ..plots.replanner import plot_avoidance

    run = _avoided(float(x), float(offset), float(size), float(front_window_deg),
                   float(mode2_segment_length), bool(adaptive), law, rules)
    if ax is None:
        _, ax = plt.subplots(figsize=FIGSIZE, layout="constrained")
    plot_avoidance(run, ax=ax)
    m = run.metrics
    modes = " → ".join(e for e in run.events["event"] if e != "sighted") or "no replanning"
    time = f"{m['time_to_goal']:.1f} s" if m["reached_goal"] else "not reached"
    print(f"{m['stop_reason']} ({time}); {modes}; min clearance {m['min_clearance']:.2f} m")
    return run


#: size of :func:`draw_replanner`'s figure [in]
FIGSIZE = (9.0, 3.9)


@functools.lru_cache(maxsize=64)
def _avoided(x, offset, size, front_window_deg, mode2_segment_length, adaptive, law, rules):
    """The run of one setting of :func:`draw_replanner`, simulated once."""
    from ..lessons.n04_replanner_modes import avoid, one_box

    return avoid([one_box(size, x, offset)], rules=rules, front_window_deg=front_window_deg,
                 mode2_segment_length=mode2_segment_length, adaptive_lookahead=adaptive, law=law)


def replanner_explorer(*, x=4.0, offset=0.0, size=0.6, front_window_deg=45.0,
                       mode2_segment_length=1.0, adaptive=True, law="seed", rules="ppbook",
                       height=None):
    """Sliders for the obstacle (x [m], lateral offset [m], side [m]), the front window
    (± [deg]), the mode-2 segment length [m], the adaptive L of 5.7, the law and the rules.

    Seed sections 4.2.7-4.2.13 and 5.7. The keywords are the controls' starting values.

    Parameters
    ----------
    x : float
        Box centre along the straight path [m] (slider 2.0 to 5.5).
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
    rules : {"ppbook", "seed"}
        The replanner's rules.
    height : str, optional
        CSS minimum height of the figure area; default the first figure's height.
    """
    controls = {
        "x": float_slider(x, 2.0, 5.5, 0.1, "obstacle x [m]", readout_format=".1f"),
        "offset": float_slider(offset, -0.6, 0.6, 0.05, "offset [m]"),
        "size": float_slider(size, 0.1, 2.0, 0.05, "side [m]"),
        "front_window_deg": float_slider(front_window_deg, 15.0, 90.0, 5.0, "window ± [deg]",
                                         readout_format=".0f"),
        "mode2_segment_length": float_slider(mode2_segment_length, 0.25, 3.0, 0.25,
                                             "mode-2 segment [m]"),
        "adaptive": W.Checkbox(value=adaptive, description="adaptive L (5.7)"),
        "law": W.Dropdown(options=["seed", "textbook"], value=law, description="law"),
        "rules": W.Dropdown(options=["ppbook", "seed"], value=rules, description="rules"),
    }

    show = replotted_view(lambda ax, values: draw_replanner(**values, ax=ax), figsize=FIGSIZE,
                          layout="constrained")

    def draw(**values):
        return show(values)

    return explorer(draw, controls, height=height)
