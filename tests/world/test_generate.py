"""Random worlds: valid, connected for the footprint, and the same bytes for the same seed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.errors import ParameterError
from fuzzynav.world.generate import random_world_yaml
from fuzzynav.world.io import load_world


@settings(deadline=None, max_examples=12)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 25))
def test_random_world_is_valid_and_connected(tmp_path_factory: pytest.TempPathFactory,
                                             seed: int, n: int) -> None:
    text = random_world_yaml(np.random.default_rng(seed), n)
    assert text == random_world_yaml(np.random.default_rng(seed), n)
    path = tmp_path_factory.mktemp("w") / "random.yaml"
    path.write_text(text)
    world = load_world(path)  # valid: start and goal clear of everything by 0.45 m
    assert world.start is not None and world.goal is not None
    reachable = world.free_space.buffer(-0.45)
    part = next(p for p in shapely.get_parts(reachable) if p.covers(shapely.Point(
        world.start[:2])))
    assert part.covers(shapely.Point(world.goal))


def test_obstacles_are_placed_and_seeds_differ(tmp_path: Path) -> None:
    a = random_world_yaml(np.random.default_rng(1), 12, (14.0, 9.0))
    b = random_world_yaml(np.random.default_rng(2), 12, (14.0, 9.0))
    assert a != b
    assert "12 of 12 obstacles placed" in a
    assert a.count("\n  - ") == 12
    assert "bounds: [0, 0, 14, 9]" in a


def test_too_small_a_room_is_refused() -> None:
    with pytest.raises(ParameterError, match=r"size_m: expected at least 3\.6 x 1\.8 m"):
        random_world_yaml(np.random.default_rng(0), 3, (2.0, 2.0))
