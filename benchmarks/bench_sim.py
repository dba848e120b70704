"""Speed of ppbook's simulation loop against two straightforward peers, on the same 60 s mission.

Run: ``python benchmarks/bench_sim.py``. Prints the best-of-N wall time of

* ppbook: ``pp.simulate`` (the loop compiled for a run without the lidar, incremental target
  search, the log recorded as one array and turned into a DataFrame only when read, vectorised
  metrics on arrays), textbook pure pursuit with the continuous lookahead; beside it the compiled
  loop alone and the Python loop alone (the replanner's runs use it; the peers are compared with
  it, the same kind of code);
* (a) the same algorithm written as a plain per-tick loop that calls numpy on every tick
  (numpy distances over a window, ``geometry.world_to_robot``, ``np.clip``, preallocated arrays);
* (b) PythonRobotics-style code (a ``State`` class, the nearest index searched over the whole
  path with numpy on every tick, list appends);

and the time to re-simulate and redraw the run figure (what a slider callback costs).

The fixed cost of a run (issue 17): the 60 s mission with its log and metrics against the 6 ms
target (10,000x real time) and beside the baseline measured in the same process, the code before
the compiled loop (:func:`before`: the Python loop, nothing kept between runs); the same run on
its path again (interpolation and projector kept, as in a sweep) and on a new path each time;
beside the compiled loop alone, the Python loop alone, and the run whose log DataFrame is then
read (``Run.log`` is built lazily; the metrics never need it); and the mission with the lidar and
the replanner among 20 obstacles beside the path against the same with one (target <= 2x), with
the lidar's own share (its scans over the same poses).
"""

from __future__ import annotations

from _timing import best_of

import contextlib
import math
import time

import numpy as np

import ppbook as pp
from ppbook.geometry import polyline_lengths, world_to_robot
from ppbook.lidar import Lidar

DT, V, L = 0.05, 0.22, 0.3
MAX_W = 2.84


def mission_path(seconds=60.0, points_per_m=20):
    """A smooth serpentine whose length takes ``seconds`` at 0.22 m/s."""
    def serpentine(x_end, n):
        x = np.linspace(0.0, x_end, n)
        return np.column_stack([x, 0.6 * np.sin(2 * np.pi * x / 4.0)])

    length = V * seconds
    x_end = length * length / polyline_lengths(serpentine(length, 2000))[-1]
    return serpentine(x_end, int(length * points_per_m) + 1)




def numpy_per_tick(path):
    """(a) The same loop, but numpy on every tick (what a first version usually looks like)."""
    n_max = int((3 * polyline_lengths(path)[-1] / V + 20) / DT) + 1
    log = np.zeros((n_max, 6))
    pose = np.array([path[0, 0], path[0, 1], math.atan2(*(path[1] - path[0])[::-1])])
    i = 0
    k = 0
    for k in range(n_max):
        if np.hypot(*(path[-1] - pose[:2])) < 0.05:
            break
        window = path[i:i + 200]
        d = np.hypot(window[:, 0] - pose[0], window[:, 1] - pose[1])
        i += int(np.argmin(d))
        ahead = np.hypot(path[i:, 0] - pose[0], path[i:, 1] - pose[1])
        j = i + int(np.argmax(ahead >= L)) if np.any(ahead >= L) else len(path) - 1
        dy = world_to_robot(path[j], pose)[1]
        w = float(np.clip(V * 2 * dy / L**2, -MAX_W, MAX_W))
        log[k] = (k * DT, pose[0], pose[1], pose[2], V, w)
        yaw1 = pose[2] + w * DT
        if abs(w) > 1e-9:
            pose = pose + np.array([V / w * (np.sin(yaw1) - np.sin(pose[2])),
                                    -V / w * (np.cos(yaw1) - np.cos(pose[2])), w * DT])
        else:
            pose = pose + np.array([V * DT * np.cos(pose[2]), V * DT * np.sin(pose[2]), 0.0])
    return log[:k + 1]


class State:
    """(b) PythonRobotics' pure_pursuit.py style."""

    def __init__(self, x=0.0, y=0.0, yaw=0.0, v=0.0):
        self.x, self.y, self.yaw, self.v = x, y, yaw, v

    def update(self, w):
        self.x += self.v * math.cos(self.yaw) * DT
        self.y += self.v * math.sin(self.yaw) * DT
        self.yaw += w * DT


