"""The seed's experiments on the built-in maps (chapters 6 and 7), named and reproducible.

The seed describes its Gazebo tests in words (its figures are not available): on the
alternative map 1 a path with two obstacles (6.1.1) and a row of obstacles (6.1.2); on the
office map 2 one obstacle (6.2.1) and consecutive obstacles (6.2.2); on the default map a run
without obstacle (7.1) and one with an obstacle, whose controller response shows the mode
transitions (7.2: detection at 25 s, mode 2 at 45 s, return at 70 s). Each is an
:class:`Experiment` (map, start, goal, obstacles) made from a placement rule stated in its
``how`` field: obstacles are put at an arc length along the planned path (Lazy Theta* on the
seed's costmap, interpolated with the seed's interpolator), turned to the path's heading and
optionally shifted across it, so the described situation happens whatever the exact plan.

>>> import ppbook as pp
>>> "alt1_test1" in pp.list_experiments()
True
>>> len(pp.get_experiment("alt1_test1").obstacles)
2
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .errors import ParameterError, require

#: columns of :func:`experiment_table` (per strategy)
TABLE_METRICS = ("reached_goal", "collided", "stop_reason", "time_to_goal", "rms_cross_track",
                 "min_clearance", "obstacles_avoided", "path_length_driven")
#: the table's column for ``rms_cross_track``, in millimetres (metres would print as 0.00)
RMS_MM = "rms_cross_track [mm]"


@dataclass(frozen=True)
class Placement:
    """An obstacle placed relative to the planned path.

    Parameters
    ----------
    s : float
        Arc length [m] along the interpolated planned path of the obstacle's centre.
    size : (w, h) or float
        A box's side lengths [m] along and across the path, or a cylinder's radius [m].
    lateral : float
        Shift [m] of the centre to the left of the path (negative: right).
    appear_at : float or None
        Time [s] at which it appears.
    """

    s: float
    size: object
    lateral: float = 0.0
    appear_at: float | None = None

    def resolve(self, local):
        """The Box / Cylinder for the local path (M, 2) [m]."""
        from .geometry import polyline_lengths
        from .world import Box, Cylinder

        arc = polyline_lengths(local)
        require(0 <= self.s <= arc[-1], f"placement s = {self.s} m is off the path (0..{arc[-1]:.2f} m)")
        k = int(min(np.searchsorted(arc, self.s), len(local) - 2))
        p, q = local[k], local[k + 1]
        h = math.atan2(q[1] - p[1], q[0] - p[0])
        frac = (self.s - arc[k]) / max(arc[k + 1] - arc[k], 1e-12)
        c = p + frac * (q - p) + self.lateral * np.array([-math.sin(h), math.cos(h)])
        if np.ndim(self.size) == 0:
            return Cylinder(tuple(c), float(self.size), appear_at=self.appear_at)
        return Box(tuple(c), tuple(self.size), yaw=h, appear_at=self.appear_at)


@dataclass(frozen=True)
class Experiment:
    """One named experiment: a built-in map, a start and a goal, and obstacles unknown to the planner.

    Attributes
    ----------
    name : str
    section : str
        The seed's section it reproduces.
    description : str
        The situation the seed describes.
    how : str
        How start, goal and obstacles were chosen.
    map : str
        Built-in map name (:func:`ppbook.list_maps`).
    start, goal : (x, y)
        [m].
    obstacles : tuple of Box / Cylinder
        Resolved from the placements on the planned path.
    params : tuple of (name, value)
        Parameters every run of this experiment uses (overridable in :meth:`run`).
    placements : tuple of Placement
        The placement rules the obstacles were resolved from.
    """

    name: str
    section: str
    description: str
    how: str
    map: str
    start: tuple
    goal: tuple
    obstacles: tuple = ()
    params: tuple = ()
    placements: tuple = ()
    _plan: object = field(default=None, repr=False, compare=False, hash=False)

    @property
    def gridmap(self):
        """The experiment's GridMap (loaded once per map)."""
        return _gridmap(self.map)

    @property
    def plan(self):
        """The Lazy Theta* plan on the seed's costmap (computed once)."""
        return self._plan

    def scenario(self, strategy: str = "modes"):
        """The same mission as a :class:`ppbook.scenario.Scenario` (for sweeps and the command
        line): map, start, goal, the resolved obstacles, the replanner with ``strategy``."""
        from .scenario import Scenario

        params = dict(self.params)
        if self.obstacles:
            params.setdefault("strategy", strategy)
        return Scenario(self.name, map=self.map, start=self.start, goal=self.goal,
                        obstacles=self.obstacles, replan=bool(self.obstacles), params=params,
                        description=f"seed {self.section}: {self.description}")

    def run(self, strategy: str = "modes", **params):
        """Simulate the experiment with the replanner (``strategy`` "modes" or "costmap"), or
        without obstacles and replanner when the experiment has none. Returns the Run.

        Parameters
        ----------
        strategy : {"modes", "costmap"}
            The replanning strategy.
        **params
            Any :func:`ppbook.simulate` parameter by name (unknown names are refused there).
        """
        from .sim import simulate

        kw = {**dict(self.params), **params}
        if self.obstacles:
            kw.setdefault("replan", True)
            kw.setdefault("strategy", strategy)
        return simulate(self.plan, gridmap=self.gridmap, obstacles=self.obstacles, **kw)


