"""The shipped rule bases: found from the source tree, and carried by a built package."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzynav.errors import InputFileError, ParameterError
from fuzzynav.rulebase import load_rulebase
from fuzzynav.sim.shipped import (
    DEFAULT_NAVIGATOR,
    packaged_rulebase_dir,
    repo_rulebase_dir,
    shipped_rulebase,
)

ROOT = Path(__file__).resolve().parents[2]


def test_the_repository_folder_is_found_from_a_source_tree() -> None:
    assert repo_rulebase_dir() == ROOT / "rulebases"
    assert shipped_rulebase() == ROOT / "rulebases" / DEFAULT_NAVIGATOR
    assert packaged_rulebase_dir().resolve() == (ROOT / "rulebases").resolve()


def test_a_built_package_carries_every_shipped_rule_base(tmp_path: Path) -> None:
    # setuptools' build_py is the step that fills a wheel: the link must become real files.
    # It runs on a copy of the sources (it writes egg-info next to pyproject.toml).
    src = tmp_path / "src"
    skip = shutil.ignore_patterns("__pycache__", "*.egg-info")
    for name in ("fuzzynav", "rulebases", "worlds", "suites"):
        shutil.copytree(ROOT / name, src / name, symlinks=True, ignore=skip)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    code = ("import setuptools, sys; sys.argv = ['setup.py', '-q', 'build_py', '-d', "
            f"{str(tmp_path / 'build')!r}]; setuptools.setup()")
    subprocess.run([sys.executable, "-c", code], cwd=src, check=True, capture_output=True)
    built = tmp_path / "build" / "fuzzynav" / "data" / "rulebases"
    assert built.is_dir() and not built.is_symlink()
    names = sorted(p.name for p in (ROOT / "rulebases").glob("*.yaml"))
    assert DEFAULT_NAVIGATOR in names
    assert sorted(p.name for p in built.glob("*.yaml")) == names
    for name in names:
        assert (built / name).read_bytes() == (ROOT / "rulebases" / name).read_bytes()
    load_rulebase(built / DEFAULT_NAVIGATOR)
    worlds = tmp_path / "build" / "fuzzynav" / "data" / "worlds"   # and the worlds
    assert not worlds.is_symlink()
    assert sorted(p.name for p in worlds.glob("*.yaml")) == sorted(
        p.name for p in (ROOT / "worlds").glob("*.yaml"))
    assert (worlds / "trajectories" / "square.yaml").is_file()
    suites = tmp_path / "build" / "fuzzynav" / "data" / "suites"   # and the bench suites
    assert not suites.is_symlink()
    assert sorted(p.name for p in suites.glob("*.yaml")) == ["ci.yaml", "test.yaml",
                                                              "train.yaml"]
    for p in suites.glob("*.yaml"):
        assert p.read_bytes() == (ROOT / "suites" / p.name).read_bytes()


def test_an_unknown_shipped_rule_base_is_a_clear_error() -> None:
    with pytest.raises(ParameterError, match=r"shipped rule base 'nope\.yaml' not found in "
                       r".*rulebases.*; give one with --rulebase"):
        shipped_rulebase("nope.yaml")


def test_shipped_worlds_and_trajectories_are_found_by_name() -> None:
    from fuzzynav.sim.shipped import shipped_world

    assert shipped_world("office") == ROOT / "worlds" / "office.yaml"
    assert shipped_world("doorway.geojson") == ROOT / "worlds" / "doorway.geojson"
    assert shipped_world("trajectories/square.yaml") == ROOT / "worlds" / "trajectories" / \
        "square.yaml"
    assert (ROOT / "fuzzynav" / "data" / "worlds").resolve() == (ROOT / "worlds").resolve()
    with pytest.raises(ParameterError, match=r"shipped world 'nope' not found in"):
        shipped_world("nope")


def test_shipped_suites_by_name_and_bench_takes_a_bare_name(tmp_path: Path,
                                                            monkeypatch: pytest.MonkeyPatch
                                                            ) -> None:
    from fuzzynav import load_suite, shipped_suite
    from fuzzynav.sim.shipped import shipped_suites

    assert shipped_suites() == ["ci", "test", "train"]
    assert shipped_suite("ci") == shipped_suite("ci.yaml") == ROOT / "suites" / "ci.yaml"
    assert (ROOT / "fuzzynav" / "data" / "suites").resolve() == (ROOT / "suites").resolve()
    monkeypatch.chdir(tmp_path)                      # no ci.yaml here: the shipped one
    suite = load_suite("ci")
    assert (suite.name, suite.n_worlds, suite.file) == ("ci", 30, ROOT / "suites" / "ci.yaml")
    (tmp_path / "ci.yaml").write_text("name: mine\nfamilies: {forest: {count: 1, seed_start: 0}}\n",
                                      encoding="utf-8")
    assert load_suite("ci.yaml").name == "mine"      # a file here wins over the shipped one
    with pytest.raises(ParameterError, match=r"shipped suite 'nope' not found in"):
        shipped_suite("nope")
    with pytest.raises(InputFileError, match=r"cii: no such file, nor a shipped suite "
                                             r"\(ci, test, train\); did you mean 'ci'\?"):
        load_suite("cii")
