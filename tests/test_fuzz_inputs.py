"""Fuzzing the file loaders: a mutated shipped file loads, or fails with located problems.

Every kind of file a user hands fuzzynav (rule bases, worlds in YAML and GeoJSON, via-point
lists in YAML and CSV, sweep files, FLL/FIS/FCL rule bases) is mutated at three levels:
bytes and characters (deletions, duplicates, swaps, tabs, NULs, non-UTF-8 bytes, unbalanced
brackets and quotes), lines (dropped, duplicated, swapped, re-indented) and structure (the
YAML loaded, a value replaced by a wrong type or an extreme number, a key deleted or
misspelled, dumped back). The loader must either succeed or raise an `InputFileError` whose
every problem names a file, a line >= 1 and a column >= 1 and says something; the CLI
(``check``, ``convert``) must exit 0 or 1 and never show a traceback. Anything else that
escapes (KeyError, TypeError, a numpy or shapely error, a hang) fails the test.

``FUZZ_EXAMPLES=3000 pytest tests/test_fuzz_inputs.py`` hunts harder than CI does; what it
found is pinned in tests/test_fuzz_regressions.py.
"""

from __future__ import annotations

import copy
import math
import os
import signal
import string
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
import yaml
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzynav.batch import load_sweep
from fuzzynav.cli import main
from fuzzynav.control.paths import load_via_points
from fuzzynav.errors import (
    FuzzyNavError,
    InputFileError,
)
from fuzzynav.rulebase.interchange import read_any
from fuzzynav.rulebase.loader import load_rulebase
from fuzzynav.world.io import load_world

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = int(os.environ.get("FUZZ_EXAMPLES", "40"))  # CI: ~30 s on one core
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])

VIA_POINTS_CSV = "# x [m], y [m], psi [deg]\nx,y,psi_deg\n0,0,0\n1,0,90\n1,1,180\n0,1,270\n"


def _shipped(*patterns: str) -> list[Path]:
    return sorted(p for pattern in patterns for p in ROOT.glob(pattern))


RULEBASES = _shipped("rulebases/*.yaml", "tests/data/rulebases/*.yaml")
WORLDS = _shipped("worlds/*.yaml", "worlds/*.geojson")
PATHS = _shipped("worlds/trajectories/*.yaml")
SWEEPS = _shipped("tests/data/sweeps/*.yaml")
INTERCHANGE = _shipped("tests/data/interchange/*")


def test_seed_files_are_found() -> None:
    assert len(RULEBASES) >= 5 and len(WORLDS) >= 5 and PATHS and SWEEPS
    assert {p.suffix for p in INTERCHANGE} == {".fll", ".fis", ".fcl"}


# ------------------------------------------------------------------ mutations

_NASTY = [b"\t", b"\x00", b"\xff", b"\xc3", b"\xe2\x82", b"\r", b"\n", b"[", b"]", b"{",
          b"}", b"(", b")", b"'", b'"', b":", b": ", b"- ", b",", b"#", b"&a", b"*a", b"!",
          b"!!python/object:os.system", b"|", b">", b"%", b"@", b"`", b"?", b"\\", b";",
          b"\xef\xbb\xbf", b"1e999", b"-0", b".nan", b"~", b"=", b":=", b"..", b"\xa0"]
_insertion = st.one_of(st.sampled_from(_NASTY), st.binary(min_size=1, max_size=4),
                       st.text(string.printable, min_size=1, max_size=6).map(str.encode))


@st.composite
def byte_mutation(draw: st.DrawFn, data: bytes) -> bytes:
    """One to four byte-level edits: delete, duplicate, swap, insert."""
    out = bytearray(data)
    for _ in range(draw(st.integers(1, 4))):
        n = len(out)
        at = draw(st.integers(0, n))
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "insert", "insert"]))
        span = draw(st.integers(1, 12))
        if op == "delete":
            del out[at:at + span]
        elif op == "duplicate":
            out[at:at] = out[at:at + span]
        elif op == "swap" and n > 1:
            other = draw(st.integers(0, n - 1))
            a, b = sorted((min(at, n - 1), other))
            out[a], out[b] = out[b], out[a]
        else:
            out[at:at] = draw(_insertion)
    return bytes(out)


@st.composite
def line_mutation(draw: st.DrawFn, data: bytes) -> bytes:
    """One to three line-level edits: drop, duplicate, swap, re-indent."""
    lines = data.split(b"\n")
    for _ in range(draw(st.integers(1, 3))):
        if not lines:
            break
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["drop", "duplicate", "swap", "indent"]))
        if op == "drop":
            del lines[i]
        elif op == "duplicate":
            lines.insert(i, lines[i])
        elif op == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        else:
            indent = draw(st.sampled_from([b"", b" ", b"  ", b"    ", b"\t", b"      "]))
            lines[i] = indent + lines[i].lstrip(b" \t")
    return b"\n".join(lines)


