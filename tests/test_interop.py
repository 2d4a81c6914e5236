"""scikit-fuzzy interop: to_skfuzzy's control system computes our outputs, from_skfuzzy reads
it back, and round trips agree by outputs."""

from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from skfuzzy import control as ctrl

from fuzzynav import from_skfuzzy, load_rulebase, rulebase_from_dict, to_skfuzzy
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.model import Defuzzifier, Mode
from fuzzynav.fuzzy.operators import SNorm, TNorm
from tests.fuzzy.test_general import _dimmer, _tipping

ROOT = Path(__file__).resolve().parents[1]


def _simulate(system: Any, cols: dict[str, np.ndarray]) -> Any:
    sim = ctrl.ControlSystemSimulation(system)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, col in cols.items():
            sim.input[name] = col
        sim.compute()
    return sim.output


def _cols(rb: Any, n: int = 200) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(3)
    return {name: rng.uniform(v.lo, v.hi, n) for name, v in rb.inputs.items()}


def test_tipping_through_skfuzzy_and_back_agrees_to_rounding() -> None:
    rb = load_rulebase(ROOT / "rulebases" / "tipping.yaml")
    system = to_skfuzzy(rb)
    cols = _cols(rb)
    ours = rb.engine(Mode.FLOAT).infer_batch(cols)
    fired = ~ours.no_rule_fired["tip"]
    theirs = np.asarray(_simulate(system, {n: c[fired] for n, c in cols.items()})["tip"])
    # scikit-fuzzy integrates its piecewise-linear aggregate exactly, as we do.
    np.testing.assert_allclose(ours["tip"][fired], theirs, atol=1e-9)
    back = from_skfuzzy(system, "tipping")
    assert set(back.inputs) == {"service", "food"} and back.mode is Mode.FLOAT
    np.testing.assert_allclose(back.engine().infer_batch(cols)["tip"][fired],
                               ours["tip"][fired], atol=1e-9)


def test_product_and_probor_and_bisector_map_to_skfuzzy() -> None:
    data = _tipping({"conjunction": "product", "disjunction": "probor"},
                    defuzzifier="bisector")
    data["rules"][2] = "if service is good or food is delicious then tip is high"
    rb = rulebase_from_dict(data)
    system = to_skfuzzy(rb, resolution=2001)
    assert all(r.and_func is np.multiply for r in system.rules)
    back = from_skfuzzy(system)
    assert back.operators.conjunction is TNorm.ALGEBRAIC_PRODUCT
    assert back.operators.disjunction is SNorm.ALGEBRAIC_SUM
    assert back.outputs["tip"].defuzzifier is Defuzzifier.BISECTOR
    cols = _cols(rb, 60)
    ours = rb.engine().infer_batch(cols)["tip"]
    theirs = np.asarray(_simulate(system, cols)["tip"])
    np.testing.assert_allclose(ours, theirs, atol=25 / 2000 * 2)      # a sample or two


def test_avoid_round_trip_by_outputs() -> None:
    rb = dataclasses.replace(load_rulebase(ROOT / "rulebases" / "avoid.yaml"),
                             mode=Mode.FLOAT, resolution=2001)
    back = from_skfuzzy(to_skfuzzy(rb), "avoid")
    cols = _cols(rb, 300)
    a, b = rb.engine().infer_batch(cols), back.engine().infer_batch(cols)
    for name, var in rb.outputs.items():
        fired = ~a.no_rule_fired[name]
        offset = cols[var.relative_to][fired] if var.relative_to else 0.0   # not in skfuzzy
        error = np.abs(a[name][fired] - offset - b[name][fired]) / (var.hi - var.lo)
        assert error.max() < 1e-3, name


def test_what_skfuzzy_cannot_hold_is_refused_with_every_reason() -> None:
    with pytest.raises(ParameterError) as info:
        to_skfuzzy(rulebase_from_dict(_dimmer()))
    text = str(info.value)
    assert "rules.invert.implication: scikit-fuzzy cannot use implication" in text
    assert text.count("test the output 'power'") == 3