def python_robotics(path):
    cx, cy = path[:, 0], path[:, 1]
    state = State(cx[0], cy[0], math.atan2(cy[1] - cy[0], cx[1] - cx[0]), V)
    xs, ys, yaws, ts = [state.x], [state.y], [state.yaw], [0.0]
    t, t_max = 0.0, 3 * polyline_lengths(path)[-1] / V + 20
    while t < t_max and math.hypot(cx[-1] - state.x, cy[-1] - state.y) > 0.05:
        d = np.hypot(cx - state.x, cy - state.y)          # whole path, every tick
        ind = int(np.argmin(d))
        while ind + 1 < len(cx) and math.hypot(cx[ind] - state.x, cy[ind] - state.y) < L:
            ind += 1
        alpha = math.atan2(cy[ind] - state.y, cx[ind] - state.x) - state.yaw
        w = max(-MAX_W, min(MAX_W, 2.0 * V * math.sin(alpha) / L))
        state.update(w)
        t += DT
        xs.append(state.x)
        ys.append(state.y)
        yaws.append(state.yaw)
        ts.append(t)
    return np.array([ts, xs, ys, yaws]).T


@contextlib.contextmanager
def before():
    """The code before the compiled loop, in this process (and in pools it forks): every run
    through the Python loop, no interpolation or path projector kept between runs."""
    from ppbook import metrics, sim

    saved = sim._compiled_kinds, metrics.kept
    sim._compiled_kinds = lambda ctrl: None
    metrics.kept = lambda cache, key, make, size=16: make()
    try:
        yield
    finally:
        sim._compiled_kinds, metrics.kept = saved


def fresh():
    """Forget the kept interpolations and path projectors (the next run builds its own)."""
    from ppbook import metrics, sim

    sim._LOCAL_PATHS.clear()
    metrics._PROJECTORS.clear()


def compiled_loop(path, kw):
    """A call of the compiled loop alone (:func:`ppbook._tracking.track`) with the arguments
    ``pp.simulate(path, **kw)`` gives it: no setup, checks or metrics."""
    from ppbook import _tracking

    args, track = [], _tracking.track
    _tracking.track = lambda *a: args.append(a) or track(*a)
    try:
        pp.simulate(path, **kw)
    finally:
        _tracking.track = track
    return lambda: track(*args[0])


def ppbook_loop(path, kw):
    """ppbook's Python per-tick loop alone (what the replanner's runs use; what the peers below
    measure), its tick count: no metrics."""
    from ppbook import sim
    from ppbook.config import Params
    from ppbook.controllers import make_controller
    from ppbook.world import World

    p = Params.build(**kw)
    ctrl = make_controller("pure_pursuit", path, p, DT)
    start = sim._default_start(path)
    limit = sim.default_time_limit(path, V)
    flat, _, _, _ = sim._loop(ctrl, start, p.robot, DT, limit, World(), None, (V, V), "never")
    return len(flat) // len(sim.COLUMNS)


def compare(points_per_m):
    path = mission_path(points_per_m=points_per_m)
    kw = dict(target="continuous", law="textbook", lookahead=L, speed_normal=V, dt=DT)
    pp.simulate(path, **kw)                               # warm-up (imports, caches)
    t_pp, run = best_of(lambda: pp.simulate(path, **kw), 7)
    t_loop, ticks = best_of(lambda: ppbook_loop(path, kw), 7)
    t_compiled, _ = best_of(compiled_loop(path, kw), 7)
    t_a, log_a = best_of(lambda: numpy_per_tick(path), 3)
    t_b, log_b = best_of(lambda: python_robotics(path), 3)
    sim_s = run.log.t.iloc[-1]
    print(f"\nmission at {points_per_m} waypoints/m: {polyline_lengths(path)[-1]:.1f} m serpentine, {len(path)} waypoints, "
          f"{sim_s:.1f} s simulated, {len(run.log)} ticks, reached_goal={run.metrics['reached_goal']}")
    print(f"ppbook simulate (loop + log + metrics):       {1000 * t_pp:7.1f} ms  "
          f"({sim_s / t_pp:,.0f}x real time)")
    print(f"ppbook's compiled loop alone:                 {1000 * t_compiled:7.2f} ms  "
          f"({1e6 * t_compiled / ticks:.2f} us a tick)")
    print(f"ppbook's Python loop alone (the replanner's): {1000 * t_loop:7.1f} ms  ({ticks} ticks)")
    print(f"(a) numpy on every tick (loop only):           {1000 * t_a:7.1f} ms  "
          f"-> ppbook's loop is {t_a / t_loop:.1f}x faster ({len(log_a)} ticks)")
    print(f"(b) PythonRobotics style (loop only):          {1000 * t_b:7.1f} ms  "
          f"-> ppbook's loop is {t_b / t_loop:.1f}x faster ({len(log_b)} ticks)")
    return path, kw


