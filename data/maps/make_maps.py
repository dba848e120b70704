"""Draw ppbook's built-in maps and write them in ROS map_server format (YAML + pgm).

Run from anywhere: ``python data/maps/make_maps.py``. The drawing is deterministic, so running
it again rewrites byte-identical files. Coordinates below are world coordinates [m]; a cell is
drawn when its centre lies inside a shape.

Maps (seed sections 3 and 6):

* ``default`` -- a practice arena in the spirit of the seed's map (Fig. 3.2 / 3.4). World (0, 0)
  and (1, 3) are free, and a wall between them makes the seed's example query bend.
* ``alt1`` -- "mapa alternativo 1" (section 6.1): an open area with a few walls, room for the
  obstacle-avoidance tests.
* ``alt2`` -- "mapa alternativo 2" (section 6.2): an office floor without furniture.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ppbook.maps import GridMap, save_map

RESOLUTION = 0.05  # [m/cell], the seed's costmap resolution
WALL = 0.15  # [m] wall thickness


class Canvas:
    """An occupancy grid being drawn, initially all unknown (-1)."""

    def __init__(self, size_m, origin_xy, resolution=RESOLUTION):
        cols, rows = (int(round(s / resolution)) for s in size_m)
        self.origin = (float(origin_xy[0]), float(origin_xy[1]), 0.0)
        self.resolution = resolution
        self.occupancy = np.full((rows, cols), -1, dtype=np.int8)
        self.x = origin_xy[0] + (np.arange(cols) + 0.5) * resolution
        self.y = origin_xy[1] + (np.arange(rows) + 0.5) * resolution

    def _box(self, x0, y0, x1, y1):
        inside_x = (self.x >= min(x0, x1)) & (self.x <= max(x0, x1))
        inside_y = (self.y >= min(y0, y1)) & (self.y <= max(y0, y1))
        return inside_y[:, None] & inside_x[None, :]

    def free(self, x0, y0, x1, y1):
        self.occupancy[self._box(x0, y0, x1, y1)] = 0

    def box(self, x0, y0, x1, y1):
        self.occupancy[self._box(x0, y0, x1, y1)] = 100

    def disc(self, cx, cy, radius):
        d2 = (self.x[None, :] - cx) ** 2 + (self.y[:, None] - cy) ** 2
        self.occupancy[d2 <= radius * radius] = 100

    def room(self, x0, y0, x1, y1):
        """Free interior [x0, x1] x [y0, y1] enclosed by walls of thickness WALL outside it."""
        self.box(x0 - WALL, y0 - WALL, x1 + WALL, y1 + WALL)
        self.free(x0, y0, x1, y1)

    def hwall(self, y, x0, x1, doors=(), door_width=1.5):
        """A horizontal wall [x0, x1] x [y, y + WALL] with door gaps centred at ``doors``."""
        self.box(x0, y, x1, y + WALL)
        for xc in doors:
            self.free(xc - door_width / 2, y, xc + door_width / 2, y + WALL)

    def vwall(self, x, y0, y1, doors=(), door_width=1.5):
        """A vertical wall [x, x + WALL] x [y0, y1] with door gaps centred at ``doors``."""
        self.box(x, y0, x + WALL, y1)
        for yc in doors:
            self.free(x, yc - door_width / 2, x + WALL, yc + door_width / 2)

    def gridmap(self, name):
        return GridMap(self.occupancy, self.resolution, self.origin, name=name)


def default_map() -> GridMap:
    """15 x 15 m practice arena; (0, 0) and (1, 3) free, a wall between them."""
    c = Canvas((15.0, 15.0), (-7.0, -6.0))
    c.room(-6.5, -5.5, 7.5, 8.5)
    c.box(-1.2, 1.4, 1.6, 1.6)  # between the seed's start (0, 0) and goal (1, 3)
    for cx, cy, r in ((-3.5, 2.5, 0.6), (4.0, -2.5, 0.5), (2.5, 5.5, 0.45), (-1.5, -1.5, 0.35)):
        c.disc(cx, cy, r)
    c.box(-5.0, -3.8, -3.0, -2.6)
    c.box(4.5, 1.5, 6.0, 3.0)
    c.box(-0.5, -5.5, 0.5, -4.0)
    c.hwall(5.0, -6.5, -1.5)  # a corridor 1.65 m wide between these two walls
    c.hwall(6.8, -4.5, 2.5)
    c.vwall(5.5, -5.5, -0.5)  # a corridor 1.85 m wide along the east wall
    return c.gridmap("default")


def alt1_map() -> GridMap:
    """12 x 12 m open area with a few walls (seed section 6.1)."""
    c = Canvas((12.0, 12.0), (-6.0, -6.0))
    c.room(-5.6, -5.6, 5.6, 5.6)
    c.box(-3.0, 3.0, 3.0, 3.2)
    c.box(-3.2, -4.0, -3.0, 0.0)
    c.box(3.0, -2.0, 3.2, 1.0)
    return c.gridmap("alt1")


def alt2_map() -> GridMap:
    """20 x 15 m office floor, no furniture: a 2 m corridor, 7 rooms, 1.5 m doors (section 6.2)."""
    c = Canvas((20.0, 15.0), (-10.0, -7.5))
    c.room(-9.5, -7.0, 9.5, 7.0)
    c.hwall(1.0, -9.5, 9.5, doors=(-7.25, -2.5, 2.5, 7.25))  # corridor y in [-1, 1]
    c.hwall(-1.0 - WALL, -9.5, 9.5, doors=(-6.5, 0.0, 6.5))
    for x in (-5.0, 5.0):
        c.vwall(x, 1.0, 7.0)
    c.vwall(0.0, 1.0, 7.0, doors=(4.2,))  # a door between two north rooms
    for x in (-3.5, 3.5):
        c.vwall(x, -7.0, -1.0)
    return c.gridmap("alt2")


def main(folder: Path | None = None) -> list[Path]:
    folder = Path(__file__).resolve().parent if folder is None else Path(folder)
    return [save_map(make(), folder / f"{name}.yaml")
            for name, make in (("default", default_map), ("alt1", alt1_map), ("alt2", alt2_map))]


if __name__ == "__main__":
    for path in main():
        print("wrote", path)
