"""Figures of the avoidance condition (seed section 4.2.8): figure 4.6 drawn from numbers, and the
Monte-Carlo outcomes over the predicted feasible region (notebook 03)."""

from __future__ import annotations

import math

import numpy as np

from ._common import axes_for, legend_outside
from .replanner import OBSTACLE_COLOR, ROBOT_COLOR

#: marker and colour of each simulated outcome (ppbook.avoidance.OUTCOMES)
OUTCOME_STYLE = {
    "avoided": dict(marker="o", color="tab:green"),
    "stopped": dict(marker="^", color="tab:orange"),
    "collided": dict(marker="X", color="tab:red"),
    "other": dict(marker="s", color="0.45"),
}


def plot_geometry(g, ax=None):
    """Figure 4.6: the robot (Burger footprint and the seed's bounding box), the front window's
    edges at ±alpha, the obstacle's front face at distance d reaching b across the path, and the
    free space e = d·tan(alpha) − b beside it, with the bounding box drawn in that space.

    Returns the Axes.

    Parameters
    ----------
    g : AvoidanceGeometry
        :func:`ppbook.avoidance.avoidance_geometry`.
    ax : matplotlib Axes, optional
        Where to draw; default a new figure.
    """
    from matplotlib.patches import Rectangle

    from ..robot import RobotParams

    ax = axes_for(ax, figsize=(7.5, 6.0))
    d, b, a, box = g.d, g.b, g.alpha, g.bbox
    edge = d * math.tan(a)
    depth = max(2.0 * b, 0.2)
    ax.add_patch(Rectangle((d, -b), depth, 2 * b, facecolor=OBSTACLE_COLOR, alpha=0.7,
                           edgecolor=OBSTACLE_COLOR, label=f"obstacle (b = {b:.2f} m)"))
    reach = max(d + depth, d) * 1.15
    for s in (1, -1):
        ax.plot([0, reach], [0, s * reach * math.tan(a)], "--", color="tab:blue", lw=1.2,
                label=f"window edge (±{math.degrees(a):.0f}°)" if s > 0 else None)
    ax.plot([0, reach], [0, 0], "-", color="0.6", lw=0.8, label="original path")
    robot = RobotParams()
    ax.add_patch(Rectangle((-0.5 * robot.footprint_length, -0.5 * robot.footprint_width),
                           robot.footprint_length, robot.footprint_width, facecolor=ROBOT_COLOR,
                           edgecolor="k", lw=0.8, zorder=5, label="Burger (0.138 x 0.178 m)"))
    ax.add_patch(Rectangle((-0.5 * box, -0.5 * box), box, box, fill=False, ls=":", edgecolor="k",
                           label=f"bounding box {box:.2f} m"))
    fits = g.feasible
    color = "tab:green" if fits else "tab:red"
    ax.annotate("", xy=(d, edge), xytext=(d, b),
                arrowprops=dict(arrowstyle="<->", color=color, lw=2.0))
    ax.text(d + 0.5 * box + 0.05, 0.5 * (b + edge), f"e = {g.e:.2f} m", color=color,
            va="center", fontsize="medium", fontweight="bold")
    ax.annotate("", xy=(d, b), xytext=(d, 0), arrowprops=dict(arrowstyle="<->", color="k", lw=1.0))
    ax.text(d - 0.04, 0.5 * b, "b", ha="right", va="center")
    ax.annotate("", xy=(d, -b - 0.12), xytext=(0, -b - 0.12),
                arrowprops=dict(arrowstyle="<->", color="k", lw=1.0))
    ax.text(0.5 * d, -b - 0.17, f"d = {d:.2f} m", ha="center", va="top")
    ax.add_patch(Rectangle((d - 0.5 * box, b), box, box, fill=False, edgecolor=color, lw=1.5,
                           ls="-", label="bounding box in the gap"))
    low, high = g.opening
    if math.isfinite(low):
        from matplotlib.patches import Wedge

        ax.add_patch(Wedge((0, 0), d, math.degrees(low), math.degrees(high), color="tab:purple",
                           alpha=0.18, lw=0, label="ppbook: open beams (bubble "
                                                   f"{g.clearance:.2f} m)"))
        wx, wy = g.waypoint
        ax.plot([0, wx], [0, wy], "-", color="tab:purple", lw=1.2)
        ax.plot(wx, wy, "D", color="tab:purple", mec="k", ms=7, zorder=6,
                label=f"ppbook: mode-1 waypoint (y = {wy:.2f} m)")
    top = max(edge, b + box) + 0.3
    ax.set_xlim(-0.6, reach)
    ax.set_ylim(-max(b, 0.3) - 0.45, top)
    ax.set_xlabel("x, along the path [m]")
    ax.set_ylabel("y, across the path [m]")
    verdict = ">" if fits else "<="
    ax.set_title(f"seed: e = d·tan α − b = {g.e:.2f} m {verdict} {box:.2f} m "
                 f"({'avoidable' if fits else 'not avoidable'}, d_min = "
                 f"{g.min_detect_distance:.2f} m)\nppbook's window condition: "
                 f"{'holds' if g.window_feasible else 'fails'}", fontsize="medium")
    legend_outside(ax, frameon=False)
    return ax


