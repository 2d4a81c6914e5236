"""The files other tools write: fuzzylite's FIS and FCL, jFuzzyLogic's FCL; FLL Discrete ends;
parse-stage and build-stage problems in one pass."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzynav.errors import RuleBaseError
from fuzzynav.fuzzy.membership import Gaussian, Ramp, Rectangle, Triangle
from fuzzynav.rulebase.interchange import read_fcl, read_fis, read_fll

# The shape of what fuzzylite 6 exports (its first line is a comment), our own content.
FIS_FROM_FUZZYLITE = """\
#Code automatically generated with fuzzylite 6.0.

[System]
Name='dimmer'
Type='mamdani'
Version=6.0
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

% a MATLAB comment line
[Input1]
Name='light'
Range=[0.000 1.000]
NumMFs=2
MF1='dark':'trimf',[0.000 0.250 0.500]
MF2='bright':'trimf',[0.500 0.750 1.000]

[Output1]
Name='power'
Range=[0.000 1.000]
NumMFs=2
MF1='low':'trimf',[0.000 0.250 0.500]
MF2='high':'trimf',[0.500 0.750 1.000]

[Rules]
1.000 , 2.000 (1.000) : 1
2.000 , 1.000 (1.000) : 1
"""


def test_fis_takes_comment_lines_as_fuzzylite_writes_them() -> None:
    rb, _ = read_fis(FIS_FROM_FUZZYLITE, "dimmer.fis")
    assert rb.name == "dimmer" and list(rb.inputs) == ["light"]
    assert rb.inputs["light"].terms["dark"] == Triangle(0.0, 0.25, 0.5)
    assert [r.text for r in rb.rules] == ["if light is dark then power is high",
                                          "if light is bright then power is low"]


FCL_FUZZYLITE = """\
//Code automatically generated with fuzzylite 6.0.

FUNCTION_BLOCK dimmer

VAR_INPUT
  light: REAL;
END_VAR

VAR_OUTPUT
  power: REAL;
END_VAR

FUZZIFY light
  ENABLED : TRUE;
  RANGE := (0.000 .. 1.000);
  LOCK : RANGE;
  TERM dark := Triangle 0.000 0.250 0.500;
  TERM dim := Gaussian 0.500 0.100;
  TERM bright := Ramp 0.500 1.000;
END_FUZZIFY

DEFUZZIFY power
  RANGE := (0.000 .. 1.000);
  TERM low := Trapezoid 0.000 0.000 0.250 0.500;
  TERM mid := Rectangle 0.250 0.750;
  TERM high := Triangle 0.500 0.750 1.000;
  METHOD : COG;
  ACCU : MAX;
  DEFAULT := nan;
END_DEFUZZIFY

RULEBLOCK
  AND : MIN;
  OR : MAX;
  ACT : MIN;
  RULE 1 : if light is dark then power is high
  RULE 2 : if light is dim or light is bright then power is low
END_RULEBLOCK

END_FUNCTION_BLOCK
"""

FLL_SAME = """\
Engine: dimmer
InputVariable: light
  range: 0 1
  term: dark Triangle 0 0.25 0.5
  term: dim Gaussian 0.5 0.1
  term: bright Ramp 0.5 1
OutputVariable: power
  range: 0 1
  default: nan
  defuzzifier: Centroid
  term: low Trapezoid 0 0 0.25 0.5
  term: mid Rectangle 0.25 0.75
  term: high Triangle 0.5 0.75 1
RuleBlock: r
  rule: if light is dark then power is high
  rule: if light is dim or light is bright then power is low
"""


def test_fcl_in_fuzzylites_dialect_reads_as_its_fll() -> None:
    rb, warnings = read_fcl(FCL_FUZZYLITE, "dimmer.fcl")
    same, _ = read_fll(FLL_SAME, "dimmer.fll")
    light = rb.inputs["light"].terms
    assert light["dark"] == Triangle(0.0, 0.25, 0.5)
    assert light["dim"] == Gaussian(0.5, 0.1)
    assert light["bright"] == Ramp(0.5, 1.0)
    assert rb.outputs["power"].terms["mid"] == Rectangle(0.25, 0.75)
    assert rb.outputs["power"].default == 0.5
    assert any("DEFAULT := nan" in w and "0.5" in w for w in warnings)
    assert [r.text for r in rb.rules] == [r.text for r in same.rules]
    xs = np.linspace(0, 1, 41)
    a = rb.engine("float").infer_batch({"light": xs})
    # fuzzylite wrote it (its first line): read with fuzzylite's centroid, as its FLL is
    b = same.engine("float").infer_batch({"light": xs})
    np.testing.assert_array_equal(a.outputs["power"], b.outputs["power"])


FCL_JFUZZY = """\
FUNCTION_BLOCK tipper
VAR_INPUT service : REAL; food : REAL; END_VAR
VAR_OUTPUT tip : REAL; END_VAR
FUZZIFY service
  TERM poor := gauss 0 1.5;
  TERM good := gbell 2 4 5;
  TERM excellent := trape 7 9 10 10;
  RANGE := (0 .. 10);
END_FUZZIFY
FUZZIFY food
  TERM rancid := trian 0 0 4;
  TERM delicious := (6, 0) (9, 1);
  RANGE := (0 .. 10);
END_FUZZIFY
DEFUZZIFY tip
  TERM cheap := 5;
  TERM generous := trian 15 25 30;
  METHOD : COG;
  DEFAULT := 0;
  RANGE := (0 .. 30);
