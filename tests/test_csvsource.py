"""Numeric CSV reading: exact messages for each kind of problem, and a round trip."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.csvsource import NumericTable, read_numeric_csv
from fuzzynav.errors import PathFileError, Problem, WorldError

XY = ("x", "y", "psi_deg")


def _write(tmp_path: Path, text: str | bytes, name: str = "f.csv") -> Path:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return path


def _problems(path: Path, required: Sequence[str], **kwargs: Any) -> list[str]:
    with pytest.raises(PathFileError) as info:
        read_numeric_csv(path, required, **kwargs)
    return [str(p) for p in info.value.problems]


def test_reads_columns_in_any_order_skipping_comments_and_blank_lines(tmp_path: Path) -> None:
    path = _write(tmp_path, "\ufeff# poses\n\n y , x,psi_deg\n 2,1,3\n  # more\n\n-0.5,\"1e3\",0\n")
    table = read_numeric_csv(path, XY)
    assert list(table.columns) == ["x", "y", "psi_deg"]
    np.testing.assert_array_equal(table["x"], [1.0, 1000.0])
    np.testing.assert_array_equal(table["y"], [2.0, -0.5])
    np.testing.assert_array_equal(table["psi_deg"], [3.0, 0.0])
    assert len(table) == 2 and table.header_line == 3 and table.lines == (4, 7)
    assert table.cell_cols["x"] == (4, 6) and table.cell_cols["y"] == (2, 1)
    assert table.problem(1, "x", "bad") == Problem(str(path), 7, 6, "x", "bad")
    assert table.problem(None, "", "none") == Problem(str(path), 3, 1, "", "none")


def test_missing_unreadable_and_empty_files(tmp_path: Path) -> None:
    assert _problems(tmp_path / "absent.csv", XY) == [f"{tmp_path / 'absent.csv'}: no such file"]
    assert _problems(tmp_path, XY) == [f"{tmp_path}: cannot read file: Is a directory"]
    empty = _write(tmp_path, "# only a comment\n\n")
    assert _problems(empty, XY) == [
        f"{empty}:1:1: expected a header 'x,y,psi_deg', but the file is empty"]
    assert _problems(empty, ("t",), one_of=("a", "b")) == [
        f"{empty}:1:1: expected a header 't,a', but the file is empty"]
    latin = _write(tmp_path, b"x,y,psi_deg\n1,2,\xb03\n")
    assert _problems(latin, XY) == [f"{latin}:2:5: expected UTF-8 text, but got byte 0xb0"]


# file text -> its problems, in file order ({f} is the file's name)
_GOLDEN = {
    "header": ("x,yy,x,psi\n1,2,3,4\n", [
        "{f}:1:1: missing column 'y'; expected x, y, psi_deg; did you mean 'yy'?",
        "{f}:1:1: missing column 'psi_deg'; expected x, y, psi_deg; did you mean 'psi'?",
        "{f}:1:3: yy: unknown column 'yy'; expected x, y, psi_deg; did you mean 'y'?",
        "{f}:1:6: x: column 'x' appears 2 times",
        "{f}:1:8: psi: unknown column 'psi'; expected x, y, psi_deg; did you mean 'psi_deg'?",
    ]),
    "cells and rows": ("x,y,psi_deg\n1, abc,3\n1,,nan\n1,2\n1,2,3,4\n-inf,\"2\"x,3\n", [
        "{f}:2:4: y: expected a number, but got 'abc'",
        "{f}:3:3: y: expected a number, but got an empty cell",
        "{f}:3:4: psi_deg: expected a finite number, but got 'nan'",
        "{f}:4:4: expected 3 cells, but got 2",
        "{f}:5:7: expected 3 cells, but got 4",
        "{f}:6:1: cannot split the line into cells: ',' expected after '\"'",
    ]),
    "quoted cells": ('x,"y",psi_deg\n"1","2,5", x\n"", "3",1e999\n', [
        "{f}:2:5: y: expected a number, but got '2,5'",
        "{f}:2:12: psi_deg: expected a number, but got 'x'",
        "{f}:3:1: x: expected a number, but got an empty cell",
        "{f}:3:5: y: expected a number, but got '\"3\"'",
        "{f}:3:9: psi_deg: expected a finite number, but got '1e999'",
    ]),
    "python-only numbers": ("x,y,psi_deg\n1_0,\uff11,\u0663\n", [
        "{f}:2:1: x: expected a number, but got '1_0'",
        "{f}:2:5: y: expected a number, but got '\uff11'",
        "{f}:2:7: psi_deg: expected a number, but got '\u0663'",
    ]),
    "header quoting": ('x,"y,psi_deg\n1,2,3\n', [
        "{f}:1:1: cannot split the line into cells: unexpected end of data",
    ]),
}


@pytest.mark.parametrize("case", list(_GOLDEN))
def test_problems_of_each_kind_with_line_and_column(tmp_path: Path, case: str) -> None:
    text, want = _GOLDEN[case]
    path = _write(tmp_path, text)
    assert _problems(path, XY) == [w.format(f=path) for w in want]


def test_extra_columns_when_allowed_are_not_read(tmp_path: Path) -> None:
    path = _write(tmp_path, "note,b,a,\nhello,1,2,\n,3,4,\n")
    table = read_numeric_csv(path, ("a", "b"), allow_extra=True)
    assert list(table.columns) == ["a", "b"]
    np.testing.assert_array_equal(table["b"], [1.0, 3.0])
    assert _problems(path, ("a", "bb"), allow_extra=True) == [
        f"{path}:1:1: missing column 'bb'; expected a, bb; did you mean 'b'?"]
    assert _problems(path, ("a", "b")) == [
        f"{path}:1:1: note: unknown column 'note'; expected a, b"]


def test_one_of_columns(tmp_path: Path) -> None:
    both = _write(tmp_path, "t,rate_deg,rate\n0,1,2\n")
    assert _problems(both, ("t",), one_of=("rate", "rate_deg")) == [
        f"{both}:1:12: rate: expected exactly one of the columns 'rate' or 'rate_deg', "
        "but got 'rate_deg' and 'rate'"]
    typo = _write(tmp_path, "t,rat\n0,1\n")
    assert _problems(typo, ("t",), one_of=("rate", "rate_deg")) == [
        f"{typo}:1:1: expected exactly one of the columns 'rate' or 'rate_deg', but got "
        "neither; did you mean 'rat'?",
        f"{typo}:1:3: rat: unknown column 'rat'; expected t, rate, rate_deg; did you mean "
        "'rate'?"]
    one = read_numeric_csv(_write(tmp_path, "rate_deg,t\n5,0\n"), ("t",), one_of=("rate",
                                                                               "rate_deg"))
    assert list(one.columns) == ["t", "rate_deg"] and "rate" not in one


def test_many_bad_cells_are_capped_with_a_count(tmp_path: Path) -> None:
    path = _write(tmp_path, "x,y,psi_deg\n" + "a,b,0\n" * 15)
    got = _problems(path, XY)
    assert len(got) == 21
    assert got[19] == f"{path}:11:3: y: expected a number, but got 'b'"
    assert got[20] == f"{path}:12:1: ... and 10 more problems in the rows"


def test_check_sees_the_table_and_its_problems_join_ours(tmp_path: Path) -> None:
    path = _write(tmp_path, "x,y,psi_deg\n1,z,3\n-1,2,3\n")
    seen: list[NumericTable] = []

    def check(table: NumericTable) -> list[Problem]:
        seen.append(table)
        return [table.problem(r, "x", "expected x >= 0") for r in range(len(table))
                if table["x"][r] < 0]

    assert _problems(path, XY, check=check) == [
        f"{path}:2:3: y: expected a number, but got 'z'",
        f"{path}:3:1: x: expected x >= 0",
    ]
    assert math.isnan(seen[0]["y"][0])
    bad_header = _write(tmp_path, "x,y\n1,2\n", "h.csv")
    assert len(_problems(bad_header, XY, check=check)) == 1 and len(seen) == 1


def test_error_class_is_the_callers(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match=r"f\.csv:1:1: missing column 'psi_deg'"):
        read_numeric_csv(_write(tmp_path, "x,y\n"), XY, error_cls=WorldError)


def test_no_rows_is_an_empty_table(tmp_path: Path) -> None:
    table = read_numeric_csv(_write(tmp_path, "x,y,psi_deg\n"), XY)
    assert len(table) == 0 and table["x"].shape == (0,) and table["x"].dtype == np.float64


_finite = st.floats(allow_nan=False, allow_infinity=False)


@settings(deadline=None, max_examples=60)
@given(rows=st.lists(st.tuples(_finite, _finite, _finite), max_size=12),
       order=st.permutations(XY), pad=st.sampled_from(["", " ", "\t "]))
def test_round_trip_of_repr_numbers(tmp_path_factory: pytest.TempPathFactory,
                                    rows: list[tuple[float, float, float]],
                                    order: list[str], pad: str) -> None:
    path = tmp_path_factory.mktemp("rt") / "r.csv"
    lines = [",".join(f"{pad}{c}{pad}" for c in order)]
    lines += [",".join(f"{pad}{dict(zip(XY, row, strict=True))[c]!r}" for c in order)
              for row in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    table = read_numeric_csv(path, XY)
    want = np.array(rows, dtype=np.float64).reshape(-1, 3)
    for j, name in enumerate(XY):
        assert table[name].tolist() == want[:, j].tolist()  # exact, -0.0 included via repr
        assert [math.copysign(1, v) for v in table[name]] == \
            [math.copysign(1, v) for v in want[:, j]]
