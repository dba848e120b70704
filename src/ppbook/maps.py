"""Occupancy-grid maps: the ROS map_server format (YAML + image) and MovingAI ``.map`` files.

:class:`GridMap` holds a ``nav_msgs/OccupancyGrid``-ordered occupancy array (row 0 is the
BOTTOM image row). :func:`load_map` reads map_server maps (and the built-in ones by name),
:func:`save_map` writes them, :func:`load_movingai` / :func:`save_movingai` read and write
MovingAI grid benchmarks. The seed's planner reads its map through ROS map_server (section 3.1).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .files import atomic_write
from .errors import MapFormatError, ParameterError, PPBookFileNotFoundError, require

MODES = ("trinary", "scale", "raw")
"""The map_server ``mode`` values."""

#: Grey levels map_saver writes (occupied 0.65, free 0.196): free 254, occupied 0, unknown 205.
FREE_PIXEL, OCCUPIED_PIXEL, UNKNOWN_PIXEL = 254, 0, 205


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
    meta : dict
        The YAML settings the map was read with (see :func:`load_map`); empty when built in code.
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

    def plot(self, ax=None, **kwargs):
        """Draw the occupancy grid in world coordinates [m]; see :func:`ppbook.plots.maps.plot_gridmap`."""
        from .plots.maps import plot_gridmap

        return plot_gridmap(self, ax=ax, **kwargs)


# --------------------------------------------------------------------------- built-in maps

def maps_dir() -> Path:
    """The folder of the built-in maps: ``$PPBOOK_MAPS_DIR`` or ``<repo>/data/maps``.

    The repository folder is found from the package source (an editable install), so it works
    from any working directory.
    """
    env = os.environ.get("PPBOOK_MAPS_DIR")
    folder = Path(env) if env else Path(__file__).resolve().parents[2] / "data" / "maps"
    require(folder.is_dir(),
            f"the built-in maps folder {folder} does not exist. Install ppbook editable from its "
            "repository (`pip install -e .`, which keeps data/maps next to src/), or set the "
            "environment variable PPBOOK_MAPS_DIR to a folder of map_server .yaml files",
            PPBookFileNotFoundError)
    return folder


def list_maps() -> list[str]:
    """Names of the built-in maps (the ``.yaml`` stems in :func:`maps_dir`), sorted.

    >>> {"default", "alt1", "alt2"} <= set(list_maps())
    True
    """
    return sorted(p.stem for p in maps_dir().glob("*.yaml"))


# --------------------------------------------------------------------------- map_server reader

def pixels_to_occupancy(grey, alpha=None, *, mode="trinary", negate=False,
                        occupied_thresh=0.65, free_thresh=0.196):
    """Convert channel-averaged grey levels (0..255) to occupancy values, as map_server does.

    Parameters
    ----------
    grey : array_like of float
        Mean of the colour channels of each pixel (alpha excluded), 0..255.
    alpha : array_like or None
        Alpha channel (0..255); a pixel with alpha 0 is unknown (-1) in modes trinary and scale.
    mode : {"trinary", "scale", "raw"}
    negate : bool
        Invert the grey levels first (v -> 255 - v).
    occupied_thresh, free_thresh : float
        Thresholds on p = (255 - v) / 255, in [0, 1].

    Returns
    -------
    np.ndarray of int8
        trinary: 100 where p > occupied_thresh, 0 where p < free_thresh, else -1.
        scale: as trinary at the ends, else trunc(1 + 98 (p - free) / (occ - free)) in 1..99.
        raw: the (negated) grey level itself, truncated to an integer and stored as int8
        (values 128..255 wrap to negative numbers, as in nav_msgs/OccupancyGrid; read them back
        with ``occupancy.view(np.uint8)``).

    Notes
    -----
    Mirrors ROS1 ``map_server/image_loader.cpp`` (strict ``>`` and ``<``); nav2's map_io uses
    ``>=``/``<=``, which gives the same result on 8-bit images with the usual thresholds.
    Alpha is where the two differ most (ROS1 marks only mid-band scale pixels with alpha < 1
    unknown, nav2 averages alpha into trinary); ppbook takes the common core: alpha 0 is unknown.

    >>> pixels_to_occupancy(np.array([0.0, 205.0, 254.0])).tolist()
    [100, -1, 0]
    """
    v = np.asarray(grey, dtype=float)
    if negate:
        v = 255.0 - v
    if mode == "raw":
        return np.trunc(v).astype(np.int64).astype(np.uint8).view(np.int8)
    p = (255.0 - v) / 255.0
    occ = np.full(v.shape, -1, dtype=np.int8)
    if mode == "scale":
        ratio = (p - free_thresh) / (occupied_thresh - free_thresh)
        band = np.trunc(1.0 + 98.0 * np.clip(ratio, 0.0, 1.0)).astype(np.int8)
        occ = band
    occ = np.where(p < free_thresh, np.int8(0), occ)
    occ = np.where(p > occupied_thresh, np.int8(100), occ).astype(np.int8)
    if alpha is not None:
        occ[np.asarray(alpha) == 0] = -1
    return occ


def _read_image(path: Path):
    """Grey level (channel mean, float) and alpha (or None) of an 8-bit image, top row first."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as img:
            img.load()
            if img.mode == "P":
                img = img.convert("RGBA" if "transparency" in img.info else "RGB")
            elif img.mode == "PA":
                img = img.convert("RGBA")
            elif img.mode == "1":
                img = img.convert("L")
            require(img.mode in ("L", "LA", "RGB", "RGBA"),
                    f"image {path} has Pillow mode {img.mode!r}; map_server reads 8-bit grey, "
                    "grey+alpha, RGB or RGBA images. Convert it, e.g. Image.open(p).convert('L')",
                    MapFormatError)
            pixels = np.asarray(img)
    except (UnidentifiedImageError, OSError) as exc:
        raise MapFormatError(f"cannot read image {path} ({exc}); map_server maps use pgm, png "
                             "or bmp images: re-export the image in one of those formats") from exc
    if pixels.ndim == 2:
        return pixels.astype(float), None
    if pixels.shape[2] == 2:
        return pixels[..., 0].astype(float), pixels[..., 1]
    alpha = pixels[..., 3] if pixels.shape[2] == 4 else None
    return pixels[..., :3].astype(float).mean(axis=2), alpha


