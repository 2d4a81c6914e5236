"""A finished run read back: its directory (summary.json, trace.parquet) or a trace alone.

`load_run(path)` takes what ``fuzzynav run`` / ``teleop`` wrote: the directory, or its
trace.parquet (summary.json beside it is read when there). Columns are read on demand from
the Parquet file (a simulated hour is 360,000 rows). `run_rulebase` finds the run's rule
base: the one given, else the file the summary names (as given when the run was made:
relative paths are tried from the current directory, then from the run directory).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from fuzzynav.errors import ParameterError

if TYPE_CHECKING:
    from fuzzynav.fuzzy.model import RuleBase

__all__ = ["RunRecord", "load_run", "parquet_columns", "parquet_names", "require_navigation",
           "run_rulebase"]

TRACE_FILE = "trace.parquet"
SUMMARY_FILE = "summary.json"


@dataclass(frozen=True)
class RunRecord:
    """A run on disk: ``summary`` (empty when only a trace was given) and its trace."""

    directory: Path
    trace_file: Path
    summary: dict[str, Any]
    names: tuple[str, ...]      # the trace's columns
    metadata: dict[str, Any] = field(default_factory=dict)   # exact: goal, rule base, mode

    def get(self, key: str) -> Any:
        """A run parameter: from the trace's metadata (exact), else from summary.json."""
        return self.metadata[key] if key in self.metadata else self.summary.get(key)

    def columns(self, names: Sequence[str]) -> dict[str, npt.NDArray[Any]]:
        """Trace columns by name, as numpy arrays (a missing one is a ParameterError)."""
        return parquet_columns(self.trace_file, names)

    def column(self, name: str) -> npt.NDArray[Any]:
        return self.columns([name])[name]

    def has(self, name: str) -> bool:
        return name in self.names

    @property
    def rows(self) -> int:
        import pyarrow.parquet as pq

        return int(pq.ParquetFile(self.trace_file).metadata.num_rows)


def parquet_names(path: Path) -> tuple[str, ...]:
    """The column names of a Parquet file; a ParameterError when it is not one."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        return tuple(pq.read_schema(path).names)
    except FileNotFoundError:
        raise ParameterError(f"{path}: no such file") from None
    except (OSError, pa.ArrowInvalid) as exc:
        raise ParameterError(f"{path}: not a Parquet file ({exc})") from None


def parquet_columns(path: Path, names: Sequence[str]) -> dict[str, npt.NDArray[Any]]:
    """The columns ``names`` of a Parquet file; every missing one named at once."""
    import pyarrow.parquet as pq

    have = parquet_names(path)
    missing = [n for n in names if n not in have]
    if missing:
        raise ParameterError(f"{path}: missing column{'s' if len(missing) > 1 else ''} "
                             f"{', '.join(missing)}")
    table = pq.read_table(path, columns=list(dict.fromkeys(names)))
    return {n: np.asarray(table.column(n).to_numpy()) for n in names}


def load_run(path: str | Path) -> RunRecord:
    """The run in directory ``path`` or the trace file ``path`` (module docstring)."""
    where = Path(path)
    if where.is_dir():
        trace = where / TRACE_FILE
        if not trace.is_file():
            present = "summary.json but no " if (where / SUMMARY_FILE).is_file() else "no "
            raise ParameterError(f"{where} is not a run directory: it holds {present}"
                                 f"{TRACE_FILE} (a run directory is what fuzzynav run, "
                                 f"teleop or track --out writes: {SUMMARY_FILE} and "
                                 f"{TRACE_FILE})")
        directory = where
    elif where.is_file():
        trace, directory = where, where.parent
    else:
        raise ParameterError(f"{where}: no such file or directory")
    names = parquet_names(trace)
    return RunRecord(directory, trace, _summary(directory / SUMMARY_FILE), names,
                     _metadata(trace))


def _metadata(trace: Path) -> dict[str, Any]:
    """The ``fuzzynav`` entry of a trace's Parquet metadata (older traces: none)."""
    import pyarrow.parquet as pq

    raw = (pq.read_schema(trace).metadata or {}).get(b"fuzzynav")
    try:
        data = json.loads(raw) if raw else {}
    except (UnicodeDecodeError, json.JSONDecodeError):
        return {}
    return data if isinstance(data, dict) else {}


def require_navigation(record: RunRecord) -> RunRecord:
    """``record`` if it is a navigation run with the fuzzy variables, else a ParameterError."""
    if record.has("inference"):
        return record
    what = ("a tracking run (fuzzynav track --plot draws it)" if "path_name" in record.summary
            else "not a navigation run, or one written before summary_version 3")
    raise ParameterError(f"{record.trace_file}: no 'inference' column: {what}")


def _summary(file: Path) -> dict[str, Any]:
    if not file.is_file():
        return {}
    try:
        data = json.loads(file.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ParameterError(f"{file}: not a summary written by fuzzynav ({exc})") from None
    if not isinstance(data, dict):
        raise ParameterError(f"{file}: expected a JSON object, but got {type(data).__name__}")
    return data


def run_rulebase(record: RunRecord, rulebase: str | Path | RuleBase | None) -> RuleBase:
    """``rulebase`` loaded (a path) or as given; None: the rule base the run's summary names."""
    from fuzzynav.fuzzy.model import RuleBase
    from fuzzynav.rulebase.loader import load_rulebase

    if isinstance(rulebase, RuleBase):
        return rulebase
    if rulebase is not None:
        return load_rulebase(rulebase)
    named = record.get("rulebase_file")
    if not named:
        raise ParameterError(f"{record.trace_file}: neither the trace nor a summary.json "
                             f"beside it names the run's rule base; give one (--rulebase RB)")
    for candidate in (Path(named), record.directory / named):
        if candidate.is_file():
            return load_rulebase(candidate)
    raise ParameterError(f"the run's rule base {named} (from {record.directory / SUMMARY_FILE}) "
                         f"is not found from here; give it (--rulebase RB)")
