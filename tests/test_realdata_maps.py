"""load_map against ROS map_server's own test images and real SLAM maps (../shared/realdata).

Expected occupancies come from map_server's test sources (see realdata/README.md, section 1);
pixel facts are read from the images with Pillow, independently of ppbook's loader.
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import ppbook as pp

pytestmark = pytest.mark.realdata


def expected_csv(path):
    return np.loadtxt(path, delimiter=",", dtype=int)


def yaml_for(tmp_path, image, **keys):
    """A YAML in tmp_path pointing at a realdata image by absolute path (nothing is copied)."""
    doc = {"image": str(image), "resolution": 0.1, "origin": [0.0, 0.0, 0.0], "negate": 0,
           "occupied_thresh": 0.65, "free_thresh": 0.196, **keys}
    path = tmp_path / f"{image.stem}_{len(list(tmp_path.iterdir()))}.yaml"
    path.write_text("".join(f"{k}: {v}\n" for k, v in doc.items()))
    return path


def pixels(path):
    with Image.open(path) as img:
        return np.asarray(img)


def test_nav2_testmap_yaml(realdata):
    folder = realdata / "ros_maps" / "map_server_test_nav2"
    m = pp.load_map(folder / "testmap.yaml")
    assert m.resolution == 0.1 and m.origin == (2.0, 3.0, 1.0) and m.meta["mode"] == "trinary"
    assert np.array_equal(m.occupancy, expected_csv(folder / "testmap_expected_occupancy.csv"))


@pytest.mark.parametrize("fmt", ["pgm", "png", "bmp"])
def test_nav2_testmap_every_format(realdata, tmp_path, fmt):
    folder = realdata / "ros_maps" / "map_server_test_nav2"
    m = pp.load_map(yaml_for(tmp_path, folder / f"testmap.{fmt}", mode="trinary"))
    assert np.array_equal(m.occupancy, expected_csv(folder / "testmap_expected_occupancy.csv"))


def test_ros1_testmaps(realdata):
    folder = realdata / "ros_maps" / "map_server_test_ros1"
    m = pp.load_map(folder / "testmap.yaml")
    assert m.meta["mode"] == "trinary"  # no mode key: the default
    assert np.array_equal(m.occupancy, expected_csv(folder / "testmap_expected_occupancy.csv"))
    m2 = pp.load_map(folder / "testmap2.yaml")
    assert m2.meta["negate"] == 1 and m2.origin == (-2.0, -3.0, -1.0) and m2.shape == (12, 12)
    assert np.array_equal(m2.occupancy, expected_csv(folder / "testmap2_expected_occupancy.csv"))


def test_spectrum_counts_in_each_mode(realdata, tmp_path):
    image = realdata / "ros_maps" / "map_server_test_ros1" / "spectrum.png"
    path = yaml_for(tmp_path, image, occupied_thresh=0.65, free_thresh=0.1)
    tri = pp.load_map(path, mode="trinary").occupancy
    assert ((tri == 100).sum(), (tri == 0).sum(), (tri == -1).sum()) == (90, 26, 140)
    scale = pp.load_map(path, mode="scale").occupancy
    assert (scale == 100).sum() == 90 and (scale == 0).sum() == 26
    assert ((scale >= 1) & (scale <= 99)).sum() == 140
    raw = pp.load_map(path, mode="raw").occupancy.view(np.uint8)
    assert np.array_equal(np.sort(raw.ravel()), np.arange(256))
    assert np.array_equal(raw, pixels(image)[::-1])  # raw values, flipped rows


def check_trinary_against_pixels(m, image, occ_th, free_th):
    """Occupancy equals the map_server rule applied to the image's own grey levels, flipped."""
    grey = pixels(image).astype(float)
    p = (255 - grey) / 255
    expected = np.where(p > occ_th, 100, np.where(p < free_th, 0, -1))[::-1]
    assert np.array_equal(m.occupancy, expected)


@pytest.mark.parametrize("folder, yaml, shape, origin", [
    ("turtlebot3_world", "map.yaml", (384, 384), (-10.0, -10.0, 0.0)),
    ("turtlebot3_world_nav2", "map.yaml", (384, 384), (-10.0, -10.0, 0.0)),
    ("turtlebot3_house", "turtlebot3_house.yaml", (384, 384), (-10.0, -10.0, 0.0)),
    ("lse_arena", "lse_arena.yaml", (60, 80), (0.0, 0.0, 0.0)),
    ("willow_full", "willow-full.yaml", (526, 584), (0.0, 0.0, 0.0)),
])
def test_real_slam_maps(realdata, folder, yaml, shape, origin):
    m = pp.load_map(realdata / "ros_maps" / folder / yaml)
    assert m.shape == shape and m.origin == origin
    check_trinary_against_pixels(m, m.meta["image"], 0.65, 0.196)
    grey = pixels(m.meta["image"])
    if folder.startswith("turtlebot3"):  # {0, 205, 254} maps: one grey level per class
        assert set(np.unique(grey).tolist()) == {0, 205, 254}
        assert ((m.occupancy == 100).sum(), (m.occupancy == -1).sum(), (m.occupancy == 0).sum()) \
            == ((grey == 0).sum(), (grey == 205).sum(), (grey == 254).sum())
    elif folder == "lse_arena":
        # the realdata README says {0, 205, 254}; the file really holds {0, 239, 255}: no unknown
        assert set(np.unique(grey).tolist()) == {0, 239, 255}
        assert set(np.unique(m.occupancy).tolist()) == {0, 100}
        assert (m.occupancy == 100).sum() == (grey == 0).sum()
    else:
        assert m.resolution == 0.1 and len(np.unique(grey)) == 255
        assert set(np.unique(m.occupancy).tolist()) == {-1, 0, 100}


