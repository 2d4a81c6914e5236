"""Numeric CSV files with positions: named float columns, and every problem at once.

A file is a header naming its columns (any order, names stripped of blanks) and one row of
numbers a line. Blank lines and lines whose first non-blank is ``#`` are skipped; a UTF-8
byte-order mark is allowed. Cells are split by Python's `csv` module (so ``"1.5"`` is
quoted 1.5 and a quoted cell may hold commas, but not line breaks). Each problem is a
`Problem` ``FILE:LINE:COL: column: message``, COL the 1-based character where the cell
starts: a missing or unreadable file, an empty file, a missing, unknown (did you mean) or
doubled column, a row with too few or too many cells, a cell that is not a finite number.
Columns with an empty name, and with ``allow_extra`` unknown ones, are carried but not read.
Columns listed in ``empty_ok`` read an empty cell as NaN (a reading that is missing).
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.errors import InputFileError, PathFileError, Problem, did_you_mean

__all__ = ["NumericTable", "read_header", "read_numeric_csv"]

# A number as data files write it: ASCII digits, optional sign, point and exponent; inf, nan.
_NUMBER = re.compile(r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan)\Z",
                     re.ASCII | re.IGNORECASE)

_LINE_BREAK = re.compile(r"\r\n?|\n")  # as editors count lines: CR alone too
_MAX_ROW_PROBLEMS = 20  # then "... and N more": a broken 10^5-row file need not print them all

#: One row's cells: (1-based character column where the cell starts, its stripped text).
_Cells = list[tuple[int, str]]


@dataclass(frozen=True)
class NumericTable:
    """The columns read from a numeric CSV, with where each value stands in the file.

    ``columns`` maps each read name (the required ones, then the ``one_of`` one present) to
    its values (n,); a bad cell reads NaN (a table with problems reaches only ``check``).
    ``lines[i]`` is the file line of row i, ``cell_cols[name][i]`` the character column
    of its cell (None when the row is too short to have it).
    """

    file: str
    header_line: int
    columns: dict[str, FloatArray]
    lines: tuple[int, ...]
    cell_cols: dict[str, tuple[int | None, ...]]

    def __len__(self) -> int:
        return len(self.lines)

    def __getitem__(self, name: str) -> FloatArray:
        return self.columns[name]

    def __contains__(self, name: object) -> bool:
        return name in self.columns

    def problem(self, row: int | None, column: str, message: str) -> Problem:
        """A problem at the cell of ``column`` in ``row`` (at the header when row is None)."""
        if row is None:
            return Problem(self.file, self.header_line, 1, column, message)
        return Problem(self.file, self.lines[row], self.cell_cols[column][row], column, message)


def read_numeric_csv(
    path: str | Path,
    required: Sequence[str],
    *,
    one_of: Sequence[str] = (),
    allow_extra: bool = False,
    check: Callable[[NumericTable], Iterable[Problem]] | None = None,
    error_cls: type[InputFileError] = PathFileError,
    empty_ok: Iterable[str] = (),
) -> NumericTable:
    """Read the float columns ``required`` (and exactly one of ``one_of``) from a CSV file.

    Other columns are problems unless ``allow_extra``. ``check`` (if given) runs on a table
    whose header is right, even when some cells are not, and returns its own problems (a
    caller's rules: times that increase, at least one row...); every problem, ours and its,
    is raised at once as ``error_cls``.
    """
    name = str(path)
    text = _read_text(name, error_cls)
    lines = [(n, line) for n, line in enumerate(_LINE_BREAK.split(text), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        header_text = ",".join([*required, *one_of[:1]])
        raise error_cls([Problem(name, 1, 1, "", f"expected a header '{header_text}', but the "
                                 "file is empty")])
    header_no, header_line = lines[0]
    header, problems = _split(name, header_no, header_line)
    if problems:
        raise error_cls(problems)
    header_problems, used = _check_header(name, header_no, header, required, one_of,
                                          allow_extra=allow_extra)
    problems += header_problems
    names = [text for _, text in header]
    index = {column: names.index(column) for column in used}
    table, row_problems = _read_rows(name, header_no, lines[1:], len(header), index,
                                     empty_ok=frozenset(empty_ok))
    problems += _capped(row_problems)
    if check is not None and not header_problems:
        problems += check(table)
    if problems:
        raise error_cls(problems)
    return table


def read_header(path: str | Path) -> tuple[str, ...]:
    """The column names of a CSV file's header; () when it cannot be read (reading the file
    with `read_numeric_csv` then says why)."""
    try:
        text = _read_text(str(path), PathFileError)
    except PathFileError:
        return ()
    for line in _LINE_BREAK.split(text):
        if line.strip() and not line.lstrip().startswith("#"):
            cells, problems = _split(str(path), 1, line)
            return () if problems else tuple(c for _, c in cells)
    return ()


def _read_text(name: str, error_cls: type[InputFileError]) -> str:
    try:
        data = Path(name).read_bytes()
    except FileNotFoundError:
        raise error_cls([Problem(name, None, None, "", "no such file")]) from None
    except OSError as exc:
        raise error_cls([Problem(name, None, None, "", f"cannot read file: "
                                 f"{exc.strerror or exc}")]) from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        col = exc.start - data.rfind(b"\n", 0, exc.start)
        raise error_cls([Problem(name, line, col, "", "expected UTF-8 text, but got byte "
                                 f"0x{data[exc.start]:02x}")]) from None


def _split(file: str, line_no: int, line: str) -> tuple[_Cells, list[Problem]]:
    """The cells of one line; a problem (and no cells) when its quoting is broken."""
    if '"' not in line:  # the common case, ~10x faster than the csv module and the scan
        cells, start = [], 1
        for part in line.split(","):
            stripped = part.strip()
            cells.append((start + (part.find(stripped[:1]) if stripped else len(part)),
                          stripped))
            start += len(part) + 1
        return cells, []
    try:
        texts = next(csv.reader([line], strict=True))
    except csv.Error as exc:
        return [], [Problem(file, line_no, 1, "", f"cannot split the line into cells: {exc}")]
    starts = _cell_starts(line)
    if len(starts) != len(texts):  # pragma: no cover - both follow the csv dialect's rules
        starts = [1] * len(texts)
    return [(col, text.strip()) for col, text in zip(starts, texts, strict=True)], []


def _cell_starts(line: str) -> list[int]:
    """1-based column of each cell's first non-blank (a quote opens only a cell's start)."""
    bounds, quoted, i = [0], line.startswith('"'), 1 if line.startswith('"') else 0
    while i < len(line):
        ch = line[i]
        if quoted and ch == '"':
            if line.startswith('""', i):
                i += 1
            else:
                quoted = False
        elif not quoted and ch == ",":
            bounds.append(i + 1)
            quoted = line.startswith('"', i + 1)
            i += quoted
        i += 1
    return [b + len(line[b:]) - len(line[b:].lstrip(" \t")) + 1 for b in bounds]


def _check_header(file: str, line_no: int, header: _Cells, required: Sequence[str],
                  one_of: Sequence[str], *, allow_extra: bool) -> tuple[list[Problem], list[str]]:
    """The header's problems, and the names to read (required, then the one_of present)."""
    names = [text for _, text in header]
    known = [*required, *one_of]
    expected = ", ".join(known)
    absent = [k for k in known if k not in names]
    unknown = [n for n in names if n and n not in known]
    problems = [] if allow_extra else [
        Problem(file, line_no, col, text, f"unknown column '{text}'; expected {expected}"
                + did_you_mean(text, absent))
        for col, text in header if text and text not in known]
    problems += [Problem(file, line_no, 1, "", f"missing column '{k}'; expected {expected}"
                         + did_you_mean(k, unknown)) for k in required if k not in names]
    problems += _one_of_problems(file, line_no, header, one_of, unknown)
    seen: set[str] = set()
    for col, text in header:
        if text in known and text in seen:
            problems.append(Problem(file, line_no, col, text, f"column '{text}' appears "
                                    f"{names.count(text)} times"))
        seen.add(text)
    return problems, [k for k in known if k in names]