def _number(doc, key, where):
    value = doc[key]
    if isinstance(value, str):  # PyYAML (YAML 1.1) leaves e.g. 1e-05 a string; yaml-cpp reads it
        try:
            value = float(value)
        except ValueError:
            pass
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    require(ok, f"{key} in {where} must be a finite number, got {value!r}; fix the YAML",
            MapFormatError)
    return float(value)


def _read_yaml(path: Path) -> dict:
    import yaml

    require(path.is_file(), f"map YAML {path} not found; check the path, or call "
            "ppbook.list_maps() for the built-in names", PPBookFileNotFoundError)
    try:
        doc = yaml.safe_load(path.read_text())
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise MapFormatError(f"{path} is not valid YAML ({exc}); fix its syntax") from exc
    require(isinstance(doc, dict), f"{path} must be a YAML mapping with keys image, resolution, "
            f"origin, negate, occupied_thresh, free_thresh; got {type(doc).__name__}",
            MapFormatError)
    return doc


def _builtin_yaml(name: str) -> Path:
    path = maps_dir() / f"{name}.yaml"
    require(path.is_file(), f"unknown built-in map {name!r}; available: "
            f"{', '.join(list_maps())}. Or pass the path of a map_server .yaml file",
            PPBookFileNotFoundError)
    return path


