"""The navigator's input sources beyond SPEC 6: goal_range, goal_free and {previous: OUT}."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import pytest

from fuzzynav.errors import RuleBaseError
from fuzzynav.fuzzy.model import Source, SourceKind
from fuzzynav.rulebase import load_rulebase, rulebase_schema
from fuzzynav.rulebase.interchange.yamlfile import write_yaml
from fuzzynav.yamlsource import load_document

ROOT = Path(__file__).resolve().parents[2]

_BASE = """\
inputs:
  seen:
    range: [0, 4]
    source: goal_range
    terms: {near: {triangle: [0, 0, 1]}}
  margin:
    range: [-3, 3]
    source: goal_free
    terms: {free: {trapezoid: [-0.4, 0, 3, 3]}}
  was:
    range: [0, 1]
    source: {previous: follow}
    terms: {on: {trapezoid: [0.3, 0.7, 1, 1]}}
outputs:
  follow:
    range: [0, 1]
    default: 0
    terms: {on: {triangle: [0.5, 1, 1]}}
rules:
  - if seen is near and margin is not free and was is on then follow is on
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "rb.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_new_sources_load(tmp_path: Path) -> None:
    rb = load_rulebase(_write(tmp_path, _BASE))
    assert rb.inputs["seen"].source == Source(SourceKind.GOAL_RANGE)
    assert rb.inputs["margin"].source == Source(SourceKind.GOAL_FREE)
    assert rb.inputs["was"].source == Source(SourceKind.PREVIOUS, previous="follow")


def test_previous_must_name_an_output(tmp_path: Path) -> None:
    text = _BASE.replace("{previous: follow}", "{previous: folow}")
    with pytest.raises(RuleBaseError, match=r"rb\.yaml:12:24: inputs\.was\.source\.previous: "
                                            r"unknown output 'folow'; did you mean 'follow'\?"):
        load_rulebase(_write(tmp_path, text))


def test_previous_and_sonar_do_not_mix(tmp_path: Path) -> None:
    text = _BASE.replace("{previous: follow}", "{previous: follow, sonar: [1]}")
    with pytest.raises(RuleBaseError, match=r"inputs\.was\.source\.sonar: unknown key 'sonar'; "
                                            r"expected one of: previous"):
        load_rulebase(_write(tmp_path, text))


def test_misspelt_named_source_suggests(tmp_path: Path) -> None:
    text = _BASE.replace("source: goal_free", "source: goal_fre")
    with pytest.raises(RuleBaseError, match=r"inputs\.margin\.source: expected one of: "
                                            r"goal_bearing, goal_distance, goal_range, "
                                            r"goal_free, travel_range, goal_gap, stall_time, "
                                            r"subgoal_bearing, subgoal_distance, "
                                            r"but got text 'goal_fre'; did you mean "
                                            r"'goal_free'\?"):
        load_rulebase(_write(tmp_path, text))


def test_sonar_source_still_requires_indices(tmp_path: Path) -> None:
    text = _BASE.replace("{previous: follow}", "{reduce: min}")
    with pytest.raises(RuleBaseError, match=r"inputs\.was\.source: missing required key "
                                            r"'sonar'"):
        load_rulebase(_write(tmp_path, text))


def test_yaml_writer_keeps_the_sources(tmp_path: Path) -> None:
    rb = load_rulebase(_write(tmp_path, _BASE))
    again = load_rulebase(_write(tmp_path, write_yaml(rb)))
    assert {n: v.source for n, v in again.inputs.items()} == {
        n: v.source for n, v in rb.inputs.items()}


def test_editor_schema_accepts_the_navigator() -> None:
    doc = load_document(ROOT / "rulebases" / "navigator.yaml")
    assert not isinstance(doc, list)
    jsonschema.Draft7Validator(rulebase_schema()).validate(doc.data)
