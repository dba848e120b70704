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