@lru_cache(maxsize=None)
def _gridmap(name):
    from .maps import load_map

    return load_map(name)


#: the experiments: name -> (section, description, how, map, start, goal, placements, params)
_SPECS = {
    "alt1_test1": (
        "6.1.1", "alternative map 1: a path on which two obstacles are placed that interfere",
        "start and goal in opposite corners of the open area so the plan has one long diagonal; "
        "two 0.4 m boxes on it, 3.8 m and 9.0 m along the path, far enough apart that the robot "
        "has rejoined the path before it sees the second",
        "alt1", (-4.5, -4.5), (4.5, 4.5), (Placement(3.8, (0.4, 0.4)), Placement(9.0, (0.4, 0.4))), ()),
    "alt1_test2": (
        "6.1.2", "alternative map 1: a series of obstacles one behind another obstructing a "
        "longer stretch of the path",
        "the same start and goal; three 0.4 m boxes in a row on the diagonal, 0.6 m apart "
        "(5.0, 5.6, 6.2 m along the path): 1.6 m of path blocked",
        "alt1", (-4.5, -4.5), (4.5, 4.5),
        (Placement(5.0, (0.4, 0.4)), Placement(5.6, (0.4, 0.4)), Placement(6.2, (0.4, 0.4))), ()),
    "alt2_test1": (
        "6.2.1", "alternative map 2 (an office without furniture): one obstacle on the path",
        "from the north-middle room to the south-middle one through the corridor; a 0.4 m box in "
        "the north room, 3.0 m along the path, where the room leaves space on both sides",
        "alt2", (-2.5, 6.0), (2.5, -6.0), (Placement(3.0, (0.4, 0.4)),), ()),
    "alt2_test2": (
        "6.2.2", "alternative map 2: consecutive obstacles interfering with the path",
        "the same start and goal; in the south room, a 0.4 m box on the path 10.0 m along it and "
        "a second one 0.9 m further and 0.35 m to the left, so the robot meets the second while "
        "it is still going round the first",
        "alt2", (-2.5, 6.0), (2.5, -6.0),
        (Placement(10.0, (0.4, 0.4)), Placement(10.9, (0.4, 0.4), lateral=0.35)), ()),
    "alt2_corridor": (
        "6.2", "alternative map 2: an obstacle in the 2 m corridor (not in the seed; the office's "
        "narrow part)",
        "the same start and goal; a 0.3 m box in the corridor, 6.7 m along the path",
        "alt2", (-2.5, 6.0), (2.5, -6.0), (Placement(6.7, (0.3, 0.3)),), ()),
    "default_no_obstacle": (
        "7.1", "default map: the planned path followed without obstacle",
        "a long plan across the default map (two straight stretches, 13 m), no obstacle",
        "default", (-2.0, -3.0), (6.0, 7.5), (), ()),
    "default_obstacle": (
        "7.2", "default map: the same path with an obstacle; detection at 25 s, mode 2 at 45 s, "
        "return at 70 s in the seed's figure 7.2.2",
        "the same path; a 0.5 m box centred 7.0 m along it, so its face is 1.3 m ahead (the "
        "detection distance) after about 25 s at 0.22 m/s, as in the seed",
        "default", (-2.0, -3.0), (6.0, 7.5), (Placement(7.0, (0.5, 0.5)),), ()),
    "alt1_segment_length": (
        "4.2.13", "figure 4.17: a badly chosen mode-2 segment length leaves the robot lost",
        "alternative map 1's row of three boxes (test 2) moved 2 m further along the diagonal "
        "(7.0, 7.6, 8.2 m), where the wall x = 3 m and the wall y = 3.1 m close in on the "
        "diversion; run with several mode2_segment_length values (segment_length_study)",
        "alt1", (-4.5, -4.5), (4.5, 4.5),
        (Placement(7.0, (0.4, 0.4)), Placement(7.6, (0.4, 0.4)), Placement(8.2, (0.4, 0.4))), ()),
}


