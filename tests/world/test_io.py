"""World files: every shipped world, both formats, and every kind of problem at once."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely

from fuzzynav.errors import WorldError
from fuzzynav.world.io import load_world
from fuzzynav.world.model import World

WORLDS = Path(__file__).resolve().parents[2] / "worlds"
SHIPPED = sorted([*WORLDS.glob("*.yaml"), *WORLDS.glob("*.geojson")])
FOOTPRINT_M = 0.45


def _connected(world: World, a: tuple[float, float], b: tuple[float, float],
               radius: float) -> bool:
    reachable = world.free_space.buffer(-radius)
    for part in shapely.get_parts(reachable):
        if part.covers(shapely.Point(a)):
            return bool(part.covers(shapely.Point(b)))
    return False


def test_the_worlds_the_issue_asks_for_are_shipped() -> None:
    names = {p.stem for p in SHIPPED}
    assert {"empty", "corridor", "office", "cluttered", "u_trap", "doorway", "lab"} <= names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_world_loads_and_the_robot_fits(path: Path) -> None:
    world = load_world(path)
    assert world.start is not None
    assert world.clearance(*world.start[:2]) >= FOOTPRINT_M
    assert not world.collides(world.start[0], world.start[1], FOOTPRINT_M)
    if world.goal is not None:
        assert world.clearance(*world.goal) >= FOOTPRINT_M
        # Far apart, and connected for the footprint (with a margin of 5 cm a side).
        xmin, ymin, xmax, ymax = world.bounds
        diagonal = math.hypot(xmax - xmin, ymax - ymin)
        assert math.dist(world.start[:2], world.goal) > 0.5 * diagonal
        assert _connected(world, world.start[:2], world.goal, FOOTPRINT_M + 0.05)


def test_lab_is_of_the_papers_scale() -> None:
    world = load_world(WORLDS / "lab.yaml")
    xmin, ymin, xmax, ymax = world.bounds
    assert (xmax - xmin, ymax - ymin) == (8.0, 6.0)


def test_doorway_is_narrow_but_passable() -> None:
    world = load_world(WORLDS / "doorway.yaml")
    assert world.start is not None and world.goal is not None
    assert _connected(world, world.start[:2], world.goal, 0.6)   # 1.2 m fits through
    assert not _connected(world, world.start[:2], world.goal, 0.7)  # 1.4 m does not


def test_u_trap_cavity_faces_the_start_with_the_goal_behind() -> None:
    world = load_world(WORLDS / "u_trap.yaml")
    assert world.start is not None and world.goal is not None
    sight = shapely.LineString([world.start[:2], world.goal])
    assert sight.intersects(world.obstacles)  # the straight line is blocked by the U
    assert world.contains(7.0, 5.0)  # the cavity is free space a robot can enter


def test_geojson_and_yaml_describe_the_same_doorway() -> None:
    a = load_world(WORLDS / "doorway.yaml")
    b = load_world(WORLDS / "doorway.geojson")
    assert a.bounds == b.bounds and a.start == b.start and a.goal == b.goal
    assert a.obstacles.symmetric_difference(b.obstacles).area < 1e-12
    assert np.array_equal(np.sort(a.edges, axis=0), np.sort(b.edges, axis=0))


def test_spec_example_loads_with_degrees_turned_to_radians(tmp_path: Path) -> None:
    path = tmp_path / "office.yaml"
    path.write_text(
        "name: office\nbounds: [0, 0, 12, 8]\nobstacles:\n"
        "  - polygon: [[2, 2], [4, 2], [4, 3], [2, 3]]\n"
        "  - circle: {center: [7, 5], radius: 0.4}\n"
        "  - wall: {from: [6, 0], to: [6, 4], thickness: 0.1}\n"
        '  - wkt: "POLYGON ((9 1, 10 1, 10 2, 9 2, 9 1))"\n'
        "start: {x: 1, y: 1, psi: 90}\ngoal: {x: 11, y: 7}\nvia_points: [[5, 6]]\n")
    world = load_world(path)
    assert world.start == (1.0, 1.0, math.pi / 2)
    assert world.via_points == ((5.0, 6.0),)
    # Polygon 2 + circle ~0.5 + wall 0.4 + wkt 1 = the union's area.
    circle = math.pi * 0.4**2 * (32 * math.sin(2 * math.pi / 32) / (2 * math.pi))
    assert world.obstacles.area == pytest.approx(2 + circle + 0.4 + 1, rel=1e-9)


BAD = """\
name: bad
bounds: [0, 0, 10, 8]
obstacels: []
obstacles:
  - polygon: [[1, 1], [3, 3], [3, 1], [1, 3]]
  - wall: {from: [5, 5], to: [5, 5], thickness: 0.1}
  - wkt: "POLYGON ((9 1, 10 1"
  - circle: {center: [2, 6], radius: 0.5}
  - circle: {center: [30, 30], radius: 1}
  - box: [1, 2]
