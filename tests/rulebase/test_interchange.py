"""Reading FLL, FIS and FCL: public examples infer as their tools document; clear refusals.

The oracles are independent: MATLAB's documented evalfis value, and plain numpy Mamdani
inference written here from the formats' definitions (no GPL code).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from fuzzynav._types import FloatArray
from fuzzynav.errors import RuleBaseError
from fuzzynav.rulebase.interchange import read_any, read_fcl, read_fis, read_fll

DATA = Path(__file__).resolve().parents[1] / "data" / "interchange"


def _tri(x: FloatArray, a: float, b: float, c: float) -> FloatArray:
    return np.clip(np.minimum((x - a) / (b - a), (c - x) / (c - b)), 0.0, 1.0)


def _pl(x: FloatArray | float, pts: list[tuple[float, float]]) -> FloatArray:
    xs, ys = zip(*pts, strict=True)
    return np.interp(x, xs, ys)


def _gauss(x: float, mean: float, sigma: float) -> float:
    return float(np.exp(-((x - mean) ** 2) / (2 * sigma**2)))


def _centroid(ys: FloatArray, clipped: list[tuple[float, FloatArray]]) -> float:
    agg = np.max([np.minimum(a, mu) for a, mu in clipped], axis=0)
    return float((agg * ys).sum() / agg.sum())


def _tipper(service: float, food: float, ys: FloatArray) -> float:
    """MATLAB's tipper by its definition: max-min, centroid over the samples ``ys``."""
    poor, good, exc = (_gauss(service, m, 1.5) for m in (0, 5, 10))
    rancid = float(_pl(food, [(0, 1), (1, 1), (3, 0)]))
    delicious = float(_pl(food, [(7, 0), (9, 1), (10, 1)]))
    return _centroid(ys, [(max(poor, rancid), _tri(ys, 0, 5, 10)),
                          (good, _tri(ys, 10, 15, 20)),
                          (max(exc, delicious), _tri(ys, 20, 25, 30))])


def _compare(path: Path, reference: Callable[[float, float], float], names: tuple[str, str],
             atol: float) -> None:
    rb, _ = read_any(path)
    a, b = np.meshgrid(np.linspace(0, 10, 11), np.linspace(0, 10, 11))
    got = rb.engine("float").infer_batch({names[0]: a.ravel(), names[1]: b.ravel()})
    want = [reference(x, y) for x, y in zip(a.ravel(), b.ravel(), strict=True)]
    np.testing.assert_allclose(got.outputs["tip"], want, rtol=0, atol=atol)


def test_fis_tipper_gives_matlabs_documented_value() -> None:
    rb, warnings = read_any(DATA / "tipper.fis")
    assert warnings == []
    assert rb.resolution == 101 and rb.outputs["tip"].default == 15.0
    # MATLAB's evalfis documentation: evalfis(readfis('tipper'), [1 2]) returns 5.5586.
    assert round(rb.engine("float").infer({"service": 1, "food": 2}).outputs["tip"], 4) == 5.5586
    _compare(DATA / "tipper.fis", lambda s, f: _tipper(s, f, np.linspace(0, 30, 101)),
             ("service", "food"), atol=1e-12)


def test_fll_tipper_agrees_with_fuzzylites_centroid() -> None:
    rb, warnings = read_any(DATA / "tipper.fll")
    assert warnings == [f"{DATA / 'tipper.fll'}:27: output 'tip': default nan (fuzzylite's "
                        "no-rule value): where no rule fires, no_rule_fired says so and the "
                        "value is the middle of the range, 15"]
    assert rb.outputs["tip"].resolution == 100
    # fuzzylite's Centroid(100) integrates at 100 midpoints, and so does the converted file
    # (engine.integration: midpoint): fuzzylite's numbers.
    assert rb.integration.value == "midpoint"
    midpoints = (np.arange(100) + 0.5) * 0.3
    _compare(DATA / "tipper.fll", lambda s, f: _tipper(s, f, midpoints), ("service", "food"),
             atol=1e-12)