_WRONG_VALUES: list[Any] = [
    "", "x", "near", "1", "nan", 0, 1, -1, 2, 7, -7, 0.5, -0.5, 1e-300, 10**400, -(10**400),
    1e308, math.inf, -math.inf, math.nan, None, True, False, [], {}, [1], [1, 2], [0, 0, 0],
    [1, 2, 3, 4], [[0, 0], [1, 1]], [None], ["a", "b"], {"a": 1}, {"triangle": [0, 1, 2]},
    [[0, 0], [1, 0], [1]], "POLYGON ((0 0, 1 0, 1 1, 0 0))", "IF x IS y THEN z IS w",
]


def _paths(value: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    yield prefix
    if isinstance(value, dict):
        for key, sub in value.items():
            yield from _paths(sub, (*prefix, key))
    elif isinstance(value, list):
        for i, sub in enumerate(value):
            yield from _paths(sub, (*prefix, i))


def _typo(key: str, draw: st.DrawFn) -> str:
    if not key:
        return "x"
    i = draw(st.integers(0, len(key) - 1))
    kind = draw(st.sampled_from(["drop", "double", "upper", "swap"]))
    if kind == "drop" and len(key) > 1:
        return key[:i] + key[i + 1:]
    if kind == "upper":
        return key.upper() if key.upper() != key else key + "_"
    if kind == "swap" and len(key) > 1:
        j = min(i + 1, len(key) - 1)
        chars = list(key)
        chars[i], chars[j] = chars[j], chars[i]
        swapped = "".join(chars)
        return swapped if swapped != key else key + "s"
    return key[:i] + key[i] + key[i:]


@st.composite
def structure_mutation(draw: st.DrawFn, data: bytes) -> bytes:
    """Load the YAML, change one to three places in the data, dump it back."""
    tree = yaml.safe_load(data.decode("utf-8"))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(list(_paths(tree))))
        if not path:
            continue
        parent: Any = tree
        for part in path[:-1]:
            parent = parent[part]
        last = path[-1]
        op = draw(st.sampled_from(["replace", "replace", "delete", "misspell"]))
        if op == "delete":
            del parent[last]
        elif op == "misspell" and isinstance(parent, dict):
            parent[_typo(str(last), draw)] = parent.pop(last)
        else:
            parent[last] = copy.deepcopy(draw(st.sampled_from(_WRONG_VALUES)))
    return yaml.safe_dump(tree, allow_unicode=True, sort_keys=False).encode()


def text_mutation(data: bytes, *, structure: bool = True) -> st.SearchStrategy[bytes]:
    options = [byte_mutation(data), line_mutation(data)]
    return st.one_of(*options, structure_mutation(data)) if structure else st.one_of(*options)


_NUMBER_SWAPS = ["nan", "inf", "-inf", "1e999", "-1e999", "", "-", "0", "1e-320", "x", "[",
                 "0x10", "1_0", "٣"]


@st.composite
def number_mutation(draw: st.DrawFn, data: bytes) -> bytes:
    """Interchange files: replace one to three numbers with odd ones."""
    text = data.decode("utf-8")
    starts = [i for i, c in enumerate(text) if c.isdigit() and (i == 0 or not text[i - 1]
                                                                .isalnum())]
    for _ in range(draw(st.integers(1, 3))):
        if not starts:
            break
        i = draw(st.sampled_from(starts))
        j = i
        while j < len(text) and (text[j].isdigit() or text[j] in ".eE-"):
            j += 1
        text = text[:i] + draw(st.sampled_from(_NUMBER_SWAPS)) + text[j:]
        starts = [s for s in starts if s < len(text) and text[s].isdigit()]
    return text.encode("utf-8")


# ------------------------------------------------------------------ the contract


class HangError(Exception):
    """A loader ran past its time limit."""


