"""Notebook 01's exercise: costmap_2d's inflation cost (seed section 3.1)."""

from __future__ import annotations

import math

from ._grader import Exercise, Mistake


def inflation_cost(distance, inscribed_radius, cost_scaling_factor):
    """costmap_2d's cost (0-254) of a cell ``distance`` [m] from the nearest lethal cell.

    254 on the lethal cell (distance 0), 253 within the inscribed radius [m], else
    floor(252·exp(−cost_scaling_factor·(distance − inscribed_radius))) (``computeCost``).

    Parameters
    ----------
    distance : float
        Distance [m] to the nearest lethal cell.
    inscribed_radius : float
        The footprint's inscribed radius [m].
    cost_scaling_factor : float
        The decay rate [1/m].
    """
    if distance == 0:
        return 254
    if distance <= inscribed_radius:
        return 253
    return int(math.floor(252.0 * math.exp(-cost_scaling_factor * (distance - inscribed_radius))))


def _strategy():
    from hypothesis import strategies as st

    return st.tuples(st.integers(0, 80).map(lambda c: c * 0.05),
                     st.sampled_from([0.05, 0.1, 0.2, 0.35, 0.55]),
                     st.sampled_from([0.5, 1.2, 3.0, 5.0, 10.0]))


def _decay(d, r, k):
    return 252.0 * math.exp(-k * (d - r))


EXERCISES = (Exercise(
    name="inflation_cost", notebook="01",
    title="costmap_2d's cost of a cell from its distance to the nearest lethal cell",
    task="Write `inflation_cost(distance, inscribed_radius, cost_scaling_factor)`: 254 on a "
         "lethal cell (distance 0), 253 within the inscribed radius, else "
         "⌊252·exp(−k·(d − r))⌋ (distances in metres, k in 1/m).",
    reference=inflation_cost,
    # FACTS' check values: 0.05 m cells, inscribed 0.1 m, k = 5 -> 254 253 196 152 92 34
    cases=tuple((c * 0.05, 0.1, 5.0) for c in (0, 2, 3, 4, 6, 10)) + ((1.0, 0.55, 1.2),),
    strategy=_strategy,
    mistakes=(
        Mistake("round", "costmap_2d truncates the decayed cost (floor), it does not round it.",
                lambda d, r, k: 254 if d == 0 else 253 if d <= r else int(round(_decay(d, r, k)))),
        Mistake("lethal_is_253", "A lethal cell (distance 0) costs 254, more than an inscribed one.",
                lambda d, r, k: 253 if d <= r else int(math.floor(_decay(d, r, k)))),
        Mistake("no_inscribed_band", "Within the inscribed radius the cost is 253 (the robot's "
                                     "centre there means contact), whatever the decay says.",
                lambda d, r, k: 254 if d == 0 else min(254, int(math.floor(_decay(d, r, k))))),
        Mistake("decay_from_zero", "The decay starts at the inscribed radius: exp(−k·(d − r)), "
                                   "not exp(−k·d).",
                lambda d, r, k: 254 if d == 0 else 253 if d <= r else
                int(math.floor(252.0 * math.exp(-k * d)))),
        Mistake("growing", "The cost decays with distance: the exponent is −k·(d − r).",
                lambda d, r, k: 254 if d == 0 else 253 if d <= r else
                int(math.floor(252.0 * math.exp(k * (d - r))))),
    ),
),)


def _figure(fn):
    import matplotlib.pyplot as plt
    import numpy as np

    from ..costmap import SEED_COST_SCALING_FACTOR as k
    from ..costmap import SEED_FOOTPRINT_HALF_SIDE, SEED_FOOTPRINT_PADDING

    inscribed = SEED_FOOTPRINT_HALF_SIDE + SEED_FOOTPRINT_PADDING     # the seed's 0.55 m
    d = np.linspace(0, 3, 121)
    fig, ax = plt.subplots(figsize=(6, 2.6), layout="constrained")
    ax.step(d, [inflation_cost(x, inscribed, k) for x in d], where="post", label="reference", lw=3,
            alpha=0.5)
    ax.step(d, [fn(x, inscribed, k) for x in d], where="post", label="yours", lw=1.2)
    ax.set(xlabel="distance to the nearest lethal cell [m]", ylabel="cost",
           title=f"inscribed radius {inscribed:g} m, cost_scaling_factor {k:g} 1/m")
    ax.legend(loc="upper right")
    return fig


figure = {"inflation_cost": _figure}
