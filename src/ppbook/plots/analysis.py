"""Figures of the linear analysis of pure pursuit (:mod:`ppbook.analysis`, seed section 5.2).

Pole maps over L, z-plane poles of the sampled loop, error responses (linear against
simulated), Bode plots with margins, and the derivation geometry of figure 5.3. Every
function takes ``ax=None`` and returns the axes it drew on.
"""

from __future__ import annotations

import numpy as np

from ._common import axes_for, legend_outside

LAW_COLOURS = {"textbook": "tab:blue", "seed": "tab:red"}


def plot_poles(model, ax=None):
    """The closed-loop poles of a :class:`ppbook.analysis.LinearModel` in the s-plane.

    Parameters
    ----------
    model : LinearModel
        The closed loop (:func:`pure_pursuit_linear_model`).
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    ax = axes_for(ax, figsize=(5.0, 4.0), equal=False)
    p = model.poles
    ax.plot(p.real, p.imag, "x", ms=10, mew=2, color=LAW_COLOURS.get(model.law, "k"),
            label=f"{model.law}: zeta = {model.zeta:.3f}, wn = {model.wn:.2f} rad/s")
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set(xlabel="Re s [rad/s]", ylabel="Im s [rad/s]",
           title=f"Poles, v = {model.v:g} m/s, L = {model.lookahead:g} m")
    ax.legend(fontsize="small")
    return ax


def plot_pole_map(pole_map, ax=None):
    """Poles of each law over the L sweep of a :class:`ppbook.analysis.PoleMap` (colour = L).

    Linear axes with equal scales, so the textbook law's poles lie on the drawn 45° lines
    (ζ = 1/√2, s = (−1 ± j)·v/L); the seed law's real poles spread along the real axis.

    Parameters
    ----------
    pole_map : PoleMap
        From :func:`ppbook.analysis.pole_map`.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(9.6, 4.0), layout="constrained")
    ax.set_aspect("equal")
    table = pole_map.table
    norm = (table["lookahead"].min(), table["lookahead"].max())
    markers = {"textbook": "o", "seed": "s"}
    art = None
    for law, rows in table.groupby("law", sort=False):
        art = ax.scatter(rows["real"], rows["imag"], c=rows["lookahead"], cmap="viridis",
                         vmin=norm[0], vmax=norm[1], marker=markers.get(law, "o"), s=30,
                         edgecolors=LAW_COLOURS.get(law, "k"), linewidths=1.0, zorder=3,
                         label=f"{law} law")
    if art is not None:
        ax.figure.colorbar(art, ax=ax, label="lookahead L [m]", fraction=0.03, pad=0.02)
    reach = float(np.abs(table["imag"]).max()) * 1.4 or 1.0
    left = float(table["real"].min()) * 1.05
    r = np.array([0.0, max(-left, reach)])
    for sign in (1, -1):
        ax.plot(-r, sign * r, color="tab:blue", ls=":", lw=1.0,
                label="ζ = 1/√2 (45° lines)" if sign == 1 else None)
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set(xlim=(left, 0.3), ylim=(-reach, reach), xlabel="Re s [rad/s]", ylabel="Im s [rad/s]",
           title=f"Closed-loop poles over L at v = {pole_map.v:g} m/s")
    legend_outside(ax, where="below", ncol=3)
    return ax


