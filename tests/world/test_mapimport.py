"""ROS map_server maps -> worlds, with maps drawn in the test (PGM and PNG via Pillow)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from click.testing import CliRunner
from PIL import Image

from fuzzynav.cli import main
from fuzzynav.errors import WorldError
from fuzzynav.world.io import load_world
from fuzzynav.world.mapimport import world_from_map

FREE, WALL, UNKNOWN = 254, 0, 205   # map_saver's grey levels


def _map(tmp: Path, pixels: np.ndarray, *, name: str = "m", suffix: str = ".pgm",
         extra: str = "", origin: str = "[-1.0, -2.0, 0.0]", mode: str = "L",
         negate: int = 0) -> Path:
    Image.fromarray(pixels.astype(np.uint8), mode=mode).save(tmp / f"{name}{suffix}")
    (tmp / f"{name}.yaml").write_text(
        f"image: {name}{suffix}\nresolution: 0.1\norigin: {origin}\nnegate: {negate}\n"
        f"occupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}")
    return tmp / f"{name}.yaml"


def _room() -> np.ndarray:
    """A 10 x 6 m room (100 x 60 cells): walls one cell thick, a 0.5 x 2 m block."""
    img = np.full((60, 100), FREE)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = WALL
    img[20:40, 40:45] = WALL          # rows 20..39 from the top: y = 2..4 m above the bottom
    return img


def test_occupied_cells_become_polygons_in_the_map_frame(tmp_path: Path) -> None:
    made = world_from_map(_map(tmp_path, _room()), start=(0.0, 0.0, 90.0), goal=(7.5, 1.0))
    out = tmp_path / "w.yaml"
    out.write_text(made.text)
    world = load_world(out)
    assert world.bounds == (-1.0, -2.0, 9.0, 4.0)               # origin = lower-left pixel
    block = shapely.box(-1.0 + 4.0, -2.0 + 2.0, -1.0 + 4.5, -2.0 + 4.0)
    walls = shapely.box(-1, -2, 9, 4).difference(shapely.box(-0.9, -1.9, 8.9, 3.9))
    expected = shapely.union_all([block, walls])
    assert world.obstacles.symmetric_difference(expected).area == pytest.approx(0, abs=1e-9)
    assert world.start == pytest.approx((0.0, 0.0, math.pi / 2))
    assert made.difficulty.shortest_path_m >= math.dist((0, 0), (7.5, 1.0))
    assert "difficulty:" in made.text and "family: map" in made.text


def test_unknown_cells_are_obstacles_and_negate_flips(tmp_path: Path) -> None:
    img = _room()
    img[45:60, 70:100] = UNKNOWN                                # bottom right: unseen
    world = _load(world_from_map(_map(tmp_path, img)).text, tmp_path)
    assert not world.contains(-1.0 + 8.5, -2.0 + 0.8)           # inside the unknown patch
    assert world.contains(-1.0 + 8.5, -2.0 + 3.0)
    flipped = world_from_map(_map(tmp_path, 255 - _room(), name="n", negate=1))
    assert "negate" not in flipped.text
    assert _load(flipped.text, tmp_path).obstacles.area == pytest.approx(
        _load(world_from_map(_map(tmp_path, _room(), name="p")).text, tmp_path).obstacles.area)


def test_png_raw_mode_and_yaw(tmp_path: Path) -> None:
    img = np.zeros((20, 40))                                    # raw: 0 % occupied = free
    img[:, -1] = 100                                            # a wall on the right edge
    yaml = _map(tmp_path, img, suffix=".png", extra="mode: raw\n", origin="[0, 0, 1.5707963]")
    world = _load(world_from_map(yaml).text, tmp_path)
    # turned a quarter turn about the origin: the map's x runs along the world's y
    assert world.bounds == pytest.approx((-2.0, 0.0, 0.0, 4.0), abs=1e-3)
    assert world.obstacles.area == pytest.approx(0.1 * 2.0, abs=1e-3)
    assert world.obstacles.bounds == pytest.approx((-2.0, 3.9, 0.0, 4.0), abs=1e-3)


def test_transparent_pixels_are_unknown(tmp_path: Path) -> None:
    rgba = np.zeros((10, 10, 4))
    rgba[..., :3] = 255
    rgba[..., 3] = 255
    rgba[:, :5, 3] = 0                                          # left half transparent
    world = _load(world_from_map(_map(tmp_path, rgba, suffix=".png", mode="RGBA")).text,
                  tmp_path)
    assert world.obstacles.area == pytest.approx(0.5 * 1.0)


def test_sixteen_bit_grey_reads_like_eight_bit(tmp_path: Path) -> None:
    deep = (_room().astype(np.float64) * (65535 / 255)).astype(np.uint16)
    Image.fromarray(deep).save(tmp_path / "d.png")
    (tmp_path / "d.yaml").write_text("image: d.png\nresolution: 0.1\norigin: [-1, -2, 0]\n")
    eight = _load(world_from_map(_map(tmp_path, _room())).text, tmp_path)
    sixteen = _load(world_from_map(tmp_path / "d.yaml").text, tmp_path)
    assert sixteen.obstacles.symmetric_difference(eight.obstacles).area == pytest.approx(0)


def test_a_bad_map_file_gets_every_problem_located(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("image: nope.pgm\nresolution: -1\norigin: [0, 0]\nmode: trinry\n"
                   "negat: 1\n")
    with pytest.raises(WorldError) as err:
        world_from_map(bad)
    text = str(err.value)
    assert f"{bad}:2:13: resolution: expected a number > 0, but got -1" in text
    assert f"{bad}:3:9: origin: expected at least 3 items, but got 2" in text
    assert "mode: expected one of: trinary, scale, raw" in text and "did you mean 'trinary'" in text
    assert f"{bad}:5:1: negat: unknown key 'negat'" in text and "did you mean 'negate'" in text
    worse = tmp_path / "worse.yaml"
    worse.write_text("image: nope.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n")
    with pytest.raises(WorldError) as err:
        world_from_map(worse)
    assert len(err.value.problems) == 2
    assert f"{worse}:1:8: image: no such image: 'nope.pgm'" in str(err.value)
    assert (f"{worse}:4:14: free_thresh: expected free_thresh < occupied_thresh, but got "
            "0.9 and 0.65") in str(err.value)
    (tmp_path / "junk.pgm").write_bytes(b"not an image")
    junk = tmp_path / "junk.yaml"
    junk.write_text("image: junk.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n")
    with pytest.raises(WorldError, match=r"junk.yaml:1:8: image: cannot read image 'junk.pgm'"):
        world_from_map(junk)


def test_from_map_command(tmp_path: Path) -> None:
    yaml = _map(tmp_path, _room())
    out = tmp_path / "office.yaml"
    ok = CliRunner().invoke(main, ["world", "from-map", str(yaml), "--out", str(out),
                                   "--start", "0,0,0", "--goal", "7.5,1"])
    assert ok.exit_code == 0, ok.output
    assert load_world(out).goal == (7.5, 1.0)
    blocked = CliRunner().invoke(main, ["world", "from-map", str(yaml), "--out", str(out),
                                        "--start", "3.2,1,0", "--goal", "7.5,1"])
    assert blocked.exit_code == 1
    assert "no way from the start (3.2, 1)" in blocked.stderr
    usage = CliRunner().invoke(main, ["world", "from-map", str(yaml), "--out", str(out),
                                      "--goal", "7.5"])
    assert usage.exit_code == 2 and "expected X,Y as 2 numbers" in usage.stderr


def _load(text: str, tmp: Path) -> object:
    path = tmp / "loaded.yaml"
    path.write_text(text)
    return load_world(path)