def overview():
    """Every named experiment: seed section, map, start, goal, obstacles, what it reproduces and
    how it was placed (a DataFrame)."""
    import pandas as pd

    rows = {}
    for name in list_experiments():
        e = get_experiment(name)
        rows[name] = {"section": e.section, "map": e.map, "start": e.start, "goal": e.goal,
                      "obstacles": len(e.obstacles), "situation": e.description, "how": e.how}
    return pd.DataFrame(rows).T


def list_experiments() -> list[str]:
    """Names of the named experiments (:func:`get_experiment`)."""
    return list(_SPECS)


@lru_cache(maxsize=None)
def get_experiment(name: str) -> Experiment:
    """The named experiment (frozen; planned once). ``name`` from :func:`list_experiments`."""
    if name not in _SPECS:
        raise ParameterError(f"unknown experiment {name!r}; choose one of {list_experiments()}")
    from .costmap import seed_costmap
    from .interpolation import interpolate
    from .planning import plan as make_plan

    section, description, how, map_name, start, goal, placements, params = _SPECS[name]
    plan = make_plan(seed_costmap(_gridmap(map_name)), start, goal)
    local = np.asarray(interpolate(plan.waypoints), dtype=float)
    obstacles = tuple(p.resolve(local) for p in placements)
    return Experiment(name, section, description, how, map_name, tuple(start), tuple(goal),
                      obstacles, tuple(params), tuple(placements), plan)


def variant(name: str, s=None, size=None, lateral=None) -> Experiment:
    """Experiment ``name`` with its first obstacle moved, resized or shifted (None keeps each).

    Parameters
    ----------
    name : str
        A named experiment (:func:`list_experiments`).
    s : float, optional
        Arc length [m] along the planned path of the obstacle's centre.
    size : float, optional
        Side [m] of the (square) box.
    lateral : float, optional
        Shift [m] to the left of the path.
    """
    from dataclasses import replace

    from .interpolation import interpolate

    exp = get_experiment(name)
    require(len(exp.placements) >= 1, f"experiment {name!r} has no obstacle to move")
    first = exp.placements[0]
    moved = Placement(first.s if s is None else float(s),
                      first.size if size is None else (float(size), float(size)),
                      first.lateral if lateral is None else float(lateral), first.appear_at)
    local = np.asarray(interpolate(exp.plan.waypoints), dtype=float)
    placements = (moved, *exp.placements[1:])
    return replace(exp, obstacles=tuple(p.resolve(local) for p in placements), placements=placements)


# --------------------------------------------------------------------------- tables and studies


