"""Explorers of pure pursuit's geometry, laws and the PID comparison (notebooks 05 and 07).

Each callback is one ppbook compute call plus one plot call; the same compute functions
(:func:`ppbook.analysis.pursuit_geometry`, :func:`ppbook.simulate`,
:func:`ppbook.lessons.n07_pp_vs_pid.compare_controllers`) are called in plain notebook cells and
in pytest. The law and gains explorers draw the error against the distance driven beside the map,
where a slider's effect shows even when the trajectories on the map barely move.
"""

from __future__ import annotations

import functools
import math

from ..controllers import GoToGoalParams, PurePursuitParams
from ..robot import RobotParams
from ._common import dropdown as _dropdown
from ._common import explorer, float_slider, kept_view, replotted_view


def geometry_explorer(bearing_deg=35.0, lookahead=0.2, *, height=None):
    """Figure 5.3 live: the target's bearing [deg] and L [m] -> the arc and κ = 2y/L².

    Seed section 5.2.

    Parameters
    ----------
    bearing_deg : float
        Bearing of the target from the robot's heading [deg].
    lookahead : float
        Lookahead distance L [m].
    height : str
        CSS minimum height of the explorer's figure area.
    """
    from ..analysis import pursuit_geometry
    from ..plots.analysis import GEOMETRY_FIGSIZE, GEOMETRY_POSITION

    def plot(ax, g):
        ax.set_position(GEOMETRY_POSITION)     # as g.plot() places it in a figure of its own
        g.plot(ax)

    show = replotted_view(plot, figsize=GEOMETRY_FIGSIZE)

    def draw(bearing_deg, lookahead):
        g = pursuit_geometry(math.radians(bearing_deg), lookahead)
        print(f"target (x, y) = ({g.target[0]:.3f}, {g.target[1]:.3f}) m   "
              f"κ = 2y/L² = {g.curvature:.3f} 1/m   r = {g.radius:.3f} m   "
              f"w = v·κ = {RobotParams.max_speed * g.curvature:.3f} rad/s at "
              f"{RobotParams.max_speed:g} m/s")
        return show(g)

    controls = {
        "bearing_deg": float_slider(bearing_deg, -170.0, 170.0, 5.0, "target bearing [deg]",
                                    readout_format=".0f"),
        "lookahead": float_slider(lookahead, 0.05, 1.0, 0.01, "L [m]"),
    }
    return explorer(draw, controls, height=height)


def law_explorer(path, *, gridmap=None, lookahead=0.2, speed=PurePursuitParams.speed_normal,
                 law="seed", target="seed", start_pose=None, height=None):
    """Simulate pure pursuit on ``path`` with sliders for L [m], speed [m/s], law and supply.

    Each redraw is ``simulate(path, gridmap=gridmap, lookahead=L, speed_normal=speed, law=law,
    target=target)`` (kept per setting) shown as :func:`ppbook.plots.analysis.plot_run_error`
    (the run on the map beside its cross-track error [mm] against the distance driven), titled
    with time and RMS, on a kept figure (:func:`run_error_view`).
    ``path`` is local waypoints (N, 2) or a Plan; ``gridmap`` is drawn under the run and used for
    collisions and clearance. The speed slider reaches 0.30 m/s, above the Burger's 0.22 m/s:
    there the command saturates (``Robot.max_speed``). Seed sections 5.4–5.6.

    Parameters
    ----------
    path : array_like (N, 2) or Plan
        Local waypoints [m] or a plan.
    gridmap : GridMap, optional
        Map drawn under the run and used for collisions.
    lookahead : float
        Lookahead distance L [m].
    speed : float
        ``speed_normal`` [m/s].
    law : {"textbook", "seed"}
        ω = v·2y/L² (Coulter) or ω = 2y/L² (the seed's node).
    target : str
        Initial waypoint supply.
    start_pose : (x, y, yaw), optional
        Start pose [m, m, rad] (the path's start when None).
    height : str or None
        CSS height of the explorer's figure area (None: the figure's own size).
    """
    from ..controllers import LAWS, TARGETS
    from ..sim import simulate

    @functools.lru_cache(maxsize=64)
    def simulated(lookahead, speed, law, target):
        """The run of one setting, simulated once (a slider moved back only re-draws)."""
        return simulate(path, start_pose=start_pose, gridmap=gridmap, lookahead=lookahead,
                        speed_normal=speed, law=law, target=target)

    show = run_error_view()

    def draw(lookahead, speed, law, target):
        run = simulated(lookahead, speed, law, target)
        m = run.metrics
        time = f"{m['time_to_goal']:.1f} s" if m["reached_goal"] else f"not finished ({m['stop_reason']})"
        return show(run, f"L = {lookahead:.2f} m, {law} law, {target} supply: {time}, "
                         f"RMS {1e3 * m['rms_cross_track']:.1f} mm")

    controls = {
        "lookahead": float_slider(lookahead, 0.05, 1.5, 0.01, "L [m]"),
        "speed": float_slider(speed, 0.02, 0.30, 0.01, "speed_normal [m/s]"),
        "law": _dropdown(LAWS, law, "law"),
        "target": _dropdown(TARGETS, target, "waypoint supply"),
    }
    return explorer(draw, controls, height=height)


