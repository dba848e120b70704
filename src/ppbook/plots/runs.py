"""Figures of a simulated run: the seed's grafica.py plot, the controller response, an animation."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._common import axes_for
from ..files import atomic_write
from .maps import plot_gridmap

GLOBAL_COLOR = "red"
LOCAL_COLOR = "tab:blue"
ODOM_COLOR = "gold"


def plot_run(run, ax=None, *, waypoints=None, show_map=True, title=None):
    """The seed's grafica.py figure: global waypoints red, local blue, odometry yellow.

    Parameters
    ----------
    run : Run
    ax : matplotlib Axes, optional
    waypoints : (K, 2), optional
        Global waypoints to draw; default ``run.waypoints`` (the Plan's), if any.
    show_map : bool
        Draw ``run.gridmap`` underneath when the run has one.

    Returns
    -------
    matplotlib Axes
    """
    ax = axes_for(ax)
    if show_map and run.gridmap is not None:
        plot_gridmap(run.gridmap, ax=ax, zorder=0)
    path = np.asarray(run.path)
    ax.plot(path[:, 0], path[:, 1], ".", color=LOCAL_COLOR, ms=3, label="local waypoints")
    wp = run.waypoints if waypoints is None else np.asarray(waypoints, dtype=float)
    if wp is not None:
        ax.plot(wp[:, 0], wp[:, 1], "o", color=GLOBAL_COLOR, ms=5, label="global waypoints")
    log = run.log
    ax.plot(log["x"], log["y"], "-", color=ODOM_COLOR, lw=2, label="odometry")
    m = run.metrics
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title if title is not None else
                 f"{run.controller}: {m['stop_reason']}, RMS {1000 * m['rms_cross_track']:.1f} mm")
    ax.legend(loc="best", fontsize="small")
    return ax


def plot_response(run, axes=None, *, title=None):
    """The seed's figure 7.1.2: the error dy [m] on top, the commanded yaw rate w [rad/s] below.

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
    axes[1].set_ylabel("w [rad/s]")
    axes[1].set_xlabel("t [s]")
    axes[0].set_title(title if title is not None else "controller response")
    return axes


def animate_run(run, *, stride: int = 4, ax=None, interval: int | None = None, trail=True):
    """A FuncAnimation of the run: footprint, lookahead circle, target point, odometry trail.

    Parameters
    ----------
    stride : int
        Show every ``stride``-th tick (>= 1).
    interval : int, optional
        Milliseconds between frames; default real time (stride · dt).

    Returns
    -------
    matplotlib.animation.FuncAnimation
    """
    from matplotlib.animation import FuncAnimation
    from matplotlib.patches import Circle, Polygon

    from ..errors import require

    require(int(stride) >= 1, f"stride must be a positive integer, got {stride!r}")
    stride = int(stride)
    ax = plot_run(run, ax=ax)
    fig = ax.figure
    log = run.log
    frames = list(range(0, len(log), stride))
    if frames[-1] != len(log) - 1:
        frames.append(len(log) - 1)
    x, y, yaw = (log[c].to_numpy() for c in ("x", "y", "yaw"))
    tx, ty, la = (log[c].to_numpy() for c in ("target_x", "target_y", "lookahead"))
    robot = run.params.robot
    body = Polygon(robot.footprint((x[0], y[0], yaw[0])), closed=True, fc="tab:green",
                   ec="k", alpha=0.7, zorder=5)
    circle = Circle((x[0], y[0]), 0.0, fill=False, ec="tab:purple", ls="--", zorder=4)
    ax.add_patch(body)
    ax.add_patch(circle)
    (target,) = ax.plot([], [], "x", color="tab:purple", ms=9, mew=2, zorder=6)
    (path_line,) = ax.plot([], [], "-", color="darkorange", lw=2, zorder=3)
    label = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", fontsize="small")

    def draw(k):
        body.set_xy(robot.footprint((x[k], y[k], yaw[k])))
        circle.center = (x[k], y[k])
        circle.set_radius(la[k] if np.isfinite(la[k]) else 0.0)
        target.set_data([tx[k]], [ty[k]])
        if trail:
            path_line.set_data(x[: k + 1], y[: k + 1])
        label.set_text(f"t = {log['t'].iat[k]:.2f} s")
        return body, circle, target, path_line, label

    dt = run.params.sim.dt
    return FuncAnimation(fig, draw, frames=frames, blit=False,
                         interval=interval if interval is not None else int(1000 * dt * stride))


def animation_html(run, *, stride: int = 4, **kwargs) -> str:
    """The animation as an HTML/JavaScript player (``FuncAnimation.to_jshtml``)."""
    import matplotlib.pyplot as plt

    anim = animate_run(run, stride=stride, **kwargs)
    html = anim.to_jshtml()
    plt.close(anim._fig)
    return html


def save_gif(run, path, *, stride: int = 4, fps: int = 10, **kwargs) -> Path:
    """Write the animation as a GIF with PillowWriter; atomic (temp file + os.replace)."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import PillowWriter

    anim = animate_run(run, stride=stride, **kwargs)
    try:
        return atomic_write(path, lambda tmp: anim.save(tmp, writer=PillowWriter(fps=fps)),
                            suffix=".gif")
    finally:
        plt.close(anim._fig)
