"""Figures of the interpolator (seed section 4.1, figures 4.1 and 4.2) and its comparisons."""

from __future__ import annotations

import numpy as np

from ._common import axes_for, legend_outside

#: colour of each piece case (seed figures: global waypoints red, local waypoints blue)
CASE_COLOURS = {"linear": "tab:blue", "x-monotone": "tab:orange", "y-monotone": "tab:green",
                "arc": "tab:purple"}


def plot_interpolation(interp, ax=None, *, by_case=True, show_points=False, label=None,
                       linestyle="-", show_waypoints=True):
    """Local waypoints of an :class:`~ppbook.interpolation.Interpolation` over the global ones.

    Parameters
    ----------
    interp : Interpolation
    ax : matplotlib Axes, optional
    by_case : bool
        Colour each piece by its case (else all blue, as the seed's figures).
    show_points : bool
        Mark every local waypoint with a dot (in its piece's colour).
    label : str, optional
        Legend label when ``by_case`` is False.
    linestyle : str
    show_waypoints : bool
        Draw the global waypoints (red).

    Returns
    -------
    matplotlib Axes
    """
    ax = axes_for(ax)
    p = interp.points
    seen = set()
    for piece in interp.pieces:
        seg = p[piece.start:piece.end + 1]
        colour = CASE_COLOURS.get(piece.case, "tab:blue") if by_case else "tab:blue"
        name = piece.case if by_case else label
        ax.plot(seg[:, 0], seg[:, 1], color=colour, linestyle=linestyle, lw=1.8,
                marker="." if show_points else None, ms=3, label=None if name in seen else name)
        seen.add(name)
    if show_waypoints:
        w = interp.waypoints
        ax.plot(w[:, 0], w[:, 1], "o", color="tab:red", ms=6, zorder=5,
                label=None if "global waypoints" in seen else "global waypoints")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="best", fontsize="small")
    return ax


def plot_profile(results: dict, quantity="curvature", ax=None, *, log=False, floor=0.01):
    """Curvature [1/m] or heading change per step [deg] against arc length for several
    interpolations.

    ``results`` maps a label to an Interpolation. With ``log=True`` the y axis is logarithmic
    from ``floor`` up; smaller values (straight runs, where the change is 0 up to rounding) are
    drawn at ``floor``, and the axis label says so. Returns the Axes.

    Parameters
    ----------
    results : dict
        Label -> Interpolation.
    quantity : {"curvature", "heading"}
        What to plot.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    log : bool
        Logarithmic y axis.
    floor : float
        With ``log``: values below it are drawn at it.
    """
    ax = axes_for(ax, figsize=(8.0, 3.5), equal=False)
    styles = ["-", "--", ":", "-."]   # curves that coincide somewhere stay visible
    for k, (name, interp) in enumerate(results.items()):
        m = interp.metrics()
        y = np.abs(m["curvature"]) if quantity == "curvature" else m["heading_changes_deg"]
        ax.plot(m["s"], np.maximum(y, floor) if log else y, lw=1.6 if k % 4 else 1.2,
                linestyle=styles[k % 4], label=name)
    unit = "|curvature| [1/m]" if quantity == "curvature" else "heading change per step [deg]"
    ax.set_xlabel("arc length s [m]")
    if log:
        ax.set_yscale("log")
        ax.set_ylim(bottom=0.5 * floor)
        unit += f"\n(values below {floor:g} drawn at {floor:g})"
    ax.set_ylabel(unit)
    legend_outside(ax)
    return ax


#: size of :func:`plot_triple`'s and :func:`plot_density`'s figures [in]
TRIPLE_FIGSIZE, DENSITY_FIGSIZE = (5.0, 5.0), (6.0, 5.0)


