"""Explorer of notebook 06: pick a cell of a sweep and see its run (seed section 5.10).

The callback is one compute call (:func:`ppbook.lookahead_studies.cell_run`, also called in a
plain notebook cell and in pytest) plus one plot call (``Run.plot``).
"""

from __future__ import annotations

import ipywidgets as W

from ._common import explorer


def _dropdown(options, value, description):
    return W.Dropdown(options=list(options), value=value, description=description,
                      style={"description_width": "initial"}, layout=W.Layout(width="210px"))


def _steps(options, value, description):
    """A SelectionSlider over a sweep's values (fires on release, as every ppbook slider)."""
    return W.SelectionSlider(options=list(options), value=value, description=description,
                             continuous_update=False, style={"description_width": "initial"})


def _prefer(options, value):
    return value if value in options else options[0]


def cell_explorer(df, *, kind_parameter="waypoint_tolerance", height=None):
    """Dropdowns over a sweep table's scenario, law and supply, sliders over its L and ``kind_parameter``
    (waypoint tolerance [m] or points per metre [1/m]); each choice re-simulates that cell and
    draws the seed's figure, titled with the cell's metrics.

    Parameters
    ----------
    df : pandas.DataFrame
        A sweep table of :func:`ppbook.lookahead_studies.run_studies` (``lt`` or ``lp``): columns
        ``scenario``, ``law``, ``target``, ``lookahead`` [m] and ``kind_parameter``.
    kind_parameter : str
        The second swept parameter: ``"waypoint_tolerance"`` [m] or ``"points_per_m"`` [1/m].
    height : str, optional
        CSS minimum height of the figure area (e.g. ``"520px"``); default the first figure's.

    Returns
    -------
    ipywidgets.VBox
        The controls above the figure of the chosen cell (``.refresh()`` redraws).
    """
    from ..lookahead_studies import cell_run

    def values(name):
        return sorted(df[name].unique().tolist())

    def draw(scenario, law, target, lookahead, second):
        run = cell_run(scenario, law=law, target=target, lookahead=lookahead,
                       **{kind_parameter: second})
        m = run.metrics
        run.plot(title=f"{scenario}: L = {lookahead:g} m, {kind_parameter} = {second:g}")
        print(f"{m['stop_reason']}: RMS {1e3 * m['rms_cross_track']:.1f} mm, loops {m['loops']}, "
              f"time to goal {m['time_to_goal']:.2f} s, max error {1e3 * m['max_cross_track']:.1f}"
              f" mm, w reversals {m['w_reversals_per_m']:.2f} /m, saturated "
              f"{100 * m['saturated_fraction']:.1f} %, longest stall {m['stagnation_time']:.1f} s")

    ls, seconds = values("lookahead"), values(kind_parameter)
    unit = "[m]" if kind_parameter == "waypoint_tolerance" else "[1/m]"
    controls = {
        "scenario": _dropdown(values("scenario"), values("scenario")[0], "path"),
        "law": _dropdown(values("law"), _prefer(values("law"), "seed"), "law"),
        "target": _dropdown(values("target"), _prefer(values("target"), "seed"), "supply"),
        "lookahead": _steps(ls, ls[len(ls) // 2], "L [m]"),
        "second": _steps(seconds, seconds[len(seconds) // 2],
                         f"{kind_parameter.replace('_', ' ')} {unit}"),
    }
    return explorer(draw, controls, height=height)


__all__ = ["cell_explorer"]
