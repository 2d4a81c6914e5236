"""Every notebook in notebooks/ is stored without outputs and runs top to bottom.

Executed with nbclient on a real kernel (the notebooks assert their own numbers: an
exception in any cell fails the test). Each must finish within its time budget. They run
against the package as pip installs it, not the source checkout: setuptools' build_py
fills a folder as it fills a wheel (the data links become real files), the compiled ray
caster is copied beside it, the kernel imports fuzzynav from there (PYTHONPATH; a first
cell checks) and starts in a scratch folder outside the repository.
"""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import nbclient
import nbformat
import pytest

import fuzzynav

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
BUDGET_S = 60  # per notebook (issue 7)
PUBLIC = {*fuzzynav.__all__, "__file__"}
EXPECTED = {"01-kinematics", "02-trajectory-tracking", "03-rulebases", "04-navigation-sweep",
            "05-bench"}


def _ids(path: Path) -> str:
    return path.stem


def test_the_four_notebooks_are_there() -> None:
    assert {p.stem for p in NOTEBOOKS} >= EXPECTED


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids)
def test_stored_without_outputs(path: Path) -> None:
    book = nbformat.read(path, as_version=4)
    nbformat.validate(book)
    dirty = [i for i, cell in enumerate(book.cells) if cell.cell_type == "code"
             and (cell.get("outputs") or cell.get("execution_count") is not None)]
    assert not dirty, f"{path.name}: cells {dirty} have stored outputs; strip them"


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The package as a wheel would install it (module docstring), in a scratch folder."""
    tmp = tmp_path_factory.mktemp("installed")
    src = tmp / "src"
    skip = shutil.ignore_patterns("__pycache__", "*.egg-info", "*.so")
    for name in ("fuzzynav", "rulebases", "worlds"):
        shutil.copytree(ROOT / name, src / name, symlinks=True, ignore=skip)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    code = ("import setuptools, sys; sys.argv = ['setup.py', '-q', 'build_py', '-d', "
            f"{str(tmp / 'site')!r}]; setuptools.setup()")
    subprocess.run([sys.executable, "-c", code], cwd=src, check=True, capture_output=True)
    for so in (ROOT / "fuzzynav" / "sensors").glob("*.so"):
        shutil.copy(so, tmp / "site" / "fuzzynav" / "sensors" / so.name)
    return tmp / "site"


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids)
def test_runs_within_budget(path: Path, installed: Path, tmp_path: Path,
                            monkeypatch: pytest.MonkeyPatch) -> None:
    """Every cell runs (the notebooks assert their own numbers), none longer than the budget,
    from the installed package; whatever a notebook writes lands in a scratch folder."""
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("PYTHONPATH", str(installed))
    book = nbformat.read(path, as_version=4)
    check = (f"import fuzzynav, pathlib\nassert pathlib.Path(fuzzynav.__file__).is_relative_to("
             f"{str(installed)!r}), fuzzynav.__file__")
    book.cells.insert(0, nbformat.v4.new_code_cell(check))
    client = nbclient.NotebookClient(book, timeout=BUDGET_S, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [out for cell in book.cells for out in cell.get("outputs", [])
              if out.get("output_type") == "error"]
    assert not errors


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids)
def test_uses_only_the_public_api(path: Path) -> None:
    book = nbformat.read(path, as_version=4)
    private = []
    for cell in book.cells:
        if cell.cell_type != "code":
            continue
        for node in ast.walk(ast.parse(cell.source)):
            modules = ([node.module or ""] if isinstance(node, ast.ImportFrom)
                       else [a.name for a in node.names] if isinstance(node, ast.Import) else [])
            private += [m for m in modules if m.startswith("fuzzynav.")]
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                    and node.value.id == "fuzzynav" and node.attr not in PUBLIC:
                private.append(f"fuzzynav.{node.attr}")
    assert private == []