def obstacle_field(path, n, offset=0.8):
    """``n`` 0.3 m boxes beside ``path``, evenly spread along it, ``offset`` [m] off it, on
    alternating sides (none on the path: the replanner is not triggered)."""
    s = polyline_lengths(path)
    boxes = []
    for k in range(n):
        i = int(np.searchsorted(s, s[-1] * (k + 0.5) / n))
        d = path[min(i + 1, len(path) - 1)] - path[max(i - 1, 0)]
        normal = np.array([-d[1], d[0]]) / np.hypot(*d)
        boxes.append(pp.Box(tuple(path[i] + (offset if k % 2 else -offset) * normal), (0.3, 0.3)))
    return boxes


def interleaved(fns, repeat):
    """Best CPU time [s] of each of ``fns`` (one thread: its wall time on an idle machine),
    run in turns so that a load that drifts hits them alike (their ratios are the figures)."""
    best = [math.inf] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            t0 = time.process_time()
            fn()
            best[i] = min(best[i], time.process_time() - t0)
    return best


def fixed_cost(path, kw):
    """The mission's fixed cost against its target and its baseline, and the lidar among many
    obstacles."""
    run = pp.simulate(path, **kw)
    sim_s = run.metrics["duration"]

    def baseline():
        with before():
            return pp.simulate(path, **kw).metrics

    def new_path():
        fresh()
        return pp.simulate(path, **kw).metrics

    t_base, t_metrics, t_new, t_log, t_loop, t_compiled = interleaved(
        [baseline, lambda: pp.simulate(path, **kw).metrics, new_path,
         lambda: pp.simulate(path, **kw).log, lambda: ppbook_loop(path, kw),
         compiled_loop(path, kw)], 25)
    print(f"\nthe fixed cost of a run ({sim_s:.1f} s mission, {run.metrics['ticks']} ticks; CPU time):")
    print(f"baseline, the code before (Python loop): {1000 * t_base:6.2f} ms = {sim_s / t_base:8,.0f}x "
          f"real time")
    print(f"simulate + metrics (log not read):       {1000 * t_metrics:6.2f} ms = {sim_s / t_metrics:8,.0f}x "
          f"real time; target 6 ms (10,000x): {t_metrics / 0.006:.2f}x the target, "
          f"{t_base / t_metrics:.1f}x faster than the baseline")
    print(f"  the same on a new path each run:       {1000 * t_new:6.2f} ms = {sim_s / t_new:8,.0f}x "
          f"real time; {t_new / 0.006:.2f}x the target, {t_base / t_new:.1f}x faster than the baseline")
    print(f"  beside the compiled loop alone:        {1000 * t_compiled:6.2f} ms -> the run costs "
          f"{t_metrics / t_compiled:.1f}x its loop")
    print(f"  beside the Python loop alone:          {1000 * t_loop:6.2f} ms")
    print(f"  beside the same run, log read:         {1000 * t_log:6.2f} ms -> reading the DataFrame "
          f"adds {t_log / t_metrics - 1:+.0%}")
    fields = {n: obstacle_field(path, n) for n in (1, 20)}
    runs = {n: pp.simulate(path, obstacles=fields[n], replan=True, **kw) for n in fields}
    lidars = {n: Lidar(pp.World(None, fields[n])) for n in fields}
    poses = runs[20].log[["x", "y", "yaw"]].to_numpy()
    t1, t20, s1, s20 = interleaved(
        [lambda: pp.simulate(path, obstacles=fields[1], replan=True, **kw),
         lambda: pp.simulate(path, obstacles=fields[20], replan=True, **kw),
         lambda: [lidars[1].scan(q, 0.0) for q in poses],
         lambda: [lidars[20].scan(q, 0.0) for q in poses]], 7)
    for n, t, s in ((1, t1, s1), (20, t20, s20)):
        m = runs[n].metrics
        print(f"lidar + replanner, {n:2d} obstacle(s) beside the path: {1000 * t:6.1f} ms "
              f"({m['stop_reason']}, {m['replans']} replans; its {len(poses)} scans {1000 * s:5.1f} ms)")
    print(f"  20 against 1 obstacle: the run {t20 / t1:.2f}x (target <= 2x), its scans {s20 / s1:.2f}x")


def main():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path, kw = compare(20)
    compare(100)
    fixed_cost(path, kw)

    fig, ax = plt.subplots(figsize=(6, 4))

    def redraw():
        ax.clear()
        pp.simulate(path, **kw).plot(ax=ax)
        fig.canvas.draw()

    redraw()
    t_draw, _ = best_of(redraw, 5)
    print(f"re-simulate + redraw the run figure (a slider callback): {1000 * t_draw:.1f} ms")
    plt.close(fig)


if __name__ == "__main__":
    main()
