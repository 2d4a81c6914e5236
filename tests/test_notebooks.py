"""Every notebook in notebooks/ is stored without outputs and runs top to bottom.

Executed with nbclient on a real kernel (the notebooks assert their own numbers: an
exception in any cell fails the test). Each must finish within its time budget.
"""

from __future__ import annotations

import ast
from pathlib import Path

import nbclient
import nbformat
import pytest

import fuzzynav

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
BUDGET_S = 60  # per notebook (issue 7)
PUBLIC = {*fuzzynav.__all__, "__file__"}
EXPECTED = {"01-kinematics", "02-trajectory-tracking", "03-rulebases", "04-navigation-sweep"}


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


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids)
def test_runs_within_budget(path: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Every cell runs (the notebooks assert their own numbers), none longer than the budget;
    the kernel starts in a scratch folder, so whatever a notebook writes lands there."""
    monkeypatch.setenv("MPLBACKEND", "Agg")
    book = nbformat.read(path, as_version=4)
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
