"""The coordinate search: it stays feasible, finds a box-constrained minimum, keeps the best
vector on Ctrl-C and repeats itself for a seed."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzynav.learn.search import coordinate_search


def _box(theta: np.ndarray) -> bool:
    return bool(np.all(theta >= 0.0) and np.all(theta <= 1.0) and theta[0] <= theta[1])


def test_minimum_on_the_boundary_of_the_feasible_set() -> None:
    target = np.array([0.8, 0.3, 1.7])      # theta0 <= theta1 and <= 1 bind: (0.55, 0.55, 1)
    seen: list[np.ndarray] = []

    def loss(theta: np.ndarray) -> float:
        assert _box(theta)                  # never asked about an infeasible vector
        seen.append(theta)
        return float(np.sum((theta - target) ** 2))

    result = coordinate_search(loss, np.full(3, 0.2), _box, steps=np.full(3, 0.25),
                               floors=np.full(3, 1e-4), rng=np.random.default_rng(0),
                               max_evaluations=5000)
    assert result.theta == pytest.approx([0.55, 0.55, 1.0], abs=2e-3)
    assert result.loss < result.initial_loss and not result.interrupted
    assert result.evaluations == len(seen)


def test_ctrl_c_keeps_the_best_so_far() -> None:
    calls = {"n": 0}

    def loss(theta: np.ndarray) -> float:
        calls["n"] += 1
        if calls["n"] == 30:
            raise KeyboardInterrupt
        return float(np.sum((theta - 0.9) ** 2))

    result = coordinate_search(loss, np.zeros(2), _box, steps=np.full(2, 0.1),
                               floors=np.full(2, 1e-3), rng=np.random.default_rng(1))
    assert result.interrupted and result.evaluations == 29
    assert result.loss == pytest.approx(float(np.sum((result.theta - 0.9) ** 2)))
    assert result.loss < result.initial_loss


def test_same_seed_same_path() -> None:
    def run(seed: int) -> np.ndarray:
        return coordinate_search(lambda t: float(np.sum(np.abs(t - 0.37))), np.zeros(4),
                                 lambda t: bool(np.all(np.abs(t) <= 1)),
                                 steps=np.full(4, 0.3), floors=np.full(4, 1e-3),
                                 rng=np.random.default_rng(seed), max_evaluations=40).theta
    np.testing.assert_array_equal(run(3), run(3))
