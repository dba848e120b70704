"""costmap_2d inflation (ROS1 ``costmap_2d::InflationLayer``) on a :class:`~ppbook.maps.GridMap`.

The seed's planner (section 3.1, Fig. 3.3) runs a static layer plus an inflation layer with
footprint ±0.5 m, footprint_padding 0.05, inflation_radius 3.0 and cost_scaling_factor 1.2.
:func:`inflate` computes the same master grid, vectorised with a Euclidean distance transform.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError, is_finite_number, require
from .maps import GridMap

FREE_SPACE = 0
INSCRIBED = 253
LETHAL = 254
NO_INFORMATION = 255

#: Number of vertices costmap_2d's ``makeFootprintFromRadius`` uses for a round robot.
RADIUS_FOOTPRINT_VERTICES = 16

#: Occupancy at or above which a map cell is an obstacle (costmap_2d's ``lethal_cost_threshold``,
#: the seed's 100).
LETHAL_THRESHOLD = 100

# The seed's planner costmap (section 3.1, Fig. 3.3), the one place these numbers live:
#: ``inflation_radius`` [m]
SEED_INFLATION_RADIUS = 3.0
#: ``cost_scaling_factor`` [1/m]
SEED_COST_SCALING_FACTOR = 1.2
#: half side of the seed's square footprint [m] (its YAML vertices are ±0.5 m)
SEED_FOOTPRINT_HALF_SIDE = 0.5
#: ``footprint_padding`` [m]
SEED_FOOTPRINT_PADDING = 0.05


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
        Of the (padded) footprint [m].
    inflation_radius : float
        [m].
    cost_scaling_factor : float
        [1/m].
    footprint : np.ndarray (N, 2) or None
        The padded footprint polygon [m] in the robot frame.
    """

    cost: np.ndarray
    gridmap: GridMap
    inscribed_radius: float
    circumscribed_radius: float
    inflation_radius: float = 0.0
    cost_scaling_factor: float = 0.0
    footprint: np.ndarray | None = None

    @property
    def resolution(self) -> float:
        return self.gridmap.resolution

    @property
    def origin(self):
        return self.gridmap.origin

    @property
    def shape(self) -> tuple[int, int]:
        return self.cost.shape

    def blocked(self, threshold: int = INSCRIBED, *, unknown: bool = True) -> np.ndarray:
        """Bool grid of cells a planner must avoid: ``cost >= threshold``.

        Parameters
        ----------
        threshold : int
            253 (default) blocks cells where the robot's inscribed circle would touch an
            obstacle; 254 blocks only lethal cells.
        unknown : bool
            Whether unknown cells (255) count as blocked.
        """
        require(0 < threshold <= NO_INFORMATION,
                f"threshold must be a cost in 1..255, got {threshold!r}", ParameterError)
        blocked = self.cost >= threshold
        if not unknown:
            blocked &= self.cost != NO_INFORMATION
        return blocked

    def to_occupancy(self) -> np.ndarray:
        """The int8 ``nav_msgs/OccupancyGrid`` data costmap_2d publishes for this costmap.

        0 -> 0, 1..252 -> 1 + floor(97 (c - 1) / 251), 253 -> 99, 254 -> 100, 255 -> -1
        (ROS1 ``Costmap2DPublisher``'s translation table).
        """
        return occupancy_translation_table()[self.cost]

    def to_gridmap(self) -> GridMap:
        """The exported occupancy (:meth:`to_occupancy`) as a :class:`GridMap` in mode "scale"."""
        g = self.gridmap
        return GridMap(self.to_occupancy(), g.resolution, g.origin, name=f"{g.name} costmap",
                       meta={"mode": "scale"})

    def plot(self, ax=None, **kwargs):
        """Draw the costs in world coordinates [m]; see :func:`ppbook.plots.maps.plot_costmap`."""
        from .plots.maps import plot_costmap

        return plot_costmap(self, ax=ax, **kwargs)


