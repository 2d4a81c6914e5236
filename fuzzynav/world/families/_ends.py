"""Where start and goal go: near the left and right walls, heading drawn at random."""

from __future__ import annotations

import numpy as np

from fuzzynav.world._layout import Layout

__all__ = ["left_to_right"]


def left_to_right(rng: np.random.Generator, size_m: tuple[float, float], r: float, *,
                  inset_m: float = 1.2) -> Layout:
    """An empty layout with the start ``inset_m`` from the left wall, the goal as far from
    the right, each at a height drawn clear of the floor and ceiling walls."""
    width, height = size_m
    margin = r + 0.3
    start = (inset_m, float(rng.uniform(margin, height - margin)),
             float(rng.uniform(-180.0, 180.0)))
    goal = (width - inset_m, float(rng.uniform(margin, height - margin)))
    return Layout(size_m, start, goal)