END_DEFUZZIFY
RULEBLOCK No1
  AND : MIN;
  ACT : MIN;
  ACCU : MAX;
  RULE 1 : IF service IS poor OR food IS rancid THEN tip IS cheap;
  RULE 2 : IF service IS good THEN tip IS generous;
  RULE 3 : IF service IS excelent THEN tip IS generous;
END_RULEBLOCK
END_FUNCTION_BLOCK
"""


def test_jfuzzylogic_fcl_every_problem_at_once_parse_and_build() -> None:
    text = FCL_JFUZZY.replace("gbell 2 4 5", "freeform 2 4 5")
    with pytest.raises(RuleBaseError) as err:
        read_fcl(text, "tipper.fcl")
    lines = str(err.value).splitlines()
    assert lines == [
        "tipper.fcl:6:16: unknown term kind 'freeform' (expected a point list, a number, "
        "jFuzzyLogic's trian, trape, gauss, gbell, sigm, dsigm, or fuzzylite's Triangle, "
        "Trapezoid, Bell, ...)",
        "tipper.fcl:16:8: outputs.tip.terms.cheap: a constant term is a Takagi-Sugeno "
        "consequent: it needs defuzzifier weighted_average or weighted_sum, not centroid",
        # a build-stage problem, in the same pass:
        "tipper.fcl:28:3: rules.No1.rules[2]: column 15 of the rule: unknown term 'excelent' "
        "for input 'service'; did you mean 'excellent'?",
    ]


JFUZZY_SINGLETONS = """\
FUNCTION_BLOCK tipper   // jFuzzyLogic's dialect: its shapes, singletons defuzzified by COGS
VAR_INPUT service : REAL; food : REAL; END_VAR
VAR_OUTPUT tip : REAL; END_VAR
FUZZIFY service
  TERM poor := gauss 0 1.5;
  TERM good := gbell 2 4 5;
  TERM excellent := sigm 3 8;
  RANGE := (0 .. 10);
END_FUZZIFY
FUZZIFY food
  TERM rancid := trape 0 0 1 4;
  TERM delicious := trian 5 10 15;
  RANGE := (0 .. 10);
END_FUZZIFY
DEFUZZIFY tip
  TERM cheap := 5;
  TERM average := 15;
  TERM generous := 25;
  METHOD : COGS;
  DEFAULT := 0;
  RANGE := (0 .. 30);
END_DEFUZZIFY
RULEBLOCK No1
  AND : PROD;
  ACT : MIN;
  ACCU : MAX;
  RULE 1 : IF service IS poor OR food IS rancid THEN tip IS cheap;
  RULE 2 : IF service IS good THEN tip IS average;
  RULE 3 : IF service IS excellent AND food IS delicious THEN tip IS generous WITH 0.5;
END_RULEBLOCK
END_FUNCTION_BLOCK
"""


def test_jfuzzylogic_shapes_and_singletons_compute_as_defined() -> None:
    rb, warnings = read_fcl(JFUZZY_SINGLETONS, "tipper.fcl")
    assert warnings == []
    s, f = np.meshgrid(np.linspace(0, 10, 21), np.linspace(0, 10, 21))
    s, f = s.ravel(), f.ravel()
    poor = np.exp(-s**2 / (2 * 1.5**2))
    good = 1 / (1 + np.abs((s - 5) / 2) ** 8)                 # gbell a=2, b=4, mean 5
    excellent = 1 / (1 + np.exp(-3 * (s - 8)))                # sigm gain 3, center 8
    rancid = np.clip((4 - f) / 3, 0, 1)                        # trape 0 0 1 4
    delicious = np.clip((f - 5) / 5, 0, 1)                     # trian 5 10 15 on [0, 10]
    # OR is AND's dual: PROD -> probabilistic sum; singletons weighed by activation
    w = [poor + rancid - poor * rancid, good, 0.5 * excellent * delicious]
    want = (5 * w[0] + 15 * w[1] + 25 * w[2]) / (w[0] + w[1] + w[2])
    got = rb.engine("float").infer_batch({"service": s, "food": f})
    np.testing.assert_allclose(got.outputs["tip"], want, rtol=0, atol=1e-12)


def test_fll_discrete_keeps_its_end_grades_beyond_the_ends() -> None:
    text = FLL_SAME.replace("term: dark Triangle 0 0.25 0.5",
                            "term: dark Discrete 0.2 1 0.6 0").replace(
        "term: bright Ramp 0.5 1", "term: bright Discrete 0.4 0 0.5 1 0.8 1")
    rb, _ = read_fll(text, "d.fll")
    dark, bright = rb.inputs["light"].terms["dark"], rb.inputs["light"].terms["bright"]
    # fuzzylite's Discrete: the first and last grades hold beyond the first and last points
    assert [dark.scalar(x) for x in (0.0, 0.1, 0.2, 0.4, 0.6, 1.0)] == pytest.approx(
        [1.0, 1.0, 1.0, 0.5, 0.0, 0.0])
    assert [bright.scalar(x) for x in (0.0, 0.45, 0.9, 1.0)] == pytest.approx(
        [0.0, 0.5, 1.0, 1.0])


def test_fll_reading_and_building_problems_come_together() -> None:
    text = FLL_SAME.replace("term: dim Gaussian 0.5 0.1", "term: dim Ellipse 0.5 0.1").replace(
        "then power is high", "then power is hihg")
    with pytest.raises(RuleBaseError) as err:
        read_fll(text, "f.fll")
    lines = str(err.value).splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("f.fll:5:13: term 'dim': Ellipse terms are not supported")
    assert lines[1] == ("f.fll:15:40: rules.r.rules[0]: unknown term 'hihg' for output "
                        "'power'; did you mean 'high'?")
