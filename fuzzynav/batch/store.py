"""The results store of a sweep: nothing lost, nothing corrupt, nothing twice.

Layout of the output folder::

    DIR/runs/<run_id>.json       one row per finished run (failed runs too)
    DIR/traces/<run_id>.parquet  its trace, with --traces (written before the row)
    DIR/results.parquet          every finished row of the sweep, in grid order
    DIR/sweep.json               the sweep's name, file, and run count
    DIR/.lock                    held while a sweep writes here

Every file is written to a temporary name in the same folder, flushed to disk (fsync), then
renamed over its final name (``os.replace`` is atomic on POSIX and Windows), and the folder
is synced: a crash at any instant, ``kill -9`` included, leaves each file either absent or
whole. A run's row file names it by its id, so a row exists at most once; a run is finished
exactly when its row file exists. ``results.parquet`` is rebuilt from the row files when a
sweep ends (or is interrupted) and on every rerun, so it cannot disagree with them.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterator, Sequence
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from fuzzynav.batch.worker import RunRecord
from fuzzynav.errors import ParameterError

__all__ = ["ResultsStore"]

_TMP_SUFFIX = ".tmp"


class ResultsStore:
    """Atomic, idempotent storage of run rows in an output folder (module docstring)."""

    def __init__(self, out_dir: str | Path) -> None:
        self.root = Path(out_dir)
        self.runs_dir = self.root / "runs"
        self.traces_dir = self.root / "traces"
        self.results_path = self.root / "results.parquet"
        self._lock: IO[bytes] | None = None

    # -- lifetime ------------------------------------------------------------------------
    def __enter__(self) -> ResultsStore:
        self.open()
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def open(self) -> None:
        """Create the folders, take the lock, and drop temporary files a crash left."""
        try:
            self.runs_dir.mkdir(parents=True, exist_ok=True)
            self.traces_dir.mkdir(exist_ok=True)
        except OSError as exc:
            raise ParameterError(f"cannot create {self.root}: {exc.strerror or exc}") from None
        self._lock = _take_lock(self.root / ".lock")
        for folder in (self.runs_dir, self.traces_dir, self.root):
            for stale in folder.glob(f".*{_TMP_SUFFIX}"):
                stale.unlink(missing_ok=True)

    def close(self) -> None:
        if self._lock is not None:
            self._lock.close()  # releases the lock
            self._lock = None

    # -- rows ----------------------------------------------------------------------------
    def finished(self, *, include_failed: bool = True) -> set[str]:
        """Ids of the runs with a row (``include_failed=False``: successful runs only)."""
        if include_failed:
            return {p.stem for p in self.runs_dir.glob("*.json")}
        return {run_id for run_id, row in self._rows() if row.get("error") is None}

    def add(self, record: RunRecord) -> None:
        """Store one finished run: its trace first, then its row (the commit point)."""
        if record.trace_parquet is not None:
            _write_atomic(self.traces_dir / f"{record.run_id}.parquet", record.trace_parquet)
        text = json.dumps(record.row, allow_nan=True, separators=(",", ":"))
        _write_atomic(self.runs_dir / f"{record.run_id}.json", text.encode("utf-8"))

    def row(self, run_id: str) -> dict[str, Any] | None:
        """The stored row of ``run_id``, or None."""
        path = self.runs_dir / f"{run_id}.json"
        try:
            return json.loads(path.read_text(encoding="utf-8"))  # type: ignore[no-any-return]
        except FileNotFoundError:
            return None

    def _rows(self) -> Iterator[tuple[str, dict[str, Any]]]:
        for path in sorted(self.runs_dir.glob("*.json")):
            yield path.stem, json.loads(path.read_text(encoding="utf-8"))

    # -- the table -----------------------------------------------------------------------
    def consolidate(self, run_ids: Sequence[str], leading: Sequence[str]) -> int:
        """Rewrite results.parquet with the rows of ``run_ids`` that exist, in that order;
        ``leading`` columns first, then the others in order of first appearance. Returns
        the number of rows."""
        import pandas as pd

        rows = [row for row in (self.row(i) for i in run_ids) if row is not None]
        columns: list[str] = list(leading)
        for row in rows:
            columns += [key for key in row if key not in columns]
        trailing: list[str] = [c for c in ("error", "wall_s", "cpu_s", "run_id")
                               if c in columns]
        columns = [c for c in columns if c not in trailing] + trailing
        frame = pd.DataFrame.from_records(rows, columns=columns)
        buffer = _parquet_bytes(frame)
        _write_atomic(self.results_path, buffer)
        return len(rows)

    def write_manifest(self, manifest: dict[str, Any]) -> None:
        _write_atomic(self.root / "sweep.json",
                      (json.dumps(manifest, indent=2) + "\n").encode("utf-8"))


def _parquet_bytes(frame: Any) -> bytes:
    import io

    buffer = io.BytesIO()
    frame.to_parquet(buffer, index=False)
    return buffer.getvalue()


def _write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that it is either absent, the old file, or whole."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}{_TMP_SUFFIX}")
    try:
        with open(tmp, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise ParameterError(f"cannot write {path}: {exc.strerror or exc}") from None
    _sync_folder(path.parent)


def _sync_folder(folder: Path) -> None:
    """Make the rename durable (POSIX); a no-op where folders cannot be opened."""
    with contextlib.suppress(OSError, AttributeError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _take_lock(path: Path) -> IO[bytes]:
    """An exclusive lock on ``path`` (released on close, and by the OS when we die)."""
    handle = open(path, "ab")  # noqa: SIM115 - held open for the sweep's lifetime
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: no advisory locks, no check
        return handle
    try:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        handle.close()
        raise ParameterError(f"{path.parent} is in use by another sweep (its lock "
                             f"{path.name} is held); wait for it or use another --out") from None
    return handle
