"""Located problems of the FIS and FLL readers: one problem per fault, no follow-up ones."""

from __future__ import annotations

import pytest

from fuzzynav.errors import RuleBaseError
from fuzzynav.rulebase.interchange import read_fis, read_fll

_FIS = """[System]
Name='t'
Type='mamdani'
NumInputs=1
NumOutputs=1
NumRules=1
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='x'
Range=[0 1]
NumMFs=2
MF1='lo':'trimf',[0 0 1]
MF2='hi':'trimf',[0 1 1]

[Output1]
Name='y'
Range=[0 1]
NumMFs=1
MF1='c':'trimf',[0 0.5 1]

[Rules]
1, 1 (1) : 1
"""

_FLL = """Engine: t
InputVariable: x
  enabled: true
  range: 0.000 1.000
  term: lo Triangle 0.000 0.000 1.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  default: nan
  defuzzifier: Centroid 100
  aggregation: Maximum
  term: c Triangle 0.000 0.500 1.000
RuleBlock: r
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is lo then y is c
"""


def _problems(read: object, text: str) -> list[str]:
    with pytest.raises(RuleBaseError) as err:
        read(text, "t")  # type: ignore[operator]
    return [str(p) for p in err.value.problems]


def test_a_bad_fis_output_range_is_one_problem_not_a_missing_default_too() -> None:
    assert _problems(read_fis, _FIS.replace("Range=[0 1]\nNumMFs=1", "Range=[0.000]\nNumMFs=1")) \
        == ["t:22:7: output 'y': expected Range=[lo hi]"]


def test_fis_rule_indices_that_are_no_numbers_or_out_of_range_say_so() -> None:
    assert _problems(read_fis, _FIS.replace("1, 1 (1) : 1", "1..0, 1 (1) : 1")) \
        == ["t:27:1: expected a number as a term index, but got '1..0'"]
    assert _problems(read_fis, _FIS.replace("1, 1 (1) : 1", "3, 1 (1) : 1")) \
        == ["t:27:1: 'x': expected a term index 1..2 (or 0: not tested), but the rule uses 3"]


def test_a_bad_fll_output_range_is_one_problem_not_a_bad_default_too() -> None:
    assert _problems(read_fll, _FLL.replace("range: 0.000 1.000\n  default",
                                            "range: 0.000 abc\n  default")) \
        == ["t:8:10: expected 'range: LO HI', but got '0.000 abc'"]