def plot_z_poles(discrete, ax=None):
    """Sampled-loop poles against ``exp(p·dt)`` in the z-plane (:class:`~ppbook.analysis.DiscreteModel`).

    Parameters
    ----------
    discrete : DiscreteModel
        From :func:`ppbook.analysis.discretise`.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    ax = axes_for(ax, figsize=(4.5, 4.5), equal=True)
    a = np.linspace(0.0, 2.0 * np.pi, 200)
    ax.plot(np.cos(a), np.sin(a), color="0.6", lw=0.8)
    z, zc = discrete.poles, discrete.c2d_poles
    ax.plot(zc.real, zc.imag, "o", mfc="none", ms=9, label="exp(p·dt) = c2d of the loop")
    ax.plot(z.real, z.imag, "x", ms=9, mew=2,
            label=f"sampled control, delay {discrete.delay_steps} tick(s)")
    ax.set(xlabel="Re z", ylabel="Im z",
           title=f"{discrete.model.law} law, dt = {discrete.dt:g} s: zeta {discrete.zeta:.3f}")
    ax.legend(fontsize="small", loc="lower left")
    return ax


def plot_error_response(response, ax=None, *, normalise=True, **style):
    """Lateral error e/e0 (or e [m]) against the distance travelled [m].

    Parameters
    ----------
    response : ErrorResponse
        The lateral error against time.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    normalise : bool
        Plot e/e0 instead of e [m].
    **style
        Passed to :meth:`matplotlib.axes.Axes.plot` (which rejects unknown names).
    """
    ax = axes_for(ax, figsize=(7.0, 3.5), equal=False)
    y = response.e / response.offset if normalise else response.e
    ax.plot(response.distance, y, label=response.label, **style)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set(xlabel="distance travelled [m]", ylabel="e / e0" if normalise else "e [m]")
    ax.legend(fontsize="small")
    return ax


def plot_error_responses(responses, ax=None):
    """Several :class:`~ppbook.analysis.ErrorResponse` overlaid (e.g. linear against simulated).

    Parameters
    ----------
    responses : sequence of ErrorResponse
        Responses to overlay.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    ax = axes_for(ax, figsize=(7.0, 3.5), equal=False)
    styles = [{"lw": 2.5, "alpha": 0.6}, {"ls": "--"}, {"ls": ":"}, {"ls": "-."}]
    for k, r in enumerate(responses):
        plot_error_response(r, ax=ax, **styles[k % len(styles)])
    ax.set_title("Lateral error after an initial offset, robot parallel to the line")
    return ax


