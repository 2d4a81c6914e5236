"""The files other tools write: fuzzylite's FIS and FCL, jFuzzyLogic's FCL; FLL Discrete ends;
parse-stage and build-stage problems in one pass."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fuzzynav.errors import RuleBaseError
from fuzzynav.fuzzy.membership import Gaussian, Points, Ramp, Rectangle, Triangle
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
  defuzzifier: Centroid 101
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
    # The FLL reader keeps fuzzylite's midpoint centroid; FCL has none: compare the systems.
    same = dataclasses.replace(same, integration=rb.integration)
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
    with pytest.raises(RuleBaseError) as err:
        read_fcl(FCL_JFUZZY, "tipper.fcl")
    lines = str(err.value).splitlines()
    assert lines == [
        "tipper.fcl:6:16: jFuzzyLogic's gbell (generalized bell) terms are not supported",
        "tipper.fcl:16:17: a singleton term (jFuzzyLogic, defuzzified by COGS: a "
        "Takagi-Sugeno constant) is not supported: fuzzynav runs Mamdani with centroid",
        # a build-stage problem, in the same pass:
        "tipper.fcl:28:3: rules[2]: column 15 of the rule: unknown term 'excelent' for input "
        "'service'; did you mean 'excellent'?",
    ]


def test_jfuzzylogic_shapes_that_fuzzynav_runs() -> None:
    text = (FCL_JFUZZY.replace("gbell 2 4 5", "trian 2 5 8")
            .replace("TERM cheap := 5;", "TERM cheap := trian 0 5 10;")
            .replace("excelent", "excellent"))
    rb, _ = read_fcl(text, "tipper.fcl")
    assert rb.inputs["service"].terms["poor"] == Gaussian(0.0, 1.5)
    assert rb.inputs["food"].terms["rancid"] == Triangle(0.0, 0.0, 4.0)
    assert rb.inputs["food"].terms["delicious"] == Points((6.0, 9.0), (0.0, 1.0))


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
    text = FLL_SAME.replace("term: dim Gaussian 0.5 0.1", "term: dim Arc 0.5 0.1").replace(
        "then power is high", "then power is hihg")
    with pytest.raises(RuleBaseError) as err:
        read_fll(text, "f.fll")
    lines = str(err.value).splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("f.fll:5:13: term 'dim': Arc terms are not supported")
    assert lines[1] == ("f.fll:15:40: rules.r.rules[0]: unknown term 'hihg' for output "
                        "'power'; did you mean 'high'?")
