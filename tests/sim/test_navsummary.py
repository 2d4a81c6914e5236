"""The summary's least clearance: exact, though most rows are bounded rather than measured."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzynav.sim.navsummary import _min_clearance
from fuzzynav.world import load_world

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("name", ["office", "cluttered"])
@pytest.mark.parametrize("seed", range(4))
def test_least_clearance_is_the_brute_force_minimum_bit_for_bit(name: str, seed: int) -> None:
    world = load_world(ROOT / "worlds" / f"{name}.yaml")
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = world.bounds
    n = int(rng.integers(1, 3000))
    # a random walk of platform-sized steps (some into obstacles: negative clearances)
    steps = rng.normal(0.0, 0.004, (n, 2)).cumsum(axis=0)
    x = np.clip(rng.uniform(xmin, xmax) + steps[:, 0], xmin - 0.5, xmax + 0.5)
    y = np.clip(rng.uniform(ymin, ymax) + steps[:, 1], ymin - 0.5, ymax + 0.5)
    assert _min_clearance(world, x, y) == float(np.min(world.clearance(x, y)))


def test_a_platform_standing_still_and_one_jumping_about() -> None:
    world = load_world(ROOT / "worlds" / "office.yaml")
    still = np.full(50, 2.0)
    assert _min_clearance(world, still, still) == float(world.clearance(2.0, 2.0))
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0.0, 10.0, 500), rng.uniform(0.0, 8.0, 500)
    assert _min_clearance(world, x, y) == float(np.min(world.clearance(x, y)))
