"""The engine against the independent reference in reference.py, on random rule bases."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.model import BoardConfig, Mode, RuleBase
from tests.fuzzy.bases import obstacle, random_rulebase, tipping
from tests.fuzzy.reference import board_reference, float_reference


def _rows(rb: RuleBase, rng: np.random.Generator, n: int) -> list[dict[str, float]]:
    """Random rows that also leave each range by up to 20 % (to exercise clipping)."""
    rows = []
    for _ in range(n):
        rows.append({name: float(rng.uniform(v.lo - 0.2 * (v.hi - v.lo),
                                             v.hi + 0.2 * (v.hi - v.lo)))
                     for name, v in rb.inputs.items()})
    return rows


def _span(rb: RuleBase, name: str) -> float:
    return rb.outputs[name].hi - rb.outputs[name].lo


def _check_float(rb: RuleBase, rows: list[dict[str, float]]) -> None:
    eng = Engine(rb, Mode.FLOAT)
    batch = eng.infer_batch({n: [r[n] for r in rows] for n in eng.input_names})
    for i, row in enumerate(rows):
        ref = float_reference(rb, row)
        res = eng.infer(row)
        assert res.no_rule_fired == ref.empty
        np.testing.assert_allclose(res.firing, ref.firing, rtol=0, atol=1e-12)
        for name, value in ref.outputs.items():
            # The reference's fine grid is good to ~1e-9 of the span over the mean aggregate
            # (a tiny aggregate magnifies it); never looser than issue 13's 1e-4.
            tol = _span(rb, name) * min(1e-4, max(1e-6, 1e-9 / max(ref.means[name], 1e-30)))
            assert res.outputs[name] == pytest.approx(value, abs=tol)
            assert batch[name][i] == pytest.approx(value, abs=tol)
            assert bool(batch.no_rule_fired[name][i]) == (name in ref.empty)


def _check_board(rb: RuleBase, rows: list[dict[str, float]]) -> None:
    eng = Engine(rb, Mode.BOARD)
    batch = eng.infer_batch({n: [r[n] for r in rows] for n in eng.input_names})
    for i, row in enumerate(rows):
        ref = board_reference(rb, row)
        res = eng.infer(row)
        assert res.no_rule_fired == ref.empty
        assert list(res.firing) == ref.firing                 # exact: integer grades
        assert res.outputs == ref.outputs                     # exact: same host formula
        assert {n: float(batch[n][i]) for n in batch} == ref.outputs
        assert {n for n in batch if batch.no_rule_fired[n][i]} == ref.empty


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 2**32 - 1))
def test_float_mode_matches_the_definition(seed: int) -> None:
    rng = np.random.default_rng(seed)
    rb = random_rulebase(rng, n_inputs=int(rng.integers(1, 5)), n_outputs=int(rng.integers(1, 3)),
                         n_terms=int(rng.integers(2, 5)), n_rules=int(rng.integers(1, 14)),
                         resolution=int(rng.integers(2, 130)))
    _check_float(rb, _rows(rb, rng, 12))


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 2**32 - 1))
def test_board_mode_matches_an_integer_computation(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n_inputs = int(rng.integers(1, 5))
    board = BoardConfig(elements=int(rng.integers(2, 80)), grade_bits=int(rng.integers(1, 7)),
                        rules_per_chip=1000, inputs_per_chip=n_inputs, outputs_per_chip=2)
    rb = random_rulebase(rng, n_inputs=n_inputs, n_outputs=int(rng.integers(1, 3)),
                         n_terms=int(rng.integers(2, 5)), n_rules=int(rng.integers(1, 14)),
                         board=board)
    _check_board(rb, _rows(rb, rng, 12))


@pytest.mark.parametrize("make", [obstacle, tipping])
def test_shipped_like_bases_match_the_definition(make) -> None:  # type: ignore[no-untyped-def]
    rb = make()
    rows = _rows(rb, np.random.default_rng(7), 60)
    _check_float(rb, rows)
    _check_board(rb, rows)


def test_many_terms_use_the_direct_fallback_and_still_match() -> None:
    # 14 overlapping gaussian output terms: too many for the level/group tables.
    rng = np.random.default_rng(3)
    rb = random_rulebase(rng, n_inputs=2, n_outputs=1, n_terms=14, n_rules=20, resolution=257)
    eng_f, eng_b = Engine(rb, Mode.FLOAT), Engine(rb, Mode.BOARD)
    assert not eng_f._arith.centroids[0].tabulated          # the fallback is what is tested
    assert not eng_b._arith.centroids[0].tabulated
    rows = _rows(rb, rng, 20)
    _check_float(rb, rows)
    _check_board(rb, rows)