def occupancy_translation_table() -> np.ndarray:
    """The 256-entry int8 table cost -> OccupancyGrid value of costmap_2d's publisher.

    >>> occupancy_translation_table()[[0, 1, 252, 253, 254, 255]].tolist()
    [0, 1, 98, 99, 100, -1]
    """
    table = np.empty(256, dtype=np.int8)
    table[0] = 0
    i = np.arange(1, 253)
    table[1:253] = 1 + (97 * (i - 1)) // 251
    table[INSCRIBED], table[LETHAL], table[NO_INFORMATION] = 99, 100, -1
    return table


# --------------------------------------------------------------------------- footprints

def _finite_polygon(footprint) -> np.ndarray:
    poly = np.asarray(footprint, dtype=float)
    require(poly.ndim == 2 and poly.shape[1] == 2 and poly.shape[0] >= 3,
            f"footprint must be a list of at least 3 (x, y) vertices [m], got shape {poly.shape}; "
            "e.g. the seed's [[0.5, 0.5], [0.5, -0.5], [-0.5, -0.5], [-0.5, 0.5]]", ParameterError)
    require(np.isfinite(poly).all(), "footprint vertices must be finite numbers [m]",
            ParameterError)
    return poly


def footprint_from_radius(radius: float) -> np.ndarray:
    """The 16-gon costmap_2d uses for ``robot_radius`` (``makeFootprintFromRadius``) [m].

    Parameters
    ----------
    radius : float
        Robot radius [m].

    >>> footprint_from_radius(1.0).shape
    (16, 2)
    """
    require(np.isfinite(radius) and radius >= 0,
            f"robot_radius must be a finite number >= 0 m, got {radius!r}", ParameterError)
    angle = np.arange(RADIUS_FOOTPRINT_VERTICES) * (2.0 * np.pi / RADIUS_FOOTPRINT_VERTICES)
    return np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])


def square_footprint(half_side: float) -> np.ndarray:
    """A square footprint of side ``2 * half_side`` [m], vertices in the seed's order (Fig. 3.3).

    Parameters
    ----------
    half_side : float
        Half the square's side [m] (the seed's vertices ±0.5 m).
    """
    h = float(half_side)
    require(np.isfinite(h) and h > 0, f"half_side must be > 0 m, got {half_side!r}",
            ParameterError)
    return np.array([[h, h], [h, -h], [-h, -h], [-h, h]])


def pad_footprint(footprint, padding: float) -> np.ndarray:
    """Move every vertex outward by ``padding`` [m] in x and in y (costmap_2d ``padFootprint``).

    A vertex coordinate that is exactly 0 is not moved in that axis.

    Parameters
    ----------
    footprint : array_like (N, 2)
        Robot polygon [m] in the robot frame.
    padding : float
        ``footprint_padding`` [m], added outward.
    """
    poly = _finite_polygon(footprint)
    require(np.isfinite(padding) and padding >= 0,
            f"footprint_padding must be a finite number >= 0 m, got {padding!r}", ParameterError)
    return poly + np.sign(poly) * padding


def footprint_radii(footprint) -> tuple[float, float]:
    """(inscribed, circumscribed) radius [m]: min distance from the robot origin to the
    polygon's edges and vertices, and max distance to its vertices
    (costmap_2d ``calculateMinAndMaxDistances``).

    Parameters
    ----------
    footprint : array_like (N, 2)
        Robot polygon [m] in the robot frame.

    >>> footprint_radii([[0.5, 0.5], [0.5, -0.5], [-0.5, -0.5], [-0.5, 0.5]])
    (0.5, 0.7071067811865476)
    """
    a = _finite_polygon(footprint)
    b = np.roll(a, -1, axis=0)
    edge = b - a
    length2 = np.einsum("ij,ij->i", edge, edge)
    t = np.where(length2 > 0, np.clip(-np.einsum("ij,ij->i", a, edge) / np.where(
        length2 > 0, length2, 1.0), 0.0, 1.0), 0.0)
    nearest = a + t[:, None] * edge
    vertex = np.hypot(a[:, 0], a[:, 1])
    inscribed = float(min(np.hypot(nearest[:, 0], nearest[:, 1]).min(), vertex.min()))
    return inscribed, float(vertex.max())


