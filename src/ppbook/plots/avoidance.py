"""Figures of the avoidance condition (seed sections 4.2.7-4.2.8, notebook 03): figure 4.6 drawn
from numbers, the simulated outcomes over the predicted feasible region, the front-window sweep
and one case."""

from __future__ import annotations

import math

import numpy as np

from ._common import axes_for, legend_outside
from .replanner import OBSTACLE_COLOR, ROBOT_COLOR

#: marker and colour of each simulated outcome (``n03_avoidance_geometry.OUTCOMES``)
OUTCOME_STYLE = {
    "avoided": dict(marker="o", color="tab:green"),
    "stopped": dict(marker="^", color="tab:orange"),
    "collided": dict(marker="X", color="tab:red"),
    "other": dict(marker="s", color="0.45"),
}


#: size of :func:`plot_geometry`'s figure [in]
GEOMETRY_FIGSIZE = (7.5, 6.0)


def plot_geometry(g, ax=None):
    """Figure 4.6: the robot (Burger footprint and the seed's bounding box), the front window's
    edges at ±alpha, the obstacle's front face at distance d reaching b across the path, and the
    free space e = d·tan(alpha) − b beside it, with the bounding box drawn in that space.

    Returns the Axes.

    Parameters
    ----------
    g : AvoidanceGeometry
        :func:`ppbook.lessons.n03_avoidance_geometry.avoidance_geometry`.
    ax : matplotlib Axes, optional
        Where to draw; default a new figure.
    """
    from matplotlib.patches import Rectangle

    from ..robot import RobotParams

    ax = axes_for(ax, figsize=GEOMETRY_FIGSIZE)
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
                           edgecolor="k", lw=0.8, zorder=5, label=f"Burger ({robot.footprint_length:g} x {robot.footprint_width:g} m)"))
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


def _reach(t):
    """The window edge's lateral reach d·tan(alpha) [m] of each case (inf at 90° or more)."""
    from ..lessons.n03_avoidance_geometry import margin

    return margin(t["d"], 0.0, np.radians(t["alpha_deg"]))


def plot_outcomes(studies, titles=None, *, axes=None, top=None):
    """Simulated cases in the plane (b, d·tan α), marked by outcome, one panel per study: the
    seed's boundary d·tan α = b + 0.5 m (its feasible side shaded), the same with the YAML
    footprint's 1 m square (dotted), and ppbook's window condition at α = 45° (dashed).

    Returns the Axes.

    Parameters
    ----------
    studies : sequence of CaseStudy
        :func:`ppbook.lessons.n03_avoidance_geometry.run_cases` results (e.g. one per rule set).
    titles : sequence of str, optional
        One title per panel; default the study's rules and agreement.
    axes : sequence of matplotlib Axes, optional
        Where to draw; default a new figure of one row.
    top : float, optional
        Upper limit of the vertical axis [m]; default the largest reach of the cases.
    """
    import matplotlib.pyplot as plt

    from ..lessons.n03_avoidance_geometry import YAML_BOUNDING_BOX, window_condition

    studies = list(studies)
    if axes is None:
        _, axes = plt.subplots(1, len(studies), figsize=(9.4, 4.4), sharey=True,
                               layout="constrained", squeeze=False)
        axes = axes[0]
    finite = [r[np.isfinite(r)] for r in (_reach(s.table) for s in studies)]
    bhi = max(float(s.table["b"].max()) for s in studies) * 1.08
    top = top if top is not None else max(float(r.max()) for r in finite) * 1.06
    bb = np.linspace(0.0, bhi, 200)
    for k, (ax, study) in enumerate(zip(axes, studies)):
        t = study.table
        box = study.bbox
        ax.fill_between(bb, bb + box, top, color="tab:green", alpha=0.10, lw=0,
                        label=f"seed: e > {box:g} m (inside)")
        ax.plot(bb, bb + box, "-", color="tab:green", lw=1.2)
        ax.plot(bb, bb + YAML_BOUNDING_BOX, ":", color="k", lw=1.2,
                label=f"seed, YAML footprint: e > {YAML_BOUNDING_BOX:g} m")
        B, D = np.meshgrid(bb, np.linspace(0.05, top, 200))
        ax.contour(B, D, window_condition(D, B, math.pi / 4, study.clearance).astype(float),
                   levels=[0.5], colors="k", linestyles="--", linewidths=1.0)
        if k == 0:
            ax.plot([], [], "k--", lw=1.0,
                    label=f"ppbook: window condition at 45° (bubble {study.clearance:.2f} m)")
        reach = _reach(t)
        for name, style in OUTCOME_STYLE.items():
            sel = (t["outcome"] == name).to_numpy()
            ax.scatter(t.loc[sel, "b"], reach[sel], s=34, edgecolors="k", linewidths=0.4,
                       label=f"simulated: {name}" if k == 0 else None, zorder=4, **style)
        ax.set_xlim(0.0, bhi)
        ax.set_ylim(0.0, top)
        ax.set_xlabel("b, path to the obstacle's edge [m]")
        if k == 0:
            ax.set_ylabel("d·tan α, window edge's reach [m]")
        ax.set_title(titles[k] if titles is not None else
                     f"rules '{study.variant}': the seed's condition predicts "
                     f"{100 * study.agreement.value:.0f} %", fontsize="medium")
    fig = axes[0].figure
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncol=3,
               fontsize="small", frameon=False)
    return axes