def plot_margins(margins, ax=None):
    """Bode magnitude and phase of the loop with the crossover and phase margin marked.

    ``ax``: None or a pair of axes (magnitude, phase). Returns the pair.

    Parameters
    ----------
    margins : StabilityMargins
        From :func:`ppbook.analysis.stability_margins`.
    ax : pair of matplotlib Axes, optional
        Magnitude and phase axes; a new figure when None.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(2, 1, figsize=(6.5, 5.0), sharex=True, layout="constrained")
    ax_mag, ax_phase = ax
    w, mag, phase = margins.frequency_response()
    m = margins.model
    label = f"{m.law}, L = {m.lookahead:g} m, v = {m.v:g} m/s"
    ax_mag.loglog(w, mag, label=label)
    ax_mag.axhline(1.0, color="0.6", lw=0.8)
    ax_phase.semilogx(w, phase, label=label)
    ax_phase.axhline(-180.0, color="0.6", lw=0.8)
    wc = margins.crossover_frequency
    if np.isfinite(wc):
        for a in ax:
            a.axvline(wc, color="0.4", ls=":", lw=0.8)
        ax_phase.annotate(f"PM {margins.phase_margin:.1f}°\ndelay margin {margins.delay_margin:.3f} s",
                          (wc, -180.0 + margins.phase_margin), textcoords="offset points",
                          xytext=(6, -28), fontsize="small")
    ax_mag.set(ylabel="|L(jw)|", title="Loop transfer function (broken at the w command)")
    ax_phase.set(xlabel="w [rad/s]", ylabel="phase [deg]")
    ax_mag.legend(fontsize="small")
    return ax


#: size [in] of :func:`plot_pursuit_geometry`'s own figure, and its axes' position there
GEOMETRY_FIGSIZE, GEOMETRY_POSITION = (8.5, 5.5), (0.09, 0.09, 0.46, 0.83)


def plot_pursuit_geometry(geometry, ax=None):
    """Figure 5.3: robot, target at lookahead L, chord, arc, centre of curvature and radius.

    Drawn in the robot frame with x forward (up the page is +y, to the robot's left). The
    labels give both namings: ROS ``(x forward, y left)`` and the seed's (lateral Δx, forward Δy).

    Parameters
    ----------
    geometry : PursuitGeometry
        From :func:`ppbook.analysis.pursuit_geometry`.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    own_figure = ax is None
    ax = axes_for(ax, figsize=GEOMETRY_FIGSIZE, equal=True)
    if own_figure:  # room on the right for the legend (no tight bbox: one render per redraw)
        ax.set_position(GEOMETRY_POSITION)
    g = geometry
    L, (tx, ty) = g.lookahead, g.target
    arc = g.arc()
    ax.plot(arc[:, 0], arc[:, 1], color="tab:blue", lw=2.5, label=f"arc, κ = 2·y/L² = {g.curvature:.2f} 1/m")
    ax.plot([0.0, tx], [0.0, ty], color="tab:green", lw=1.5, label=f"chord L = {L:g} m")
    ax.plot([tx, tx], [0.0, ty], color="tab:orange", ls="--", lw=1.2,
            label=f"y = {ty:.3f} m (seed: Δx)")
    ax.plot([0.0, tx], [0.0, 0.0], color="tab:purple", ls="--", lw=1.2,
            label=f"x = {tx:.3f} m (seed: Δy)")
    ax.plot(tx, ty, "o", color="tab:red", ms=9, label="target point")
    circle = np.linspace(0.0, 2.0 * np.pi, 200)
    ax.plot(L * np.cos(circle), L * np.sin(circle), color="0.75", lw=0.8, ls=":")
    if np.isfinite(g.radius) and abs(g.radius) < 20 * L:
        cx, cy = g.centre
        r = abs(g.radius)
        ax.plot(cx + r * np.cos(circle), cy + r * np.sin(circle), color="tab:blue", lw=0.6, alpha=0.4)
        ax.plot(cx, cy, "+", color="k", ms=12, mew=2, label=f"centre (0, r), r = L²/(2y) = {g.radius:.3f} m")
        ax.plot([tx, cx], [ty, cy], color="k", lw=0.8)
        ax.annotate("r", ((tx + cx) / 2, (ty + cy) / 2), textcoords="offset points", xytext=(4, 4))
        ax.plot([0.0, tx], [ty, ty], color="0.3", lw=0.8, ls=":")
        ax.plot([0.0, 0.0], [ty, cy], color="tab:brown", lw=2.0, label=f"d = r − y = {g.d:.3f} m")
        ax.annotate("", (0.35 * L, 0.0), (0.0, 0.0), arrowprops={"arrowstyle": "-|>", "lw": 2})
    ax.annotate("", (0.0, 0.35 * L), (0.0, 0.0), arrowprops={"arrowstyle": "-|>", "lw": 1, "color": "0.4"})
    ax.text(0.37 * L, -0.06 * L, "x (forward)", fontsize="small")
    ax.text(0.02 * L, 0.37 * L, "y (left)", fontsize="small")
    ax.set(xlim=(-1.1 * L, 1.3 * L), ylim=(-1.3 * L, 1.6 * L),  # the whole circle of radius L
           xlabel="x, robot frame [m]", ylabel="y, robot frame [m]",
           title=f"Pure pursuit geometry (fig. 5.3): bearing {np.degrees(g.bearing):.0f}°")
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return ax


def plot_controller_comparison(comparison, ax=None):
    """Trajectories of a :class:`ppbook.lessons.n07_pp_vs_pid.ControllerComparison` over its
    reference path (and the map, when the runs had one).

    Parameters
    ----------
    comparison : ControllerComparison
        From :func:`ppbook.lessons.n07_pp_vs_pid.compare_controllers`.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    ax = axes_for(ax, figsize=(6.5, 6.0), equal=True)
    first = next(iter(comparison.runs.values()))
    if first.gridmap is not None:
        from .maps import plot_gridmap

        plot_gridmap(first.gridmap, ax=ax)
        xy = np.vstack([r.log[["x", "y"]].to_numpy() for r in comparison.runs.values()])
        lo, hi = xy.min(axis=0) - 0.5, xy.max(axis=0) + 0.5
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]))
    ref = comparison.reference
    ax.plot(ref[:, 0], ref[:, 1], ".", color="0.45", ms=2, label="local waypoints (pure pursuit's path)")
    wp = comparison.waypoints
    ax.plot(wp[:, 0], wp[:, 1], "o", color="red", ms=5, label="global waypoints (PID goals)")
    if not np.array_equal(np.asarray(comparison.given.get("go-to-goal PID (diff_drive)", ref)), ref):
        ax.plot(wp[:, 0], wp[:, 1], "-", color="red", lw=0.8, alpha=0.7,
                label="polyline through the goals (the PID's path)")
    styles = ["-", "--", "-."]
    for k, (label, run) in enumerate(comparison.runs.items()):
        row = comparison.table.loc[label]
        ax.plot(run.log["x"], run.log["y"], styles[k % 3], lw=2,
                label=f"{label}: {row['time to goal [s]']:.1f} s, RMS {row['RMS [mm]']:.0f} mm "
                      "(against its own path)")
    ax.set(xlabel="x [m]", ylabel="y [m]", title="Pure pursuit against diff_drive's go-to-goal")
    legend_outside(ax, where="below", ncol=1)
    return ax


def plot_controller_signals(comparison, axes=None):
    """Applied speed v [m/s] and yaw rate w [rad/s] against time for each controller.

    Shows go-to-goal's stop-and-turn at each goal against pure pursuit's constant speed.
    Returns the two axes.

    Parameters
    ----------
    comparison : ControllerComparison
        From :func:`ppbook.lessons.n07_pp_vs_pid.compare_controllers`.
    axes : pair of matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(2, 1, sharex=True, figsize=(8.0, 4.8), layout="constrained")
    styles = ["-", "--", "-."]
    for k, (label, run) in enumerate(comparison.runs.items()):
        log = run.log
        axes[0].plot(log["t"], log["v_actual"], styles[k % 3], label=label)
        axes[1].plot(log["t"], log["w_actual"], styles[k % 3], label=label)
    axes[0].set_ylabel("v [m/s]")
    axes[1].set(xlabel="t [s]", ylabel="w [rad/s]")
    legend_outside(axes[1], where="below", ncol=3, bbox_to_anchor=(0.5, -0.3))
    axes[0].set_title("Commands applied to the robot")
    return axes


def plot_target_distance(run, ax=None):
    """Figure 5.5: distance from the robot to its current target against time, with L.

    With the seed's supply the distance starts at L when a target is taken and shrinks to
    the waypoint tolerance before the next one; the continuous supply keeps it at L.

    Parameters
    ----------
    run : Run
        A simulated run (:func:`ppbook.simulate`).
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure when None.
    """
    ax = axes_for(ax, figsize=(8.0, 3.2), equal=False)
    log = run.log[~run.log["stop"]]
    d = np.hypot(log["target_x"] - log["x"], log["target_y"] - log["y"])
    ax.plot(log["t"], d, label="robot -> target distance")
    pp_params = run.params.pure_pursuit
    ax.axhline(pp_params.lookahead, color="tab:green", ls="--", label=f"L = {pp_params.lookahead:g} m")
    ax.axhline(pp_params.waypoint_tolerance, color="tab:red", ls=":",
               label=f"waypoint tolerance {pp_params.waypoint_tolerance:g} m")
    ax.set(xlabel="t [s]", ylabel="distance [m]",
           title=f"Waypoint supply '{pp_params.target}' (seed fig. 5.5)")
    legend_outside(ax)
    return ax


def _distance_driven(log):
    xy = log[["x", "y"]].to_numpy()
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])


