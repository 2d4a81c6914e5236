"""``fuzzynav schema rulebase`` and the schema file shipped for editors."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from click.testing import CliRunner

from fuzzynav.cli import main
from fuzzynav.rulebase.schema import rulebase_schema, rulebase_schema_json
from fuzzynav.yamlsource import load_document

ROOT = Path(__file__).resolve().parents[2]
SHIPPED_SCHEMA = ROOT / "fuzzynav" / "data" / "rulebase.schema.json"


def test_cli_prints_the_schema() -> None:
    result = CliRunner().invoke(main, ["schema", "rulebase"])
    assert result.exit_code == 0
    assert json.loads(result.stdout) == rulebase_schema()


def test_cli_unknown_kind_is_a_usage_error() -> None:
    result = CliRunner().invoke(main, ["schema", "rulebas"])
    assert result.exit_code == 2
    assert ("'rulebas' is not one of 'rulebase', 'world', 'viapoints', 'sweep', "
            "'calibration', 'suite', 'tune'" in result.stderr)


def test_the_tune_spec_schema_accepts_the_shipped_spec_and_flags_a_bad_one() -> None:
    result = CliRunner().invoke(main, ["schema", "tune"])
    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    jsonschema.Draft7Validator.check_schema(schema)
    doc = load_document(ROOT / "benchmarks" / "tune" / "spec.yaml")
    assert not isinstance(doc, list)
    jsonschema.Draft7Validator(schema).validate(doc.data)
    bad = {"sampler": "annealing", "params": {"rules[0].weight": [1]}}
    found = sorted(e.validator for e in jsonschema.Draft7Validator(schema).iter_errors(bad))
    assert found == ["enum", "oneOf"]


def test_shipped_schema_file_is_in_sync() -> None:
    assert SHIPPED_SCHEMA.read_text(encoding="utf-8") == rulebase_schema_json()


def test_schema_is_a_valid_json_schema() -> None:
    jsonschema.Draft7Validator.check_schema(rulebase_schema())


@pytest.mark.parametrize("path", sorted((ROOT / "rulebases").glob("*.yaml")),
                         ids=lambda p: p.name)
def test_schema_accepts_every_shipped_rulebase(path: Path) -> None:
    doc = load_document(path)
    assert not isinstance(doc, list)
    jsonschema.Draft7Validator(rulebase_schema()).validate(doc.data)


@pytest.mark.parametrize("path", sorted((ROOT / "rulebases").glob("*.yaml")),
                         ids=lambda p: p.name)
def test_shipped_rulebases_carry_the_modeline(path: Path) -> None:
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first == "# yaml-language-server: $schema=../fuzzynav/data/rulebase.schema.json"
    target = (path.parent / "../fuzzynav/data/rulebase.schema.json").resolve()
    assert target == SHIPPED_SCHEMA


def test_schema_rejects_what_editors_should_flag() -> None:
    validator = jsonschema.Draft7Validator(rulebase_schema())
    good = {"inputs": {"x": {"range": [0, 1], "terms": {"a": {"triangle": [0, 0, 1]}}}},
            "outputs": {"y": {"range": [0, 1], "default": 0,
                              "terms": {"a": {"triangle": [0, 0, 1]}}}},
            "rules": ["if x is a then y is a"]}
    assert validator.is_valid(good)
    bad_mf = json.loads(json.dumps(good))
    bad_mf["inputs"]["x"]["terms"]["a"] = {"triangle": [0, 1]}
    no_default = json.loads(json.dumps(good))
    del no_default["outputs"]["y"]["default"]
    bad_name = json.loads(json.dumps(good))
    bad_name["inputs"]["x y"] = bad_name["inputs"].pop("x")
    bad_sonar = json.loads(json.dumps(good))
    bad_sonar["inputs"]["x"]["source"] = {"sonar": [24]}
    for bad in (bad_mf, no_default, bad_name, bad_sonar):
        assert not validator.is_valid(bad)


@pytest.mark.parametrize(("kind", "example"), [
    ("world", ROOT / "worlds" / "office.yaml"),
    ("viapoints", ROOT / "worlds" / "trajectories" / "square.yaml"),
    ("sweep", ROOT / "tests" / "data" / "sweeps" / "small.yaml"),
    ("rulebase", ROOT / "rulebases" / "navigator.yaml"),
])
def test_every_kind_prints_a_schema_its_shipped_files_satisfy(kind: str, example: Path) -> None:
    result = CliRunner().invoke(main, ["schema", kind])
    assert result.exit_code == 0, result.output
    schema = json.loads(result.stdout)
    jsonschema.Draft7Validator.check_schema(schema)
    jsonschema.validate(load_document(example).data, schema)


def test_the_map_kind_is_ros_map_server_yaml(tmp_path: Path) -> None:
    """`fuzzynav schema map` describes what `world from-map` reads: a ROS map file passes,
    one with a misspelt key or a non-numeric resolution does not."""
    result = CliRunner().invoke(main, ["schema", "map"])
    assert result.exit_code == 0, result.output
    schema = json.loads(result.stdout)
    jsonschema.Draft7Validator.check_schema(schema)
    good = {"image": "room.pgm", "resolution": 0.05, "origin": [-10.0, -10.0, 0.0],
            "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196, "mode": "trinary"}
    jsonschema.validate(good, schema)
    validator = jsonschema.Draft7Validator(schema)
    assert not validator.is_valid({**good, "resolution": "fine"})
    assert not validator.is_valid({k: v for k, v in good.items() if k != "image"})
    assert not validator.is_valid({**good, "ocupied_thresh": 0.6})
