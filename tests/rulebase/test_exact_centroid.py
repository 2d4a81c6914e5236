"""Float centroids are exact (issue 13 item 2): the shipped rule bases over analyze's grid
against the definition (tests/fuzzy/reference.py: a fine midpoint grid), the regenerated
golden tables against it too, and the tipping case worked out by hand."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.fuzzy.model import Integration, Mode
from fuzzynav.rulebase.analysis import default_grid
from fuzzynav.rulebase.analysis_grid import grid_values
from fuzzynav.rulebase.loader import load_rulebase
from tests.fuzzy.reference import float_reference
from tests.rulebase import golden

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted(p.stem for p in (ROOT / "rulebases").glob("*.yaml"))


def test_tipping_service_10_food_2_5_is_the_exact_centroid() -> None:
    # low cut at rancid = 0.25: a trapezoid of area 2.1875 about 5; high: the triangle
    # 20..25 of area 2.5 about 23 1/3; (2.1875 * 5 + 2.5 * 70 / 3) / 4.6875 = 133 / 9.
    eng = load_rulebase(ROOT / "rulebases" / "tipping.yaml").engine(Mode.FLOAT)
    assert eng.infer({"service": 10, "food": 2.5}).outputs["tip"] == pytest.approx(
        133 / 9, abs=1e-12)
    assert eng.infer_batch({"service": [10], "food": [2.5]})["tip"][0] == pytest.approx(
        133 / 9, abs=1e-12)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_float_centroids_are_exact_on_analyzes_grid(name: str) -> None:
    rb = load_rulebase(ROOT / "rulebases" / f"{name}.yaml")
    assert rb.integration is Integration.EXACT
    values = grid_values(rb, default_grid(len(rb.inputs)))
    rng = np.random.default_rng(7)            # 30 points of the (millions-point) grid
    picks = [rng.integers(0, len(v), 30) for v in values]
    rows = [{n: float(v[p[k]]) for n, v, p in zip(rb.inputs, values, picks, strict=True)}
            for k in range(30)]
    eng = rb.engine(Mode.FLOAT)
    batch = eng.infer_batch({n: [r[n] for r in rows] for n in rb.inputs})
    for k, row in enumerate(rows):
        ref = float_reference(rb, row)
        for out, var in rb.outputs.items():
            error = abs(batch[out][k] - ref.outputs[out]) / (var.hi - var.lo)
            assert error <= 1e-4, f"{out} at {row}: {error:.2e} of the range"
            assert error <= 1e-7      # in fact: the reference's own fine-grid error


@pytest.mark.parametrize("name", sorted(golden.GRIDS))
def test_golden_float_columns_are_the_exact_centroids(name: str) -> None:
    header, rows = golden.read(name)
    rb = golden.rulebase(name)
    for row in rows[::max(1, len(rows) // 25)]:
        inputs = {n: float(row[header.index(n)]) for n in rb.inputs}
        ref = float_reference(dataclasses.replace(rb, mode=Mode.FLOAT), inputs)
        for out, var in rb.outputs.items():
            got = float(row[header.index(f"{out}.float")])
            assert got == pytest.approx(ref.outputs[out], abs=1e-7 * (var.hi - var.lo))