def plot_run_error(run, axes=None, *, title=None):
    """A run on its path (left) beside its cross-track error [mm] against the distance driven
    (right), so that a change too small to see on the map shows in the error.

    Parameters
    ----------
    run : Run
        A simulated run (:func:`ppbook.simulate`).
    axes : pair of matplotlib Axes, optional
        Axes to draw on; a new 9.6 x 4 in figure when None.
    title : str, optional
        Title of the error panel.
    """
    import matplotlib.pyplot as plt

    from ..metrics import cross_track

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(9.6, 4.0), layout="constrained",
                               gridspec_kw={"width_ratios": (1.0, 1.3)})
    ax_map, ax_err = axes
    run.plot(ax=ax_map, legend=None, title="the path (blue) and the run (yellow)")
    log = run.log[~run.log["stop"]]
    _zoom_on_run(ax_map, run, log)
    err = 1000 * cross_track(log[["x", "y"]].to_numpy(), run.path)
    ax_err.plot(_distance_driven(log), err, color="tab:blue")
    ax_err.set(xlabel="distance driven [m]", ylabel="cross-track error [mm]",
               title=title or f"RMS {1e3 * run.metrics['rms_cross_track']:.1f} mm")
    ax_err.set_ylim(bottom=0.0)
    ax_err.grid(alpha=0.3)
    return axes