def gains_explorer(waypoints, *, lookahead=0.2, kp=GoToGoalParams.kp, ka=GoToGoalParams.ka,
                   kb=GoToGoalParams.kb, local=None, height=None):
    """Pure pursuit's L against the go-to-goal PID's kP, kA, kB on the same path (seed 5.11).

    The PID's gains are rates: v = kP·ρ [m/s] for a distance ρ [m], w = kA·α + kB·β [rad/s]
    for angles α, β [rad], so kP, kA and kB are in 1/s. Each redraw is
    ``compare_controllers(...)`` (kept per setting) shown as its ``plot_errors()`` (drawn once,
    then updated in place, :func:`ppbook.plots.analysis.update_controller_errors`): the
    trajectories beside each controller's error against the distance driven.

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m] (the PID's goals).
    lookahead : float
        Lookahead distance L [m].
    kp, ka, kb : float
        Go-to-goal gains (diff_drive's defaults 3, 8, -1.5).
    local : array_like (M, 2), optional
        Local path pure pursuit follows [m].
    height : str or None
        CSS height of the explorer's figure area (None: the figure's own size).
    """
    from ..lessons.n07_pp_vs_pid import compare_controllers
    from ..plots.analysis import update_controller_errors

    @functools.lru_cache(maxsize=64)
    def compared(lookahead, kp, ka, kb):
        """Both controllers' runs of one setting, simulated once."""
        return compare_controllers(waypoints, lookahead=lookahead, kp=kp, ka=ka, kb=kb,
                                   local=local)

    def moving(fig):                 # the curves on the map, the whole error panel (its limits)
        ax_map, ax_err = fig.axes[:2]
        return [*ax_map.lines[2:], ax_err]

    def plot(fig, comparison):
        axes = fig.subplots(1, 2, gridspec_kw={"width_ratios": (1.0, 1.25)})
        comparison.plot_errors(axes)
        return moving(fig)

    def update(fig, comparison):
        update_controller_errors(fig.axes[:2], comparison)
        return moving(fig)

    show = kept_view(plot, update, figsize=(9.6, 4.6), layout="constrained")

    def draw(lookahead, kp, ka, kb):
        return show(compared(lookahead, kp, ka, kb))

    controls = {
        "lookahead": float_slider(lookahead, 0.05, 1.5, 0.01, "L [m]"),
        "kp": float_slider(kp, 0.1, 10.0, 0.1, "kP [1/s]", readout_format=".1f"),
        "ka": float_slider(ka, 0.5, 20.0, 0.5, "kA [1/s]", readout_format=".1f"),
        "kb": float_slider(kb, -8.0, 0.0, 0.1, "kB [1/s]", readout_format=".1f"),
    }
    return explorer(draw, controls, height=height)


def run_error_view(figsize=(9.6, 4.0), width_ratios=(1.0, 1.3)):
    """``show(run, title=None, suptitle=None) -> Figure``: a run on its path beside its error
    (:func:`ppbook.plots.analysis.plot_run_error`) on a kept figure, updated in place on later
    calls (:func:`~ppbook.plots.analysis.update_run_error`): the map is drawn once, only the
    odometry, the error panel and the titles are drawn again.

    Parameters
    ----------
    figsize : (float, float)
        Figure size [in].
    width_ratios : (float, float)
        Widths of the map and the error panel.
    """
    from ..plots.analysis import plot_run_error, update_run_error

    def titled(fig, moving, suptitle):
        if suptitle is None:
            return moving
        fig.suptitle(suptitle, fontsize=10)
        return [*moving, fig._suptitle]

    def plot(fig, run, title=None, suptitle=None):
        axes = fig.subplots(1, 2, gridspec_kw={"width_ratios": width_ratios})
        plot_run_error(run, axes, title=title)
        return titled(fig, [*axes[0].lines, axes[1]], suptitle)

    def update(fig, run, title=None, suptitle=None):
        return titled(fig, update_run_error(fig.axes[:2], run, title=title), suptitle)

    return kept_view(plot, update, figsize=figsize, layout="constrained")


__all__ = ["gains_explorer", "geometry_explorer", "law_explorer", "run_error_view"]
