"""Notebook 04's measurements: the replanner's modes on one and two obstacles, the mode-2
segment length, the adaptive L of section 5.7, the detection rule, and the findings.

Every function simulates with :func:`ppbook.simulate` (``replan=True``) and returns Runs or a
tidy DataFrame; :func:`findings_04` turns them into the notebook's findings table, and
``tests/test_replan_studies.py`` asserts its verdicts.
"""

from __future__ import annotations

import math

import numpy as np

from .findings import Finding, verdict

#: the walkthrough's straight path [m] (8 m along x, the seed's 60 points per metre)
STRAIGHT = ((0.0, 0.0), (8.0, 0.0))
#: metrics every table here reports
COLUMNS = ("stop_reason", "reached_goal", "collided", "obstacles_avoided", "time_to_goal",
           "path_length_driven", "max_deviation_original", "min_clearance", "w_sign_reversals")


def straight_path(points_per_m: float = 60.0) -> np.ndarray:
    """The 8 m straight local path of the walkthrough (seed interpolator, 60 points/m).

    Parameters
    ----------
    points_per_m : float
        Local waypoints per metre [1/m] (the seed's ``escala_npoints``).
    """
    from .interpolation import interpolate

    return interpolate(np.array(STRAIGHT), points_per_m)


def one_box(size: float = 0.6, x: float = 4.0, offset: float = 0.0, yaw: float = 0.0):
    """A square box of side ``size`` [m] across the straight path at ``x`` [m], ``offset`` [m] to
    the left of it.

    Parameters
    ----------
    size : float
        Side [m].
    x : float
        Centre's distance [m] along the path.
    offset : float
        Centre's distance [m] to the left of the path (negative: to the right).
    yaw : float
        Rotation [rad] of the box about its centre.
    """
    from .world import Box

    return Box((x, offset), (size, size), yaw=yaw)


def two_boxes(gap: float = 2.5, size: float = 0.4):
    """Two boxes on the straight path, ``gap`` [m] apart centre to centre (figure 4.16).

    Parameters
    ----------
    gap : float
        Centre-to-centre distance [m]; the first box is at x = 3 m.
    size : float
        Side [m] of each square box.
    """
    return (one_box(size, 3.0), one_box(size, 3.0 + gap))


def avoid(obstacles, path=None, **params):
    """One replanning run on ``path`` (default the straight path) with ``obstacles``.

    Parameters
    ----------
    obstacles : iterable of ppbook.world.Box or ppbook.world.Cylinder
        The obstacles unknown to the planner.
    path : array_like (N, 2) or Plan, optional
        Local path [m]; default :func:`straight_path` ().
    **params
        Passed to :func:`ppbook.simulate` (any parameter name, e.g. ``mode2_segment_length``).
    """
    from .sim import simulate

    return simulate(straight_path() if path is None else path, obstacles=tuple(obstacles),
                    replan=True, **params)


def _row(run, **labels) -> dict:
    m = run.metrics
    return {**labels, **{k: m[k] for k in COLUMNS}}


def events_at(run, event: str):
    """The rows of ``run.events`` of one kind (``"mode1"``, ``"mode2"``, ``"mode3"``, ...).

    Parameters
    ----------
    run : ppbook.sim.Run
        A replanning run.
    event : str
        The event kind (:attr:`ppbook.sim.Run.events`).
    """
    return run.events[run.events["event"] == event]


def segment_length_study(lengths=(0.25, 0.5, 1.0, 1.5, 2.0, 3.0), obstacles=None):
    """Outcome per mode-2 segment length [m] (seed ``longitud_tramos_modo_2``, section 4.2.13).

    Default obstacles: a 1.5 m x 0.5 m box across the straight path. Returns a DataFrame, one
    row per length.

    Parameters
    ----------
    lengths : sequence of float
        Mode-2 segment lengths [m] to try.
    obstacles : iterable of Box / Cylinder, optional
        The obstacles; the default box when None.
    """
    import pandas as pd

    from .world import Box

    obstacles = (Box((4.0, 0.0), (1.5, 0.5)),) if obstacles is None else tuple(obstacles)
    rows = [_row(avoid(obstacles, mode2_segment_length=L), mode2_segment_length=L)
            for L in lengths]
    return pd.DataFrame(rows)


def lookahead_study(obstacles=None, laws=("seed", "textbook")):
    """The adaptive L of section 5.7 on and off, and the release of a passed held target, for
    both laws (seed supply). Returns a DataFrame, one row per (law, adaptive, release).

    Parameters
    ----------
    obstacles : iterable of Box / Cylinder, optional
        The obstacles; :func:`one_box` () when None.
    laws : sequence of {"seed", "textbook"}
        Control laws to compare.
    """
    import pandas as pd

    obstacles = (one_box(),) if obstacles is None else tuple(obstacles)
    rows = []
    for law in laws:
        for adaptive in (True, False):
            for release in ("replan", "never"):
                run = avoid(obstacles, law=law, adaptive_lookahead=adaptive,
                            release_passed_target=release)
                log = run.log[~run.log["stop"]]
                rows.append(_row(run, law=law, adaptive_lookahead=adaptive,
                                 release_passed_target=release,
                                 max_abs_w=float(np.abs(log["w"]).max())))
    return pd.DataFrame(rows)