@contextmanager
def time_limit(seconds: int) -> Iterator[None]:
    """Raise `HangError` in the block after ``seconds`` (where SIGALRM exists)."""
    def _raise(_signum: int, _frame: object) -> None:
        raise HangError(f"no answer within {seconds} s")

    if not hasattr(signal, "SIGALRM"):
        yield
        return
    previous = signal.signal(signal.SIGALRM, _raise)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def assert_loads_or_located(load: Callable[[Path], object], file: Path, *,
                            own_file_only: bool = True) -> None:
    """``load(file)`` succeeds, or fails with problems that name a file, line and column."""
    try:
        with time_limit(20):
            load(file)
    except InputFileError as exc:
        assert exc.problems
        for problem in exc.problems:
            assert problem.file, problem
            if own_file_only:
                assert problem.file == str(file), problem
            assert problem.line is not None and problem.line >= 1, problem
            assert problem.col is not None and problem.col >= 1, problem
            assert problem.message.strip(), problem
    except FuzzyNavError as exc:  # not about a place in the file: still has a message
        assert str(exc).strip()


def assert_cli_clean(args: list[str]) -> None:
    """The CLI exits 0 or 1 (with "Error: ..." when 1), raises nothing, shows no traceback."""
    with time_limit(20):
        result = CliRunner().invoke(main, args)
    output = result.output + (result.stderr if result.stderr_bytes is not None else "")
    assert "Traceback" not in output, output
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    assert result.exit_code in (0, 1), (result.exit_code, output)
    if result.exit_code == 1:
        assert "Error:" in result.stderr or "error" in result.stderr.lower(), result.stderr


def write_file(tmp_path: Path, name: str, content: bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(content)
    return path


# ------------------------------------------------------------------ rule bases


@pytest.mark.parametrize("seed", RULEBASES, ids=lambda p: p.name)
@FUZZ
@given(data=st.data())
def test_rulebase_mutations(tmp_path: Path, seed: Path, data: st.DataObject) -> None:
    original = seed.read_bytes()
    mutated = data.draw(text_mutation(original, structure=_is_yaml(original)))
    file = write_file(tmp_path, "rb.yaml", mutated)
    assert_loads_or_located(load_rulebase, file)
    assert_cli_clean(["check", str(file)])


def _is_yaml(data: bytes) -> bool:
    try:
        yaml.safe_load(data.decode("utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError):
        return False
    return True


# ------------------------------------------------------------------ worlds


@pytest.mark.parametrize("seed", WORLDS, ids=lambda p: p.name)
@FUZZ
@given(data=st.data())
def test_world_mutations(tmp_path: Path, seed: Path, data: st.DataObject) -> None:
    mutated = data.draw(text_mutation(seed.read_bytes()))
    file = write_file(tmp_path, "world" + seed.suffix, mutated)
    assert_loads_or_located(load_world, file)
    assert_cli_clean(["check", str(file)])


# ------------------------------------------------------------------ via points


@pytest.mark.parametrize("seed", PATHS, ids=lambda p: p.name)
@FUZZ
@given(data=st.data())
def test_via_point_yaml_mutations(tmp_path: Path, seed: Path, data: st.DataObject) -> None:
    mutated = data.draw(text_mutation(seed.read_bytes()))
    file = write_file(tmp_path, "path.yaml", mutated)
    assert_loads_or_located(load_via_points, file)
    assert_cli_clean(["check", str(file)])


@FUZZ
@given(data=st.data())
def test_via_point_csv_mutations(tmp_path: Path, data: st.DataObject) -> None:
    original = VIA_POINTS_CSV.encode()
    mutated = data.draw(st.one_of(byte_mutation(original), line_mutation(original),
                                  number_mutation(original)))
    file = write_file(tmp_path, "path.csv", mutated)
    assert_loads_or_located(load_via_points, file)
    assert_cli_clean(["check", str(file)])


# ------------------------------------------------------------------ sweeps


@pytest.mark.parametrize("seed", SWEEPS, ids=lambda p: p.name)
@FUZZ
@given(data=st.data())
def test_sweep_mutations(sweep_dir: Path, seed: Path, data: st.DataObject) -> None:
    mutated = data.draw(text_mutation(seed.read_bytes()))
    file = write_file(sweep_dir, "sweep.yaml", mutated)
    # the problems of a world or rule base the sweep names carry that file's name
    assert_loads_or_located(load_sweep, file, own_file_only=False)
    assert_cli_clean(["check", str(file)])


# ------------------------------------------------------------------ FLL, FIS, FCL


@pytest.mark.parametrize("seed", INTERCHANGE, ids=lambda p: p.name)
@FUZZ
@given(data=st.data())
def test_interchange_mutations(tmp_path: Path, seed: Path, data: st.DataObject) -> None:
    original = seed.read_bytes()
    mutated = data.draw(st.one_of(byte_mutation(original), line_mutation(original),
                                  number_mutation(original)))
    file = write_file(tmp_path, "in" + seed.suffix, mutated)
    assert_loads_or_located(read_any, file)
    assert_cli_clean(["convert", str(file), str(tmp_path / "out.yaml")])