# --------------------------------------------------------------------------- inflation

def cell_inflation_radius(inflation_radius: float, resolution: float) -> int:
    """Inflation radius in cells: ``ceil(inflation_radius / resolution)`` (cellDistance).

    Parameters
    ----------
    inflation_radius : float
        costmap_2d ``inflation_radius`` [m].
    resolution : float
        Cell size [m].
    """
    return int(max(0.0, math.ceil(inflation_radius / resolution)))


def inflation_cost(distance_cells, resolution, inscribed_radius, cost_scaling_factor):
    """costmap_2d's ``computeCost``: the cost of a cell ``distance_cells`` cells from an obstacle.

    254 at distance 0; 253 if ``distance_cells * resolution <= inscribed_radius``; else
    ``floor(252 * exp(-cost_scaling_factor * (distance_cells * resolution - inscribed_radius)))``.
    No cut-off is applied here (see :func:`cell_inflation_radius`).

    Parameters
    ----------
    distance_cells : array_like
        Distance to the nearest lethal cell [cells].
    resolution : float
        Cell size [m].
    inscribed_radius : float
        Footprint's inscribed radius [m].
    cost_scaling_factor : float
        costmap_2d ``cost_scaling_factor`` [1/m].

    >>> inflation_cost(np.array([0, 2, 3, 4, 6, 10]), 0.05, 0.1, 5.0).tolist()
    [254, 253, 196, 152, 92, 34]
    """
    d = np.asarray(distance_cells, dtype=float)
    metres = d * resolution
    decayed = np.floor(252.0 * np.exp(-cost_scaling_factor * (metres - inscribed_radius)))
    cost = np.where(metres <= inscribed_radius, INSCRIBED, np.clip(decayed, 0, 252))
    return np.where(d == 0, LETHAL, cost).astype(np.uint8)


def static_layer_cost(gridmap: GridMap, *, lethal_threshold: int = LETHAL_THRESHOLD,
                      track_unknown: bool = True) -> np.ndarray:
    """Costs of costmap_2d's static layer (trinary): 254 where occupancy >= lethal_threshold,
    255 where unknown (-1, if ``track_unknown``), else 0 (``StaticLayer::interpretValue``).

    As in ROS, the occupancy is compared as an unsigned byte (raw values 128..255 count as
    128..255).

    Parameters
    ----------
    gridmap : GridMap
        The occupancy grid.
    lethal_threshold : int
        Occupancy at or above which a cell is lethal (254).
    track_unknown : bool
        Unknown cells (-1) cost 255 (else 0, free).
    """
    require(0 < lethal_threshold <= 255 and float(lethal_threshold).is_integer(),
            f"lethal_threshold must be an integer in 1..255, got {lethal_threshold!r}",
            ParameterError)
    value = np.asarray(gridmap.occupancy).astype(np.int8).view(np.uint8)
    unknown = value == 255
    cost = np.where(value >= lethal_threshold, LETHAL, FREE_SPACE).astype(np.uint8)
    cost[unknown] = NO_INFORMATION if track_unknown else FREE_SPACE
    return cost