def plot_triple(comparison, ax=None, *, name=None):
    """Three points P1..P3, the seed's interpolation by case and ``"smooth"`` dashed.

    Coincident points share one label ("P1 = P2"); ``name`` is added to the title when it is
    not the case's own name.

    Parameters
    ----------
    comparison : TripleComparison
        From :func:`ppbook.lessons.n02_interpolation_monotonicity.compare_triple`.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    name : str, optional
        The example's name, added to the title when it differs from the case.
    """
    ax = axes_for(ax, figsize=TRIPLE_FIGSIZE)
    plot_interpolation(comparison.seed, ax=ax)
    plot_interpolation(comparison.smooth, ax=ax, by_case=False, label="smooth (arc-rounded)",
                       linestyle="--", show_waypoints=False)
    points = np.asarray(comparison.waypoints, float)
    groups = {}
    for k, p in enumerate(points, start=1):
        groups.setdefault(tuple(np.round(p, 9)), []).append(f"P{k}")
    centre = points.mean(axis=0)
    for (x, y), labels in groups.items():
        away = np.array([x, y]) - centre
        away = away / np.hypot(*away) if np.hypot(*away) > 1e-9 else np.array([0.0, 1.0])
        ax.annotate(" = ".join(labels), (x, y), textcoords="offset points", xytext=tuple(14 * away),
                    ha="center", va="center", fontsize="small",
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
    ax.margins(0.15)
    from matplotlib.transforms import ScaledTranslation

    below = ax.transAxes + ScaledTranslation(0.0, -0.5, ax.figure.dpi_scale_trans)  # under the x label
    legend_outside(ax, where="below", fontsize=10, bbox_to_anchor=(0.5, 0.0), bbox_transform=below)
    case = comparison.case
    ax.set_title(f"{name}: seed case {case}" if name and name != case else f"seed case: {case}",
                 fontsize="medium")
    return ax


def plot_case_grid(comparisons: dict, *, cols=4, width=9.4):
    """Several :class:`TripleComparison` panels on one figure ``width`` inches wide; one shared
    legend fills the first empty panel (or sits below), so the panels keep readable text.
    Returns the Figure.

    Parameters
    ----------
    comparisons : dict
        Name -> TripleComparison (:func:`ppbook.lessons.n02_interpolation_monotonicity.compare_triple`).
    cols : int
        Panels per row.
    width : float
        Figure width [in] (9.4 in at 100 dpi fits JupyterLab's 968 px output area).
    """
    import matplotlib.pyplot as plt

    rows = -(-len(comparisons) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width, 2.9 * rows), layout="constrained")
    handles = {}
    for ax, (name, comparison) in zip(axes.flat, comparisons.items()):
        plot_triple(comparison, ax=ax, name=name)
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
        ax.get_legend().remove()
        ax.margins(x=0.2, y=0.4)   # room for the point labels below the two-line title
        ax.autoscale_view()
        case = comparison.case
        ax.set_title(f"{name}\nseed case: {case}" if name != case else f"seed case: {case}",
                     fontsize=10)
        ax.tick_params(labelsize=9)
        ax.xaxis.label.set_fontsize(9)
        ax.yaxis.label.set_fontsize(9)
    spare = list(axes.flat)[len(comparisons):]
    for ax in spare:
        ax.axis("off")
    if spare:
        spare[0].legend(list(handles.values()), list(handles), loc="center", fontsize=10,
                        frameon=False)
    else:
        fig.legend(list(handles.values()), list(handles), loc="outside lower center",
                   ncol=min(len(handles), 5), fontsize=10, frameon=False)
    return fig


def plot_density(check, ax=None):
    """Path, local points, lookahead circle at the robot's place and the points within L.

    Parameters
    ----------
    check : DensityCheck
        From :func:`ppbook.lessons.n02_interpolation_monotonicity.lookahead_density`.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    import matplotlib.patches as mpatches

    ax = axes_for(ax, figsize=DENSITY_FIGSIZE)
    interp = check.interpolation
    p = interp.points
    plot_interpolation(interp, ax=ax, by_case=False, label="local waypoints", show_points=True)
    i, j = check.position_index, check.target_index
    ax.add_patch(mpatches.Circle(p[i], check.lookahead, fill=False, color="k", lw=1, ls=":"))
    ax.plot(*p[i], "ks", ms=7, label="robot")
    ax.plot(*p[j], "*", color="gold", mec="k", ms=14, label="goal point (first at >= L)")
    ax.set_title(f"L = {check.lookahead:.2f} m, {interp.points_per_m:g} points/m: "
                 f"{check.points_per_lookahead} points per L")
    ax.legend(loc="best", fontsize="small")
    return ax
