"""Fixtures shared by several test modules."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

ROOT = Path(__file__).resolve().parents[1]

# CI (CI=true) draws hypothesis examples from a fixed seed, so a run is reproducible and a
# rare example cannot turn main red at random; locally every run explores new examples.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture
def sweep_dir(tmp_path: Path) -> Path:
    """tmp/a/b/c: the shipped sweeps' ``../../../worlds/...`` resolve to the real files."""
    for name in ("worlds", "rulebases"):
        (tmp_path / name).symlink_to(ROOT / name)
    deep = tmp_path / "a" / "b" / "c"
    deep.mkdir(parents=True)
    return deep
