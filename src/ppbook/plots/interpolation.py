"""Figures of the interpolator (seed section 4.1, figures 4.1 and 4.2) and its comparisons."""

from __future__ import annotations

from ._common import axes_for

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


def plot_profile(results: dict, quantity="curvature", ax=None):
    """Curvature [1/m] or heading jump [deg] against arc length for several interpolations.

    ``results`` maps a label to an Interpolation. Returns the Axes.
    """
    ax = axes_for(ax, figsize=(8.0, 3.5), equal=False)
    for name, interp in results.items():
        m = interp.metrics()
        y = m["curvature"] if quantity == "curvature" else m["heading_changes_deg"]
        ax.plot(m["s"], y, lw=1.2, label=name)
    ax.set_xlabel("arc length s [m]")
    ax.set_ylabel("curvature [1/m]" if quantity == "curvature" else "heading change per step [deg]")
    ax.legend(fontsize="small")
    return ax


def plot_triple(comparison, ax=None):
    """Three points P1..P3, the seed's interpolation by case and ``"smooth"`` dashed."""
    ax = axes_for(ax, figsize=(5.0, 5.0))
    plot_interpolation(comparison.seed, ax=ax)
    plot_interpolation(comparison.smooth, ax=ax, by_case=False, label="smooth (arc-rounded)",
                       linestyle="--", show_waypoints=False)
    for k, (x, y) in enumerate(comparison.waypoints, start=1):
        ax.annotate(f"P{k}", (x, y), textcoords="offset points", xytext=(6, 6))
    ax.set_title(f"seed case: {comparison.case}")
    return ax


def plot_density(check, ax=None):
    """Path, local points, lookahead circle at the robot's place and the points within L."""
    import matplotlib.patches as mpatches

    ax = axes_for(ax, figsize=(6.0, 5.0))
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