start: {x: 2, y: 6.2, psi: 0}
goal: {x: 12, y: 4}
via_points: [[8.8, 7.7]]
"""


def _problems(tmp_path: Path, text: str, name: str = "bad.yaml") -> list[str]:
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(WorldError) as info:
        load_world(path)
    return [str(p) for p in info.value.problems]


def test_every_problem_of_a_file_at_once_with_positions(tmp_path: Path) -> None:
    text = "\n".join(_problems(tmp_path, BAD))
    f = str(tmp_path / "bad.yaml")
    assert f"{f}:3:1: obstacels: unknown key 'obstacels'" in text
    assert "did you mean 'obstacles'?" in text
    assert f"{f}:5:14: obstacles[0].polygon: polygon is not valid: Self-intersection" in text
    assert "'from' equals 'to'" in text
    assert "obstacles[2].wkt: not valid WKT" in text
    assert "obstacles[4]: this circle lies entirely outside the bounds" in text
    assert "obstacles[5].box: unknown key 'box'; expected one of: circle, polygon, wall, wkt" \
        in text
    assert f"{f}:11:8: start: start (2, 6.2) is inside obstacles[3] (circle)" in text
    assert "goal: goal (12, 4) is outside the bounds [0, 0, 10, 8]" in text
    assert ("via_points[0]: via point 0 (8.8, 7.7) is 0.3 m from the outer walls; the robot "
            "footprint (radius 0.45 m) needs 0.15 m more") in text


def test_too_close_says_by_how_much_and_to_what(tmp_path: Path) -> None:
    text = _problems(tmp_path, "bounds: [0, 0, 10, 8]\nobstacles:\n"
                               "  - polygon: [[2, 2], [4, 2], [4, 3], [2, 3]]\n"
                               "start: {x: 4.2, y: 2.5}\n")
    assert text == [f"{tmp_path / 'bad.yaml'}:4:8: start: start (4.2, 2.5) is 0.2 m from "
                    "obstacles[0] (polygon); the robot footprint (radius 0.45 m) needs 0.25 m "
                    "more"]


def test_bounds_out_of_order_and_wrong_types(tmp_path: Path) -> None:
    text = _problems(tmp_path, "bounds: [5, 0, 1, 8]\nobstacles:\n  - circle: {center: [1, x],"
                               " radius: -1}\n")
    joined = "\n".join(text)
    assert "bounds: expected [xmin, ymin, xmax, ymax] with xmin < xmax" in joined
    assert "obstacles[0].circle.center[1]: expected a number, but got text 'x'" in joined
    assert "obstacles[0].circle.radius: expected a number > 0, but got -1" in joined


def test_wkt_of_a_line_is_refused(tmp_path: Path) -> None:
    text = _problems(tmp_path, 'bounds: [0, 0, 5, 5]\nobstacles:\n'
                               '  - wkt: "LINESTRING (0 0, 1 1)"\n')
    assert text[0].endswith("obstacles[0].wkt: expected a POLYGON or MULTIPOLYGON, but got "
                            "LINESTRING")


def test_geojson_problems(tmp_path: Path) -> None:
    text = "\n".join(_problems(tmp_path, """{
  "type": "FeatureCollection", "bbox": [0, 0, 10, 10],
  "features": [
    {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [5, 5]}},
    {"type": "Feature", "properties": {"thicknes": 0.1},
     "geometry": {"type": "LineString", "coordinates": [[1, 1], [2, 2]]}},
    {"type": "Feature", "properties": {"role": "start"},
     "geometry": {"type": "Point", "coordinates": [8, 8]}},
    {"type": "Feature", "properties": {"role": "start"},
     "geometry": {"type": "Point", "coordinates": [8, 2]}}
  ]
}""", name="bad.geojson"))
    assert "features[0]: a Point obstacle needs a 'radius' property" in text
    assert "features[1].properties.thicknes: unknown key 'thicknes'" in text
    assert "did you mean 'thickness'?" in text
    assert "features[1]: a LineString wall needs a 'thickness' property" in text
    assert "features[3]: a second start point; a world has one" in text


def test_missing_file_and_not_yaml(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match="no such file"):
        load_world(tmp_path / "nowhere.yaml")
    assert "invalid YAML" in _problems(tmp_path, "bounds: [0, 0\n")[0]