def _row(run) -> dict:
    m = run.metrics
    row = {(RMS_MM if k == "rms_cross_track" else k): m[k] for k in TABLE_METRICS}
    row[RMS_MM] = 1e3 * row[RMS_MM]
    return row | {"obstacles": len(run.obstacles)}


@dataclass(frozen=True, eq=False)
class ExperimentTable:
    """Every experiment run with both strategies (:func:`experiment_table`).

    Attributes
    ----------
    table : pandas.DataFrame
        Index: experiment name; columns a MultiIndex (strategy, metric) with the metrics of
        :data:`TABLE_METRICS` [s, m; the RMS cross-track error in mm] and ``obstacles``.
    runs : dict
        (name, strategy) -> Run.
    """

    table: object
    runs: dict

    def summary(self):
        """The two strategies side by side: success, time [s], path length [m], minimum
        clearance [m] (columns (metric, strategy))."""
        cols = ["reached_goal", "stop_reason", "time_to_goal", "path_length_driven", "min_clearance",
                "obstacles_avoided"]
        t = self.table.swaplevel(axis=1)
        strategies = list(dict.fromkeys(self.table.columns.get_level_values(0)))
        return t[[(c, s) for c in cols for s in strategies]]

    def plot(self, name, axes=None):
        """The two strategies' runs of experiment ``name`` side by side (figure 4.12 each)."""
        import matplotlib.pyplot as plt

        from .plots.replanner import plot_avoidance

        strategies = [s for (n, s) in self.runs if n == name]
        if axes is None:
            _, axes = plt.subplots(1, len(strategies), figsize=(6.5 * len(strategies), 5.2),
                                   layout="constrained", squeeze=False)
            axes = axes[0]
        for ax, s in zip(axes, strategies):
            run = self.runs[(name, s)]
            m = run.metrics
            plot_avoidance(run, ax=ax, legend=ax is axes[-1],
                           title=f"{name}, {s}: {m['stop_reason']}, {m['obstacles_avoided']} avoided")
        return axes


def experiment_table(names=None, strategies=("modes", "costmap"), params=None) -> ExperimentTable:
    """Run each experiment with each strategy. Returns an :class:`ExperimentTable`.

    Parameters
    ----------
    names : sequence of str, optional
        Experiments; default all of :func:`list_experiments` except the segment-length one.
    strategies : sequence of str
        Replanning strategies ("modes", "costmap").
    params : dict, optional
        Simulation parameters for every run.
    """
    params = dict(params or {})
    import pandas as pd

    names = [n for n in list_experiments() if n != "alt1_segment_length"] if names is None else list(names)
    runs, rows = {}, {}
    for name in names:
        exp = get_experiment(name)
        for s in strategies:
            run = exp.run(strategy=s, **params)
            runs[(name, s)] = run
            rows[(name, s)] = _row(run)
    frames = {s: pd.DataFrame({n: rows[(n, s)] for n in names}).T for s in strategies}
    table = pd.concat(frames, axis=1)
    table.index.name = "experiment"
    return ExperimentTable(table=table, runs=runs)


def mode_times(run):
    """Times [s] of the first detection (mode 1), first mode 2, first mode 3 and the rejoin of
    a modes run (NaN when absent), from its events. Returns a dict.

    Parameters
    ----------
    run : Run
        A run with the replanner (``strategy="modes"``).
    """
    ev = run.events
    out = {}
    for key, kind in (("mode 1", "mode1"), ("mode 2", "mode2"), ("mode 3", "mode3"),
                      ("rejoined", "rejoined")):
        sel = ev[ev["event"] == kind] if len(ev) else ev
        out[key] = float(sel["t"].iloc[0]) if len(sel) else math.nan
    return out


#: the seed's mode transitions in figure 7.2.2 [s]: detection (mode 1), mode 2, return
SEED_TIMES_7_2 = {"mode 1": 25.0, "mode 2": 45.0, "return": 70.0}