def inflate(gridmap: GridMap, inflation_radius: float, cost_scaling_factor: float, *,
            robot_radius: float | None = None, footprint=None, footprint_padding: float = 0.0,
            inflate_unknown: bool = False, lethal_threshold: int = LETHAL_THRESHOLD,
            track_unknown: bool = True) -> Costmap:
    """Inflate a map as costmap_2d's static layer + inflation layer do (seed section 3.1).

    Parameters
    ----------
    gridmap : GridMap
    inflation_radius : float
        [m], >= 0. Cells whose distance to the nearest lethal cell is at most
        ``ceil(inflation_radius / resolution)`` cells are inflated; 0 disables inflation.
    cost_scaling_factor : float
        Exponential decay rate k [1/m], > 0.
    robot_radius : float, optional
        [m]; the footprint is then costmap_2d's 16-gon of that radius.
    footprint : array_like (N, 2), optional
        Robot polygon [m] in the robot frame, N >= 3. Give ``robot_radius`` or ``footprint``,
        not both (ROS silently prefers the footprint); with neither, the robot is a point
        (inscribed radius 0).
    footprint_padding : float
        [m], >= 0, added outward to every vertex in x and y.
    inflate_unknown : bool
        If true, an unknown cell takes any inflated cost > 0; otherwise it stays 255 unless
        the inflated cost is >= 253.
    lethal_threshold : int
        Occupancy at or above which a cell is lethal (the seed's 100).
    track_unknown : bool
        Unknown (-1) cells cost 255 (True, the seed's ``unknown_cost_value: -1``) or 0.

    Returns
    -------
    Costmap
        cost = max(static cost, inflated cost), with inflated cost
        :func:`inflation_cost` of the Euclidean distance (cell centres) to the nearest lethal cell.

    Notes
    -----
    costmap_2d propagates obstacle sources outwards cell by cell in order of distance, which
    almost always finds the nearest lethal cell; here the exact nearest lethal cell comes from
    ``scipy.ndimage.distance_transform_edt``. Where the two differ (rare), ppbook's cost is the
    higher, safer one.

    >>> occ = np.zeros((5, 5), np.int8); occ[2, 2] = 100
    >>> cm = inflate(GridMap(occ, 0.05), 0.1, 5.0, robot_radius=0.0)
    >>> cm.cost[2].tolist()
    [152, 196, 254, 196, 152]
    """
    from scipy.ndimage import distance_transform_edt

    require(isinstance(gridmap, GridMap), f"inflate needs a GridMap, got {type(gridmap).__name__}",
            ParameterError)
    require(is_finite_number(inflation_radius) and inflation_radius >= 0,
            f"inflation_radius must be a finite number >= 0 m, got {inflation_radius!r}",
            ParameterError)
    require(is_finite_number(cost_scaling_factor) and cost_scaling_factor > 0,
            f"cost_scaling_factor must be a finite number > 0 (1/m), got {cost_scaling_factor!r}",
            ParameterError)
    require(robot_radius is None or footprint is None,
            "give robot_radius or footprint, not both (costmap_2d would silently use the "
            "footprint); drop one of them", ParameterError)
    require(is_finite_number(footprint_padding) and footprint_padding >= 0,
            f"footprint_padding must be a finite number >= 0 m, got {footprint_padding!r}",
            ParameterError)
    polygon = footprint_from_radius(0.0 if robot_radius is None else robot_radius) \
        if footprint is None else _finite_polygon(footprint)
    polygon = pad_footprint(polygon, footprint_padding)
    inscribed, circumscribed = footprint_radii(polygon)

    cost = static_layer_cost(gridmap, lethal_threshold=lethal_threshold,
                             track_unknown=track_unknown)
    res = gridmap.resolution
    radius_cells = cell_inflation_radius(inflation_radius, res)
    lethal = cost == LETHAL
    if radius_cells > 0 and lethal.any():
        rows, cols = np.indices(cost.shape)
        near_row, near_col = distance_transform_edt(~lethal, return_distances=False,
                                                    return_indices=True)
        d2 = (rows - near_row) ** 2 + (cols - near_col) ** 2  # squared distance [cells^2]
        # the cached_costs_ table of costmap_2d, indexed by squared distance; 0 beyond the cut-off
        # no cell lies farther than the map's diagonal: cap the table there (a huge radius
        # would otherwise ask numpy for an array of radius² entries)
        radius_cells = min(radius_cells, int(np.ceil(np.hypot(*cost.shape))) + 1)
        r2 = radius_cells * radius_cells
        table = inflation_cost(np.sqrt(np.arange(r2 + 2)), res, inscribed, cost_scaling_factor)
        table[-1] = FREE_SPACE
        inflated = table[np.minimum(d2, r2 + 1)]
        unknown = cost == NO_INFORMATION
        takes = inflated > FREE_SPACE if inflate_unknown else inflated >= INSCRIBED
        cost = np.where(unknown & takes, inflated, np.maximum(cost, inflated)).astype(np.uint8)
    return Costmap(cost, gridmap, inscribed, circumscribed, float(inflation_radius),
                   float(cost_scaling_factor), polygon)


