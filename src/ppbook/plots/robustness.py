"""The replanner in any placement (issue 14): reached / feasible per obstacle family and strategy,
with the Wilson 95 % intervals (:meth:`ppbook.robustness.RobustnessStudy.summary`)."""

from __future__ import annotations

import numpy as np

from ._common import axes_for, legend_outside

#: one colour per strategy, in the study's order
STRATEGY_COLORS = ("tab:blue", "tab:green", "tab:orange", "tab:gray")


def plot_robustness(summary, ax=None, *, target=95.0):
    """Horizontal bars: per family (rows) and strategy (bars), the share of feasible placements
    that reached the goal [%], the 95 % interval as an error bar, the target as a dashed line,
    and a red cross where a run collided (exact footprint check).

    Parameters
    ----------
    summary : pandas.DataFrame
        :meth:`ppbook.robustness.RobustnessStudy.summary`.
    ax : matplotlib Axes, optional
        Default: a new 9.6 x 5.2 in figure.
    target : float
        The target share [%] drawn as a line (issue 14: 95 %).
    """
    ax = axes_for(ax, figsize=(9.6, 5.2), equal=False)
    families = list(dict.fromkeys(summary["family"]))
    strategies = list(dict.fromkeys(summary["strategy"]))
    height = 0.8 / max(len(strategies), 1)
    for i, strategy in enumerate(strategies):
        rows = summary[summary["strategy"] == strategy].set_index("family").reindex(families)
        y = np.arange(len(families)) - 0.4 + (i + 0.5) * height
        share = rows["reached %"].to_numpy(dtype=float)
        err = np.vstack([share - rows["95% low %"].to_numpy(dtype=float),
                         rows["95% high %"].to_numpy(dtype=float) - share])
        color = STRATEGY_COLORS[i % len(STRATEGY_COLORS)]
        ax.barh(y, share, height=0.9 * height, color=color, alpha=0.85, label=strategy,
                xerr=err, error_kw=dict(ecolor="black", lw=0.8, capsize=2))
        hit = rows["collisions"].to_numpy(dtype=float) > 0
        if hit.any():
            ax.plot(share[hit], y[hit], "x", color="red", ms=8, mew=2)
    ax.axvline(target, color="black", ls="--", lw=1)
    ax.set_yticks(np.arange(len(families)))
    ax.set_yticklabels([f.replace("_", " ") for f in families])
    ax.invert_yaxis()
    ax.set_xlim(0, 100)
    ax.set_xlabel("reached the goal [% of feasible placements], 95 % interval")
    n = summary.groupby("family")["feasible"].max()
    span = f"{int(n.min())}" if n.min() == n.max() else f"{int(n.min())}-{int(n.max())}"
    ax.set_title(f"The replanner in any placement: {span} feasible placements per family "
                 f"(dashed: the {target:.0f} % target)", fontsize=11)
    legend_outside(ax, where="right", title="strategy")
    return ax


__all__ = ["plot_robustness", "STRATEGY_COLORS"]
