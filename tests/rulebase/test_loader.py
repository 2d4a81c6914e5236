"""Loading rule bases: what a good file becomes, and every problem of a bad one."""

from __future__ import annotations

import math
import re
import textwrap
from pathlib import Path

import pytest

from fuzzynav.errors import RuleBaseError
from fuzzynav.fuzzy.membership import Gaussian, Points, Trapezoid, Triangle
from fuzzynav.fuzzy.model import And, Consequent, Is, Mode, Or, Reduce, SourceKind
from fuzzynav.rulebase.loader import load_rulebase, rulebase_from_dict

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "rulebases"

GOOD = """\
name: small
engine: {mode: float, resolution: 51}
board: {elements: 32, grade_bits: 3, chips: 2}
inputs:
  front:
    range: [0, 4]
    source: {sonar: [22, 23, 0, 1, 2], reduce: mean}
    terms:
      near: {trapezoid: [0, 0, 0.4, 1.0]}
      far:  {points: [[0.5, 0], [2, 1]]}
  bearing:
    range: [-180, 180]
    source: goal_bearing
    terms:
      left:  {gaussian: [90, 30]}
      right: {gaussian: {mean: -90, sigma: 30}}
outputs:
  speed:
    range: [0, 0.5]
    default: 0.1
    terms:
      slow: {triangle: [0, 0, 0.25]}
      fast: {triangle: [0.25, 0.5, 0.5]}
  heading:
    range: [-90, 90]
    default: 0
    relative_to: bearing
    terms:
      left: {triangle: [0, 45, 90]}
      right: {triangle: [-90, -45, 0]}
rules:
  - if front is near and (bearing is left or bearing is not right) then speed is slow
  - if front is far then speed is fast and heading is left with 0.5
"""


