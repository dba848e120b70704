"""Explorer of notebook 06: pick a cell of a sweep and see its run (seed section 5.10).

The callback is one compute call
(:func:`ppbook.lessons.n06_lookahead_and_tolerance_studies.cell_run`, also called in a plain
notebook cell and in pytest) plus one plot call (``Run.plot``). The controls are laid out like
every ppbook explorer (:mod:`ppbook.widgets._common`: one label width, one control width).
"""

from __future__ import annotations

import functools

import ipywidgets as W

from ._common import _style, dropdown, explorer


def _steps(options, value, description):
    """A SelectionSlider over a sweep's values (fires on release, as every ppbook slider)."""
    return W.SelectionSlider(options=list(options), value=value, description=description,
                             continuous_update=False, **_style({}))


def _prefer(options, value):
    return value if value in options else options[0]


_LABELS = {"waypoint_tolerance": "waypoint tolerance [m]", "points_per_m": "points per metre [1/m]"}


def cell_explorer(df, *, kind_parameter="waypoint_tolerance", height=None):
    """Dropdowns over a sweep table's path, law and robot (actuator lag), sliders over its L and
    ``kind_parameter``; each choice simulates that cell (once: a cell seen before is only
    re-drawn) and draws its run on the path beside its cross-track error along the run
    (:func:`ppbook.plots.analysis.plot_run_error` on a kept figure,
    :func:`ppbook.widgets.control.run_error_view`, so a change too small to see on the map
    shows), with the cell's metrics printed below.

    Parameters
    ----------
    df : pandas.DataFrame
        A sweep table of :func:`ppbook.lessons.n06_lookahead_and_tolerance_studies.run_studies`
        (``lt``): columns ``scenario``, ``law``, ``target``, ``lookahead`` [m] and
        ``kind_parameter`` (``actuator_tau`` [s] when present).
    kind_parameter : str
        The second swept parameter: ``"waypoint_tolerance"`` [m] or ``"points_per_m"`` [1/m].
    height : str, optional
        CSS minimum height of the figure area (e.g. ``"520px"``); default the first figure's.

    Returns
    -------
    ipywidgets.VBox
        The controls above the figure of the chosen cell (``.refresh()`` redraws).
    """
    from ..lessons.n06_lookahead_and_tolerance_studies import cell_run
    from .control import run_error_view

    def values(name):
        return sorted(df[name].unique().tolist()) if name in df.columns else [0.0]

    @functools.lru_cache(maxsize=64)
    def simulated(scenario, law, target, actuator_tau, lookahead, second):
        """The run of one cell, simulated once (a control moved back only re-draws)."""
        return cell_run(scenario, law=law, target=target, actuator_tau=actuator_tau,
                        lookahead=lookahead, **{kind_parameter: second})

    show = run_error_view(figsize=(9.4, 3.4), width_ratios=(1.2, 1.0))

    def draw(scenario, law, target, actuator_tau, lookahead, second):
        run = simulated(scenario, law, target, actuator_tau, lookahead, second)
        m = run.metrics
        print(f"{m['stop_reason']}: RMS {1e3 * m['rms_cross_track']:.1f} mm, loops {m['loops']}, "
              f"time to goal {m['time_to_goal']:.2f} s, max error {1e3 * m['max_cross_track']:.1f}"
              f" mm, w reversals {m['w_reversals_per_m']:.2f} /m, saturated "
              f"{100 * m['saturated_fraction']:.1f} %, longest stall {m['stagnation_time']:.1f} s")
        # the error beside the map: small changes show there
        return show(run, None, f"{scenario}: {law} law, lag {actuator_tau:g} s, L = {lookahead:g} m, "
                               f"{_LABELS.get(kind_parameter, kind_parameter)} = {second:g}")

    Ls, seconds, taus = values("lookahead"), values(kind_parameter), values("actuator_tau")
    controls = {
        "scenario": dropdown(values("scenario"), values("scenario")[0], "path"),
        "law": dropdown(values("law"), _prefer(values("law"), "seed"), "law"),
        "target": dropdown(values("target"), _prefer(values("target"), "seed"), "supply"),
        "actuator_tau": dropdown(taus, taus[0], "actuator lag [s]"),
        "lookahead": _steps(Ls, _prefer(Ls, 0.2), "L [m]"),
        "second": _steps(seconds, _prefer(seconds, 0.05) if kind_parameter == "waypoint_tolerance"
                         else seconds[len(seconds) // 2],
                         _LABELS.get(kind_parameter, kind_parameter)),
    }
    return explorer(draw, controls, height=height)


__all__ = ["cell_explorer"]