def plot_feasibility(study, ax=None):
    """The Monte-Carlo cases in the (b, d) plane, marked by simulated outcome, over the seed's
    feasible region (d > (b + bbox)/tan alpha, shaded) and ppbook's window condition (dashed).

    Returns the Axes.

    Parameters
    ----------
    study : FeasibilityStudy
        :func:`ppbook.avoidance.feasibility_study`.
    ax : matplotlib Axes, optional
        Where to draw; default a new figure.
    """
    from ..avoidance import min_detect_distance, window_condition

    ax = axes_for(ax, figsize=(8.0, 5.5), equal=False)
    t = study.table
    blo, bhi = float(t["b"].min()), float(t["b"].max())
    dlo, dhi = float(t["d"].min()), float(t["d"].max())
    bb = np.linspace(0.0, bhi * 1.05, 200)
    dmin = min_detect_distance(bb, study.alpha, study.bbox)
    top = dhi * 1.05
    ax.fill_between(bb, dmin, top, color="tab:green", alpha=0.10, lw=0,
                    label=f"seed: e > {study.bbox:.2f} m (feasible)")
    ax.plot(bb, dmin, "-", color="tab:green", lw=1.2)
    # the window condition's boundary as a contour of the vectorised prediction
    B, D = np.meshgrid(bb, np.linspace(max(dlo * 0.9, 0.05), top, 200))
    ax.contour(B, D, window_condition(D, B, study.alpha, study.clearance).astype(float), levels=[0.5],
               colors="k", linestyles="--", linewidths=1.0)
    ax.plot([], [], "k--", lw=1.0, label=f"ppbook: window condition (bubble {study.clearance:.2f} m)")
    for name, style in OUTCOME_STYLE.items():
        sel = t["outcome"] == name
        if sel.any():
            ax.scatter(t.loc[sel, "b"], t.loc[sel, "d"], s=28, edgecolors="k", linewidths=0.4,
                       label=f"simulated: {name} ({int(sel.sum())})", zorder=4, **style)
    ax.set_xlim(0.0, bhi * 1.05)
    ax.set_ylim(max(dlo * 0.9, 0.0), top)
    ax.set_xlabel("b, path to the obstacle's edge [m]")
    ax.set_ylabel("d, detection distance [m]")
    ax.set_title(f"{len(t)} simulated cases: the seed's condition agrees in "
                 f"{100 * study.agreement:.0f} %, the window condition in "
                 f"{100 * study.window_agreement:.0f} %")
    legend_outside(ax, frameon=False)
    return ax


__all__ = ["plot_feasibility", "plot_geometry", "OUTCOME_STYLE"]