def test_two_slam_runs_of_turtlebot3_world(realdata):
    a = pp.load_map(realdata / "ros_maps" / "turtlebot3_world" / "map.yaml")
    b = pp.load_map(realdata / "ros_maps" / "turtlebot3_world_nav2" / "map.yaml")
    assert {(a.occupancy == 100).sum(), (b.occupancy == 100).sum()} == {795, 870}


def test_depot_grey_is_free(realdata):
    m = pp.load_map(realdata / "ros_maps" / "depot" / "depot.yaml")
    assert m.shape == (307, 604) and m.meta["free_thresh"] == 0.25
    assert not (m.occupancy == -1).any()  # p(205) = 0.196 < 0.25
    grey = pixels(m.meta["image"])
    assert (m.occupancy == 100).sum() == (grey == 0).sum()
    assert (m.occupancy == 0).sum() == ((grey == 205) | (grey == 254)).sum()


def test_warehouse_resolution_origin_and_thresholds(realdata):
    m = pp.load_map(realdata / "ros_maps" / "warehouse" / "warehouse.yaml")
    assert m.resolution == 0.03 and m.origin == (-15.1, -25.0, 0.0) and m.shape == (1674, 1006)
    assert m.size_m == pytest.approx((1006 * 0.03, 1674 * 0.03))
    grey = pixels(m.meta["image"])
    assert set(np.unique(grey).tolist()) == {0, 205, 254, 255}
    check_trinary_against_pixels(m, m.meta["image"], 0.65, 0.1)
    assert (m.occupancy == -1).sum() == (grey == 205).sum()  # 0.1 < 0.196 < 0.65


def test_big_lab_four_element_origin(realdata):
    path = realdata / "ros_maps" / "upo_big_lab" / "big_lab.yaml"
    with pytest.raises(pp.MapFormatError, match="strict_origin=False"):
        pp.load_map(path)
    m = pp.load_map(path, strict_origin=False)
    assert m.origin == (0.0, 0.0, 0.0) and m.shape == (847, 1144)
    assert m.meta["origin"] == [0, 0, 0.0, 0.0]
    check_trinary_against_pixels(m, m.meta["image"], 0.65, 0.196)


def test_real_map_inflates_and_round_trips(realdata, tmp_path):
    m = pp.load_map(realdata / "ros_maps" / "turtlebot3_world" / "map.yaml")
    back = pp.load_map(pp.save_map(m, tmp_path / "tb3.yaml"))
    assert np.array_equal(back.occupancy, m.occupancy) and back.origin == m.origin
    cm = pp.seed_costmap(m)
    assert (cm.cost == 254).sum() == (m.occupancy == 100).sum()
    assert cm.cost.dtype == np.uint8 and set(np.unique(cm.cost).tolist()) >= {253, 254, 255}


def double_corners(b):
    """2 x 2 windows where two blocked cells touch only at a corner."""
    main = b[:-1, :-1] & b[1:, 1:] & ~b[:-1, 1:] & ~b[1:, :-1]
    anti = b[:-1, 1:] & b[1:, :-1] & ~b[:-1, :-1] & ~b[1:, 1:]
    return int(main.sum() + anti.sum())


@pytest.mark.parametrize("path, shape, corners", [
    ("arena/arena.map", (49, 49), 0),
    ("den312d/den312d.map", (81, 65), 0),  # 65 wide, 81 high
    ("random512-20-0/random512-20-0.map", (512, 512), 12130),
    ("anyangle_benchmark/maps/AR0500SR.map", (320, 320), 0),
    ("anyangle_benchmark/maps/maze512-2-5.map", (512, 512), 0),
    ("anyangle_benchmark/maps/Milan_1_1024.map", (1024, 1024), 2),
])
def test_movingai_maps(realdata, path, shape, corners):
    file = realdata / "movingai" / path
    blocked = pp.load_movingai(file)
    assert blocked.shape == shape and blocked.dtype == bool
    body = file.read_text().splitlines()[4:]
    assert blocked.sum() == sum(line.count("@") + line.count("T") for line in body)
    assert double_corners(blocked) == corners


@pytest.mark.parametrize("scen", ["arena/arena.map.scen", "den312d/den312d.map.scen"])
def test_movingai_scenario_endpoints_are_passable(realdata, scen):
    """Scenario starts and goals (x = column, y = row) all lie on passable cells."""
    file = realdata / "movingai" / scen
    rows = [line.split("\t") for line in file.read_text().splitlines()[1:] if line.strip()]
    blocked = pp.load_movingai(file.with_suffix(""))
    h, w = blocked.shape
    for row in rows:
        assert (int(row[2]), int(row[3])) == (w, h)
        sx, sy, gx, gy = (int(v) for v in row[4:8])
        assert not blocked[sy, sx] and not blocked[gy, gx]
