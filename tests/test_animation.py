"""Animations of a Run: what each frame draws, the frame budget, the HTML player and the GIF."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest
from PIL import Image

import ppbook as pp
from ppbook.plots import runs


@pytest.fixture(scope="module")
def run():
    return pp.simulate([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], target="continuous", lookahead=0.3)


class _WithScans:
    def __init__(self, run, scans):
        for f in dataclasses.fields(run):
            setattr(self, f.name, getattr(run, f.name))
        self.scans = scans


def test_frame_budget_keeps_a_long_mission_small():
    frames = runs.animation_frames(1200, stride=4, max_frames=150)  # 60 s at 20 Hz
    assert len(frames) <= 151 and frames[0] == 0 and frames[-1] == 1199
    assert np.all(np.diff(frames) > 0)
    assert runs.animation_frames(40, stride=4, max_frames=150) == list(range(0, 40, 4)) + [39]
    with pytest.raises(pp.PPBookError, match="stride"):
        runs.animation_frames(10, stride=0)


def test_each_frame_draws_the_trail_so_far_the_robot_the_circle_and_the_mode(run):
    fig, draw, moving = runs._scene(run)
    trail, body, circle, target = moving[:4]
    k = len(run.log) // 2
    draw(k)
    assert trail.get_label().startswith("trail") and len(trail.get_xdata()) == k + 1
    assert np.allclose(body.get_xy()[:4], run.params.robot.footprint(
        tuple(run.log[["x", "y", "yaw"]].iloc[k])))
    assert circle.get_radius() == pytest.approx(run.log["lookahead"].iat[k])
    assert target.get_xdata()[0] == pytest.approx(run.log["target_x"].iat[k])
    assert "mode 0" in moving[-1].get_text() and f"{run.log['t'].iat[k]:5.2f} s" in moving[-1].get_text()
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "odometry" not in labels  # the whole trace would give the ending away
    assert {"robot footprint", "lookahead circle L", "target"} <= set(labels)


def test_lidar_hits_are_drawn_at_their_beam_angles(run):
    scans = np.full((len(run.log), 360), np.inf)
    scans[:, 90] = 0.5  # straight left of the robot, 0.5 m
    fig, draw, moving = runs._scene(_WithScans(run, scans))
    draw(0)
    hits = moving[5]
    x, y, yaw = run.log[["x", "y", "yaw"]].iloc[0]
    assert hits.get_label() == "lidar hits" and len(hits.get_xdata()) == 1
    assert hits.get_xdata()[0] == pytest.approx(x - 0.5 * np.sin(yaw))
    assert hits.get_ydata()[0] == pytest.approx(y + 0.5 * np.cos(yaw))


def test_html_player_shows_its_first_frame_with_a_size_and_needs_no_network(run):
    html = run.to_jshtml(stride=10)
    frames = runs.animation_frames(len(run.log), 10)
    img = re.search(r'<img src="(data:image/png;base64,[^"]+)" width="(\d+)" height="(\d+)"', html)
    assert img and int(img.group(2)) > 0 and int(img.group(3)) > 0
    assert html.count("data:image/png;base64,") == len(frames) + 1  # the img and every frame
    assert "https://" not in html and "http://" not in html
    assert f'max="{len(frames) - 1}"' in html


def test_gif_has_the_budgeted_frames(run, tmp_path):
    out = run.save_gif(tmp_path / "run.gif", stride=1, max_frames=20, fps=5)
    with Image.open(out) as gif:
        assert gif.n_frames == len(runs.animation_frames(len(run.log), 1, 20))
        assert gif.info["duration"] == 200
    assert [p.name for p in tmp_path.iterdir()] == ["run.gif"]


def test_animation_into_a_given_axes_keeps_its_legend_inside(run, tmp_path):
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=(4, 4), dpi=50)
    out = run.save_gif(tmp_path / "small.gif", stride=20, ax=ax)
    with Image.open(out) as gif:
        assert gif.size == (200, 200)


def test_appended_waypoints_appear_when_the_replanner_appends_them():
    from ppbook.plots.runs import _scene

    path = pp.interpolate([[0.0, 0.0], [6.0, 0.0]], 60)
    run = pp.simulate(path, obstacles=[pp.Box((3.0, 0.0), (0.5, 0.5))], replan=True)
    fig, draw, moving = _scene(run)
    grown = next(a for a in moving if a.get_label() == "appended by the replanner")
    first = run.events.loc[run.events.event == "mode1", "t"].iloc[0]
    before = int((run.log["t"] < first).sum()) - 1
    draw(before)
    assert len(grown.get_xdata()) == 0
    draw(len(run.log) - 1)
    assert len(grown.get_xdata()) == sum(len(s) for s in run.appended)