def _zoom_on_run(ax_map, run, log):
    """On a map, the limits around the run and its path (0.3 m margin), not the whole map."""
    if run.gridmap is not None:
        xy = np.vstack([log[["x", "y"]].to_numpy(), run.path])
        lo, hi = xy.min(axis=0) - 0.3, xy.max(axis=0) + 0.3
        ax_map.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]))


def _autoscale(ax, **kwargs):
    """Limits of ``ax`` fitted again to its artists' data, as a new plot would fit them."""
    ax.relim()
    ax.set_autoscale_on(True)
    ax.autoscale_view(**kwargs)


def update_run_error(axes, run, *, title=None):
    """Show another run on axes drawn by :func:`plot_run_error` (same map, no obstacles),
    changing only the path, the odometry, the error curve, the limits and the error's title.

    Returns the artists that changed: the odometry and the path (left), the whole error axes
    (its limits move with the error).

    Parameters
    ----------
    axes : pair of matplotlib Axes
        From :func:`plot_run_error`.
    run : Run
        A simulated run without obstacles (:func:`ppbook.simulate`).
    title : str, optional
        Title of the error panel.
    """
    from ..metrics import cross_track

    ax_map, ax_err = axes
    if getattr(run, "obstacles", ()):
        raise ValueError("update_run_error draws runs without obstacles; plot this run afresh "
                         "with plot_run_error")
    path, *points, odometry = ax_map.lines     # plot_run's order: path, [global waypoints], odometry
    run_path = np.asarray(run.path)
    path.set_data(run_path[:, 0], run_path[:, 1])
    if points and run.waypoints is not None:
        points[0].set_data(run.waypoints[:, 0], run.waypoints[:, 1])
    log = run.log
    odometry.set_data(log["x"].to_numpy(), log["y"].to_numpy())
    _autoscale(ax_map)
    log = log[~log["stop"]]
    _zoom_on_run(ax_map, run, log)
    err = 1000 * cross_track(log[["x", "y"]].to_numpy(), run.path)
    ax_err.lines[0].set_data(_distance_driven(log), err)
    ax_err.set_title(title or f"RMS {1e3 * run.metrics['rms_cross_track']:.1f} mm")
    _autoscale(ax_err)
    ax_err.set_ylim(bottom=0.0)
    return [path, *points, odometry, ax_err]


def plot_controller_errors(comparison, axes=None):
    """The trajectories of a ControllerComparison (left) beside each controller's error [mm]
    against the path it was given, over the distance driven (right).

    Parameters
    ----------
    comparison : ControllerComparison
        From :func:`ppbook.lessons.n07_pp_vs_pid.compare_controllers`.
    axes : pair of matplotlib Axes, optional
        Axes to draw on; a new 9.6 x 4.6 in figure when None.
    """
    import matplotlib.pyplot as plt

    if axes is None:
        fig, axes = plt.subplots(1, 2, figsize=(9.6, 4.6), layout="constrained",
                                 gridspec_kw={"width_ratios": (1.0, 1.25)})
    ax_map, ax_err = axes
    ref = comparison.reference
    ax_map.plot(ref[:, 0], ref[:, 1], color="0.6", lw=4, alpha=0.5)
    wp = comparison.waypoints
    ax_map.plot(wp[:, 0], wp[:, 1], "o", color="red", ms=5)
    styles = ["-", "--", "-."]
    for k, (xy, (distance, err), label) in enumerate(_controller_curves(comparison)):
        line, = ax_map.plot(xy[:, 0], xy[:, 1], styles[k % 3], lw=1.8)
        ax_err.plot(distance, err, styles[k % 3], color=line.get_color(), label=label)
    ax_map.set_aspect("equal")
    ax_map.set(xlabel="x [m]", ylabel="y [m]", title="trajectories (red: the PID's goals)")
    ax_err.set(xlabel="distance driven [m]", ylabel="error against its own path [mm]",
               title="error along the run")
    ax_err.set_ylim(bottom=0.0)
    ax_err.grid(alpha=0.3)
    legend_outside(ax_err, where="below", ncol=1, fontsize="small")
    return axes