def load_map(name_or_yaml_path, *, mode=None, strict_origin=True) -> GridMap:
    """Read a ROS map_server map (YAML + pgm/png/bmp image) or a built-in map by name.

    Implements what ROS map_server does for the seed's planner (section 3.1): the YAML keys
    ``image`` (relative to the YAML's folder), ``resolution`` [m/cell], ``origin`` [x, y, yaw]
    of the lower-left pixel, ``negate``, ``occupied_thresh``, ``free_thresh`` and optional
    ``mode`` (trinary, the default | scale | raw); pixels are converted by
    :func:`pixels_to_occupancy`, and the image is flipped so that occupancy row 0 is the bottom
    image row.

    Parameters
    ----------
    name_or_yaml_path : str or path-like
        A built-in name (see :func:`list_maps`) or the path of a ``.yaml`` file.
    mode : {"trinary", "scale", "raw"}, optional
        Overrides the YAML's ``mode``.
    strict_origin : bool
        ``origin`` must have exactly 3 elements (nav2's rule, the default). With False, a longer
        origin list is accepted and its first three elements are read, as ROS1 map_server does
        (needed for e.g. ``upo_big_lab/big_lab.yaml``, whose origin is ``[0,0, 0.0, 0.0]``).

    Returns
    -------
    GridMap
        ``meta`` holds the YAML settings (yaml, image, mode, negate, occupied_thresh,
        free_thresh, origin as written).

    Raises
    ------
    PPBookFileNotFoundError
        Missing YAML or image, or unknown built-in name.
    MapFormatError
        Malformed YAML, a missing key, a bad origin, resolution or thresholds, an unknown mode.

    >>> m = load_map("default")
    >>> m.resolution, m.occupancy.dtype.name
    (0.05, 'int8')
    """
    require(isinstance(name_or_yaml_path, (str, os.PathLike)),
            f"load_map takes a built-in map name (see list_maps()) or the path of a map_server "
            f".yaml file, got {name_or_yaml_path!r} ({type(name_or_yaml_path).__name__})",
            ParameterError)
    arg = os.fspath(name_or_yaml_path)
    is_name = isinstance(name_or_yaml_path, str) and not any(c in arg for c in "/\\") \
        and not arg.endswith((".yaml", ".yml"))
    path = _builtin_yaml(arg) if is_name else Path(arg)
    doc = _read_yaml(path)
    where = path.name
    missing = [k for k in ("image", "resolution", "origin", "negate", "occupied_thresh",
                           "free_thresh") if k not in doc]
    require(not missing, f"{where} lacks the key(s) {', '.join(missing)}; a map_server YAML "
            "needs image, resolution, origin, negate, occupied_thresh and free_thresh",
            MapFormatError)
    resolution = _number(doc, "resolution", where)
    require(resolution > 0, f"resolution in {where} must be > 0 m/cell, got {resolution!r}",
            MapFormatError)
    origin = doc["origin"]
    require(isinstance(origin, (list, tuple)) and len(origin) >= 3,
            f"origin in {where} must be [x, y, yaw] (3 numbers), got {origin!r}", MapFormatError)
    require(len(origin) == 3 or not strict_origin,
            f"origin in {where} has {len(origin)} elements ({origin!r}), it must be [x, y, yaw]. "
            "nav2 rejects this; fix the YAML, or pass strict_origin=False to read the first three "
            "as ROS1 map_server does", MapFormatError)
    origin_xyz = [_number({"origin": v}, "origin", where) for v in origin[:3]]
    occ_th, free_th = _number(doc, "occupied_thresh", where), _number(doc, "free_thresh", where)
    require(0.0 <= free_th < occ_th <= 1.0,
            f"thresholds in {where} must satisfy 0 <= free_thresh < occupied_thresh <= 1, got "
            f"free_thresh={free_th}, occupied_thresh={occ_th}", MapFormatError)
    negate = doc["negate"]
    require(negate in (0, 1) and not isinstance(negate, float),
            f"negate in {where} must be 0 or 1 (or true/false), got {negate!r}", MapFormatError)
    if mode is None:
        mode = doc.get("mode", "trinary")
        require(isinstance(mode, str) and mode.lower() in MODES,
                f"mode in {where} must be one of {', '.join(MODES)}, got {mode!r}", MapFormatError)
    else:
        require(isinstance(mode, str) and mode.lower() in MODES,
                f"mode must be one of {', '.join(MODES)}, got {mode!r}", ParameterError)
    mode = mode.lower()
    image = doc["image"]
    require(isinstance(image, str) and image.strip(),
            f"image in {where} must be a file name, got {image!r}", MapFormatError)
    image_path = path.parent / image
    require(image_path.is_file(), f"image {image_path} (from {where}) not found; the image path "
            "is relative to the YAML's folder: fix `image:` or move the file",
            PPBookFileNotFoundError)
    grey, alpha = _read_image(image_path)
    occupancy = pixels_to_occupancy(grey, alpha, mode=mode, negate=bool(negate),
                                    occupied_thresh=occ_th, free_thresh=free_th)
    meta = {"yaml": str(path), "image": str(image_path), "mode": mode, "negate": int(negate),
            "occupied_thresh": occ_th, "free_thresh": free_th, "origin": list(origin)}
    return GridMap(np.ascontiguousarray(occupancy[::-1]), resolution, tuple(origin_xyz),
                   name=arg if is_name else path.stem, meta=meta)


# --------------------------------------------------------------------------- map_server writer

_PIL_FORMATS = {"pgm": "PPM", "png": "PNG", "bmp": "BMP"}


