"""fuzzylite's example engines (from the installed pyfuzzylite, never copied) converted by
fuzzynav and compared with fuzzylite's own expected outputs (its FLD tables) to 1e-3 of the
output range; every file that does not convert is listed below with the missing feature.

The list is the to-do of issue 13 item 1: a file that converts now must leave it (the test
says so), and a file that stops converting fails the test. pyfuzzylite is installed by .ci/run
(``--no-deps``: it declares numpy < 2, which the rest of the stack cannot take; it runs on
numpy 2), and so is Debian's fuzzylite 6 command line, which writes the examples as FIS and
FCL (fuzzylite's own exports, made at test time). Without them the tests skip outside CI
and fail in CI.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from fuzzynav.rulebase.interchange import read_fll, write_fll
from fuzzynav.rulebase.loader import load_rulebase
from fuzzynav.sim.shipped import shipped_rulebase
from tests.rulebase import fuzzylite_exports
from tests.rulebase.fuzzylite_oracle import (
    TOLERANCE,
    available,
    example_files,
    exporter,
    run_example,
)

if not available():
    if os.environ.get("CI"):
        pytest.fail("pyfuzzylite is not installed (.ci/run installs it)", pytrace=False)
    pytest.skip("pyfuzzylite is not installed: pip install --no-deps pyfuzzylite==8.0.6",
                allow_module_level=True)

_TS = "aggregation none"              # Takagi-Sugeno outputs: no aggregation, weighted average
_TERM = "terms are not supported"
#: file -> (text that its refusal must contain, the missing feature)
EXPECTED_REFUSALS: dict[str, tuple[str, str]] = {
    "hybrid/obstacle_avoidance": ("WeightedAverage", "Takagi-Sugeno outputs beside Mamdani"),
    "hybrid/tipper": (_TS, "Takagi-Sugeno outputs beside Mamdani"),
    "mamdani/all_terms": ("Sigmoid " + _TERM, "every term kind"),
    "mamdani/laundry": ("MeanOfMaximum", "mean-of-maximum defuzzifier"),
    "mamdani/matlab/mam21": ("Bell " + _TERM, "generalized bell term"),
    "mamdani/matlab/mam22": ("Bell " + _TERM, "generalized bell term"),
    "mamdani/matlab/tank": ("AlgebraicProduct", "product conjunction"),
    "mamdani/matlab/tank2": ("AlgebraicProduct", "product conjunction"),
    "mamdani/obstacle_avoidance": ("AlgebraicProduct", "product implication"),
    "mamdani/octave/investment_portfolio": ("ZShape " + _TERM, "S/Z/Pi terms"),
    "mamdani/octave/mamdani_tip_calculator": ("AlgebraicSum", "probabilistic-sum aggregation"),
    "mamdani/simple_dimmer_chained": ("Cosine " + _TERM, "cosine term, chained outputs"),
    "mamdani/simple_dimmer_inverse": ("Cosine " + _TERM, "cosine term"),
    "takagi_sugeno/approximation": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/matlab/fpeaks": ("Bell " + _TERM, "bell term, Takagi-Sugeno"),
    "takagi_sugeno/matlab/invkine1": ("Bell " + _TERM, "bell term, Takagi-Sugeno"),
    "takagi_sugeno/matlab/invkine2": ("Bell " + _TERM, "bell term, Takagi-Sugeno"),
    "takagi_sugeno/matlab/juggler": ("Bell " + _TERM, "bell term, Takagi-Sugeno"),
    "takagi_sugeno/matlab/membrn1": ("Bell " + _TERM, "bell term, Takagi-Sugeno"),
    "takagi_sugeno/matlab/membrn2": ("Bell " + _TERM, "bell term, Takagi-Sugeno"),
    "takagi_sugeno/matlab/slbb": ("Bell " + _TERM, "bell term, Takagi-Sugeno"),
    "takagi_sugeno/matlab/slcp": ("Bell " + _TERM, "bell term, Takagi-Sugeno"),
    "takagi_sugeno/matlab/slcp1": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/matlab/slcpp1": ("ZShape " + _TERM, "S/Z terms, Takagi-Sugeno"),
    "takagi_sugeno/matlab/sltbu_fl": ("ZShape " + _TERM, "S/Z terms, Takagi-Sugeno"),
    "takagi_sugeno/matlab/sugeno1": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/matlab/tanksg": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/matlab/tippersg": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/obstacle_avoidance": ("WeightedAverage", "Takagi-Sugeno"),
    "takagi_sugeno/octave/cubic_approximator": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/octave/heart_disease_risk": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/octave/linear_tip_calculator": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/octave/sugeno_tip_calculator": (_TS, "Takagi-Sugeno"),
    "takagi_sugeno/simple_dimmer": (_TS, "Takagi-Sugeno"),
    "terms/arc": ("Arc " + _TERM, "arc term (fuzzylite 8)"),
    "terms/bell": ("Bell " + _TERM, "generalized bell term"),
    "terms/binary": ("-inf", "binary term"),
    "terms/concave": ("Concave " + _TERM, "concave term"),
    "terms/constant": (_TS, "constant terms (Takagi-Sugeno)"),
    "terms/cosine": ("Cosine " + _TERM, "cosine term"),
    "terms/function": ("expected numbers", "function terms"),
    "terms/gaussian_product": ("GaussianProduct " + _TERM, "gaussian product term"),
    "terms/linear": (_TS, "linear terms (Takagi-Sugeno)"),
    "terms/pi_shape": ("PiShape " + _TERM, "Pi term"),
    "terms/semi_ellipse": ("SemiEllipse " + _TERM, "semi-ellipse term (fuzzylite 8)"),
    "terms/sigmoid": ("Sigmoid " + _TERM, "sigmoid term"),
    "terms/sigmoid_difference": ("SigmoidDifference " + _TERM, "difference of sigmoids"),
    "terms/sigmoid_product": ("SigmoidProduct " + _TERM, "product of sigmoids"),
    "terms/spike": ("Spike " + _TERM, "spike term"),
    "terms/zs_shape": ("ZShape " + _TERM, "S/Z terms"),
    "tsukamoto/tsukamoto": ("Bell " + _TERM, "bell term, Tsukamoto"),
}


def test_every_example_agrees_with_fuzzylite_or_is_an_expected_refusal() -> None:
    outcomes = [run_example(name, path) for name, path in example_files()]
    assert len(outcomes) == 61                        # pyfuzzylite 8.0.6 ships 61 with tables
    wrong = []
    for o in outcomes:
        expected = EXPECTED_REFUSALS.get(o.name)
        if expected is None and o.status != "pass":
            wrong.append(f"{o.name}: {o.status}: {o.detail}")
        elif expected is not None and o.status != "refused":
            wrong.append(f"{o.name}: now {o.status} ({o.detail or 'agrees'}): remove it from "
                         "EXPECTED_REFUSALS")
        elif expected is not None and expected[0] not in o.detail:
            wrong.append(f"{o.name}: refused, but not for '{expected[0]}': {o.detail}")
    assert wrong == []
    passed = [o for o in outcomes if o.status == "pass"]
    assert len(passed) == len(outcomes) - len(EXPECTED_REFUSALS) == 10
    assert all(o.rows > 100 and o.worst <= TOLERANCE for o in passed)


def _compare_on_fresh_inputs(text: str, name: str, seed: int) -> None:
    """fuzzylite and fuzzynav on the same FLL text and the same fresh random inputs."""
    import fuzzylite as fl

    theirs = fl.FllImporter().from_string(text)
    rb = read_fll(text, name)[0]
    rng = np.random.default_rng(seed)
    rows = {n: rng.uniform(v.lo, v.hi, 300) for n, v in rb.inputs.items()}
    for n, column in rows.items():           # pyfuzzylite 8 runs arrays of inputs at once
        theirs.input_variable(n).value = column
    theirs.process()
    ours = rb.engine("float").infer_batch(rows)
    for out, var in rb.outputs.items():
        expect = np.asarray(theirs.output_variable(out).value, dtype=float)
        fired = ~np.asarray(ours.no_rule_fired[out])
        np.testing.assert_array_equal(fired, ~np.isnan(expect))
        np.testing.assert_allclose(np.asarray(ours.outputs[out])[fired], expect[fired], rtol=0,
                                   atol=TOLERANCE * (var.hi - var.lo))


def test_fuzzylite_and_fuzzynav_agree_on_fresh_inputs() -> None:
    passing = [(n, p) for n, p in example_files() if n not in EXPECTED_REFUSALS]
    for k, (name, path) in enumerate(passing):
        _compare_on_fresh_inputs(path.read_text(encoding="utf-8"), f"{name}.fll", k)


def test_fuzzylite_runs_what_fuzzynav_writes() -> None:
    text, _ = write_fll(load_rulebase(shipped_rulebase("tipping.yaml")))
    _compare_on_fresh_inputs(text, "tipping.fll", 13)


@pytest.mark.parametrize("fmt", ["fis", "fcl"])
def test_fuzzylites_own_fis_and_fcl_exports_convert_or_are_expected(fmt: str) -> None:
    if exporter() is None:
        if os.environ.get("CI"):
            pytest.fail("Debian's fuzzylite is not installed (.ci/run installs it)")
        pytest.skip("no fuzzylite command line: apt-get install fuzzylite")
    expected = {"fis": fuzzylite_exports.FIS, "fcl": fuzzylite_exports.FCL}[fmt]
    outcomes = [run_example(name, path, fmt) for name, path in example_files()]
    wrong = []
    for o in outcomes:
        status, text = expected.get(o.name, ("pass", ""))
        if o.status != status or text not in o.detail:
            wrong.append(f"{o.name}: {o.status} ({o.detail.split('; ')[0]}), expected {status}"
                         f"{' for ' + repr(text) if text else ''}: update fuzzylite_exports.py")
    assert wrong == []
    passed = [o for o in outcomes if o.status == "pass"]
    # FIS keeps MATLAB's sampled centroid (4 agree); FCL is read with exact centroids (10 agree).
    assert len(passed) == {"fis": 4, "fcl": 10}[fmt] and all(o.worst <= TOLERANCE for o in passed)
    # the mismatches are the end-sample bias only: within 5e-3 of the range
    assert all(o.worst < 5e-3 for o in outcomes if o.status == "mismatch")
