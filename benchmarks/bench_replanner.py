"""Speed of the lidar and the replanner (issue 7's figures), ratios measured in one process.

Run: ``python benchmarks/bench_replanner.py``. Prints

* scans per second: ppbook's compiled grid walk with exact box/circle hits against a per-beam
  Python ray marcher (1 cm steps, the straightforward first version), on the default map;
* a 60 s mission at 20 Hz with the lidar and the replanner (one box avoided) against the same
  mission without obstacles or lidar, and against the lidar alone (replan on, nothing to avoid);
  and, per strategy, the same mission avoiding two boxes (issue 14's bar: at most 8x the plain
  mission; :func:`bench_replanner_robustness.two_obstacle_speed`);
  and a planned mission on the default map (walls in view all the way) with and without them;
* the latency of notebook 04's explorer with the replanner on (simulate + draw + PNG).
"""

from __future__ import annotations

from _timing import best_of

import math

import numpy as np

import ppbook as pp
from ppbook.lidar import Lidar, beam_angles
from ppbook.world import World


def python_scan(world, pose, n=360, rmax=3.5, step=0.01):
    """Per-beam ray marching in plain Python (the straightforward first version): step 1 cm
    along each beam until a wall cell or an obstacle contains the point."""
    from ppbook.world import Box

    st = world.static
    boxes = [(*o.center, o.size[0] / 2, o.size[1] / 2, math.cos(o.yaw), math.sin(o.yaw))
             for o in world.obstacles if isinstance(o, Box)]
    circles = [(*o.center, o.radius) for o in world.obstacles if not isinstance(o, Box)]
    occupied = st.occupied.tolist()
    x, y, yaw = pose
    out = []
    for a in (yaw + beam_angles(n)).tolist():
        c, s = math.cos(a), math.sin(a)
        r, hit = 0.0, math.inf
        while r <= rmax and hit == math.inf:
            px, py = x + r * c, y + r * s
            gx, gy = st.to_grid(px, py)
            row, col = int(gy // st.res), int(gx // st.res)
            if 0 <= row < st.rows and 0 <= col < st.cols and occupied[row][col]:
                hit = r
            for bx, by, hx, hy, cb, sb in boxes:
                u, v = cb * (px - bx) + sb * (py - by), -sb * (px - bx) + cb * (py - by)
                if abs(u) <= hx and abs(v) <= hy:
                    hit = r
            for cx, cy, rad in circles:
                if math.hypot(px - cx, py - cy) <= rad:
                    hit = r
            r += step
        out.append(hit)
    return np.array(out)


def main():
    gm = pp.load_map("default")
    world = World(gm, [pp.Box((1.0, 0.6), (0.4, 0.3)), pp.Cylinder((-0.8, 0.2), 0.25)])
    lidar = Lidar(world)
    pose = (0.1, 0.2, 0.7)
    lidar.scan(pose)                                            # compile once
    fast, _ = best_of(lambda: [lidar.scan(pose) for _ in range(200)], repeat=3)
    slow, _ = best_of(lambda: python_scan(world, pose), repeat=1)
    per_fast = fast / 200
    print(f"lidar scan (360 beams, default map + 2 obstacles): ppbook {per_fast * 1e6:.0f} us "
          f"({1 / per_fast:,.0f} scans/s); Python ray marching {slow * 1e3:.0f} ms "
          f"({1 / slow:.1f} scans/s); ratio {slow / per_fast:,.0f}x")

    length = 0.22 * 60.0                                        # a 60 s mission at full speed
    path = pp.interpolate([[0.0, 0.0], [length, 0.0]], 60)
    box = [pp.Box((length / 2, 0.0), (0.4, 0.4))]
    kw = dict(speed_replan=0.22)                                 # same speed, so also 60 s of driving
    plain_t, plain = best_of(lambda: pp.simulate(path), repeat=5)
    lidar_t, _ = best_of(lambda: pp.simulate(path, replan=True, **kw), repeat=5)
    avoid_t, avoid = best_of(lambda: pp.simulate(path, obstacles=box, replan=True, **kw), repeat=5)
    print(f"60 s mission (simulated {plain.metrics['duration']:.0f} s / "
          f"{avoid.metrics['duration']:.0f} s): no obstacles {plain_t * 1e3:.1f} ms; lidar + "
          f"replanner, nothing to avoid {lidar_t * 1e3:.1f} ms ({lidar_t / plain_t:.1f}x); one box "
          f"avoided ({avoid.metrics['stop_reason']}) {avoid_t * 1e3:.1f} ms "
          f"({avoid_t / plain_t:.1f}x the plain mission)")

    from bench_replanner_robustness import two_obstacle_speed

    plain_t, speed = two_obstacle_speed()
    print(f"the same mission avoiding two boxes, per strategy, CPU time (bar 8x the plain {plain_t * 1e3:.1f} ms): "
          + "; ".join(f"{name} {ratio:.1f}x ({reason})" for name, ratio, reason, _ in speed))

    cm = pp.seed_costmap(gm)
    plan = pp.plan(cm, (-5.5, -4.5), (-5.5, 6.2))
    plain_t, plain = best_of(lambda: pp.simulate(plan, gridmap=gm), repeat=3)
    lidar_t, run = best_of(lambda: pp.simulate(plan, gridmap=gm, replan=True), repeat=3)
    print(f"default map, planned mission ({plain.metrics['duration']:.0f} s, walls in view all the "
          f"way): no lidar {plain_t * 1e3:.1f} ms; lidar + replanner + monitor {lidar_t * 1e3:.1f} ms "
          f"({lidar_t / plain_t:.1f}x; {run.metrics['stop_reason']})")

    try:
        from ppbook.widgets.replanner import replanner_explorer
    except ImportError:                                          # pragma: no cover
        return
    import matplotlib

    matplotlib.use("Agg")
    import contextlib
    import io

    with contextlib.redirect_stdout(io.StringIO()):
        box_widget = replanner_explorer()
        latency, _ = best_of(box_widget.refresh, repeat=5)
    print(f"notebook 04 explorer with the replanner on (simulate + draw + PNG): {latency * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