def _occupancy_to_pixels(occ: np.ndarray, mode: str, thresholds):
    """Grey levels (uint8) and alpha (or None) that :func:`pixels_to_occupancy` maps to ``occ``."""
    if mode == "raw":
        return occ.view(np.uint8).copy(), None
    values = set(np.unique(occ).tolist())
    if mode == "trinary":
        bad = values - {-1, 0, 100}
        require(not bad, f"a trinary map holds only -1, 0, 100; this one has {sorted(bad)[:5]}. "
                "Save it with mode='scale' (values 1..99) or mode='raw'", MapFormatError)
        table = {0: FREE_PIXEL, 100: OCCUPIED_PIXEL, -1: UNKNOWN_PIXEL}
    else:
        bad = values - set(range(-1, 101))
        require(not bad, f"a scale map holds -1..100; this one has {sorted(bad)[:5]}. Save it "
                "with mode='raw'", MapFormatError)
        decoded = pixels_to_occupancy(np.arange(256.0), mode="scale", occupied_thresh=thresholds[0],
                                      free_thresh=thresholds[1])
        table = {0: FREE_PIXEL, 100: OCCUPIED_PIXEL, -1: UNKNOWN_PIXEL}
        for v in range(255, -1, -1):
            table.setdefault(int(decoded[v]), v)
        assert set(range(101)) <= set(table), "scale thresholds must reach every value 0..100"
    lut = np.zeros(256, dtype=np.uint8)
    for value, pixel in table.items():
        lut[value & 0xFF] = pixel
    grey = lut[occ.view(np.uint8)]
    alpha = None
    if mode == "scale" and -1 in values:
        alpha = np.where(occ == -1, 0, 255).astype(np.uint8)
    return grey, alpha


def _yaml_float(value: float) -> str:
    """Shortest exact text of a float that YAML 1.1 also reads as a float (1e-05 -> 1.0e-05)."""
    text = repr(float(value))
    mantissa, _, exponent = text.partition("e")
    if exponent and "." not in mantissa:
        text = f"{mantissa}.0e{exponent}"
    return text


def save_map(gridmap: GridMap, yaml_path, *, image_format="pgm", mode=None) -> Path:
    """Write ``gridmap`` as a map_server YAML plus image (atomically), as ROS map_saver does.

    ``load_map(save_map(m, p))`` gives back the same occupancy, resolution and origin: trinary
    maps are written as grey 254 free / 0 occupied / 205 unknown with occupied_thresh 0.65 and
    free_thresh 0.196; scale maps with thresholds 166/255 and 50/255 (so that every value 1..99
    has a grey level) and grey levels chosen to decode to each value (unknown cells as
    transparent pixels, so they need ``image_format="png"``); raw maps with the values
    themselves (negate 0 always).

    Parameters
    ----------
    gridmap : GridMap
    yaml_path : path-like
        Where to write the YAML; the image goes next to it as ``<stem>.<image_format>``.
    image_format : {"pgm", "png", "bmp"}
    mode : {"trinary", "scale", "raw"}, optional
        Defaults to ``gridmap.meta["mode"]``, else trinary.

    Returns
    -------
    pathlib.Path
        The YAML path.
    """
    from PIL import Image

    require(isinstance(gridmap, GridMap), f"save_map needs a GridMap, got {type(gridmap).__name__}",
            ParameterError)
    require(image_format in _PIL_FORMATS, f"image_format must be one of "
            f"{', '.join(_PIL_FORMATS)}, got {image_format!r}", ParameterError)
    mode = (mode or gridmap.meta.get("mode", "trinary"))
    require(mode in MODES, f"mode must be one of {', '.join(MODES)}, got {mode!r}", ParameterError)
    yaml_path = Path(yaml_path)
    require(yaml_path.parent.is_dir(), f"folder {yaml_path.parent} does not exist; create it first",
            PPBookFileNotFoundError)
    # a scale map's value 99 needs p == occupied_thresh exactly, so scale maps get thresholds
    # that are grey levels: p(89) = 166/255 (0.651) and p(205) = 50/255 (0.196)
    thresholds = (166 / 255, 50 / 255) if mode == "scale" else (0.65, 0.196)
    occ = np.asarray(gridmap.occupancy).astype(np.int8)
    grey, alpha = _occupancy_to_pixels(occ, mode, thresholds)
    if alpha is not None:
        require(image_format == "png", "this scale map has unknown cells, which map_server reads "
                "from transparent pixels; pgm and bmp have no alpha: use image_format='png'",
                MapFormatError)
        img = Image.fromarray(np.stack([grey, alpha], axis=-1)[::-1].copy(), "LA")
    else:
        img = Image.fromarray(grey[::-1].copy(), "L")
    image_path = yaml_path.with_suffix(f".{image_format}")
    atomic_write(image_path, lambda tmp: img.save(tmp, format=_PIL_FORMATS[image_format]))
    x, y, yaw = (_yaml_float(v) for v in gridmap.origin)
    text = (f"image: {image_path.name}\n"
            f"mode: {mode}\n"
            f"resolution: {_yaml_float(gridmap.resolution)}\n"
            f"origin: [{x}, {y}, {yaw}]\n"
            f"negate: 0\n"
            f"occupied_thresh: {thresholds[0]!r}\n"
            f"free_thresh: {thresholds[1]!r}\n")
    atomic_write(yaml_path, lambda tmp: tmp.write_text(text))
    return yaml_path