def _controller_curves(comparison):
    """Per run of a ControllerComparison: (trajectory (n, 2) [m], (distance driven [m], error
    [mm]), legend label)."""
    from ..metrics import cross_track

    out = []
    for label, run in comparison.runs.items():
        log = run.log[~run.log["stop"]]
        xy = log[["x", "y"]].to_numpy()
        err = 1000 * cross_track(xy, comparison.given.get(label, comparison.reference))
        row = comparison.table.loc[label]
        out.append((xy, (_distance_driven(log), err),
                    f"{label}: {row['time to goal [s]']:.1f} s, RMS {row['RMS [mm]']:.0f} mm"))
    return out


def update_controller_errors(axes, comparison):
    """Show another comparison of the same controllers on axes drawn by
    :func:`plot_controller_errors`, changing only the curves, the legend and the limits.

    Parameters
    ----------
    axes : pair of matplotlib Axes
        From :func:`plot_controller_errors`.
    comparison : ControllerComparison
        Same path, same controllers.
    """
    ax_map, ax_err = axes
    ref, wp = comparison.reference, comparison.waypoints
    ax_map.lines[0].set_data(ref[:, 0], ref[:, 1])
    ax_map.lines[1].set_data(wp[:, 0], wp[:, 1])
    texts = ax_err.get_legend().get_texts()
    for k, (xy, (distance, err), label) in enumerate(_controller_curves(comparison)):
        ax_map.lines[2 + k].set_data(xy[:, 0], xy[:, 1])
        ax_err.lines[k].set_data(distance, err)
        ax_err.lines[k].set_label(label)
        texts[k].set_text(label)
    for ax in axes:
        _autoscale(ax)
    ax_err.set_ylim(bottom=0.0)
    return axes


def plot_saturation(study, axes=None):
    """Seed section 5.6: ω against the distance driven at the smallest L with the Burger's limit
    ±ω_max marked (left), and the saturated share over L with each law's bound L = 2g/ω_max
    marked (right).

    Parameters
    ----------
    study : SaturationStudy
        From :func:`ppbook.lessons.n05_pure_pursuit_derivation.saturation_study`.
    axes : pair of matplotlib Axes, optional
        Axes to draw on; a new 9.6 x 3.8 in figure when None.
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(9.6, 3.8), layout="constrained")
    ax_w, ax_s = axes
    t = study.table
    smallest = float(t["L [m]"].min())
    for law, rows in t.groupby("law", sort=False):
        colour = LAW_COLOURS.get(law, "k")
        run = study.runs[(law, smallest)]
        log = run.log[~run.log["stop"]]
        ax_w.plot(_distance_driven(log), log["w"], color=colour, lw=1.2, label=f"{law} law, commanded")
        ax_s.plot(rows["L [m]"], rows["saturated [%]"], "o-", color=colour, label=f"{law} law")
        bound = float(rows["bound 2g/w_max [m]"].iat[0])
        ax_s.axvline(bound, color=colour, ls="--", lw=1.0)
        ax_s.annotate(f"L = 2g/ω_max\n= {bound:.3f} m", (bound, 1.0), xycoords=("data", "axes fraction"),
                      xytext=(4, -4), textcoords="offset points", va="top", fontsize="small", color=colour)
    for sign in (1, -1):
        ax_w.axhline(sign * study.w_max, color="k", ls=":", lw=1.2,
                     label=f"±ω_max = {study.w_max:g} rad/s" if sign == 1 else None)
    ax_w.set(xlabel="distance driven [m]", ylabel="ω [rad/s]",
             title=f"ω at L = {smallest:g} m, v = {study.speed:g} m/s")
    ax_s.set(xscale="log", xlabel="L [m]", ylabel="saturated ticks [%]", title="saturation over L")
    legend_outside(ax_w, where="below", ncol=2, fontsize="small")
    legend_outside(ax_s, where="below", ncol=2, fontsize="small")
    return axes