def plot_alpha_sweep(studies, ax=None):
    """The seed's 4.2.7 trade-off: the largest deviation from the path [m] against the front
    window's half-width [deg], one colour per b, one line style per rule set; stopped runs
    marked at their deviation (hollow triangles), the condition's narrowest window as a tick.

    Returns the Axes.

    Parameters
    ----------
    studies : sequence of CaseStudy
        :func:`ppbook.lessons.n03_avoidance_geometry.alpha_sweep` results (seed's rules first).
    ax : matplotlib Axes, optional
        Where to draw; default a new figure.
    """
    from ..lessons.n03_avoidance_geometry import min_window

    ax = axes_for(ax, figsize=(9.4, 4.2), equal=False)
    colors = ("tab:blue", "tab:orange", "tab:purple", "tab:brown")
    styles = ("-", "--", ":")
    for j, study in enumerate(studies):
        for k, (b, g) in enumerate(study.table.groupby("b")):
            g = g.sort_values("alpha_deg")
            c = colors[k % len(colors)]
            ok = g["avoided"].to_numpy()
            ax.plot(g["alpha_deg"], np.where(ok, g["max_deviation"], np.nan), styles[j % 3],
                    color=c, lw=1.4, label=f"b = {b:.2f} m, rules '{study.variant}'")
            ax.plot(g.loc[ok, "alpha_deg"], g.loc[ok, "max_deviation"], "o", color=c, ms=5)
            ax.plot(g.loc[~ok, "alpha_deg"], g.loc[~ok, "max_deviation"], "^", mfc="none",
                    mec=c, ms=8, mew=1.3)
            if j == 0:
                amin = math.degrees(float(min_window(b, float(g["d"].iloc[0]), study.bbox)))
                ax.axvline(amin, ymax=0.06, color=c, lw=2.5)
    ax.plot([], [], "ko", ms=5, label="avoided")
    ax.plot([], [], "k^", mfc="none", ms=8, label="not avoided (stopped)")
    ax.plot([], [], "-", color="0.3", lw=2.5, label="condition's narrowest α (tick)")
    ax.axvline(45.0, color="0.6", lw=0.8, ls="-.")
    ax.set_xticks(sorted(set(studies[0].table["alpha_deg"])))
    ax.set_xlabel("α, front window's half-width [deg] (seed: 45)")
    ax.set_ylabel("largest deviation from the path [m]")
    ax.set_ylim(bottom=-0.1)
    ax.set_title(f"d = {float(studies[0].table['d'].iloc[0]):.2f} m: the deviation against the "
                 "window's width", fontsize="medium")
    legend_outside(ax, frameon=False)
    return ax


#: size of :func:`plot_case`'s figure [in]
FIGSIZE = (9.4, 3.6)


def plot_case(run, ax=None, *, title=None):
    """One case of notebook 03 (figure 4.12 of one box), sized for the output area.

    Returns the Axes.

    Parameters
    ----------
    run : Run
        :func:`ppbook.lessons.n03_avoidance_geometry.simulate_case`.
    ax : matplotlib Axes, optional
        Where to draw; default a new 9.4 x 3.6 in figure.
    title : str, optional
        Axes title (default: the run's metrics).
    """
    from .replanner import plot_avoidance

    ax = axes_for(ax, figsize=FIGSIZE)
    return plot_avoidance(run, ax=ax, title=title)


__all__ = ["OUTCOME_STYLE", "plot_alpha_sweep", "plot_case", "plot_geometry", "plot_outcomes"]
