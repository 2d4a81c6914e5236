"""The shipped suites, suite files' errors, and the suite schema at the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from fuzzynav.bench import SUITE_SCHEMA, load_suite
from fuzzynav.cli import main
from fuzzynav.errors import InputFileError

SUITES = Path(__file__).resolve().parents[2] / "suites"


def _seeds(name: str) -> dict[str, set[int]]:
    suite = load_suite(SUITES / f"{name}.yaml")
    return {p.family: set(p.seeds) for p in suite.families}


def test_shipped_suites_sizes() -> None:
    test, ci, train = (load_suite(SUITES / f"{n}.yaml") for n in ("test", "ci", "train"))
    assert test.n_worlds >= 300 and len({p.family for p in test.families}) >= 6
    assert ci.n_worlds >= 30
    assert train.n_worlds >= 300
    assert {p.family for p in test.families} == {p.family for p in train.families}


def test_train_test_and_ci_seed_sets_are_disjoint() -> None:
    sets = {name: _seeds(name) for name in ("train", "test", "ci")}
    for family in sets["test"]:
        train, test, ci = (sets[n].get(family, set()) for n in ("train", "test", "ci"))
        assert not (train & test) and not (train & ci) and not (test & ci), family


def test_suite_problems_are_located_all_at_once(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nseeds: 0\nfamilies:\n  forrest: {count: 2, seed_start: 0}\n"
                   "  maze: {count: 2, seed_start: 0, options: {cel: 2, loops: 3}}\n"
                   "  rooms: {count: 1, seed_start: 0, options: {door: 0.5}}\n"
                   "worlds: [nowhere.yaml]\n")
    with pytest.raises(InputFileError) as err:
        load_suite(bad)
    text = str(err.value)
    assert f"{bad}:2:8: seeds: expected a number >= 1, but got 0" in text
    assert f"{bad}:4:3: families.forrest: unknown world family 'forrest'; did you mean " \
           "'forest'?" in text
    assert "families.maze.options.cel: unknown option 'cel' of maze; did you mean 'cell'?" \
        in text
    assert "families.maze.options.loops: expected a number in [0, 1], but got 3" in text
    assert "families.rooms: rooms cannot give a world the footprint can cross: doors 0.5 m" \
        in text
    assert f"{bad}:7:10: worlds[0]: no such file: 'nowhere.yaml'" in text


def test_check_and_schema_know_suites(tmp_path: Path) -> None:
    ok = CliRunner().invoke(main, ["check", str(SUITES / "ci.yaml")])
    assert ok.exit_code == 0 and f"{SUITES / 'ci.yaml'}: ok" in ok.stdout
    bad = tmp_path / "s.yaml"
    bad.write_text("families:\n  maze: {count: 1}\n")
    result = CliRunner().invoke(main, ["check", str(bad)])
    assert result.exit_code == 1
    assert f"{bad}:2:9: families.maze: missing required key 'seed_start'" in result.stderr
    printed = CliRunner().invoke(main, ["schema", "suite"])
    assert printed.exit_code == 0 and json.loads(printed.stdout) == SUITE_SCHEMA


def test_a_suite_is_told_from_a_sweep_and_refused_by_its_loader(tmp_path: Path) -> None:
    from fuzzynav.batch import load_sweep
    from fuzzynav.filekind import FileKind, yaml_kind

    assert yaml_kind("s.yaml", {"families": {}}) is FileKind.SUITE
    assert yaml_kind("s.yaml", {"worlds": ["a.yaml"]}) is FileKind.SUITE
    assert yaml_kind("s.yaml", {"worlds": ["a.yaml"], "rulebases": ["r.yaml"]}) \
        is FileKind.SWEEP
    with pytest.raises(InputFileError, match=r"ci.yaml:\d+:1: families: this is a bench suite "
                                             r"\(keys families\), not a sweep; give it to "
                                             r"fuzzynav bench"):
        load_sweep(SUITES / "ci.yaml")