def detection_study(offsets=(0.0, 0.1, 0.2, 0.25, 0.3, 0.35), size=0.4):
    """The seed's detection rule against ppbook's footprint rule for a box whose centre is
    ``offset`` [m] to the side of the path (its edge ``offset - size/2`` from the path line),
    with the collision monitor off so that only detection decides. One row per (rule, offset).

    Parameters
    ----------
    offsets : sequence of float
        Box centre's distance [m] to the left of the path.
    size : float
        Side [m] of the square box.
    """
    import pandas as pd

    rows = []
    for rule in ("seed", "footprint"):
        for off in offsets:
            run = avoid([one_box(size, offset=off)], detection=rule, collision_monitor=False)
            rows.append(_row(run, detection=rule, offset=off, edge_from_path=off - size / 2,
                             replans=run.metrics["replans"]))
    return pd.DataFrame(rows)


def tolerance_slip(tolerances=(0.004, 0.01, 0.05), points_per_m: float = 60.0):
    """A 3 mm cylinder midway between two waypoints against the seed rule's tolerance [m]
    (monitor off): below half the waypoint spacing it is not seen. One row per tolerance.

    Parameters
    ----------
    tolerances : sequence of float
        The seed rule's ``detect_tolerance`` values [m].
    points_per_m : float
        Waypoint density [1/m] of the straight path and of the replanner's interpolation; the
        cylinder sits midway between the two waypoints around x = 4 m.
    """
    import warnings

    import pandas as pd

    from .world import Cylinder

    thin = [Cylinder((4.0 + 0.5 / points_per_m, 0.0), 0.003)]
    rows = []
    for tol in tolerances:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            run = avoid(thin, straight_path(points_per_m), detection="seed",
                        detect_tolerance=tol, collision_monitor=False, points_per_m=points_per_m)
        rows.append(_row(run, detect_tolerance=tol, half_spacing=0.5 / points_per_m,
                         replans=run.metrics["replans"]))
    return pd.DataFrame(rows)