def test_fll_obstacle_avoidance_with_min_implication() -> None:
    rb, _ = read_any(DATA / "obstacle_avoidance_min.fll")
    xs = np.linspace(0, 1, 41)
    got = rb.engine("float").infer_batch({"obstacle": xs}).outputs["mSteer"]
    ys = (np.arange(100) + 0.5) / 100          # fuzzylite's midpoints
    # Ramp 1 0 (left) is 1 - x, Ramp 0 1 (right) is x; left -> steer right and vice versa.
    want = [_centroid(ys, [(1 - x, ys), (x, 1 - ys)]) for x in xs]
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got, 1 - got[::-1], atol=1e-12)      # the example's symmetry


def test_fll_product_implication_reads_and_runs_as_fuzzylite() -> None:
    rb, _ = read_any(DATA / "obstacle_avoidance.fll")
    assert rb.blocks[0].operators.implication.value == "algebraic_product"
    xs = np.linspace(0, 1, 41)
    got = rb.engine("float").infer_batch({"obstacle": xs}).outputs["mSteer"]
    ys = (np.arange(100) + 0.5) / 100          # fuzzylite's midpoints
    # left (1 - x) -> steer right (y), right (x) -> steer left (1 - y): sets scaled, max
    sets = [np.maximum((1 - x) * ys, x * (1 - ys)) for x in xs]
    want = [float(y @ ys / y.sum()) for y in sets]
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_fcl_tipper_points_not_and_weight() -> None:
    rb, warnings = read_any(DATA / "tipper.fcl")
    assert warnings == []
    assert (rb.inputs["service"].lo, rb.inputs["service"].hi) == (0.0, 9.0)   # from its terms
    # NOT (poor OR rancid) is pushed to the literals (De Morgan).
    assert [r.text for r in rb.rules][2] == ("if service is not poor and food is not rancid "
                                            "and service is excellent then tip is generous "
                                            "with 0.8")

    def reference(s: float, f: float) -> float:
        poor = float(_pl(s, [(0, 1), (4, 0)]))
        good = float(_pl(s, [(1, 0), (4, 1), (6, 1), (9, 0)]))
        exc = float(_pl(s, [(6, 0), (9, 1)]))
        rancid = float(_pl(f, [(0, 1), (1, 1), (3, 0)]))
        ys = (np.arange(60_000) + 0.5) / 2000      # ~ the exact integral (fine midpoints)
        strong = 0.8 * min(1 - max(poor, rancid), exc)
        return _centroid(ys, [(max(poor, rancid), _tri(ys, 0, 5, 10)),
                              (good, _tri(ys, 10, 15, 20)), (strong, _tri(ys, 20, 25, 30))])

    _compare(DATA / "tipper.fcl", reference, ("service", "food"), atol=1e-7 * 30)


SUGENO_FIS = """\
% a two-rule Takagi-Sugeno system, MATLAB's way
[System]
Name='sug'
Type='sugeno'
NumInputs=2
NumOutputs=1
NumRules=2
AndMethod='prod'
OrMethod='probor'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'

[Input1]
Name='x'
Range=[0 10]
NumMFs=2
MF1='lo':'trimf',[-10 0 10]
MF2='hi':'trimf',[0 10 20]

[Input2]
Name='y'
Range=[0 1]
NumMFs=1
MF1='all':'trapmf',[-1 0 1 2]

[Output1]
Name='z'
Range=[0 30]
NumMFs=2
MF1='k':'constant',[2]
MF2='l':'linear',[3 -1 1]

[Rules]
1 1, 1 (1) : 1
2.2 1, 2 (0.5) : 1
"""


@pytest.mark.parametrize("method", ["wtaver", "wtsum"])
def test_sugeno_fis_runs_as_matlab_defines_it(method: str) -> None:
    rb, _ = read_fis(SUGENO_FIS.replace("wtaver", method), "s.fis")
    x, y = np.linspace(0, 10, 11), np.linspace(0, 1, 11)
    got = rb.engine("float").infer_batch({"x": x, "y": y})
    w1, w2 = (10 - x) / 10, 0.5 * (x / 10) ** 2         # term 2.2: 'hi' with the hedge very
    num = w1 * 2 + w2 * (3 * x - y + 1)
    want = num / (w1 + w2) if method == "wtaver" else num
    np.testing.assert_allclose(got.outputs["z"], want, rtol=0, atol=1e-12)