def _write(tmp_path: Path, text: str, name: str = "rb.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def _problems(tmp_path: Path, text: str) -> list[str]:
    with pytest.raises(RuleBaseError) as info:
        load_rulebase(_write(tmp_path, text))
    return [str(p).replace(str(tmp_path) + "/", "") for p in info.value.problems]


def _replace(old: str, new: str) -> str:
    assert old in GOOD
    return GOOD.replace(old, new, 1)


# ---------------------------------------------------------------- good files


def test_good_file_becomes_the_model(tmp_path: Path) -> None:
    rb = load_rulebase(_write(tmp_path, GOOD))
    assert rb.name == "small"
    assert (rb.mode, rb.resolution) == (Mode.FLOAT, 51)
    assert (rb.board.elements, rb.board.grade_bits, rb.board.chips) == (32, 3, 2)
    assert rb.board.rules_per_chip == 102  # defaults for what the file leaves out
    front = rb.inputs["front"]
    assert (front.lo, front.hi) == (0.0, 4.0)
    assert front.source.kind is SourceKind.SONAR
    assert front.source.sonar_indices == (22, 23, 0, 1, 2)
    assert front.source.reduce is Reduce.MEAN
    assert front.terms["near"] == Trapezoid(0, 0, 0.4, 1.0)
    assert front.terms["far"] == Points((0.5, 2.0), (0.0, 1.0))
    assert rb.inputs["bearing"].source.kind is SourceKind.GOAL_BEARING
    assert rb.inputs["bearing"].terms["left"] == Gaussian(90, 30)
    assert rb.inputs["bearing"].terms["right"] == Gaussian(-90, 30)
    assert rb.outputs["speed"].default == 0.1
    assert rb.outputs["heading"].relative_to == "bearing"
    assert rb.outputs["speed"].terms["slow"] == Triangle(0, 0, 0.25)
    assert rb.rules[0].antecedent == And((
        Is("front", "near"), Or((Is("bearing", "left"), Is("bearing", "right", negated=True)))))
    assert rb.rules[1].consequents == (Consequent("speed", "fast"), Consequent("heading", "left"))
    assert rb.rules[1].weight == 0.5
    assert rb.file == str(tmp_path / "rb.yaml")


def test_name_defaults_to_the_file_stem(tmp_path: Path) -> None:
    rb = load_rulebase(_write(tmp_path, GOOD.replace("name: small\n", ""), "my_base.yaml"))
    assert rb.name == "my_base"
    assert rb.mode is Mode.FLOAT


def test_from_dict_and_its_problems_without_positions() -> None:
    data = {"inputs": {"x": {"range": [0, 1], "terms": {"lo": {"triangle": [0, 0, 1]}}}},
            "outputs": {"y": {"range": [0, 1], "default": 0,
                              "terms": {"lo": {"triangle": [0, 0, 1]}}}},
            "rules": ["if x is lo then y is lo"]}
    rb = rulebase_from_dict(data)
    assert rb.mode is Mode.BOARD and rb.rules[0].antecedent == Is("x", "lo")
    data["rules"] = ["if x is low then y is lo"]
    with pytest.raises(RuleBaseError, match=r"^<dict>: rules\[0\]: column 9 of the rule: "
                                            r"unknown term 'low' for input 'x'; did you mean "
                                            r"'lo'\?$"):
        rulebase_from_dict(data)


@pytest.mark.parametrize("name", ["tipping", "avoid"])
def test_shipped_rulebases_load(name: str) -> None:
    rb = load_rulebase(ROOT / "rulebases" / f"{name}.yaml")
    assert rb.rules and rb.inputs and rb.outputs


def test_avoid_is_laid_out_as_documented() -> None:
    rb = load_rulebase(ROOT / "rulebases" / "avoid.yaml")
    sectors = {n: v.source.sonar_indices for n, v in rb.inputs.items()
               if v.source.kind is SourceKind.SONAR}
    # 0 faces forward, CCW at 15 deg: left centred on 6, back on 12, right on 18.
    centres = {n: math.degrees(math.atan2(
        sum(math.sin(math.radians(15 * i)) for i in ix),
        sum(math.cos(math.radians(15 * i)) for i in ix))) for n, ix in sectors.items()}
    centres = {n: round(c, 9) % 360 for n, c in centres.items()}
    assert centres == pytest.approx({"front": 0.0, "left": 90.0, "back": 180.0,
                                     "right": 270.0}, abs=1e-9)
    assert all(v.source.reduce is Reduce.MIN for n, v in rb.inputs.items() if n in sectors)
    assert (rb.outputs["speed"].lo, rb.outputs["speed"].hi) == (0.0, 0.5)
    assert rb.outputs["heading"].relative_to == "goal_bearing"
    assert set(rb.outputs) == {"speed", "heading", "turn_rate"}
    assert rb.engine("board").chips_used == rb.board.chips == 3
    assert all(len(r.consequents) <= 2 for r in rb.rules)


# ---------------------------------------------------------------- bad files


def test_every_problem_of_a_file_at_once() -> None:
    with pytest.raises(RuleBaseError) as info:
        load_rulebase(DATA / "many_errors.yaml")
    lines = [str(p).split("many_errors.yaml:")[1] for p in info.value.problems]
    assert lines == [
        "2:16: engine.mode: expected one of: board, float, but got text 'bord'; "
        "did you mean 'board'?",
        "5:12: inputs.front.range: expected [lo, hi] with lo < hi, but got [4, 0]",
        "6:25: inputs.front.source.sonar[1]: expected a number <= 23, but got 24",
        "6:38: inputs.front.source.reduce: expected one of: min, mean, but got text 'mini'; "
        "did you mean 'min'?",
        "8:24: inputs.front.terms.near.triangle: expected non-decreasing points, "
        "but got [0.0, 2.0, 1.0]",
        "9:14: inputs.front.terms.far.trapzoid: unknown key 'trapzoid'; expected one of: "
        "arc, bell, binary, concave, constant, cosine, function, gaussian, gaussian_product, "
        "linear, pi_shape, points, ramp, rectangle, s_shape, semi_ellipse, sigmoid, "
        "sigmoid_difference, sigmoid_product, spike, trapezoid, triangle, z_shape; did you "
        "mean 'trapezoid'?",
        "10:3: inputs.and: 'and' is a keyword of the rule grammar and cannot name a variable",
        "12:27: inputs.and.terms.x.gaussian: expected 1e-150 <= sigma <= 1e+150, but got -1.0",
        "16:14: outputs.speed.default: expected a default inside the range [0, 0.5], "
        "but got 0.7",
        "17:18: outputs.speed.relative_to: unknown input 'frnt'; did you mean 'front'?",
        "20:12: outputs.speed.terms.out: term is 0 everywhere on the range [0, 0.5]; "
        "expected a membership function that reaches into the range",
        "22:17: rules[0]: unknown term 'nera' for input 'front'; did you mean 'near'?",
        "23:9: rules[1]: unknown input 'frnt'; did you mean 'front'?",
        "23:36: rules[1]: unknown term 'fast' for output 'speed'; expected one of: out, slow",
        "23:46: rules[1]: expected a weight in (0, 1], but got 1.5",
        "24:27: rules[2]: 'front' is an input: a consequent sets outputs (speed)",
        "25:45: rules[3]: output 'speed' is set twice in one rule",
        "26:14: rules[4]: expected 'is' after 'front', but got 'near'",
        "27:5: rules[5]: expected text, but got 3",
    ]


def test_columns_point_at_the_token_in_the_file() -> None:
    """Each reported column is where the offending word starts on that line."""
    text = (DATA / "many_errors.yaml").read_text(encoding="utf-8").splitlines()
    with pytest.raises(RuleBaseError) as info:
        load_rulebase(DATA / "many_errors.yaml")
    words = {"rules[0]": "nera", "rules[3]": "speed", "rules[4]": "near"}
    for problem in info.value.problems:
        word = words.get(problem.key_path)
        if word is not None and problem.line and problem.col:
            assert text[problem.line - 1][problem.col - 1:].startswith(word)


def test_unknown_term_message(tmp_path: Path) -> None:
    with pytest.raises(RuleBaseError, match=r"rb\.yaml:32:17: rules\[0\]: unknown term 'nera' "
                                            r"for input 'front'; did you mean 'near'\?"):
        load_rulebase(_write(tmp_path, _replace("front is near and", "front is nera and")))


def test_python_tag_is_refused_and_runs_nothing(tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(RuleBaseError, match=r"python_tag\.yaml:2:7: name: tag "
                                            r"'!!python/object/apply:os\.system' is not allowed"):
        load_rulebase(DATA / "python_tag.yaml")
    assert not (tmp_path / "MARKER").exists()


def test_duplicate_keys_are_errors() -> None:
    with pytest.raises(RuleBaseError, match=r"duplicate_key\.yaml:4:3: inputs\.x: "
                                            r"duplicate key 'x' \(first given on line 3\)"):
        load_rulebase(DATA / "duplicate_key.yaml")


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(RuleBaseError, match=r"nope\.yaml: no such file"):
        load_rulebase(tmp_path / "nope.yaml")


def test_syntax_error_in_yaml(tmp_path: Path) -> None:
    with pytest.raises(RuleBaseError, match=r"rb\.yaml:\d+:\d+: invalid YAML"):
        load_rulebase(_write(tmp_path, "inputs: {a: [1, 2}\n"))


@pytest.mark.parametrize(("old", "new", "expected"), [
    ("default: 0.1", "", r"rb\.yaml:19:5: outputs\.speed: missing required key 'default'"),
    ("sonar: [22, 23, 0, 1, 2]", "sonar: [22, 22]",
     r"inputs\.front\.source\.sonar: \[22, 22\] has non-unique elements"),
    ("source: goal_bearing", "source: goal_bearng",
     r"rb\.yaml:13:13: inputs\.bearing\.source: expected one of: goal_bearing, goal_distance, "
     r"goal_range, goal_free, travel_range, goal_gap, stall_time, subgoal_bearing, "
     r"subgoal_distance, but got text 'goal_bearng'; "
     r"did you mean 'goal_bearing'\?"),
    ("relative_to: bearing", "relative_to: speed",
     r"outputs\.heading\.relative_to: unknown input 'speed'; expected one of: bearing, front"),
    ("range: [0, 0.5]", "range: [0.5, 0.5]",
     r"rb\.yaml:19:12: outputs\.speed\.range: expected \[lo, hi\] with lo < hi, "
     r"but got \[0\.5, 0\.5\]"),
    ("{triangle: [0, 0, 0.25]}", "{triangle: [0.1, 0.1, 0.1]}",
     r"outputs\.speed\.terms\.slow: term has zero width"),
    ("{points: [[0.5, 0], [2, 1]]}", "{points: [[0.5, 0], [2, 1.5]]}",
     r"inputs\.front\.terms\.far\.points: expected mu values in \[0, 1\]"),
    ("{points: [[0.5, 0], [2, 1]]}", "{points: [[2, 0], [0.5, 1]]}",
     r"inputs\.front\.terms\.far\.points: points \(x values\): expected non-decreasing"),
    ("{gaussian: [90, 30]}", "{gaussian: [90]}",
     r"inputs\.bearing\.terms\.left\.gaussian: expected at least 2 items, but got 1"),
    ("{gaussian: {mean: -90, sigma: 30}}", "{gaussian: {mean: -90, sigma: 0}}",
     r"inputs\.bearing\.terms\.right\.gaussian\.sigma: expected a number > 0, but got 0"),
    ("{gaussian: {mean: -90, sigma: 30}}",
     "{gaussian: {mean: -90, sigma: 30}, triangle: [0, 1, 2]}",
     r"inputs\.bearing\.terms\.right: expected exactly one of: arc, bell, .*, gaussian, .*, "
     r"triangle, z_shape, but got 2 keys"),
    ("resolution: 51", "resolution: 1",
     r"engine\.resolution: expected a number >= 2, but got 1"),
    ("chips: 2", "chip: 2", r"board\.chip: unknown key 'chip'.*did you mean 'chips'\?"),
    ("chips: 2", "inputs_per_rule: 4", r"rb\.yaml:3:\d+: board\.inputs_per_rule: "
                                       r"'inputs_per_rule' was a limit per rule; the board now "
                                       r"has ports per chip \('inputs_per_chip', rules placed "
                                       r"onto chips\): run `fuzzynav fmt --upgrade .*rb\.yaml` "
                                       r"to rewrite the file"),
    ("chips: 2", "outputs_per_rule: 2", r"board\.outputs_per_rule: 'outputs_per_rule' was a "
                                        r"limit per rule.*'outputs_per_chip'"),
    ("with 0.5", "with 0", r"rb\.yaml:33:65: rules\[1\]: expected a weight in \(0, 1\], "
                           r"but got 0\.0"),
    ("  speed:\n", "  front:\n", r"outputs\.front: 'front' names both an input and an output"),
    ("rules:", "rule:", r"rb\.yaml:31:1: rule: unknown key 'rule'; expected one of: board, "
                        r"description, engine, inputs, name, outputs, rules; did you mean "
                        r"'rules'\?"),
    ("rules:", "rule:", r"rb\.yaml:1:1: missing required key 'rules'"),
    ("  bearing:\n", "  bear ing:\n", r"rb\.yaml:11:3: inputs\.bear ing: 'bear ing' is not a "
                                     r"valid name for a variable: expected letters, digits "
                                     r"and _, not starting with a digit"),
    ("      near:", "      2near:", r"inputs\.front\.terms\.2near: '2near' is not a valid name "
                                     r"for a term"),
    ("      left:  {gaussian", "      not:  {gaussian",
     r"inputs\.bearing\.terms\.not: 'not' is a keyword of the rule grammar and cannot name "
     r"a term"),
])
def test_one_problem(tmp_path: Path, old: str, new: str, expected: str) -> None:
    problems = _problems(tmp_path, _replace(old, new))
    assert any(re.search(expected, p) for p in problems), problems


def test_quoted_rule_columns_are_exact(tmp_path: Path) -> None:
    text = _replace("  - if front is far then", "  - 'if front is fra then")
    text = text.replace("with 0.5\n", "with 0.5'\n")
    assert _problems(tmp_path, text) == [
        "rb.yaml:33:18: rules[1]: unknown term 'fra' for input 'front'; did you mean 'far'?"]


def test_folded_rule_falls_back_to_the_rule_start(tmp_path: Path) -> None:
    text = _replace("  - if front is far then speed is fast and heading is left with 0.5",
                    "  - >-\n    if front is far then\n    speed is fats")
    assert _problems(tmp_path, text) == [
        "rb.yaml:33:5: rules[1]: column 31 of the rule: unknown term 'fats' for output "
        "'speed'; did you mean 'fast'?"]