def seed_costmap(gridmap: GridMap) -> Costmap:
    """The seed's planner costmap (section 3.1, Fig. 3.3): footprint ±0.5 m square, padding
    0.05 m, inflation_radius 3.0 m, cost_scaling_factor 1.2 1/m, lethal threshold 100.

    Note: the seed's text calls the footprint "a square of 0.5 m side", but its YAML vertices
    (±0.5, ±0.5) describe a 1.0 m square; costmap_2d uses the vertices, so the inscribed radius is
    0.55 m with the padding, and ``robot_radius: 0.20`` is ignored when a footprint is given.

    Parameters
    ----------
    gridmap : GridMap
        The occupancy grid.

    >>> round(seed_costmap(GridMap(np.zeros((40, 40), np.int8), 0.05)).inscribed_radius, 3)
    0.55
    """
    return inflate(gridmap, SEED_INFLATION_RADIUS, SEED_COST_SCALING_FACTOR,
                   footprint=square_footprint(SEED_FOOTPRINT_HALF_SIDE),
                   footprint_padding=SEED_FOOTPRINT_PADDING, lethal_threshold=LETHAL_THRESHOLD)


class ObstacleDistance:
    """Clearance: the exact distance [m] from world points to the nearest obstacle cell.

    The one definition of clearance in ppbook (run metrics, interpolation, planner studies): the
    Euclidean distance from a point to the closed square of the nearest obstacle cell, 0 inside
    one. Obstacle cells are a Costmap's lethal cells (cost 254) or a GridMap's occupied cells
    (occupancy >= ``occupied``, costmap_2d's ``lethal_cost_threshold``). Built once per map (a
    KD-tree on the obstacle cell centres), then vectorised over points.

    >>> grid = np.zeros((5, 5), np.int8); grid[2, 4] = 100
    >>> d = ObstacleDistance(GridMap(grid, 1.0))
    >>> d([[0.5, 2.5], [4.5, 2.5]]).tolist()
    [3.5, 0.0]
    """

    def __init__(self, grid, *, occupied: int = LETHAL_THRESHOLD):
        from scipy.spatial import cKDTree

        if isinstance(grid, Costmap):
            obstacle, self.gridmap = grid.cost == LETHAL, grid.gridmap
        else:
            require(hasattr(grid, "occupancy"),
                    "expected a Costmap or a GridMap (pp.inflate / pp.load_map)")
            obstacle, self.gridmap = np.asarray(grid.occupancy) >= occupied, grid
        rows, cols = np.nonzero(obstacle)
        res = self.gridmap.resolution
        self._half = 0.5 * res
        self._centres = np.column_stack([(cols + 0.5) * res, (rows + 0.5) * res])
        self._tree = cKDTree(self._centres) if len(self._centres) else None

    def __call__(self, points) -> np.ndarray:
        """Clearance (m,) [m] of world points (m, 2); +inf on a map without obstacles."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        if self._tree is None:
            return np.full(len(p), np.inf)
        gx, gy = self.gridmap.world_to_grid(p[:, 0], p[:, 1])
        res = self.gridmap.resolution
        g = np.column_stack([np.atleast_1d(gx) * res, np.atleast_1d(gy) * res])  # map frame [m]
        k = min(16, len(self._centres))
        _, idx = self._tree.query(g, k=k)
        nearest = self._centres[np.asarray(idx).reshape(len(g), k)]
        gap = np.maximum(np.abs(nearest - g[:, None, :]) - self._half, 0.0)
        return np.hypot(gap[..., 0], gap[..., 1]).min(axis=1)


def clearance_at(grid, points) -> np.ndarray:
    """Clearance [m] of world points (m, 2) on a Costmap or GridMap (see :class:`ObstacleDistance`).

    Parameters
    ----------
    grid : GridMap or Costmap
        The map whose obstacle cells the distance is measured to.
    points : array_like (N, 2)
        World points [m].
    """
    return ObstacleDistance(grid)(points)
