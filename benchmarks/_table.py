"""A plain-text table for the benchmark scripts (they run as files: `python benchmarks/X.py`)."""

from __future__ import annotations

from collections.abc import Sequence


def print_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
    """Columns left-aligned to their widest cell, a dashed rule under the header."""
    widths = [max(len(r[k]) for r in (header, *rows)) for k in range(len(header))]
    for row in (header, tuple("-" * w for w in widths), *rows):
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)))
