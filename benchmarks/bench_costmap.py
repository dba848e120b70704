"""Vectorised costmap inflation (ppbook.inflate, one distance transform) against a
straightforward loop that stamps a cost kernel around every lethal cell, on the built-in
"default" map with the seed's settings (footprint ±0.5 m, padding 0.05, inflation_radius 3.0,
cost_scaling_factor 1.2). Both are run in this process; the script prints times and the ratio,
and checks that the two costmaps are identical.

    python benchmarks/bench_costmap.py [--repeat N]
"""

from __future__ import annotations

from _timing import best_of

import argparse

import numpy as np

import ppbook as pp
from ppbook.costmap import (
    INSCRIBED,
    LETHAL,
    NO_INFORMATION,
    SEED_COST_SCALING_FACTOR,
    SEED_FOOTPRINT_HALF_SIDE,
    SEED_FOOTPRINT_PADDING,
    SEED_INFLATION_RADIUS,
    cell_inflation_radius,
    inflation_cost,
    square_footprint,
    static_layer_cost,
)

SEED = dict(inflation_radius=SEED_INFLATION_RADIUS, cost_scaling_factor=SEED_COST_SCALING_FACTOR)
FOOTPRINT = dict(footprint=square_footprint(SEED_FOOTPRINT_HALF_SIDE),
                 footprint_padding=SEED_FOOTPRINT_PADDING)


def inflate_by_stamping(gridmap, inflation_radius, cost_scaling_factor, inscribed_radius):
    """Baseline: for each lethal cell, max a (2R+1)^2 kernel of costs into the grid."""
    cost = static_layer_cost(gridmap)
    res = gridmap.resolution
    r = cell_inflation_radius(inflation_radius, res)
    dy, dx = np.mgrid[-r:r + 1, -r:r + 1]
    d = np.hypot(dy, dx)
    kernel = np.where(d <= r, inflation_cost(d, res, inscribed_radius, cost_scaling_factor), 0)
    kernel = kernel.astype(np.uint8)
    rows, cols = cost.shape
    inflated = np.zeros_like(cost)
    for row, col in np.argwhere(cost == LETHAL):
        r0, r1 = max(row - r, 0), min(row + r + 1, rows)
        c0, c1 = max(col - r, 0), min(col + r + 1, cols)
        window = inflated[r0:r1, c0:c1]
        np.maximum(window, kernel[r0 - row + r:r1 - row + r, c0 - col + r:c1 - col + r], out=window)
    unknown = cost == NO_INFORMATION
    return np.where(unknown & (inflated >= INSCRIBED), inflated, np.maximum(cost, inflated))




def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    m = pp.load_map("default")
    pp.inflate(m, **SEED, **FOOTPRINT)  # warm-up (imports scipy)
    t_vec, cm = best_of(lambda: pp.inflate(m, **SEED, **FOOTPRINT), args.repeat)
    t_loop, looped = best_of(
        lambda: inflate_by_stamping(m, SEED["inflation_radius"], SEED["cost_scaling_factor"],
                                    cm.inscribed_radius), max(1, args.repeat // 2))
    lethal = int((cm.cost == LETHAL).sum())
    print(f"map 'default' {m.shape[0]}x{m.shape[1]} cells, {lethal} lethal cells, "
          f"inflation radius {cell_inflation_radius(3.0, m.resolution)} cells")
    print(f"ppbook.inflate (distance transform): {t_vec * 1e3:8.2f} ms")
    print(f"per-lethal-cell kernel loop        : {t_loop * 1e3:8.2f} ms")
    print(f"speed-up: {t_loop / t_vec:.1f}x   identical costmaps: {np.array_equal(cm.cost, looped)}")


if __name__ == "__main__":
    main()
