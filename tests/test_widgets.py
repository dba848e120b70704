"""The explorer frame every widget uses: figures rendered to PNG, errors surfaced, not swallowed."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

import ppbook as pp
from ppbook.widgets import explorer, float_slider


def _draw(a):
    _, ax = plt.subplots()
    ax.plot([0, a])


def test_each_value_change_redraws_a_new_png_and_closes_the_figure():
    box = explorer(_draw, {"a": float_slider(1.0, 0.0, 2.0, 0.1, "a")})
    first = bytes(box.figures.children[0].value)
    assert first.startswith(b"\x89PNG")
    box.controls["a"].value = 1.5
    assert bytes(box.figures.children[0].value) != first
    assert not plt.get_fignums()


def test_a_failing_first_draw_fails_the_cell():
    def broken(a):
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        explorer(broken, {"a": float_slider(1.0, 0.0, 2.0, 0.1, "a")})


def test_a_failing_redraw_is_recorded_and_raised_on_request():
    calls = []

    def sometimes(a):
        calls.append(a)
        if a > 1.2:
            raise ValueError("too large")
        _draw(a)

    box = explorer(sometimes, {"a": float_slider(1.0, 0.0, 2.0, 0.1, "a")})
    with pytest.raises(ValueError):
        box.controls["a"].value = 1.5
    assert isinstance(box.last_error, ValueError)
    with pytest.raises(ValueError, match="too large"):
        box.refresh(raise_errors=True)


def test_law_explorer_with_a_map_redraws_on_every_control():
    from ppbook.widgets.control import law_explorer

    path = np.column_stack([np.linspace(0, 2, 81), np.zeros(81)])
    gridmap = pp.GridMap(np.zeros((20, 60), np.int8), 0.05, (-0.5, -0.5, 0.0))
    box = law_explorer(path, gridmap=gridmap, lookahead=0.3)
    assert box.last_error is None and box.figures.children
    box.controls["law"].value = "textbook"
    assert box.last_error is None
    run = pp.simulate(path, lookahead=0.3, law="textbook", target="seed")
    assert run.metrics["reached_goal"]


def _all_explorers():
    """Every explorer of the workbook, built on small inputs."""
    from ppbook import lessons
    from ppbook.widgets import control, interpolation, maps, overview, planning

    gridmap = pp.load_map("default")
    costmap = pp.seed_costmap(gridmap)
    plan = pp.plan(costmap, (0.0, 0.0), (1.0, 3.0))
    small = pp.planning.random_grid((16, 24), 0.2, seed=3, kind="rectangles")
    return {
        "law": control.law_explorer(plan, gridmap=gridmap),
        "lookahead": overview.lookahead_explorer(plan, gridmap),
        "geometry": control.geometry_explorer(),
        "gains": control.gains_explorer(lessons.L_PATH_WAYPOINTS),
        "costmap": maps.costmap_explorer(gridmap),
        "planner": planning.planner_explorer(costmap, (0.0, 0.0), (1.0, 3.0)),
        "trace": planning.trace_explorer(small, (0, 0), (24, 16)),
        "triple": interpolation.triple_explorer(),
        "density": interpolation.density_explorer(plan.waypoints),
    }


@pytest.fixture(scope="module")
def all_explorers():
    """The explorers of :func:`_all_explorers`, built once for the tests that only read them."""
    return _all_explorers()


def test_every_slider_has_a_unit_and_a_default_inside_its_range_and_room_to_move(all_explorers):
    from ppbook.widgets import _common

    for name, box in all_explorers.items():
        assert box.last_error is None, name
        for key, w in box.controls.items():
            if not hasattr(w, "step"):
                continue  # a dropdown
            assert w.description.endswith("]") and "[" in w.description, (name, w.description)
            assert w.min < w.value < w.max, (name, key, w.min, w.value, w.max)
            assert not w.continuous_update, (name, key)
            assert w.style.description_width == _common.DESCRIPTION_WIDTH, (name, key)


def test_explorer_figures_are_shown_at_their_own_pixel_size_and_fit_the_window(all_explorers):
    from PIL import Image
    import io

    from ppbook.widgets import _common

    for name, box in all_explorers.items():
        for image in box.figures.children:
            png = Image.open(io.BytesIO(bytes(image.value)))
            width, height = (int(image.layout.width[:-2]), int(image.layout.height[:-2]))
            assert png.size == (width * _common.PIXEL_RATIO, height * _common.PIXEL_RATIO), name
            assert width <= _common.MAX_WIDTH and height <= _common.MAX_HEIGHT, (name, width, height)
        assert box.figures.layout.min_height == f"{max(int(i.layout.height[:-2]) for i in box.figures.children)}px"


def test_a_redraw_reuses_the_first_layout_and_never_shrinks_the_area():
    from ppbook.widgets.maps import costmap_explorer

    box = costmap_explorer(pp.load_map("default"))
    height = box.figures.layout.min_height
    box.controls["inflation_radius"].value = 1.0
    assert box.last_error is None and box.figures.layout.min_height == height
    assert bytes(box.figures.children[0].value).startswith(b"\x89PNG")


def test_printed_text_is_shown_under_the_figure():
    def chatty(a):
        _draw(a)
        print(f"a = {a:.1f} <m>")

    box = explorer(chatty, {"a": float_slider(1.0, 0.0, 2.0, 0.1, "a [m]")})
    text = box.children[2]
    assert "a = 1.0 &lt;m&gt;" in text.value
    box.controls["a"].value = 1.5
    assert "a = 1.5" in text.value


def _pixels(png):
    import io

    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


@pytest.mark.parametrize("which", ["planner", "costmap"])
def test_a_kept_figure_moved_shows_what_a_new_explorer_shows(which):
    """The costmap and planner explorers update one kept figure and redraw only what moves
    (blitting); the picture after a move equals the first picture of an explorer built there."""
    from ppbook.widgets import maps, planning

    gridmap = pp.load_map("default")
    if which == "planner":
        costmap = pp.seed_costmap(gridmap)
        build = lambda **kw: planning.planner_explorer(costmap, (0.0, 0.0), (1.0, 3.0), **kw)
        key, value = "cost_weight", 4.0
    else:
        build, key, value = (lambda **kw: maps.costmap_explorer(gridmap, **kw)), "inflation_radius", 1.5
    box = build()
    first = bytes(box.figures.children[0].value)
    box.controls[key].value = value
    moved = _pixels(bytes(box.figures.children[0].value))
    fresh = _pixels(bytes(build(**{key: value}).figures.children[0].value))
    assert moved.shape == fresh.shape
    assert np.mean(np.any(moved != fresh, axis=-1)) < 1e-3      # a few antialiased edge pixels
    assert bytes(box.figures.children[0].value) != first
    assert not plt.get_fignums()                                 # kept figures live outside pyplot


def _updates():
    """name -> (plot(fig, x), update(fig, x), first x, second x): a figure drawn for one value
    and updated to another, against the same figure drawn for the other afresh."""
    from ppbook import lessons
    from ppbook.lessons import n00_overview, n07_pp_vs_pid
    from ppbook.plots import analysis, tracking

    gridmap = pp.load_map("default")
    plan = pp.plan(pp.seed_costmap(gridmap), (0.0, 0.0), (1.0, 3.0))
    on_map = [pp.simulate(plan, gridmap=gridmap, lookahead=L) for L in (0.2, 0.6)]
    plain = [pp.simulate(lessons.l_path(), lookahead=L, law="textbook") for L in (0.15, 0.6)]
    two = lambda fig: fig.subplots(1, 2, gridspec_kw={"width_ratios": (1.0, 1.3)})
    views = [n00_overview.lookahead_view(plan, gridmap, L) for L in (0.5, 0.2, 0.9)]
    comparisons = [n07_pp_vs_pid.compare_controllers(lessons.L_PATH_WAYPOINTS, kp=kp)
                   for kp in (3.0, 1.0)]
    run_error = (lambda fig, run: analysis.plot_run_error(run, two(fig), title=f"{run.metrics['rms_cross_track']}"),
                 lambda fig, run: analysis.update_run_error(fig.axes, run, title=f"{run.metrics['rms_cross_track']}"))
    view = (lambda fig, v: tracking.plot_lookahead_view(v, tracking.lookahead_view_axes(v, fig)),
            lambda fig, v: tracking.update_lookahead_view(fig.axes, v))
    return {
        "run error on a map": (*run_error, *on_map),
        "run error without a map": (*run_error, *plain),
        "lookahead view": (*view, views[0], views[2]),
        "lookahead view at the reference L": (*view, views[0], views[1]),
        "controller errors": (lambda fig, c: c.plot_errors(two(fig)),
                              lambda fig, c: analysis.update_controller_errors(fig.axes, c),
                              *comparisons),
    }


@pytest.mark.parametrize("which", ["run error on a map", "run error without a map", "lookahead view",
                                   "lookahead view at the reference L", "controller errors"])
def test_a_figure_updated_in_place_draws_what_it_draws_afresh(which):
    """The update functions the explorers' kept figures use: a figure drawn for one value and
    updated to another renders as the same figure drawn for the other (same axes positions,
    as an explorer's redraw keeps its first layout)."""
    from matplotlib.figure import Figure

    from ppbook.widgets._common import figure_png

    plot, update, a, b = _updates()[which]
    kept, fresh = Figure(figsize=(9.6, 4.2)), Figure(figsize=(9.6, 4.2))
    plot(kept, a)
    first = figure_png(kept)[0]
    update(kept, b)
    plot(fresh, b)
    moved, drawn = _pixels(figure_png(kept)[0]), _pixels(figure_png(fresh)[0])
    assert moved.shape == drawn.shape and not np.any(moved != drawn)
    assert not np.array_equal(_pixels(first), moved)


def test_a_replotted_axes_draws_what_a_new_axes_draws():
    """Explorers whose plots vary in structure (figure 4.12) draw again on one kept axes: after
    another run, the picture is the one a new figure of that run shows."""
    from ppbook.lessons import n04_replanner_modes as n04
    from ppbook.plots.replanner import plot_avoidance
    from ppbook.widgets._common import figure_png, replotted_view

    runs = [n04.avoid([n04.one_box(size, x, 0.0)], rules="ppbook") for size, x in ((0.6, 4.0), (1.2, 3.0))]
    assert len(runs[0].events) != len(runs[1].events)            # a different set of artists
    def draw(ax, run):
        plot_avoidance(run, ax=ax)
        ax.figure.set_layout_engine("none")        # the explorer's redraws keep the first layout

    kept = replotted_view(draw, figsize=(9.0, 3.9))
    first = figure_png(kept(runs[0]))[0]
    moved = _pixels(figure_png(kept(runs[1]))[0])
    fresh = _pixels(figure_png(replotted_view(draw, figsize=(9.0, 3.9))(runs[1]))[0])
    assert moved.shape == fresh.shape and not np.any(moved != fresh)
    assert not np.array_equal(_pixels(first), moved)


def test_every_kept_explorer_blits_what_a_full_render_draws(monkeypatch):
    """After a move, the background kept from an earlier render plus the artists that moved
    (blitting) is the picture a full render of the figure draws."""
    import pandas as pd

    from ppbook import lessons
    from ppbook.widgets import _common, control, maps, overview, planning, studies

    gridmap = pp.load_map("default")
    costmap = pp.seed_costmap(gridmap)
    plan = pp.plan(costmap, (0.0, 0.0), (1.0, 3.0))
    cells = pd.DataFrame([dict(scenario="l_path", law="seed", target="seed", lookahead=L,
                               waypoint_tolerance=0.05) for L in (0.2, 0.3, 0.4)])
    rendered = []
    real = _common.figure_png
    monkeypatch.setattr(_common, "figure_png", lambda fig, **kw: rendered.append(fig) or real(fig, **kw))
    cases = [(lambda: planning.planner_explorer(costmap, (0.0, 0.0), (1.0, 3.0)), "cost_weight", 4.0),
             (lambda: maps.costmap_explorer(gridmap), "inflation_radius", 1.5),
             (lambda: overview.lookahead_explorer(plan, gridmap), "lookahead", 0.8),
             (lambda: control.law_explorer(plan, gridmap=gridmap), "lookahead", 0.45),
             (lambda: control.law_explorer(lessons.l_path()), "lookahead", 0.45),
             (lambda: control.gains_explorer(lessons.L_PATH_WAYPOINTS), "kp", 1.2),
             (lambda: studies.cell_explorer(cells), "lookahead", 0.4)]
    for build, key, value in cases:
        box = build()
        box.controls[key].value = value
        fig = rendered[-1]
        assert box.last_error is None and fig.moving, key
        blitted = _pixels(bytes(box.figures.children[0].value))
        for artist in fig.moving:
            artist.set_animated(False)
        fig.moving = []
        full = _pixels(real(fig)[0])
        assert blitted.shape == full.shape
        assert np.mean(np.any(blitted != full, axis=-1)) < 2e-3, (key, build)


def test_the_trace_explorer_s_kept_figure_shows_what_a_new_figure_shows():
    from ppbook.plots.paths import plot_expansion_trace
    from ppbook.widgets import planning
    from ppbook.widgets._common import figure_png

    small = pp.planning.random_grid((16, 24), 0.2, seed=3, kind="rectangles")
    box = planning.trace_explorer(small, (0, 0), (24, 16))
    step = box.controls["step"]
    upto = step.value + 7
    step.value = upto
    moved = _pixels(bytes(box.figures.children[0].value))
    plot_expansion_trace(pp.plan_grid(small, (0, 0), (24, 16), "lazy_theta_star", trace=True),
                         small, upto=upto)
    fresh = _pixels(figure_png(plt.gcf())[0])
    plt.close("all")
    assert moved.shape == fresh.shape and np.mean(np.any(moved != fresh, axis=-1)) < 1e-3
    step.value = step.max                        # the search's end: the path on a new figure
    assert box.last_error is None and not plt.get_fignums()


def test_the_text_caching_canvas_draws_what_agg_draws():
    """Explorers render on a canvas that keeps text layouts and glyph bitmaps: every pixel is
    Agg's, for text at whole and fractional pixel positions, rotated, not antialiased, in
    mathtext, drawn again after the glyphs were cached at other positions and dpi."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ppbook.widgets._agg import TextCachingCanvas

    def figure(shift, dpi):
        fig = Figure(figsize=(4.0, 3.0), dpi=dpi)
        ax = fig.add_subplot()
        ax.plot([0, 1], [0, 1], label="a line, 0.25 m/s")
        ax.set(xlim=(shift, 1 + shift), xlabel="x [m]", ylabel="y [m]", title=f"shift {shift:.3f}")
        ax.text(0.1 + shift, 0.5, "Text at 1/7 px steps: ÄÖ ω κ", fontsize=9 + shift)
        ax.text(0.3, 0.2 + shift, "rotated 30°", rotation=30)
        ax.text(0.5, 0.8, "not antialiased", antialiased=False)
        ax.text(0.2, 0.3, r"$\kappa = 2y/L^2$")
        ax.legend()
        return fig

    cached_once = TextCachingCanvas(figure(0.0, 100))
    cached_once.draw()                                   # the caches filled at other positions
    for shift in (0.0, 1 / 7, 0.31):
        for dpi in (100, 137):
            agg = FigureCanvasAgg(figure(shift, dpi))
            ours = TextCachingCanvas(figure(shift, dpi))
            agg.draw()
            ours.draw()
            ours.draw()                                  # and drawn from the caches
            assert np.array_equal(np.asarray(agg.buffer_rgba()), np.asarray(ours.buffer_rgba()))
    import matplotlib

    from ppbook.widgets import _agg

    if matplotlib.__version__.startswith("3.11."):   # the internals the cache was written for
        assert _agg.GLYPH_BY_GLYPH and _agg._glyphs and _agg._layouts, \
            "the text cache fell back to plain Agg or was never used"


def test_figure_png_holds_exactly_the_pixels_rendered():
    """The explorers' own PNG writer (rows unfiltered): decoded by Pillow, it is the rendered
    figure's pixels, cropped to the ink plus the margin."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ppbook.widgets._common import figure_png

    fig = Figure(figsize=(3.0, 2.0), dpi=100)
    ax = fig.add_subplot()
    ax.imshow(np.random.default_rng(0).integers(0, 255, (20, 30, 3), dtype=np.uint8))
    ax.set_title("noise")
    png, width, height = figure_png(fig, margin=0)
    rendered = FigureCanvasAgg(fig)
    rendered.draw()
    rgb = np.asarray(rendered.buffer_rgba())[..., :3]
    ink = np.argwhere(np.any(rgb != 255, axis=-1))
    (top, left), (bottom, right) = ink.min(axis=0), ink.max(axis=0) + 1
    assert (width, height) == (right - left, bottom - top)
    assert np.array_equal(_pixels(png), rgb[top:bottom, left:right])
