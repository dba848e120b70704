"""Figures with a legend beside an equal-aspect axes (figure 4.12: notebooks 03, 04, 08) and
notebook 08's panels keep every axis label, tick label, title and legend inside the figure, in
plain cells and in explorers."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pytest


def _outside(fig):
    """What of ``fig`` lies outside its bounding box after a draw: (what, its extent)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    inside = fig.bbox.padded(0.5)
    out = []
    for ax in fig.axes:
        parts = {"y label": ax.yaxis.label.get_window_extent(renderer),
                 "x label": ax.xaxis.label.get_window_extent(renderer),
                 "axes with ticks and legend": ax.get_tightbbox(renderer)}
        out += [(name, box) for name, box in parts.items()
                if not (inside.x0 <= box.x0 and box.x1 <= inside.x1
                        and inside.y0 <= box.y0 and box.y1 <= inside.y1)]
    return out


def _plain_figures():
    from ppbook.lessons import n03_avoidance_geometry as n03
    from ppbook.plots.avoidance import plot_case
    from ppbook.widgets.experiments import explore_experiment
    from ppbook.widgets.replanner import draw_replanner

    yield "draw_replanner (notebook 04's default)", lambda: draw_replanner()
    yield "draw_replanner, a 1.2 m box", lambda: draw_replanner(x=3.0, size=1.2)
    yield "plot_case (notebook 03)", lambda: plot_case(n03.simulate_case(0.5, 1.3))
    yield "explore_experiment (notebook 08)", lambda: explore_experiment()
    yield "plot_runs (notebook 08's panels)", _two_strategies
    yield "Run.plot, a title wider than the axes (notebook 06)", _long_title


def _long_title():
    from ppbook.lessons import n06_lookahead_and_tolerance_studies as n06

    n06.cell_run("curvy", law="textbook", target="seed", lookahead=0.5, waypoint_tolerance=0.05
                 ).plot(legend="outside", title="curvy: textbook law, seed's supply, L = 0.5 m, "
                                                "tolerance 0.05 m")


def _two_strategies():
    from ppbook.lessons import n08_map_experiments as n08
    from ppbook.plots.experiments import plot_runs

    scenario = n08.moved("default_obstacle", s=7.0, size=0.5)
    plot_runs([n08.run(scenario, "modes"), n08.run(scenario, "costmap")], ["modes", "costmap"])


@pytest.mark.parametrize("name", [name for name, _ in _plain_figures()])
def test_a_plain_figure_4_12_keeps_its_labels_inside(name):
    draw = dict(_plain_figures())[name]
    plt.close("all")
    draw()
    fig = plt.gcf()
    try:
        assert not _outside(fig), _outside(fig)
    finally:
        plt.close(fig)


def _explorers():
    from ppbook.widgets import avoidance, experiments, replanner

    return {"04 replanner_explorer": (replanner.replanner_explorer, {"size": 2.0, "offset": 0.6}),
            "03 case_explorer": (avoidance.case_explorer, {"b": 1.4, "alpha_deg": 180.0}),
            "08 experiment_explorer": (experiments.experiment_explorer, {"size": 1.2})}


@pytest.mark.parametrize("name", list(_explorers()))
def test_an_explorer_s_figure_4_12_keeps_its_labels_inside_after_moves(name, monkeypatch):
    """The explorer lays its figure out once; after moves its labels are still inside."""
    from ppbook.widgets import _common

    build, moves = _explorers()[name]
    rendered = []
    real = _common.figure_png
    monkeypatch.setattr(_common, "figure_png",
                        lambda fig, **kw: rendered.append(fig) or real(fig, **kw))
    box = build()
    assert not _outside(rendered[-1]), _outside(rendered[-1])
    for key, value in moves.items():
        box.controls[key].value = value
        assert box.last_error is None
        assert not _outside(rendered[-1]), (key, _outside(rendered[-1]))


def test_the_settled_layout_moves_a_clipped_label_in_and_leaves_others_alone():
    """The fix itself: on a figure whose labels fit, the settled layout puts the axes where
    constrained layout puts them; on one whose y label constrained layout clips, it is inside."""
    from matplotlib.figure import Figure

    from ppbook.plots._common import SettledConstrainedLayout
    from ppbook.plots.replanner import plot_avoidance
    from ppbook.widgets.replanner import FIGSIZE, _avoided

    run = _avoided(4.0, 0.0, 0.6, 45.0, 1.0, True, "seed", "ppbook")
    positions = {}
    for name in ("constrained", "settled"):
        for legend in (False, True):
            fig = Figure(figsize=FIGSIZE)
            plot_avoidance(run, ax=fig.add_subplot(), legend=legend)
            # (legend_outside gives a figure the settled layout: set the one under test)
            fig.set_layout_engine("constrained" if name == "constrained" else SettledConstrainedLayout())
            outside = _outside(fig)
            positions[name, legend] = (fig.axes[0].get_position().bounds, outside)
    assert positions["constrained", True][1], "constrained layout clips no label here any more"
    assert not positions["settled", True][1]
    assert positions["settled", False] == positions["constrained", False]
