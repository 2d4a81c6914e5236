"""Safe YAML with positions: tags refused, duplicates found, YAML 1.2 scalars, messages."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from fuzzynav.errors import Problem
from fuzzynav.yamlsource import Document, dotted, load_document, parse_document, schema_problems


def _doc(text: str) -> Document:
    doc = parse_document(text, "f.yaml")
    assert isinstance(doc, Document), doc
    return doc


def _problems(text: str) -> list[str]:
    out = parse_document(text, "f.yaml")
    assert isinstance(out, list), out
    return [str(p) for p in out]


def test_python_tags_are_refused_before_anything_runs(tmp_path: Path) -> None:
    marker = tmp_path / "ran"
    text = f"a: !!python/object/apply:os.system ['touch {marker}']\nb: !custom 3\n"
    assert _problems(text) == [
        "f.yaml:1:4: a: tag '!!python/object/apply:os.system' is not allowed: these files "
        "hold plain data only",
        "f.yaml:2:4: b: tag '!custom' is not allowed: these files hold plain data only",
    ]
    assert not marker.exists()


def test_duplicate_keys_are_all_reported_with_the_first_line() -> None:
    assert _problems("a: 1\nb:\n  c: 1\n  c: 2\na: 3\n") == [
        "f.yaml:4:3: b.c: duplicate key 'c' (first given on line 3)",
        "f.yaml:5:1: a: duplicate key 'a' (first given on line 1)",
    ]


def test_syntax_errors_have_a_position() -> None:
    (problem,) = _problems("a: [1, 2\n")
    assert problem.startswith("f.yaml:2:1: invalid YAML: while parsing a flow sequence")


@pytest.mark.parametrize(("text", "value"), [
    ("yes", "yes"), ("on", "on"), ("1e-3", 0.001), ("1E3", 1000.0), ("-.inf", -math.inf),
    ("0x1F", 31), ("0o17", 15), ("'12'", "12"), ("~", None), ("null", None), ("True", True),
    ("false", False), ("12", 12), ("-1.5", -1.5), ("1_000", "1_000"),
])
def test_scalars_follow_the_yaml_1_2_core_schema(text: str, value: object) -> None:
    assert _doc(f"k: {text}\n").data == {"k": value}


def test_nan_is_a_float() -> None:
    assert math.isnan(_doc("k: .nan\n").data["k"])


def test_positions_of_keys_and_values_are_one_based() -> None:
    doc = _doc("name: x\ninputs:\n  front:\n    range: [0, 4]\n")
    assert doc.key_pos[("inputs", "front", "range")] == (4, 5)
    assert doc.value_pos[("inputs", "front", "range", 1)] == (4, 16)
    assert doc.where(("inputs", "front", "terms", "near")) == (4, 5)  # nearest ancestor
    assert dotted(("inputs", "front", "range", 1)) == "inputs.front.range[1]"


def test_missing_file_is_a_problem(tmp_path: Path) -> None:
    out = load_document(tmp_path / "none.yaml")
    assert out == [Problem(str(tmp_path / "none.yaml"), None, None, "", "no such file")]


SCHEMA = {
    "type": "object", "additionalProperties": False, "required": ["name"],
    "properties": {
        "name": {"type": "string"},
        "mode": {"enum": ["board", "float"]},
        "size": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
        "speed": {"type": "number", "exclusiveMinimum": 0},
    },
}


def test_schema_problems_are_rewritten_and_all_reported() -> None:
    doc = _doc("mdoe: board\nmode: flaot\nsize: [1]\nspeed: 'fast'\n")
    assert [str(p) for p in schema_problems(doc, SCHEMA)] == [
        "f.yaml:1:1: mdoe: unknown key 'mdoe'; expected one of: mode, name, size, speed; "
        "did you mean 'mode'?",
        "f.yaml:1:1: missing required key 'name'",
        "f.yaml:2:7: mode: expected one of: board, float, but got text 'flaot'; "
        "did you mean 'float'?",
        "f.yaml:3:7: size: expected at least 2 items, but got 1",
        "f.yaml:4:8: speed: expected a number, but got text 'fast'",
    ]


def test_keep_going_carries_build_problems_to_the_schema_check() -> None:
    # Without keep_going a refused tag or a duplicate key stops the parse (the old contract,
    # for callers that do not validate); with it the value is left out and the schema check
    # reports those problems first, then its own, none twice.
    text = ("name: x\nname: y\nsize: !!python/object:os.system 3\n"
            f"count: {10**400}\nextra: 1\n")
    stopped = parse_document(text, "f.yaml")
    assert isinstance(stopped, list) and len(stopped) == 3
    doc = parse_document(text, "f.yaml", keep_going=True)
    assert isinstance(doc, Document)
    assert doc.data == {"name": "x", "size": None, "count": None, "extra": 1}
    assert doc.dropped == {"size", "count"}
    schema = {"type": "object", "additionalProperties": False,
              "properties": {"name": {"type": "string"}, "size": {"type": "number"},
                             "count": {"type": "integer"}}}
    lines = [str(p) for p in schema_problems(doc, schema)]
    assert lines[:3] == [str(p) for p in stopped]
    assert lines[3:] == ["f.yaml:5:1: extra: unknown key 'extra'; expected one of: count, "
                         "name, size"]


def test_an_unknown_key_whose_value_was_refused_is_still_reported() -> None:
    # The tag's problem sits at 'gaol'; the unknown key is the parent mapping's error.
    doc = parse_document("goal: 1\ngaol: !!set {a}\n", "w.yaml", keep_going=True)
    assert isinstance(doc, Document)
    schema = {"type": "object", "additionalProperties": False,
              "properties": {"goal": {"type": "number"}}}
    assert [str(p) for p in schema_problems(doc, schema)] == [
        "w.yaml:2:7: gaol: tag '!!set' is not allowed: these files hold plain data only",
        "w.yaml:2:1: gaol: unknown key 'gaol'; expected one of: goal; did you mean 'goal'?",
    ]
