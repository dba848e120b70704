"""Explorers of the avoidance condition (notebook 03, seed sections 4.2.7-4.2.8).

Each callback is one ppbook compute call plus one plot call; the same functions
(:func:`ppbook.lessons.n03_avoidance_geometry.avoidance_geometry`,
:func:`~ppbook.lessons.n03_avoidance_geometry.simulate_case`, :func:`case_summary`) are called
in plain notebook cells and in pytest.
"""

from __future__ import annotations

import functools

from ._common import dropdown, explorer, float_slider, replotted_view


def geometry_explorer(d=1.3, b=0.5, alpha_deg=45.0, bbox=0.5, *, height=None):
    """Figure 4.6 live: d [m], b [m], the window half-width alpha [deg] and the bounding box [m]
    -> e = d·tan(alpha) − b against the box, and ppbook's mode-1 opening and waypoint.

    Parameters
    ----------
    d, b : float
        Initial detection distance and edge distance [m].
    alpha_deg : float
        Initial window half-width [deg].
    bbox : float
        Initial bounding box [m].
    height : str, optional
        CSS minimum height of the figure area; default the first figure's height.
    """
    from ..lessons.n03_avoidance_geometry import avoidance_geometry

    from ..plots.avoidance import GEOMETRY_FIGSIZE

    show = replotted_view(lambda ax, g: g.plot(ax), figsize=GEOMETRY_FIGSIZE)

    def draw(d, b, alpha_deg, bbox):
        g = avoidance_geometry(d, b, alpha_deg, bbox)
        print(f"e = {g.e:.3f} m, bounding box {g.bbox:.2f} m, "
              f"d_min = {g.min_detect_distance:.3f} m, "
              f"largest b at this d {g.max_edge_distance:.3f} m; ppbook's window condition "
              f"{'holds' if g.window_feasible else 'fails'}")
        return show(g)

    controls = {
        "d": float_slider(d, 0.3, 3.0, 0.05, "d [m]"),
        "b": float_slider(b, 0.0, 1.5, 0.05, "b [m]"),
        "alpha_deg": float_slider(alpha_deg, 10.0, 80.0, 1.0, "α [deg]", readout_format=".0f"),
        "bbox": float_slider(bbox, 0.1, 1.0, 0.05, "bounding box [m]"),
    }
    return explorer(draw, controls, height=height)


def case_summary(run, b, d, alpha_deg=45.0) -> str:
    """One line about a simulated case: outcome, stop reason, e [m], both predictions, clearance.

    Parameters
    ----------
    run : Run
        :func:`~ppbook.lessons.n03_avoidance_geometry.simulate_case`.
    b, d : float
        The case's edge distance and detection distance [m].
    alpha_deg : float
        Its front-window half-width [deg].
    """
    import math

    from ..lessons.n03_avoidance_geometry import BOUNDING_BOX, margin, outcome, window_condition

    alpha = math.radians(alpha_deg)
    e = float(margin(d, b, alpha))
    m = run.metrics
    return (f"{outcome(run)} ({m['stop_reason']}); e = {e:.3f} m: the seed predicts "
            f"{'avoided' if e > BOUNDING_BOX else 'not avoided'}, the window condition "
            f"{'avoided' if window_condition(d, b, alpha) else 'not avoided'}; closest approach "
            f"{m['min_clearance']:.3f} m (robot centre), largest deviation "
            f"{m['max_deviation_original']:.2f} m")


def case_explorer(b=0.5, d=1.3, offset=0.0, alpha_deg=45.0, variant="seed", *, height=None):
    """One case simulated: a cube reaching b [m] across the path (centred ``offset`` [m] to the
    left), detection distance d [m], window half-width alpha [deg], the replanner's rules
    -> the avoidance (figure 4.12) and its outcome. Each setting is simulated once and drawn on
    one kept axes (:func:`ppbook.widgets._common.replotted_view`).

    Parameters
    ----------
    b, d, offset : float
        Initial values [m] (:func:`~ppbook.lessons.n03_avoidance_geometry.simulate_case`).
    alpha_deg : float
        Initial front-window half-width [deg].
    variant : {"seed", "ppbook"}
        Initial replanner rules.
    height : str, optional
        CSS minimum height of the figure area; default the first figure's height.
    """
    from ..lessons.n03_avoidance_geometry import VARIANTS, outcome, simulate_case
    from ..plots.avoidance import FIGSIZE, plot_case

    simulated = functools.lru_cache(maxsize=64)(simulate_case)   # each setting simulated once

    def plot(ax, b, d, offset, alpha_deg, variant):
        run = simulated(b, d, offset=offset, alpha_deg=alpha_deg, variant=variant)
        plot_case(run, ax, title=f"b = {b:.2f} m, d = {d:.2f} m, α = {alpha_deg:.0f}°, rules "
                                 f"'{variant}': {outcome(run)}")
        print(case_summary(run, b, d, alpha_deg))

    show = replotted_view(plot, figsize=FIGSIZE, layout="constrained")

    def draw(b, d, offset, alpha_deg, variant):
        return show(b, d, offset, alpha_deg, variant)

    controls = {
        "b": float_slider(b, 0.05, 1.4, 0.05, "b [m]"),
        "d": float_slider(d, 0.4, 2.5, 0.05, "d [m]"),
        "offset": float_slider(offset, -0.5, 0.5, 0.05, "offset [m]"),
        "alpha_deg": float_slider(alpha_deg, 15.0, 180.0, 5.0, "α [deg]", readout_format=".0f"),
        "variant": dropdown(VARIANTS, variant, "replanner rules"),
    }
    return explorer(draw, controls, height=height)


__all__ = ["case_explorer", "case_summary", "geometry_explorer"]