FLL_HEAD = """\
Engine: e
InputVariable: x
  range: 0 10
  term: lo Triangle 0 0 5
OutputVariable: y
  range: 0 1
  default: 0
  term: a Triangle 0 0 1
RuleBlock: r
"""


@pytest.mark.parametrize(("body", "where", "message"), [
    ("  rule: if x is loo then y is a\n", "10:17", "rules.r.rules[0]: unknown term 'loo' for input "
                                                   "'x'; did you mean 'lo'?"),
    ("  activation: Highest\n  rule: if x is lo then y is a\n", "10:15",
     "activation Highest is not supported"),
    ("  conjunction: Product\n  rule: if x is lo then y is a\n", "10:16",
     "conjunction Product is not a fuzzylite t-norm; expected one of: Minimum, "
     "AlgebraicProduct"),
    ("  rule if x is lo then y is a\n", "10:3", "expected 'key: value', but got"),
])
def test_fll_problems_point_into_the_file(body: str, where: str, message: str) -> None:
    with pytest.raises(RuleBaseError, match=rf"^f\.fll:{where}: .*{re.escape(message)}"):
        read_fll(FLL_HEAD + body, "f.fll")


def test_fll_bad_terms_and_ranges() -> None:
    text = FLL_HEAD.replace("range: 0 10", "range: 0 x").replace(
        "term: a Triangle 0 0 1", "term: a Bell 0 1 2 0.5") + "  rule: if x is lo then y is a\n"
    with pytest.raises(RuleBaseError) as info:
        read_fll(text, "f.fll")
    assert str(info.value).splitlines() == [
        "f.fll:3:10: expected 'range: LO HI', but got '0 x'",
        "f.fll:8:11: term 'a': Bell: height 0.5 is not supported (our terms have height 1)"]


def test_fis_and_fcl_syntax_errors() -> None:
    fis = (DATA / "tipper.fis").read_text().replace("MF2='good':'gaussmf',[1.5 5]",
                                                    "MF2='good':'foomf',[2 4 6]")
    with pytest.raises(RuleBaseError, match=r"t\.fis:21:5: term 'good': membership function "
                                            r"'foomf' is not supported"):
        read_fis(fis, "t.fis")
    bad_rule = (DATA / "tipper.fis").read_text().replace("2 0, 2 (1) : 1", "2 0 2 (1) : 1")
    with pytest.raises(RuleBaseError, match=r"t\.fis:41:1: expected a rule"):
        read_fis(bad_rule, "t.fis")
    counts = (DATA / "tipper.fis").read_text().replace("NumRules=3", "NumRules=4").replace(
        "NumMFs=2", "NumMFs=3")
    with pytest.raises(RuleBaseError) as info:
        read_fis(counts, "t.fis")
    assert str(info.value).splitlines() == ["t.fis:9:10: NumRules=4, but the file has 3",
                                            "t.fis:27:8: NumMFs=3, but the section has 2 MF "
                                            "lines"]
    fcl = (DATA / "tipper.fcl").read_text().replace("TERM excellent := (6, 0) (9, 1);",
                                                    "TERM excellent := (6, 0) (9, 1)")
    with pytest.raises(RuleBaseError, match=r"t\.fcl:18:1: expected ';', but got 'END_FUZZIFY'"):
        read_fcl(fcl, "t.fcl")
    cogs = (DATA / "tipper.fcl").read_text().replace("METHOD : COG", "METHOD : CENTRE")
    with pytest.raises(RuleBaseError, match=r"t\.fcl:30:14: METHOD : CENTRE is not supported "
                                            r"\(expected one of: COG, COA, MM"):
        read_fcl(cogs, "t.fcl")
