"""Where the shipped files are: the repository's rulebases/, worlds/ and suites/, or
packaged copies.

One source of truth, no copy to keep in step: ``fuzzynav/data/rulebases``,
``fuzzynav/data/worlds`` and ``fuzzynav/data/suites`` are symbolic links to the repository's
``rulebases/``, ``worlds/`` (with worlds/trajectories/, the via-point files) and ``suites/``
(the bench suites). From a source tree (a
clone, an editable install) the repository folder is used directly; building a wheel or
sdist follows the link, so an installed fuzzynav carries real copies as package data
(``data/**/*`` in pyproject.toml), found here when no repository is around. A test
builds the package data and checks it.
"""

from __future__ import annotations

from pathlib import Path

from fuzzynav.errors import ParameterError

__all__ = ["DEFAULT_NAVIGATOR", "packaged_rulebase_dir", "repo_rulebase_dir",
           "shipped_rulebase", "shipped_suite", "shipped_suites", "shipped_world"]

#: The rule base `fuzzynav run` uses when none is given.
DEFAULT_NAVIGATOR = "navigator.yaml"

_PACKAGE = Path(__file__).resolve().parents[1]


def repo_rulebase_dir() -> Path | None:
    """The repository's rulebases/ next to the package; None outside a source tree."""
    root = _PACKAGE.parent
    if not (root / "pyproject.toml").is_file():  # site-packages: not our repository
        return None
    return root / "rulebases"


def packaged_rulebase_dir() -> Path:
    """The rule bases packaged with fuzzynav (fuzzynav/data/rulebases/)."""
    return _PACKAGE / "data" / "rulebases"


def shipped_rulebase(name: str = DEFAULT_NAVIGATOR) -> Path:
    """The path of shipped rule base ``name`` (module docstring for where it is looked up)."""
    folders = [d for d in (repo_rulebase_dir(), packaged_rulebase_dir()) if d is not None]
    for folder in folders:
        path = folder / name
        if path.is_file():
            return path
    raise ParameterError(f"shipped rule base '{name}' not found in "
                         f"{' or '.join(map(str, folders))}; give one with --rulebase")


def shipped_world(name: str) -> Path:
    """The path of a shipped world (``"office"`` or ``"office.yaml"``) or trajectory
    (``"trajectories/square.yaml"``): from the repository's worlds/, else the packaged copy."""
    return _shipped("worlds", name, (".yaml", ".geojson"), "world")


def shipped_suite(name: str) -> Path:
    """The path of a shipped bench suite (``"ci"`` or ``"ci.yaml"``): from the repository's
    suites/, else the packaged copy."""
    return _shipped("suites", name, (".yaml",), "suite")


def shipped_suites() -> list[str]:
    """The names of the shipped bench suites (``["ci", "test", "train"]``)."""
    return sorted({p.stem for d in _folders("suites") for p in d.glob("*.yaml")})


def _folders(kind: str) -> list[Path]:
    root = _PACKAGE.parent
    folders = [root / kind] if (root / "pyproject.toml").is_file() else []
    return [*folders, _PACKAGE / "data" / kind]


def _shipped(kind: str, name: str, suffixes: tuple[str, ...], what: str) -> Path:
    folders = _folders(kind)
    names = [name] if Path(name).suffix else [f"{name}{s}" for s in suffixes]
    for folder in folders:
        for candidate in names:
            if (folder / candidate).is_file():
                return folder / candidate
    raise ParameterError(f"shipped {what} '{name}' not found in "
                         f"{' or '.join(map(str, folders))}")
