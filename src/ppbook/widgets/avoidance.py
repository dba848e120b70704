"""Explorers of the avoidance condition (notebook 03, seed section 4.2.8).

Each callback is one ppbook compute call plus one plot call; the same functions
(:func:`ppbook.avoidance.avoidance_geometry`, :func:`ppbook.avoidance.simulate_case`) are called
in plain notebook cells and in pytest.
"""

from __future__ import annotations

from ._common import explorer, float_slider


def geometry_explorer(d=1.3, b=0.5, alpha_deg=45.0, bbox=0.5, *, height="470px"):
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
    height : str
        CSS minimum height of the figure area.
    """
    from ..avoidance import avoidance_geometry

    def draw(d, b, alpha_deg, bbox):
        g = avoidance_geometry(d, b, alpha_deg, bbox)
        g.plot()
        print(f"e = {g.e:.3f} m, bounding box {g.bbox:.2f} m, d_min = {g.min_detect_distance:.3f} m; "
              f"ppbook's window condition {'holds' if g.window_feasible else 'fails'}")

    controls = {
        "d": float_slider(d, 0.3, 3.0, 0.05, "d [m]"),
        "b": float_slider(b, 0.0, 1.5, 0.05, "b [m]"),
        "alpha_deg": float_slider(alpha_deg, 10.0, 80.0, 1.0, "α [deg]", readout_format=".0f"),
        "bbox": float_slider(bbox, 0.1, 1.0, 0.05, "bounding box [m]"),
    }
    return explorer(draw, controls, height=height)


def case_explorer(b=0.5, d=1.3, offset=0.0, *, height="520px"):
    """One case of the study simulated: a cube reaching b [m] across the path (centred ``offset``
    [m] to the left), detection distance d [m] -> the avoidance (figure 4.12) and its outcome.

    Parameters
    ----------
    b, d, offset : float
        Initial values [m] (:func:`ppbook.avoidance.simulate_case`).
    height : str
        CSS minimum height of the figure area.
    """
    from ..avoidance import outcome, simulate_case
    from ..plots.replanner import plot_avoidance

    def draw(b, d, offset):
        run = simulate_case(b, d, offset=offset)
        plot_avoidance(run, title=f"b = {b:.2f} m, d = {d:.2f} m: {outcome(run)} "
                                  f"({run.metrics['stop_reason']})")

    controls = {
        "b": float_slider(b, 0.05, 1.4, 0.05, "b [m]"),
        "d": float_slider(d, 0.4, 2.5, 0.05, "d [m]"),
        "offset": float_slider(offset, -0.5, 0.5, 0.05, "offset [m]"),
    }
    return explorer(draw, controls, height=height)


__all__ = ["case_explorer", "geometry_explorer"]
