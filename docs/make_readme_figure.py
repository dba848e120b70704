"""Draw the README's pictures: the seed's costmap with Lazy Theta* waypoints and a pure pursuit
run (readme_mission.png), and an animation of pure pursuit at a corner (readme_pursuit.gif).

Run from anywhere: ``python docs/make_readme_figure.py``.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ppbook as pp  # noqa: E402

HERE = Path(__file__).parent

gridmap = pp.load_map("default")
costmap = pp.seed_costmap(gridmap)
plan = pp.plan(costmap, (-5.5, -4.5), (-5.5, 6.2))
run = pp.simulate(plan, gridmap=gridmap)
fig, axes = plt.subplots(1, 2, figsize=(11, 5.2), layout="constrained")
plan.plot(ax=axes[0])
axes[0].set_title(f"Lazy Theta* on the seed's costmap: {len(plan.waypoints)} waypoints, {plan.length:.1f} m")
run.plot(ax=axes[1])
axes[1].set_title(f"pure pursuit, L = 0.2 m: {run.metrics['time_to_goal']:.1f} s, "
                  f"RMS {1e3 * run.metrics['rms_cross_track']:.1f} mm")
fig.savefig(HERE / "readme_mission.png", dpi=80)

corner = pp.interpolate([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]], method="linear")
pursuit = pp.simulate(corner, lookahead=0.35, law="textbook", target="continuous")
fig = plt.figure(figsize=(6.4, 4.2), dpi=64)
ax = fig.add_axes((0.1, 0.12, 0.52, 0.78))        # the legend goes right of the axes
pursuit.save_gif(HERE / "readme_pursuit.gif", stride=6, fps=12, ax=ax)

straight = pp.interpolate([[0.0, 0.0], [6.0, 0.0]])
avoiding = pp.simulate(straight, obstacles=[pp.Box((3.0, 0.0), (0.5, 0.5))], replan=True)
fig = plt.figure(figsize=(8.4, 3.4), dpi=64)
ax = fig.add_axes((0.1, 0.15, 0.6, 0.72))
avoiding.save_gif(HERE / "readme_replan.gif", max_frames=90, fps=12, ax=ax)