def timing_table(run):
    """The seed's figure 7.2.2 transition times next to ppbook's (mode 3 is the seed's "return").
    Returns a DataFrame [s].

    Parameters
    ----------
    run : Run
        The chapter-7 run with an obstacle (``strategy="modes"``).
    """
    import pandas as pd

    t = mode_times(run)
    ours = {"mode 1": t["mode 1"], "mode 2": t["mode 2"], "return": t["mode 3"]}
    df = pd.DataFrame({"seed [s]": SEED_TIMES_7_2, "ppbook [s]": ours})
    df["difference [s]"] = df["ppbook [s]"] - df["seed [s]"]
    return df


def segment_length_study(lengths=None, name="alt1_segment_length", params=None):
    """Experiment ``name`` (modes) with each ``mode2_segment_length`` [m]: the effect the seed's
    4.2.13 describes (short: curly, long: the robot strays and is lost, figure 4.17).
    Returns a DataFrame indexed by the length, and the runs in ``.attrs["runs"]``.

    Parameters
    ----------
    lengths : sequence of float, optional
        ``mode2_segment_length`` values [m]; default six from 0.25 to 3 (four under
        ``PPBOOK_FAST=1``).
    name : str
        The experiment.
    params : dict, optional
        Further simulation parameters for every run.
    """
    params = dict(params or {})
    import pandas as pd

    from .studies import fast_mode

    if lengths is None:
        lengths = (0.25, 0.5, 1.0, 3.0) if fast_mode() else (0.25, 0.5, 1.0, 1.5, 2.0, 3.0)
    exp = get_experiment(name)
    rows, runs = {}, {}
    for length in lengths:
        run = exp.run(strategy="modes", mode2_segment_length=float(length), **params)
        runs[float(length)] = run
        m = run.metrics
        rows[float(length)] = {**_row(run), "max_deviation_original": m["max_deviation_original"],
                               "mode2_segments": int((run.events["event"] == "mode2").sum())}
    table = pd.DataFrame(rows).T
    table.index.name = "mode2_segment_length [m]"
    table.attrs["runs"] = runs
    return table


def plot_segment_runs(segments, lengths=None, axes=None):
    """The runs of :func:`segment_length_study` side by side (figure 4.12 each), titled with the
    segment length and the stop reason. Returns the Axes.

    Parameters
    ----------
    segments : pandas.DataFrame
        :func:`segment_length_study`'s table (its runs in ``.attrs["runs"]``).
    lengths : sequence of float, optional
        Which lengths [m] to draw; default all.
    axes : array of Axes, optional
        Where to draw; default a new figure.
    """
    import matplotlib.pyplot as plt

    from .plots.replanner import plot_avoidance

    runs = segments.attrs["runs"]
    lengths = sorted(runs) if lengths is None else list(lengths)
    if axes is None:
        cols = 2 if len(lengths) == 4 else min(3, len(lengths))
        rows = -(-len(lengths) // cols)
        _, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.4 * rows), layout="constrained",
                               squeeze=False)
        for ax in axes.ravel()[len(lengths):]:
            ax.set_visible(False)
    flat = np.asarray(axes).ravel()
    for ax, length in zip(flat, lengths):
        run = runs[length]
        plot_avoidance(run, ax=ax, legend=False,
                       title=f"segment {length:g} m: {run.metrics['stop_reason']}")
    handles, labels = {}, {}
    for ax in flat[:len(lengths)]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    flat[0].figure.legend(list(handles.values()), list(handles), loc="outside lower center",
                          ncols=4, fontsize="small", frameon=False)
    return flat[:len(lengths)]


