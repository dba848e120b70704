"""Draw the README's picture: the seed's costmap, Lazy Theta* waypoints and a pure pursuit run.

Run from anywhere: ``python docs/make_readme_figure.py`` (writes docs/readme_mission.png).
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ppbook as pp  # noqa: E402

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
fig.savefig(Path(__file__).with_name("readme_mission.png"), dpi=80)
