"""costmap_2d inflation (ROS1 ``costmap_2d::InflationLayer``) on a :class:`~ppbook.maps.GridMap`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .maps import GridMap

FREE_SPACE = 0
INSCRIBED = 253
LETHAL = 254
NO_INFORMATION = 255


@dataclass(frozen=True, eq=False)
class Costmap:
    """A costmap_2d master grid.

    Attributes
    ----------
    cost : np.ndarray of uint8, shape (rows, cols), same order as ``gridmap.occupancy``
        0 free, 1..252 inflated, 253 inscribed, 254 lethal, 255 unknown.
    gridmap : GridMap
        The map it was inflated from (resolution, origin, frames).
    inscribed_radius, circumscribed_radius : float
        Of the footprint [m].
    """

    cost: np.ndarray
    gridmap: GridMap
    inscribed_radius: float
    circumscribed_radius: float
    inflation_radius: float = 0.0
    cost_scaling_factor: float = 0.0

    @property
    def resolution(self) -> float:
        return self.gridmap.resolution

    @property
    def origin(self):
        return self.gridmap.origin
