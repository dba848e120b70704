"""map_server and MovingAI I/O, and the built-in maps, on data made here (no third-party files)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image
from scipy import ndimage

import ppbook as pp
from ppbook.maps import GridMap, load_movingai, maps_dir, save_movingai

REPO = Path(__file__).resolve().parents[1]
YAML_DEFAULTS = {"resolution": 0.1, "origin": [1.5, -2.0, 0.25], "negate": 0,
                 "occupied_thresh": 0.65, "free_thresh": 0.196}


def write_map(folder: Path, pixels, *, image="map.png", yaml_name="map.yaml", mode=None,
              **overrides) -> Path:
    """Write ``pixels`` (top image row first) as an image plus a YAML; return the YAML path."""
    img = pixels if isinstance(pixels, Image.Image) else \
        Image.fromarray(np.asarray(pixels, np.uint8))
    (folder / image).parent.mkdir(parents=True, exist_ok=True)
    img.save(folder / image)
    doc = {"image": image, **YAML_DEFAULTS, **overrides}
    if mode is not None:
        doc["mode"] = mode
    lines = [f"{k}: {v}" for k, v in doc.items()]
    path = folder / yaml_name
    path.write_text("\n".join(lines) + "\n")
    return path


# ----------------------------------------------------------------------------- pixel rules

def test_trinary_thresholds_by_hand(tmp_path):
    # p = (255 - v) / 255: v=89 -> 0.651 (> 0.65), v=90 -> 0.647, v=205 -> 0.19608 (> 0.196),
    # v=206 -> 0.192 (< 0.196)
    pixels = [[0, 89, 90, 205, 206, 254, 255]]
    m = pp.load_map(write_map(tmp_path, pixels))
    assert m.occupancy.dtype == np.int8
    assert m.occupancy.tolist() == [[100, 100, -1, -1, 0, 0, 0]]
    assert m.meta["mode"] == "trinary"


def test_negate_inverts_grey_levels(tmp_path):
    pixels = [[0, 90, 205, 255]]
    m = pp.load_map(write_map(tmp_path, pixels, negate=1))
    # negated values 255, 165, 50, 0 -> p = 0, 0.353, 0.804, 1
    assert m.occupancy.tolist() == [[0, -1, 100, 100]]


def test_scale_mode_band_values(tmp_path):
    pixels = [[0, 254, 150, 205, 89, 90]]
    m = pp.load_map(write_map(tmp_path, pixels, mode="scale"))
    p150, p205, p90 = 105 / 255, 50 / 255, 165 / 255
    ratio = lambda p: (p - 0.196) / (0.65 - 0.196)  # noqa: E731
    expected = [100, 0, int(1 + 98 * ratio(p150)), int(1 + 98 * ratio(p205)), 100,
                int(1 + 98 * ratio(p90))]
    assert m.occupancy.tolist() == [expected]
    assert 1 <= expected[2] <= 99 and expected[3] == 1 and expected[5] == 98


def test_mode_keyword_overrides_yaml(tmp_path):
    path = write_map(tmp_path, [[150, 254]], mode="trinary")
    assert pp.load_map(path).occupancy.tolist() == [[-1, 0]]
    assert 1 <= pp.load_map(path, mode="scale").occupancy[0, 0] <= 99


def test_raw_mode_keeps_values(tmp_path):
    values = np.arange(256, dtype=np.uint8).reshape(16, 16)
    m = pp.load_map(write_map(tmp_path, values, mode="raw"))
    assert np.array_equal(m.occupancy.view(np.uint8), values[::-1])


def test_alpha_zero_is_unknown_in_trinary_and_scale_not_raw(tmp_path):
    grey = np.array([[0, 254, 0, 254]], np.uint8)
    alpha = np.array([[255, 255, 0, 0]], np.uint8)
    img = Image.fromarray(np.stack([grey, alpha], -1), "LA")
    path = write_map(tmp_path, img)
    assert pp.load_map(path).occupancy.tolist() == [[100, 0, -1, -1]]
    assert pp.load_map(path, mode="scale").occupancy.tolist() == [[100, 0, -1, -1]]
    assert pp.load_map(path, mode="raw").occupancy.view(np.uint8).tolist() == [[0, 254, 0, 254]]


def test_rgb_channels_are_averaged_and_rgba_alpha_used(tmp_path):
    rgb = np.array([[[0, 0, 255], [255, 255, 0], [254, 254, 254]]], np.uint8)
    # means 85 (p 0.667 occupied), 170 (p 0.333 unknown), 254 (free)
    m = pp.load_map(write_map(tmp_path, rgb))
    assert m.occupancy.tolist() == [[100, -1, 0]]
    rgba = np.concatenate([rgb, np.array([[[255], [255], [0]]], np.uint8)], axis=-1)
    m = pp.load_map(write_map(tmp_path, Image.fromarray(rgba, "RGBA"), image="rgba.png"))
    assert m.occupancy.tolist() == [[100, -1, -1]]


@pytest.mark.parametrize("fmt", ["pgm", "png", "bmp"])
def test_image_formats_agree(tmp_path, fmt):
    pixels = np.array([[0, 205, 254], [254, 0, 205]], np.uint8)
    m = pp.load_map(write_map(tmp_path, pixels, image=f"m.{fmt}"))
    assert m.occupancy.tolist() == [[0, 100, -1], [100, -1, 0]]


def test_custom_thresholds_on_a_spectrum(tmp_path):
    values = np.arange(256, dtype=np.uint8).reshape(16, 16)
    m = pp.load_map(write_map(tmp_path, values, occupied_thresh=0.5, free_thresh=0.2))
    p = (255 - np.arange(256)) / 255
    assert (m.occupancy == 100).sum() == (p > 0.5).sum() == 128
    assert (m.occupancy == 0).sum() == (p < 0.2).sum()
    assert (m.occupancy == -1).sum() == 256 - 128 - (p < 0.2).sum()


def test_row_flip_origin_and_frames(tmp_path):
    pixels = np.full((4, 6), 254, np.uint8)
    pixels[0, 5] = 0  # top-right pixel of the image
    m = pp.load_map(write_map(tmp_path, pixels, resolution=0.5, origin=[-1.0, 2.0, 0.0]))
    assert m.shape == (4, 6) and m.resolution == 0.5 and m.origin == (-1.0, 2.0, 0.0)
    assert m.occupancy[3, 5] == 100 and (m.occupancy == 100).sum() == 1
    # the top-right cell's centre in the world
    assert m.cell_to_world(3, 5) == (1.75, 3.75)
    assert m.world_to_cell(1.9, 3.9) == (3, 5)
    assert m.extent == (-1.0, 2.0, 2.0, 4.0)


def test_meta_and_relative_image_path(tmp_path):
    path = write_map(tmp_path, [[0, 254]], image="images/floor.png", mode="trinary")
    m = pp.load_map(path)
    assert Path(m.meta["image"]) == tmp_path / "images" / "floor.png"
    assert m.meta["yaml"] == str(path) and m.meta["negate"] == 0
    assert m.meta["occupied_thresh"] == 0.65 and m.meta["free_thresh"] == 0.196
    assert m.name == "map" and m.origin == (1.5, -2.0, 0.25)


# ----------------------------------------------------------------------------- round trips

FIXTURE = HealthCheck.function_scoped_fixture  # tmp_path is reused; each example overwrites
occupancy_grids = st.tuples(st.integers(1, 12), st.integers(1, 12), st.integers(0, 2**32 - 1))


@settings(max_examples=40, deadline=None, suppress_health_check=[FIXTURE])
@given(shape_seed=occupancy_grids, res=st.floats(0.01, 1.0), ox=st.floats(-50, 50),
       oy=st.floats(-50, 50), yaw=st.floats(-3.1, 3.1), fmt=st.sampled_from(["pgm", "png", "bmp"]))
def test_trinary_round_trip(tmp_path, shape_seed, res, ox, oy, yaw, fmt):
    rows, cols, seed = shape_seed
    occ = np.random.default_rng(seed).choice(np.array([-1, 0, 100], np.int8), size=(rows, cols))
    m = GridMap(occ, res, (ox, oy, yaw), name="x")
    back = pp.load_map(pp.save_map(m, tmp_path / "rt.yaml", image_format=fmt))
    assert np.array_equal(back.occupancy, occ)
    assert back.resolution == res and back.origin == (ox, oy, yaw)


@settings(max_examples=20, deadline=None, suppress_health_check=[FIXTURE])
@given(shape_seed=occupancy_grids)
def test_scale_and_raw_round_trip(tmp_path, shape_seed):
    rows, cols, seed = shape_seed
    rng = np.random.default_rng(seed)
    scale = rng.integers(-1, 101, size=(rows, cols)).astype(np.int8)
    m = GridMap(scale, 0.05, meta={"mode": "scale"})
    back = pp.load_map(pp.save_map(m, tmp_path / "s.yaml", image_format="png"))
    assert back.meta["mode"] == "scale" and np.array_equal(back.occupancy, scale)
    raw = rng.integers(-128, 128, size=(rows, cols)).astype(np.int8)
    back = pp.load_map(pp.save_map(GridMap(raw, 0.05), tmp_path / "r.yaml", mode="raw"))
    assert np.array_equal(back.occupancy, raw)


def test_every_scale_value_round_trips(tmp_path):
    occ = np.arange(-1, 101, dtype=np.int8).reshape(6, 17)
    back = pp.load_map(pp.save_map(GridMap(occ, 0.1), tmp_path / "all.yaml", mode="scale",
                                   image_format="png"))
    assert np.array_equal(back.occupancy, occ)


def test_save_is_atomic_and_leaves_no_temp_files(tmp_path):
    m = GridMap(np.zeros((3, 3), np.int8), 0.1)
    pp.save_map(m, tmp_path / "a.yaml")
    pp.save_map(m, tmp_path / "a.yaml")  # overwrite in place
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.pgm", "a.yaml"]


def test_save_rejects_what_the_format_cannot_hold(tmp_path):
    with pytest.raises(pp.MapFormatError, match="mode='scale'"):
        pp.save_map(GridMap(np.full((2, 2), 50, np.int8), 0.1), tmp_path / "t.yaml")
    with pytest.raises(pp.MapFormatError, match="png"):
        pp.save_map(GridMap(np.array([[-1, 50]], np.int8), 0.1), tmp_path / "s.yaml",
                    mode="scale", image_format="pgm")
    with pytest.raises(pp.ParameterError, match="image_format"):
        pp.save_map(GridMap(np.zeros((2, 2), np.int8), 0.1), tmp_path / "x.yaml",
                    image_format="jpg")
    with pytest.raises(pp.PPBookFileNotFoundError, match="does not exist"):
        pp.save_map(GridMap(np.zeros((2, 2), np.int8), 0.1), tmp_path / "no" / "x.yaml")


# ----------------------------------------------------------------------------- bad input

def yaml_with(tmp_path, text):
    Image.fromarray(np.zeros((2, 2), np.uint8)).save(tmp_path / "img.png")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    return path


GOOD = ("image: img.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")


@pytest.mark.parametrize("old, new, match", [
    ("resolution: 0.05", "resolution: 0", "resolution"),
    ("resolution: 0.05", "resolution: -0.1", "resolution"),
    ("resolution: 0.05", "resolution: abc", "resolution"),
    ("origin: [0, 0, 0]", "origin: [0, 0]", "origin"),
    ("origin: [0, 0, 0]", "origin: 3", "origin"),
    ("origin: [0, 0, 0]", "origin: [0, x, 0]", "origin"),
    ("origin: [0, 0, 0]", "origin: [0,0, 0.0, 0.0]", "strict_origin=False"),
    ("free_thresh: 0.196", "free_thresh: 0.7", "free_thresh < occupied_thresh"),
    ("occupied_thresh: 0.65", "occupied_thresh: 1.5", "<= 1"),
    ("free_thresh: 0.196", "free_thresh: -0.1", "0 <= free_thresh"),
    ("negate: 0", "negate: 2", "negate"),
    ("negate: 0\n", "negate: 0\nmode: fuzzy\n", "trinary, scale, raw"),
    ("negate: 0\n", "", "negate"),
    ("image: img.png", "image: ''", "image"),
    ("free_thresh: 0.196", "free_thresh: [0.196", "not valid YAML"),
])
def test_bad_yaml_raises_map_format_error(tmp_path, old, new, match):
    assert old in GOOD
    path = yaml_with(tmp_path, GOOD.replace(old, new))
    with pytest.raises(pp.MapFormatError, match=match):
        pp.load_map(path)


def test_good_yaml_loads_and_non_strict_origin_reads_three(tmp_path):
    assert pp.load_map(yaml_with(tmp_path, GOOD)).shape == (2, 2)
    path = yaml_with(tmp_path, GOOD.replace("origin: [0, 0, 0]", "origin: [1,2, 0.5, 9.0]"))
    m = pp.load_map(path, strict_origin=False)
    assert m.origin == (1.0, 2.0, 0.5) and m.meta["origin"] == [1, 2, 0.5, 9.0]


def test_missing_files_and_names(tmp_path):
    with pytest.raises(pp.PPBookFileNotFoundError, match="not found") as info:
        pp.load_map(tmp_path / "nope.yaml")
    assert isinstance(info.value, FileNotFoundError)
    path = yaml_with(tmp_path, GOOD.replace("img.png", "missing.png"))
    with pytest.raises(pp.PPBookFileNotFoundError, match="relative to the YAML"):
        pp.load_map(path)
    with pytest.raises(pp.PPBookFileNotFoundError, match="default") as info:
        pp.load_map("no_such_map")
    assert "alt1" in str(info.value) and "alt2" in str(info.value)


def test_not_a_mapping_and_not_an_image(tmp_path):
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    with pytest.raises(pp.MapFormatError, match="mapping"):
        pp.load_map(path)
    path = yaml_with(tmp_path, GOOD)
    (tmp_path / "img.png").write_text("this is not a png")
    with pytest.raises(pp.MapFormatError, match="cannot read image"):
        pp.load_map(path)
    with pytest.raises(pp.ParameterError, match="mode"):
        pp.load_map(yaml_with(tmp_path, GOOD), mode="binary")


def test_maps_dir_env_override(tmp_path, monkeypatch):
    pp.save_map(GridMap(np.zeros((2, 2), np.int8), 0.1), tmp_path / "mine.yaml")
    monkeypatch.setenv("PPBOOK_MAPS_DIR", str(tmp_path))
    assert pp.list_maps() == ["mine"]
    assert pp.load_map("mine").name == "mine"
    monkeypatch.setenv("PPBOOK_MAPS_DIR", str(tmp_path / "absent"))
    with pytest.raises(pp.PPBookFileNotFoundError, match="PPBOOK_MAPS_DIR"):
        pp.list_maps()


# ----------------------------------------------------------------------------- built-in maps

def test_builtin_maps_are_listed_small_and_enclosed():
    assert {"default", "alt1", "alt2"} <= set(pp.list_maps())
    assert pp.list_maps() == sorted(pp.list_maps())
    assert maps_dir() == REPO / "data" / "maps"
    sizes = {"default": (15, 15), "alt1": (12, 12), "alt2": (20, 15)}
    for name, (w, h) in sizes.items():
        m = pp.load_map(name)
        assert m.name == name and m.resolution == 0.05
        assert m.size_m == pytest.approx((w, h))
        assert (maps_dir() / f"{name}.pgm").stat().st_size < 300_000
        values = set(np.unique(m.occupancy).tolist())
        assert values == {-1, 0, 100}
        # unknown only outside the walls: no free cell touches an unknown cell
        free = m.occupancy == 0
        near_unknown = ndimage.binary_dilation(m.occupancy == -1, structure=np.ones((3, 3)))
        assert not (free & near_unknown).any()
        # unknown fringe all around, as in SLAM maps
        edges = np.concatenate([m.occupancy[0], m.occupancy[-1], m.occupancy[:, 0],
                                m.occupancy[:, -1]])
        assert (edges == -1).all()


@pytest.mark.parametrize("name", ["default", "alt1", "alt2"])
def test_builtin_free_space_is_one_room_for_the_seed_robot(name):
    """With the seed's footprint (inscribed 0.55 m) every free area is reachable: no door or
    corridor is too narrow."""
    m = pp.load_map(name)
    cm = pp.seed_costmap(m)
    drivable = cm.cost < 253
    labels, count = ndimage.label(drivable)
    assert count == 1
    assert drivable.sum() > 0.3 * (m.occupancy == 0).sum()


def test_default_map_seed_query_bends():
    m = pp.load_map("default")
    cm = pp.seed_costmap(m)
    start, goal = np.array([0.0, 0.0]), np.array([1.0, 3.0])
    for x, y in (start, goal):
        assert m.contains(x, y) and cm.cost[m.world_to_cell(x, y)] < 253
    t = np.linspace(0, 1, 400)[:, None]
    line = start + t * (goal - start)
    rows, cols = m.world_to_cell(line[:, 0], line[:, 1])
    assert (m.occupancy[rows, cols] == 100).any()  # a wall blocks the straight line


def test_make_maps_rewrites_the_committed_files(tmp_path):
    folder = REPO / "data" / "maps"
    spec = importlib.util.spec_from_file_location("make_maps", folder / "make_maps.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    written = module.main(tmp_path)
    assert len(written) == 3
    for yaml_path in written:
        for suffix in (".yaml", ".pgm"):
            ours = yaml_path.with_suffix(suffix).read_bytes()
            assert ours == (folder / yaml_path.with_suffix(suffix).name).read_bytes()


def test_gridmap_plot_uses_world_extent():
    m = pp.load_map("alt1")
    image = m.plot()
    assert image.get_extent() == list(m.extent)
    assert image.axes.get_xlabel() == "x [m]"


# ----------------------------------------------------------------------------- MovingAI

def test_movingai_read_and_round_trip(tmp_path):
    path = tmp_path / "tiny.map"
    path.write_text("type octile\nheight 3\nwidth 4\nmap\n.@..\nGTSO\n..W.\n")
    blocked = load_movingai(path)
    assert blocked.dtype == bool and blocked.shape == (3, 4)
    assert blocked.tolist() == [[False, True, False, False], [False, True, False, True],
                                [False, False, True, False]]
    back = load_movingai(save_movingai(blocked, tmp_path / "back.map"))
    assert np.array_equal(back, blocked)


@pytest.mark.parametrize("text, match", [
    ("height 1\nwidth 1\nmap\n.\n", "header"),
    ("type octile\nheight 2\nwidth 2\nmap\n..\n", "height 2"),
    ("type octile\nheight 1\nwidth 3\nmap\n..\n", "width 3"),
    ("type octile\nheight 1\nwidth 2\nmap\n.x\n", "'x'"),
    ("type octile\nheight one\nwidth 2\nmap\n..\n", "integers"),
    ("type octile\nsize 2\nmap\n..\n", "header line"),
])
def test_movingai_bad_files(tmp_path, text, match):
    path = tmp_path / "bad.map"
    path.write_text(text)
    with pytest.raises(pp.MapFormatError, match=match):
        load_movingai(path)


def test_movingai_missing_file(tmp_path):
    with pytest.raises(pp.PPBookFileNotFoundError):
        load_movingai(tmp_path / "none.map")