def _one_of_problems(file: str, line_no: int, header: _Cells, one_of: Sequence[str],
                     unknown: Sequence[str]) -> list[Problem]:
    present = [(col, text) for col, text in header if text in one_of]
    if not one_of or len(present) == 1:
        return []
    choices = " or ".join(f"'{c}'" for c in one_of)
    if not present:
        hints = (did_you_mean(c, unknown) for c in one_of)
        return [Problem(file, line_no, 1, "", f"expected exactly one of the columns {choices}, "
                        "but got neither" + next((h for h in hints if h), ""))]
    col, text = present[1]
    got = " and ".join(f"'{t}'" for _, t in present)
    return [Problem(file, line_no, col, text, f"expected exactly one of the columns "
                    f"{choices}, but got {got}")]


def _read_rows(file: str, header_no: int, lines: list[tuple[int, str]], width: int,
               index: dict[str, int], *, empty_ok: frozenset[str] = frozenset()
               ) -> tuple[NumericTable, list[Problem]]:
    """The table of the columns ``index`` (name -> cell), NaN for bad cells; the problems."""
    values = {name: np.full(len(lines), math.nan) for name in index}
    cols: dict[str, list[int | None]] = {name: [] for name in index}
    problems: list[Problem] = []
    for r, (line_no, line) in enumerate(lines):
        cells, split_problems = _split(file, line_no, line)
        problems += split_problems
        if cells and len(cells) != width:
            col = cells[width][0] if len(cells) > width else len(line) + 1
            problems.append(Problem(file, line_no, col, "", f"expected {width} cells, "
                                    f"but got {len(cells)}"))
        for name, k in index.items():
            cols[name].append(cells[k][0] if k < len(cells) else None)
            if k < len(cells) and not (name in empty_ok and not cells[k][1]):
                values[name][r] = _number(file, line_no, cells[k], name, problems)
    table = NumericTable(file, header_no, values, tuple(n for n, _ in lines),
                         {name: tuple(c) for name, c in cols.items()})
    return table, problems


def _number(file: str, line_no: int, cell: tuple[int, str], name: str,
            problems: list[Problem]) -> float:
    col, text = cell
    try:
        if not _NUMBER.match(text):  # float() also reads 1_0 as 10 and non-ASCII digits
            raise ValueError(text)
        value = float(text)
    except ValueError:
        found = repr(text) if text else "an empty cell"  # repr: a NUL or tab shows
        problems.append(Problem(file, line_no, col, name, f"expected a number, but got {found}"))
        return math.nan
    if not math.isfinite(value):
        problems.append(Problem(file, line_no, col, name,
                                f"expected a finite number, but got {text!r}"))
    return value


def _capped(problems: list[Problem]) -> list[Problem]:
    """The first `_MAX_ROW_PROBLEMS`, then one line counting the rest (at the first left out)."""
    if len(problems) <= _MAX_ROW_PROBLEMS:
        return problems
    first_left = problems[_MAX_ROW_PROBLEMS]
    rest = len(problems) - _MAX_ROW_PROBLEMS
    return [*problems[:_MAX_ROW_PROBLEMS],
            Problem(first_left.file, first_left.line, first_left.col, "",
                    f"... and {rest} more problems in the rows")]
