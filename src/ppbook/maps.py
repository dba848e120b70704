"""Occupancy-grid maps: the ROS map_server format (YAML + image) and MovingAI ``.map`` files.

:class:`GridMap` holds a ``nav_msgs/OccupancyGrid``-ordered occupancy array (row 0 is the
BOTTOM image row). This module grows the readers, the writer and the built-in maps.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import MapFormatError, require


@dataclass(frozen=True, eq=False)
class GridMap:
    """An occupancy grid in nav_msgs/OccupancyGrid order.

    Parameters
    ----------
    occupancy : np.ndarray of int8, shape (rows, cols)
        Row 0 is the bottom image row. 0 free, 100 occupied, -1 unknown (1..99 in mode
        "scale", raw pixel values in mode "raw").
    resolution : float
        Cell size [m/cell], > 0.
    origin : (x, y, yaw)
        World pose [m, m, rad] of the lower-left corner of cell (0, 0).
    name : str
        A label (the built-in map's name or the YAML file's stem).
    """

    occupancy: np.ndarray
    resolution: float
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    name: str = ""
    meta: dict = field(default_factory=dict, repr=False)

    def __post_init__(self):
        occ = np.asarray(self.occupancy)
        require(occ.ndim == 2 and occ.size > 0,
                f"occupancy must be a non-empty 2-D array, got shape {occ.shape}", MapFormatError)
        res = float(self.resolution)
        require(np.isfinite(res) and res > 0,
                f"resolution must be a positive number of metres per cell, got {self.resolution!r}",
                MapFormatError)
        origin = tuple(float(v) for v in self.origin)
        require(len(origin) == 3 and all(np.isfinite(origin)),
                f"origin must be (x, y, yaw) with 3 finite numbers, got {self.origin!r}",
                MapFormatError)
        object.__setattr__(self, "occupancy", occ)
        object.__setattr__(self, "resolution", res)
        object.__setattr__(self, "origin", origin)

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols) of the grid."""
        return self.occupancy.shape

    @property
    def size_m(self) -> tuple[float, float]:
        """(width, height) of the map [m]."""
        rows, cols = self.shape
        return cols * self.resolution, rows * self.resolution

    def world_to_cell(self, x, y):
        """(row, col) integer indices of the cells containing world points (x, y) [m].

        Points outside the map get indices outside [0, rows) x [0, cols); use
        :meth:`contains` to test.

        >>> m = GridMap(np.zeros((4, 6), np.int8), 0.5, (-1.0, 0.0, 0.0))
        >>> m.world_to_cell(0.1, 0.6)
        (1, 2)
        """
        gx, gy = self.world_to_grid(x, y)
        row, col = np.floor(gy).astype(int), np.floor(gx).astype(int)
        if row.ndim == 0:
            return int(row), int(col)
        return row, col

    def cell_to_world(self, row, col):
        """World coordinates (x, y) [m] of the centres of cells (row, col).

        >>> m = GridMap(np.zeros((4, 6), np.int8), 0.5, (-1.0, 0.0, 0.0))
        >>> m.cell_to_world(1, 2)
        (0.25, 0.75)
        """
        return self.grid_to_world(np.asarray(col) + 0.5, np.asarray(row) + 0.5)

    def world_to_grid(self, x, y):
        """Continuous grid coordinates (gx along columns, gy along rows) [cells] of world points.

        The corner of cell (row, col) nearest the origin is grid point (col, row): this is the
        corner lattice the planners search.
        """
        ox, oy, yaw = self.origin
        dx, dy = np.asarray(x, dtype=float) - ox, np.asarray(y, dtype=float) - oy
        c, s = np.cos(yaw), np.sin(yaw)
        return (c * dx + s * dy) / self.resolution, (-s * dx + c * dy) / self.resolution

    def grid_to_world(self, gx, gy):
        """World coordinates (x, y) [m] of continuous grid coordinates; inverse of :meth:`world_to_grid`."""
        ox, oy, yaw = self.origin
        u, v = np.asarray(gx, dtype=float) * self.resolution, np.asarray(gy, dtype=float) * self.resolution
        c, s = np.cos(yaw), np.sin(yaw)
        x, y = ox + c * u - s * v, oy + s * u + c * v
        if x.ndim == 0:
            return float(x), float(y)
        return x, y

    def contains(self, x, y):
        """True where world points (x, y) [m] lie inside the map."""
        gx, gy = self.world_to_grid(x, y)
        rows, cols = self.shape
        return (gx >= 0) & (gx < cols) & (gy >= 0) & (gy < rows)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(left, right, bottom, top) [m] for ``imshow(..., origin="lower")`` (yaw ignored)."""
        ox, oy, _ = self.origin
        w, h = self.size_m
        return ox, ox + w, oy, oy + h
