"""Data-driven partitions: k-means centres, class thresholds, board-graded memberships."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fuzzynav import rulebase_from_dict
from fuzzynav.fuzzy.model import Mode
from fuzzynav.learn.partition import class_thresholds, kmeans_centres, memberships, spread
from fuzzynav.learn.template import input_partition, output_partition


def test_kmeans_finds_the_values_of_discrete_targets() -> None:
    y = np.repeat([-18.0, 0.0, 18.0, 41.0], [500, 300, 120, 60])
    assert kmeans_centres(y, 4, -60, 60, 3.8) == pytest.approx([-18, 0, 18, 41])


def test_thresholds_sit_where_the_classes_change() -> None:
    x = np.linspace(0.01, 3.99, 400)
    labels = np.where(x < 1.0, 0, np.where(x < 2.5, 1, 0))
    cuts = class_thresholds(x, labels, 2, 0.0, 4.0, candidates=64)
    step = 4.0 / 63
    assert cuts[0] == pytest.approx(1.0, abs=step) and cuts[1] == pytest.approx(2.5, abs=step)
    # a third threshold gains nothing: the median of the most populous segment
    assert len(class_thresholds(x, labels, 3, 0.0, 4.0, candidates=64)) == 3


def test_spread_keeps_order_and_gap() -> None:
    assert spread([1.0, 1.0, 1.0], 0.0, 4.0, 0.5) == pytest.approx([1.0, 1.5, 2.0])
    assert spread([3.9, 4.0], 0.0, 4.0, 0.5) == pytest.approx([3.5, 4.0])


def test_partitions_are_strong() -> None:
    terms = input_partition([1.0, 1.5, 2.5, 2.5], 0.0, 4.0)
    assert terms == {"near": {"trapezoid": [0, 0, 1, 1.5]},
                     "mid": {"trapezoid": [1, 1.5, 2.5, 2.5]},
                     "far": {"trapezoid": [2.5, 2.5, 4, 4]}}
    assert output_partition([-18, 0, 18, 41], -60, 60)["t1"] == {"triangle": [-36, -18, 0]}
    assert output_partition([-18, 0, 18, 41], -60, 60)["t4"] == {"triangle": [18, 41, 60]}


def test_board_memberships_are_the_chips_grades() -> None:
    rb = rulebase_from_dict({
        "name": "probe", "engine": {"mode": "board"},
        "inputs": {"a": {"range": [0, 4], "terms": {"t": {"triangle": [0, 1, 2]},
                                                   "u": {"triangle": [1, 2, 3]}}}},
        "outputs": {"y": {"range": [0, 1], "default": 0, "terms": {"z": {"triangle": [0, 0, 1]}}}},
        "rules": ["if a is t then y is z"]})
    x = np.array([-1.0, 0.0, 0.03, 1.0, 1.9, 2.49, 4.0, 7.0])
    g = memberships(x, "a", rb)
    # written out (SPEC 5): x clipped, to the nearest of 64 elements, mu -> round(15 mu) / 15
    elements = np.linspace(0, 4, 64)
    xq = elements[np.floor(np.clip(x, 0, 4) * 63 / 4 + 0.5).astype(int)]
    for k, peak in enumerate((1.0, 2.0)):
        mu = np.clip(1 - np.abs(xq - peak), 0, 1)
        np.testing.assert_array_equal(g[:, k], np.floor(mu * 15 + 0.5) / 15)
    float_rb = dataclasses.replace(rb, mode=Mode.FLOAT)
    np.testing.assert_array_equal(memberships(x, "a", float_rb)[:, 1],
                                  np.clip(1 - np.abs(np.clip(x, 0, 4) - 2), 0, 1))
