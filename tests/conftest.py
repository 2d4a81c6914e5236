"""Fixtures shared by several test modules."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def sweep_dir(tmp_path: Path) -> Path:
    """tmp/a/b/c: the shipped sweeps' ``../../../worlds/...`` resolve to the real files."""
    for name in ("worlds", "rulebases"):
        (tmp_path / name).symlink_to(ROOT / name)
    deep = tmp_path / "a" / "b" / "c"
    deep.mkdir(parents=True)
    return deep