def findings_08(table: ExperimentTable, timing=None, segments=None) -> list:
    """Notebook 08's findings. Returns a list of :class:`ppbook.Finding`.

    Parameters
    ----------
    table : ExperimentTable
        :func:`experiment_table`.
    timing : pandas.DataFrame, optional
        :func:`timing_table` of the chapter-7 run (adds one finding).
    segments : pandas.DataFrame, optional
        :func:`segment_length_study` (adds one finding).
    """
    from .findings import Finding, verdict

    t = table.table
    out = []
    for name, claim in (("alt1_test1", "the robot avoids both obstacles and reaches the goal"),
                        ("alt1_test2", "the robot goes round the whole row and rejoins the path"),
                        ("alt2_test1", "the robot avoids the obstacle in the office and reaches the goal"),
                        ("alt2_test2", "the robot avoids consecutive obstacles and reaches the goal")):
        if name not in t.index:
            continue
        r = t.loc[name]
        ok = bool(r[("modes", "reached_goal")]) and not bool(r[("modes", "collided")])
        n_ob = int(r[("modes", "obstacles")])
        avoided = int(r[("modes", "obstacles_avoided")])
        out.append(Finding(get_experiment(name).section, f"{name}: {claim} (seed's modes)",
                           f"{r[('modes', 'stop_reason')]}, {avoided} rejoin(s) for {n_ob} "
                           f"obstacle(s), min clearance {r[('modes', 'min_clearance')]:.2f} m",
                           verdict(ok, partly=avoided >= 1 and not bool(r[("modes", "collided")]))))
    both = [s for s in ("modes", "costmap") if s in t.columns.get_level_values(0)]
    if len(both) == 2:
        wins = {s: int(t[(s, "reached_goal")].astype(bool).sum()) for s in both}
        out.append(Finding("ppbook", "re-planning on a marked costmap reaches the goal in at "
                           "least as many experiments as the seed's modes",
                           f"goal reached: modes {wins['modes']}, costmap {wins['costmap']} of {len(t)}",
                           verdict(wins["costmap"] >= wins["modes"])))
        obst = t[t["modes", "obstacles"].astype(int) > 0]
        done = obst[obst[("modes", "reached_goal")].astype(bool) & obst[("costmap", "reached_goal")].astype(bool)]
        ratio = (done[("costmap", "time_to_goal")].astype(float)
                 / done[("modes", "time_to_goal")].astype(float))
        faster = int((ratio < 1).sum())
        out.append(Finding("ppbook", "re-planning reaches the goal sooner than the seed's modes "
                           "(experiments with obstacles that both finish)",
                           f"sooner in {faster} of {len(done)}; time ratio costmap/modes "
                           f"{ratio.min():.2f}..{ratio.max():.2f} (median {ratio.median():.2f})",
                           verdict(len(done) > 0 and faster == len(done), partly=faster > len(done) / 2)))
        collisions = int(t[("modes", "collided")].astype(bool).sum() + t[("costmap", "collided")].astype(bool).sum())
        out.append(Finding("ppbook", "neither strategy drives into an obstacle or a wall",
                           f"{collisions} collisions in {2 * len(t)} runs", verdict(collisions == 0)))
    if timing is not None:
        diff = timing["difference [s]"].abs()
        ours = timing["ppbook [s]"].to_numpy()
        in_order = bool(np.all(np.diff(ours) > 0))
        out.append(Finding("7.2", "mode transitions at 25 s (detection), 45 s (mode 2), 70 s (return)",
                           ", ".join(f"{k} {v:.1f} s" for k, v in timing["ppbook [s]"].items()),
                           verdict(bool((diff <= 5).all()),
                                   partly=in_order and bool(diff.iloc[0] <= 5))))
    if segments is not None:
        ok = segments["reached_goal"].astype(bool)
        bad = [f"{k:g}" for k in segments.index[~ok.to_numpy()]]
        out.append(Finding("4.2.13", "a badly chosen mode-2 segment length leaves the robot lost",
                           f"goal missed with lengths {', '.join(bad) or 'none'} m "
                           f"(of {len(segments)} tried)", verdict(0 < len(bad) < len(segments))))
    return out


__all__ = ["Experiment", "ExperimentTable", "Placement", "SEED_TIMES_7_2", "experiment_table", "overview",
           "findings_08", "get_experiment", "list_experiments", "mode_times",
           "plot_segment_runs", "segment_length_study", "timing_table", "variant"]
