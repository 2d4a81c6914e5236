"""World families: same seed same bytes, always solvable, difficulty recorded, refusals."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import shapely

from fuzzynav.errors import ParameterError
from fuzzynav.world.families import FAMILIES, generate_world
from fuzzynav.world.io import read_world
from fuzzynav.world.planning import difficulty

R = 0.45


def _solvable(world_free: shapely.Geometry, start: tuple[float, float],
              goal: tuple[float, float]) -> bool:
    """Independently of the planner: one piece of the free space shrunk by 1.01 r holds
    both ends (a disc 1 % larger than the footprint fits through)."""
    for part in shapely.get_parts(world_free.buffer(-1.01 * R, quad_segs=16)):
        if part.covers(shapely.Point(start)):
            return bool(part.covers(shapely.Point(goal)))
    return False


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_family_worlds_are_reproducible_valid_and_solvable(name: str, tmp_path: Path) -> None:
    for seed in (1,):
        made = generate_world(name, seed)
        assert made.text == generate_world(name, seed).text        # same seed, same bytes
        file = tmp_path / f"{name}-{seed}.yaml"
        file.write_text(made.text)
        world, doc = read_world(file)                               # the schema knows it all
        assert world.start is not None and world.goal is not None
        assert _solvable(world.free_space, world.start[:2], world.goal)
        recorded = doc.data["difficulty"]
        assert recorded["footprint_radius_m"] == R
        again = difficulty(world, R)                                # from the file's world
        assert again is not None
        for key, value in again.as_dict().items():
            assert recorded[key] == pytest.approx(value, rel=2e-3, abs=2e-4), key
        assert recorded["straight_line_m"] <= recorded["shortest_path_m"] + 1e-9
        assert doc.data["generator"] == {"family": name, "seed": seed,
                                         "size": list(FAMILIES[name].default_size_m),
                                         "options": made.options}
    assert generate_world(name, 2).text != made.text


def test_route_keeps_the_footprint_clear() -> None:
    made = generate_world("forest", 3)
    world = made.world()
    line = shapely.LineString(made.route.points)
    assert float(line.distance(world.obstacles)) >= R - 1e-9
    assert made.difficulty.shortest_path_m == pytest.approx(line.length)


def test_options_change_the_world_and_are_checked() -> None:
    dense = generate_world("forest", 4, options={"count": 60, "min_gap": 0.95})
    assert dense.text.count("\n  - ") > generate_world("forest", 4).text.count("\n  - ")
    assert "--set count=60 --set min_gap=0.95" in dense.text
    with pytest.raises(ParameterError, match=r"unknown option 'cont'; did you mean 'count'\?"
                                             r".*option 'posts': expected a number in \[0, 1\], "
                                             r"but got 2"):
        generate_world("forest", 0, options={"cont": 3, "posts": 2})
    with pytest.raises(ParameterError, match=r"option 'shape': expected one of cylinder, "
                                             r"block, but got 'blok'; did you mean 'block'\?"):
        generate_world("field", 0, options={"shape": "blok"})
    with pytest.raises(ParameterError, match=r"option 'steps': expected a whole number"):
        generate_world("field", 0, options={"steps": 1.5})


def test_unknown_family_has_a_did_you_mean_and_random_is_clutter() -> None:
    with pytest.raises(ParameterError, match=r"unknown world family 'forrest'; did you mean "
                                             r"'forest'\?"):
        generate_world("forrest", 0)
    assert generate_world("random", 5).text == generate_world("clutter", 5).text


@pytest.mark.parametrize(("family", "options", "reason"), [
    ("maze", {"cell": 1.0}, r"corridors 0\.9 m wide, and the footprint is 0\.9 m across"),
    ("rooms", {"door": 0.8}, r"doors 0\.8 m wide do not let the footprint"),
    ("forest", {"min_radius": 1.0, "max_radius": 0.5}, r"min_radius 1 m is above max_radius"),
    ("trap", {"width": 8.0}, r"a trap 8 m wide leaves"),
])
def test_parameters_that_cannot_be_solved_are_refused_with_the_reason(
        family: str, options: dict[str, float], reason: str) -> None:
    with pytest.raises(ParameterError, match=reason):
        generate_world(family, 0, options=options)


def test_a_field_too_full_to_cross_is_given_up_with_the_reason() -> None:
    with pytest.raises(ParameterError, match=r"field': none of 25 layouts drawn from seed 0 has "
                                             r"a way .* \(lower fill, or raise birth"):
        generate_world("field", 0, size_m=(9.0, 6.0),
                       options={"fill": 0.9, "steps": 0, "radius": 0.5})


def test_size_and_seed_are_checked() -> None:
    with pytest.raises(ParameterError, match=r"size_m: expected a width and height in"):
        generate_world("maze", 0, size_m=(0.0, 5.0))
    with pytest.raises(ParameterError, match=r"seed: expected a whole number >= 0"):
        generate_world("maze", -1)
    small = generate_world("maze", 2, size_m=(6.0, 4.5))
    assert "bounds: [0, 0, 6, 4.5]" in small.text
    assert math.isclose(small.size_m[0], 6.0)


def test_the_world_schema_checks_the_difficulty_keys(tmp_path: Path) -> None:
    from fuzzynav.errors import WorldError

    text = generate_world("trap", 0).text.replace("shortest_path_m:", "shortest_pth_m:")
    file = tmp_path / "t.yaml"
    file.write_text(text)
    with pytest.raises(WorldError, match=r"difficulty.shortest_pth_m: unknown key "
                                         r"'shortest_pth_m'.*did you mean 'shortest_path_m'"):
        read_world(file)