# --------------------------------------------------------------------------- MovingAI

MOVINGAI_PASSABLE = frozenset(".GS")
MOVINGAI_BLOCKED = frozenset("@OTW")


def load_movingai(path) -> np.ndarray:
    """Read a MovingAI grid benchmark ``.map`` file (N. Sturtevant, IEEE TCIAIG 2012).

    The header is ``type <name>``, ``height H``, ``width W``, ``map``, followed by H lines of
    W characters: '.', 'G', 'S' passable; '@', 'O', 'T', 'W' blocked.

    Parameters
    ----------
    path : str or path-like
        A MovingAI ``.map`` file.

    Returns
    -------
    np.ndarray of bool, shape (H, W)
        ``blocked[y, x]`` with y the file line (top first) and x the column.
    """
    path = Path(path)
    require(path.is_file(), f"MovingAI map {path} not found; check the path",
            PPBookFileNotFoundError)
    lines = path.read_text(errors="replace").splitlines()
    header = {}
    i = 0
    while i < len(lines) and lines[i].strip().lower() != "map":
        parts = lines[i].split()
        if parts:
            require(len(parts) == 2 and parts[0].lower() in ("type", "height", "width"),
                    f"{path.name} line {i + 1}: {lines[i]!r} is not a MovingAI header line "
                    "(expected 'type octile', 'height H', 'width W', then 'map')", MapFormatError)
            header[parts[0].lower()] = parts[1]
        i += 1
    require(i < len(lines) and {"type", "height", "width"} <= set(header),
            f"{path.name} lacks a MovingAI header ('type octile', 'height H', 'width W', 'map')",
            MapFormatError)
    try:
        height, width = int(header["height"]), int(header["width"])
    except ValueError as exc:
        raise MapFormatError(f"{path.name}: height and width must be integers, got "
                             f"{header['height']!r}, {header['width']!r}") from exc
    require(height > 0 and width > 0, f"{path.name}: height and width must be positive",
            MapFormatError)
    rows = [line.rstrip("\r\n") for line in lines[i + 1:]]
    while rows and not rows[-1].strip():
        rows.pop()
    require(len(rows) == height, f"{path.name}: the header says height {height} but "
            f"{len(rows)} map lines follow; fix the header or the file", MapFormatError)
    bad_len = [k for k, r in enumerate(rows) if len(r) != width]
    require(not bad_len, f"{path.name}: map line {bad_len[0] + 1 if bad_len else 0} has "
            f"{len(rows[bad_len[0]]) if bad_len else 0} characters, the header says width {width}",
            MapFormatError)
    chars = np.array([list(r) for r in rows])
    passable = np.isin(chars, list(MOVINGAI_PASSABLE))
    blocked = np.isin(chars, list(MOVINGAI_BLOCKED))
    unknown = ~(passable | blocked)
    if unknown.any():
        y, x = np.argwhere(unknown)[0]
        raise MapFormatError(f"{path.name}: character {chars[y, x]!r} at x={x}, y={y} is not a "
                             "MovingAI terrain; use '.', 'G', 'S' (passable) or '@', 'O', 'T', "
                             "'W' (blocked)")
    return blocked


def save_movingai(blocked, path, *, map_type="octile") -> Path:
    """Write a bool array ``blocked[y, x]`` as a MovingAI ``.map`` file ('.' free, '@' blocked).

    The inverse of :func:`load_movingai`; written atomically.

    Parameters
    ----------
    blocked : array_like of bool (rows, cols)
        True = blocked cell; ``blocked[y, x]`` is cell (x, y).
    path : str or path-like
        Destination ``.map`` file (written atomically).
    map_type : str
        The header's ``type`` line (MovingAI uses "octile").
    """
    grid = np.asarray(blocked)
    require(grid.ndim == 2 and grid.size > 0 and grid.dtype == bool,
            f"blocked must be a non-empty 2-D bool array, got {grid.dtype} {grid.shape}",
            ParameterError)
    path = Path(path)
    body = "\n".join("".join(np.where(row, "@", ".")) for row in grid)
    text = f"type {map_type}\nheight {grid.shape[0]}\nwidth {grid.shape[1]}\nmap\n{body}\n"
    atomic_write(path, lambda tmp: tmp.write_text(text))
    return path