def findings_04(walk=None, pair=None, segments=None, lookahead=None, detection=None, slip=None):
    """Notebook 04's findings (seed sections 4.2.9-4.2.13 and 5.7), from the studies above
    (each computed here when not given).

    Parameters
    ----------
    walk : ppbook.sim.Run, optional
        :func:`avoid` on :func:`one_box` ().
    pair : ppbook.sim.Run, optional
        :func:`avoid` on :func:`two_boxes` ().
    segments : pandas.DataFrame, optional
        :func:`segment_length_study` ().
    lookahead : pandas.DataFrame, optional
        :func:`lookahead_study` ().
    detection : pandas.DataFrame, optional
        :func:`detection_study` () (its grazing rows assume the default 0.4 m box).
    slip : pandas.DataFrame, optional
        :func:`tolerance_slip` ().
    """
    walk = avoid([one_box()]) if walk is None else walk
    pair = avoid(two_boxes()) if pair is None else pair
    segments = segment_length_study() if segments is None else segments
    lookahead = lookahead_study() if lookahead is None else lookahead
    detection = detection_study() if detection is None else detection
    slip = tolerance_slip() if slip is None else slip
    out = []

    m = walk.metrics
    kinds = walk.events["event"].tolist()
    ret = events_at(walk, "mode3")
    back = int(ret["return_index"].iloc[0]) if len(ret) else -1
    past = back >= 0 and walk.path[back, 0] > walk.obstacles[0].center[0]
    ok = m["reached_goal"] and not m["collided"] and "mode1" in kinds and past
    out.append(Finding("4.2.9-4.2.10", "modes 1, 2 and 3 take the robot round one obstacle and back "
                       "onto the original path past it",
                       f"{m['stop_reason']}, modes {'→'.join(k for k in kinds if k.startswith('mode'))}, "
                       f"return index {back}, min clearance {m['min_clearance']:.2f} m",
                       verdict(ok)))
    p = pair.metrics
    out.append(Finding("4.2.10, fig. 4.16", "two obstacles one after the other are avoided in one mission",
                       f"{p['stop_reason']}, {p['obstacles_avoided']} avoided, collided "
                       f"{p['collided']}", verdict(p["reached_goal"] and p["obstacles_avoided"] == 2)))

    ok_rows = segments[segments["reached_goal"]]
    short, long_ = segments.iloc[0], segments.iloc[-1]
    middle = ok_rows.iloc[len(ok_rows) // 2] if len(ok_rows) else None
    curvier = middle is not None and short["w_sign_reversals"] > middle["w_sign_reversals"]
    good = curvier and not short["reached_goal"] and not long_["reached_goal"]
    out.append(Finding("4.2.13", "a short mode-2 segment makes the detour curvier and at the extreme "
                       "fails; a long one straighter and at the extreme loses the path",
                       f"{short['mode2_segment_length']} m: {short['w_sign_reversals']} w reversals, "
                       f"{short['stop_reason']}; {long_['mode2_segment_length']} m: "
                       f"{long_['stop_reason']} (deviation {long_['max_deviation_original']:.1f} m); "
                       + (f"{middle['mode2_segment_length']} m: {middle['w_sign_reversals']} reversals; "
                          if middle is not None else "")
                       + f"goal reached for {', '.join(f'{v:g}' for v in ok_rows['mode2_segment_length'])} m",
                       verdict(good, bool(len(ok_rows)))))

    lk = lookahead.set_index(["law", "adaptive_lookahead", "release_passed_target"])
    seed_on, seed_off = lk.loc[("seed", True, "replan")], lk.loc[("seed", False, "replan")]
    tb_on, tb_off = lk.loc[("textbook", True, "replan")], lk.loc[("textbook", False, "replan")]
    tb_never = lk.loc[("textbook", True, "never")]
    tb_never_off = lk.loc[("textbook", False, "never")]
    calmer = tb_on["w_sign_reversals"] < tb_off["w_sign_reversals"]
    same_seed = (seed_on["stop_reason"] == seed_off["stop_reason"]
                 and abs(seed_on["time_to_goal"] - seed_off["time_to_goal"]) < 1.0)
    out.append(Finding("5.7", "the adaptive L (larger in modes 1 and 3, smaller in mode 2) makes "
                       "replanning more robust than a constant L",
                       f"seed law: {seed_on['stop_reason']} in {seed_on['time_to_goal']:.1f} s adaptive, "
                       f"{seed_off['stop_reason']} in {seed_off['time_to_goal']:.1f} s constant; textbook "
                       f"law: {tb_on['w_sign_reversals']} against {tb_off['w_sign_reversals']} w "
                       f"reversals; with the seed's held target the adaptive L ends "
                       f"{tb_never['stop_reason']}, the constant L {tb_never_off['stop_reason']}",
                       verdict(bool(calmer) and not same_seed and bool(tb_never["reached_goal"]),
                               bool(calmer))))
    out.append(Finding("ppbook", "with the textbook law the seed's held target circles the first "
                       "mode-1 waypoint; releasing a passed target fixes it",
                       f"held: {tb_never['stop_reason']}; released: {tb_on['stop_reason']} in "
                       f"{tb_on['time_to_goal']:.1f} s",
                       verdict(not tb_never["reached_goal"] and bool(tb_on["reached_goal"]))))

    from .robot import RobotParams

    half_width = 0.5 * RobotParams().footprint_width
    d = detection.set_index(["detection", "offset"])
    edges = detection.groupby("offset")["edge_from_path"].first()
    grazing = [o for o, e in edges.items() if 0 < e < half_width]   # edge inside the half-width
    seed_hit = [bool(d.loc[("seed", o), "collided"]) for o in grazing]
    ours_ok = [bool(d.loc[("footprint", o), "reached_goal"]) for o in grazing]
    out.append(Finding("4.2.1", "the seed's rule (scan point on a waypoint) sees every obstacle in "
                       "the robot's way",
                       f"box edge {', '.join(f'{edges[o]:.2f}' for o in grazing)} m off the path: seed rule "
                       f"collided {sum(seed_hit)}/{len(grazing)}, footprint rule reached the goal "
                       f"{sum(ours_ok)}/{len(grazing)}",
                       verdict(not any(seed_hit))))
    s = slip.sort_values("detect_tolerance")
    below = s[s["detect_tolerance"] < s["half_spacing"]]
    above = s[s["detect_tolerance"] >= s["half_spacing"]]
    slips = bool(len(below)) and bool(below["collided"].all()) and bool(above["replans"].gt(0).all())
    out.append(Finding("ppbook", "a detection tolerance below half the waypoint spacing lets an "
                       "obstacle slip between waypoints",
                       f"half spacing {s['half_spacing'].iloc[0] * 1000:.1f} mm; collided at "
                       f"{', '.join(f'{v * 1000:g}' for v in below['detect_tolerance'])} mm, seen at "
                       f"{', '.join(f'{v * 1000:g}' for v in above['detect_tolerance'])} mm",
                       verdict(slips)))
    return out


__all__ = ["straight_path", "one_box", "two_boxes", "avoid", "events_at", "segment_length_study",
           "lookahead_study", "detection_study", "tolerance_slip", "findings_04"]
