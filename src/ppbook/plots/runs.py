"""Figures of a simulated run: the seed's grafica.py plot, the controller response, an animation."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._common import axes_for, legend_outside
from ..files import atomic_write
from .maps import plot_gridmap

GLOBAL_COLOR = "red"
LOCAL_COLOR = "tab:blue"
ODOM_COLOR = "gold"


def plot_run(run, ax=None, *, waypoints=None, show_map=True, title=None, odometry=True,
             legend="best", appended=True):
    """The seed's grafica.py figure: global waypoints red, local blue, odometry yellow; with the
    replanner, the obstacles and the appended local waypoints too (the seed's figure 4.15).

    Parameters
    ----------
    run : Run
    ax : matplotlib Axes, optional
    waypoints : (K, 2), optional
        Global waypoints to draw; default ``run.waypoints`` (the Plan's), if any.
    show_map : bool
        Draw ``run.gridmap`` underneath when the run has one.
    title : str, optional
        Default: controller, stop reason and RMS error.
    odometry : bool
        Draw the whole odometry trace (the animation draws its own growing trail instead).
    appended : bool
        Draw the local waypoints the replanner appended (the animation shows each from the
        time it was appended instead).
    legend : str or None
        Legend location (matplotlib ``loc``); ``"outside"`` puts it right of the axes, None
        draws none.

    Returns
    -------
    matplotlib Axes
    """
    ax = axes_for(ax)
    if show_map and run.gridmap is not None:
        plot_gridmap(run.gridmap, ax=ax, zorder=0)
    path = np.asarray(run.path)
    ax.plot(path[:, 0], path[:, 1], ".", color=LOCAL_COLOR, ms=3, label="local waypoints")
    if getattr(run, "obstacles", ()):
        from .replanner import REPLANNED_COLOR, draw_obstacles

        draw_obstacles(ax, run.obstacles)
        for k, seg in enumerate(run.appended if appended else []):
            ax.plot(seg[:, 0], seg[:, 1], ".", color=REPLANNED_COLOR, ms=3,
                    label="appended by the replanner" if k == 0 else None)
    wp = run.waypoints if waypoints is None else np.asarray(waypoints, dtype=float)
    if wp is not None:
        ax.plot(wp[:, 0], wp[:, 1], "o", color=GLOBAL_COLOR, ms=5, label="global waypoints")
    log = run.log
    if odometry:
        ax.plot(log["x"], log["y"], "-", color=ODOM_COLOR, lw=2, label="odometry")
    m = run.metrics
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title if title is not None else
                 f"{run.controller}: {m['stop_reason']}, RMS {1000 * m['rms_cross_track']:.1f} mm")
    if legend == "outside":
        legend_outside(ax)
    elif legend is not None:
        ax.legend(loc=legend, fontsize="small")
    return ax


def plot_response(run, axes=None, *, title=None):
    """The seed's figure 7.1.2: the error dy [m] on top, the commanded yaw rate w [rad/s] below.

    Parameters
    ----------
    run : Run
    axes : two matplotlib Axes, optional
        Default: a new figure.
    title : str, optional

    Returns
    -------
    numpy array of the two Axes
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(2, 1, sharex=True, figsize=(7.0, 4.5), layout="constrained")
    axes = np.asarray(axes)
    log = run.log
    axes[0].plot(log["t"], log["dy"], color="tab:blue")
    axes[0].set_ylabel("dy [m]")
    axes[0].axhline(0.0, color="0.6", lw=0.8)
    axes[1].plot(log["t"], log["w"], color="tab:red")
    wmax = run.params.robot.max_yaw_rate
    for s in (-1, 1):
        axes[1].axhline(s * wmax, color="0.6", lw=0.8, ls="--")
    axes[1].set_ylabel(f"w [rad/s]\n(dashed: saturation ±{wmax:.2f})")
    axes[1].set_xlabel("t [s]")
    axes[0].set_title(title if title is not None else "controller response")
    return axes


MAX_FRAMES = 150
"""Default frame budget of an animation: a 60 s mission at 20 Hz (1200 ticks) shows every 8th."""


def animation_frames(n_ticks: int, stride: int = 4, max_frames: int = MAX_FRAMES) -> list[int]:
    """The log rows an animation shows: every ``stride``-th, widened to fit ``max_frames``.

    The stride grows to ``ceil(n_ticks / max_frames)`` when ``n_ticks / stride`` would exceed
    the budget, so a long mission stays small; the last tick is always shown.

    Parameters
    ----------
    n_ticks : int
        Rows of the log.
    stride : int
        Show every ``stride``-th row at least (>= 1).
    max_frames : int
        Frame budget (>= 2).

    >>> animation_frames(10, stride=4)
    [0, 4, 8, 9]
    >>> len(animation_frames(1200, stride=1, max_frames=150))
    151
    """
    from ..errors import require

    require(int(stride) >= 1, f"stride must be a positive integer, got {stride!r}")
    require(int(max_frames) >= 2, f"max_frames must be at least 2, got {max_frames!r}")
    step = max(int(stride), -(-int(n_ticks) // int(max_frames)))
    frames = list(range(0, int(n_ticks), step))
    if frames[-1] != n_ticks - 1:
        frames.append(int(n_ticks) - 1)
    return frames


def _scene(run, ax=None, *, trail=True, figsize=(7.6, 5.6), dpi=100):
    """Figure and ``draw(k)`` of the animation: everything but the moving parts is drawn once.

    Returns (figure, draw, artists); ``draw(k)`` moves the robot to log row ``k``.
    """
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle, Polygon

    from ..lidar import scan_to_world

    own_figure = ax is None
    if own_figure:  # room on the right for the legend, off the data
        fig = plt.figure(figsize=figsize, dpi=dpi)
        ax = fig.add_axes((0.09, 0.09, 0.62, 0.84))
    ax = plot_run(run, ax=ax, odometry=False, legend=None, appended=False)
    fig = ax.figure
    log = run.log
    x, y, yaw = (log[c].to_numpy() for c in ("x", "y", "yaw"))
    tx, ty, la = (log[c].to_numpy() for c in ("target_x", "target_y", "lookahead"))
    t = log["t"].to_numpy()
    mode = log["mode"].to_numpy() if "mode" in log else np.zeros(len(log), int)
    stop = log["stop"].to_numpy() if "stop" in log else np.zeros(len(log), bool)
    scans = getattr(run, "scans", None)
    robot = run.params.robot
    # the view covers the whole mission, whatever moves where (no rescaling between frames)
    pad = robot.footprint_length + np.nanmax(np.where(np.isfinite(la), la, 0.0), initial=0.0)
    xs = np.concatenate([x, np.asarray(run.path)[:, 0]])
    ys = np.concatenate([y, np.asarray(run.path)[:, 1]])
    if run.gridmap is None:
        ax.set_xlim(xs.min() - pad, xs.max() + pad)
        ax.set_ylim(ys.min() - pad, ys.max() + pad)

    (path_line,) = ax.plot([], [], "-", color=ODOM_COLOR, lw=2, zorder=3,
                           label="trail (true pose so far)")
    body = Polygon(robot.footprint((x[0], y[0], yaw[0])), closed=True, fc="tab:green",
                   ec="k", alpha=0.7, zorder=5, label="robot footprint")
    circle = Circle((x[0], y[0]), 0.0, fill=False, ec="tab:purple", ls="--", zorder=4,
                    label="lookahead circle L")
    ax.add_patch(body)
    ax.add_patch(circle)
    (target,) = ax.plot([], [], "x", color="tab:purple", ms=9, mew=2, zorder=6, label="target")
    moving = [path_line, body, circle, target]
    if scans is not None:
        scans = np.asarray(scans, dtype=float)
        rays = LineCollection([], colors="tab:red", linewidths=0.4, alpha=0.35, zorder=2)
        ax.add_collection(rays)
        (hits,) = ax.plot([], [], ".", color="tab:red", ms=3, zorder=6, label="lidar hits")
        moving += [rays, hits]
    segments = list(getattr(run, "appended", []) or [])
    if segments:
        from .replanner import REPLANNED_COLOR

        ev = run.events
        appended_at = ev.loc[ev["event"].isin(["mode1", "mode2", "mode3", "replanned"]),
                             "t"].to_numpy(dtype=float)[:len(segments)]
        (grown,) = ax.plot([], [], ".", color=REPLANNED_COLOR, ms=3, zorder=3,
                           label="appended by the replanner")
        moving.append(grown)
    label = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", fontsize="small",
                    bbox=dict(fc="white", ec="0.7", alpha=0.85), zorder=7)
    moving.append(label)
    if own_figure or ax.get_position().x1 < 0.72:   # room on the right: the legend off the data
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small",
                  borderaxespad=0.0)
    else:  # someone else's full-width axes: keep the legend inside it
        ax.legend(loc="lower right", fontsize="x-small")

    def draw(k):
        pose = (x[k], y[k], yaw[k])
        body.set_xy(robot.footprint(pose))
        circle.center = pose[:2]
        circle.set_radius(la[k] if np.isfinite(la[k]) else 0.0)
        target.set_data([tx[k]], [ty[k]])
        path_line.set_data(x[: k + 1] if trail else [], y[: k + 1] if trail else [])
        if scans is not None:
            pts = scan_to_world(scans[min(k, len(scans) - 1)], pose)[0]
            rays.set_segments([[pose[:2], p] for p in pts])
            hits.set_data(pts[:, 0], pts[:, 1])
        if segments:
            shown = [seg for seg, when in zip(segments, appended_at) if when <= t[k]]
            pts = np.vstack(shown) if shown else np.empty((0, 2))
            grown.set_data(pts[:, 0], pts[:, 1])
        state = "stopped" if stop[k] else "driving"
        label.set_text(f"t = {t[k]:5.2f} s   mode {int(mode[k])}   {state}")
        return moving

    return fig, draw, moving


def animate_run(run, *, stride: int = 4, max_frames: int = MAX_FRAMES, ax=None,
                interval: int | None = None, trail=True):
    """A FuncAnimation of the run: the robot's footprint, the lookahead circle and its target,
    the trail driven so far, the local (and global) waypoints, the map, the replanner's mode
    as text, and the lidar's rays and hits when the run has ``scans``.

    Parameters
    ----------
    run : Run
    stride : int
        Show every ``stride``-th tick (>= 1), or more sparsely to fit ``max_frames``.
    max_frames : int
        Frame budget (see :func:`animation_frames`), so a 60 s mission stays small.
    ax : matplotlib Axes, optional
        Draw into this Axes' figure instead of a new one.
    interval : int, optional
        Milliseconds between frames; default real time (shown ticks · dt).
    trail : bool
        Draw the trail (true pose up to the current frame).

    Returns
    -------
    matplotlib.animation.FuncAnimation
    """
    from matplotlib.animation import FuncAnimation

    frames = animation_frames(len(run.log), stride, max_frames)
    fig, draw, _ = _scene(run, ax=ax, trail=trail)
    step = frames[1] - frames[0] if len(frames) > 1 else 1
    dt = run.params.sim.dt
    return FuncAnimation(fig, draw, frames=frames, blit=False,
                         interval=interval if interval is not None else int(1000 * dt * step))


def _frame_images(run, frames, trail=True, ax=None):
    """Pillow RGB images of each frame and the figure's (width, height) [px].

    The still parts (map, waypoints, axes, legend) are rendered once; each frame restores that
    background and draws only the moving artists (matplotlib blitting), ~10x faster than a
    full render per frame. The figure is closed.
    """
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    fig, draw, moving = _scene(run, ax=ax, trail=trail)
    try:
        canvas = FigureCanvasAgg(fig)
        for artist in moving:
            artist.set_animated(True)
        canvas.draw()
        background = canvas.copy_from_bbox(fig.bbox)
        images = []
        for k in frames:
            draw(k)
            canvas.restore_region(background)
            for artist in moving:
                artist.axes.draw_artist(artist)
            rgba = np.asarray(canvas.buffer_rgba())
            images.append(Image.fromarray(rgba[..., :3].copy()))
        return images, canvas.get_width_height()
    finally:
        plt.close(fig)


_PLAYER = """<div id="{id}" class="ppbook-animation" style="width:{w}px;max-width:none">
<img src="{first}" width="{w}" height="{h}" alt="animation of the run"
 style="display:block;width:{w}px;height:{h}px;max-width:none">
<div style="display:flex;align-items:center;gap:6px;width:{w}px;font:13px sans-serif">
<button type="button" data-act="play" title="play / pause">&#9654; play</button>
<button type="button" data-act="prev" title="previous frame">&#9664;&#9646;</button>
<button type="button" data-act="next" title="next frame">&#9646;&#9654;</button>
<input type="range" min="0" max="{last}" value="0" step="1" style="flex:1" aria-label="frame">
<span data-role="time">t = {t0:.2f} s</span>
</div></div>
<script>
(function () {{
  var frames = {frames_json};
  var times = {times_json};
  var interval = {interval};
  function parts() {{  // looked up on every use: the player never depends on being on screen
    var root = document.getElementById("{id}");
    return root && {{img: root.querySelector("img"), range: root.querySelector("input"),
                     time: root.querySelector("[data-role=time]"),
                     play: root.querySelector("[data-act=play]")}};
  }}
  var state = {{k: 0, timer: null}};
  function show(k) {{
    var p = parts(); if (!p) return;
    state.k = Math.max(0, Math.min(frames.length - 1, k));
    p.img.src = frames[state.k]; p.range.value = state.k;
    p.time.textContent = "t = " + times[state.k].toFixed(2) + " s";
  }}
  function stop() {{
    if (state.timer) {{ clearInterval(state.timer); state.timer = null; }}
    var p = parts(); if (p) p.play.innerHTML = "&#9654; play";
  }}
  function play() {{
    if (state.timer) {{ stop(); return; }}
    if (state.k >= frames.length - 1) show(0);
    var p = parts(); if (p) p.play.innerHTML = "&#10074;&#10074; pause";
    state.timer = setInterval(function () {{
      if (!parts() || state.k >= frames.length - 1) {{ stop(); return; }}
      show(state.k + 1);
    }}, interval);
  }}
  document.addEventListener("click", function (e) {{
    var b = e.target.closest && e.target.closest("#{id} button"); if (!b) return;
    var act = b.getAttribute("data-act");
    if (act === "play") play(); else {{ stop(); show(state.k + (act === "next" ? 1 : -1)); }}
  }});
  document.addEventListener("input", function (e) {{
    if (e.target.closest && e.target.closest("#{id}")) {{ stop(); show(+e.target.value); }}
  }});
}})();
</script>
"""


def animation_html(run, *, stride: int = 4, max_frames: int = MAX_FRAMES, interval=None,
                   trail=True, ax=None) -> str:
    """The animation as a self-contained HTML player (play/pause, step, a frame slider).

    The first frame is the ``<img>``'s own source, with explicit width and height, so the
    player is visible without running any script and before it is ever on screen (JupyterLab's
    default ``windowingMode: "contentVisibility"`` left matplotlib's ``to_jshtml`` player 0×0:
    its image had no size until a script set it). Frames are PNGs at their own pixel size.
    Works in JupyterLab, Notebook, VS Code and the static HTML export (``nbconvert --to html``);
    with scripts disabled the first frame still shows.

    Parameters
    ----------
    run : Run
    stride, max_frames, trail, ax
        As in :func:`animate_run` (``ax``: draw into this Axes' figure instead of a new one).
    interval : int, optional
        Milliseconds between frames; default real time.

    Returns
    -------
    str
        HTML for ``IPython.display.HTML``.
    """
    import base64
    import io
    import json
    import uuid

    frames = animation_frames(len(run.log), stride, max_frames)
    images, (w, h) = _frame_images(run, frames, trail=trail, ax=ax)
    uris = []
    for image in images:
        buffer = io.BytesIO()
        image.save(buffer, format="PNG")
        uris.append("data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii"))
    times = [round(float(run.log["t"].iat[k]), 3) for k in frames]
    step = frames[1] - frames[0] if len(frames) > 1 else 1
    if interval is None:
        interval = int(1000 * run.params.sim.dt * step)
    return _PLAYER.format(id=f"ppbook-anim-{uuid.uuid4().hex}", w=w, h=h, first=uris[0],
                          last=len(uris) - 1, t0=times[0], frames_json=json.dumps(uris),
                          times_json=json.dumps(times), interval=int(interval))


def save_gif(run, path, *, stride: int = 4, fps: int = 10, max_frames: int = MAX_FRAMES,
             trail=True, ax=None) -> Path:
    """Write the animation as a GIF (Pillow), atomically (temp file + ``os.replace``).

    Parameters
    ----------
    run : Run
    path : str or Path
        The GIF file to write.
    stride, max_frames, trail, ax
        As in :func:`animate_run`.
    fps : int
        Frames per second.

    Returns
    -------
    Path
    """
    from ..errors import require

    require(fps > 0, f"fps must be positive, got {fps!r}")
    frames = animation_frames(len(run.log), stride, max_frames)
    images, _ = _frame_images(run, frames, trail=trail, ax=ax)
    images = [image.quantize(colors=128) for image in images]

    def write(tmp):
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                       duration=int(round(1000 / fps)), loop=0, optimize=True)

    return atomic_write(path, write, suffix=".gif")
