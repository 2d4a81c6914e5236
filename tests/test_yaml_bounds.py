"""Bounded documents (issue 12 item 1): an alias bomb, a huge file and a cycle are refused
at once, located, by every loader and by ``fuzzynav check``."""

from __future__ import annotations

import itertools
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from fuzzynav import yamlbounds
from fuzzynav.batch import load_sweep
from fuzzynav.control.paths import load_via_points
from fuzzynav.errors import InputFileError
from fuzzynav.rulebase.loader import load_rulebase
from fuzzynav.world.io import load_world
from fuzzynav.yamlsource import MAX_DOCUMENT_BYTES, MAX_DOCUMENT_NODES, Document, parse_document
from tests.test_fuzz_inputs import ROOT, time_limit

# The issue's 384 bytes: nine levels of anchors, each a list of nine aliases of the previous;
# expanded, 9^9 = 387,420,489 strings.
_LEVELS = "abcdefgh"
BOMB = "\n".join(
    ["# a rule base of 9^9 strings.", "inputs: {}",
     'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    + [f"{n}: &{n} [{','.join([f'*{p}'] * 9)}]" for p, n in itertools.pairwise(_LEVELS)]
    + [f"rules: [{','.join(['*h'] * 9)}]"]) + "\n"
# Counted by hand: a names 10 nodes, b 91, c 820, d 7,381, e 66,430; the document holds 74,740
# after line 7, and 74,742 + 3 x 66,430 > 250,000: the third '*e' on line 8 crosses the bound.
BOMB_PROBLEM = ("bomb.yaml:8:14: expected at most 250,000 nodes once aliases are expanded, "
                "but alias '*e' here (a node of 66,430) brings the document past that")

LOADERS: list[Callable[[Path], object]] = [load_rulebase, load_world, load_via_points,
                                           load_sweep]


def test_the_bomb_is_the_issues() -> None:
    assert len(BOMB.encode()) == 384
    assert BOMB.count("*") == 8 * 9


@pytest.mark.parametrize("load", LOADERS, ids=lambda f: f.__name__)
def test_every_loader_refuses_the_bomb_at_the_alias(tmp_path: Path,
                                                    load: Callable[[Path], object]) -> None:
    file = tmp_path / "bomb.yaml"
    file.write_text(BOMB, encoding="utf-8")
    with time_limit(5), pytest.raises(InputFileError) as info:
        load(file)
    assert [str(p).replace(str(tmp_path) + "/", "") for p in info.value.problems] == [
        BOMB_PROBLEM]


def test_check_refuses_the_bomb_without_a_traceback(tmp_path: Path) -> None:
    file = tmp_path / "bomb.yaml"
    file.write_text(BOMB, encoding="utf-8")
    # a wall-clock guard, not a speed assertion: before the fix this ran for minutes
    done = subprocess.run([sys.executable, "-m", "fuzzynav", "check", "bomb.yaml"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=20, check=False)
    assert done.returncode == 1
    assert done.stderr.splitlines() == [BOMB_PROBLEM, "Error: 1 problem in 1 of 1 file"]


def test_a_file_beyond_the_byte_bound_is_refused_where_it_crosses(tmp_path: Path) -> None:
    file = tmp_path / "huge.yaml"
    line = "# " + "x" * 1021 + "\n"   # 1 KiB a line
    file.write_text("name: huge\n" + line * (MAX_DOCUMENT_BYTES // 1024 + 10), encoding="utf-8")
    with time_limit(5), pytest.raises(InputFileError) as info:
        load_world(file)
    # byte 4,194,304 (0-based) is the 11 bytes of line 1, then 4,095 lines of 1,024, then
    # 1,013 more: line 4,097, column 1,014
    assert [str(p) for p in info.value.problems] == [
        f"{file}:4097:1014: expected a file of at most 4,194,304 bytes (4 MiB), but it goes on "
        "past that here"]


def test_text_beyond_the_byte_bound_is_refused() -> None:
    out = parse_document("é" * (MAX_DOCUMENT_BYTES // 2) + "x", "t.yaml")  # é: 2 bytes
    assert [str(p) for p in out] == [  # type: ignore[union-attr]
        f"t.yaml:1:{MAX_DOCUMENT_BYTES // 2 + 1}: expected a file of at most 4,194,304 bytes "
        "(4 MiB), but it goes on past that here"]


def test_a_document_of_too_many_plain_nodes_is_refused_before_it_is_built() -> None:
    # 2 bytes a node, no alias: the count runs on any document that could pass the bound
    text = "[" + "1," * MAX_DOCUMENT_NODES + "]"
    with time_limit(10):
        out = parse_document(text, "t.yaml")
    # node 1 is the list, so item k is node k + 1: item 249,999 (column 2 + 2 * 249,999)
    assert [str(p) for p in out] == [  # type: ignore[union-attr]
        "t.yaml:1:500000: expected at most 250,000 nodes once aliases are expanded, but the "
        "document goes on past that here"]


def test_the_bound_counts_an_alias_as_what_it_names(monkeypatch: pytest.MonkeyPatch) -> None:
    # mapping 1, key a 1, [1, 2] 3, key b 1, the list 1: 7; each *a adds 3 -> 10, 13, 16
    text = "a: &a [1, 2]\nb: [*a, *a, *a]\n"
    monkeypatch.setattr(yamlbounds, "MAX_DOCUMENT_NODES", 16)
    doc = parse_document(text, "t.yaml")
    assert isinstance(doc, Document)
    assert doc.data == {"a": [1, 2], "b": [[1, 2]] * 3}
    monkeypatch.setattr(yamlbounds, "MAX_DOCUMENT_NODES", 15)
    assert [str(p) for p in parse_document(text, "t.yaml")] == [  # type: ignore[union-attr]
        "t.yaml:2:13: expected at most 15 nodes once aliases are expanded, but alias '*a' here "
        "(a node of 3) brings the document past that"]


def test_an_alias_inside_what_it_names_is_a_located_cycle() -> None:
    # this used to recurse until Python's stack ran out
    assert [str(p) for p in parse_document("a: &a [1, {b: *a}]\n", "t.yaml")] == [  # type: ignore[union-attr]
        "t.yaml:1:15: alias '*a' stands inside the node it names: a cycle, which plain data "
        "cannot hold"]


def _nodes(node: yaml.Node) -> int:
    """Expanded node count, independently of yamlsource (PyYAML's composer, recursion)."""
    if isinstance(node, yaml.MappingNode):
        return 1 + sum(_nodes(k) + _nodes(v) for k, v in node.value)
    if isinstance(node, yaml.SequenceNode):
        return 1 + sum(_nodes(v) for v in node.value)
    return 1


def test_shipped_files_pass_the_bounds_with_a_wide_margin() -> None:
    files = [p for pattern in ("rulebases/*.yaml", "worlds/**/*.yaml", "worlds/*.geojson",
                               "tests/data/sweeps/*.yaml")
             for p in sorted(ROOT.glob(pattern))]
    assert len(files) >= 14
    for file in files:
        assert file.stat().st_size * 100 < MAX_DOCUMENT_BYTES, file
        assert _nodes(yaml.compose(file.read_text(encoding="utf-8"))) * 100 < MAX_DOCUMENT_NODES
