"""A trace recorder: one row of plain floats a step, into a preallocated numpy array.

The rows come from whatever takes part in the run and says what it can report: the
simulation's command, the plant's truth and estimate, the controller's target (each a
`Traceable`). A step appends its floats to a Python list (a C-level extend); every
`_CHUNK_ROWS` rows the list goes into the numpy buffer in one conversion (assigning a
numpy row from a tuple each step costs about 2.5 times what the list and its share of the
chunk's conversion cost). The buffer grows by doubling when a run outlives its capacity,
so a Ctrl-C or a long run never loses rows; `data`, `frame` and `write_parquet` hand the
part that ran to numpy, pandas and pyarrow.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.sim.loop import Outcome, Simulation

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["COMMAND_COLUMNS", "RowBuffer", "TraceRecorder", "Traceable"]

#: The command applied over the step that ended at the row's time.
COMMAND_COLUMNS = ("cmd_speed_m_s", "cmd_theta_rad", "cmd_psidot_rad_s")
_CHUNK_ROWS = 1024      # rows gathered in the list before they go into the numpy buffer


class RowBuffer:
    """A growing float64 table fed through a flat Python list, a chunk at a time.

    Callers extend ``pending`` (row after row, flat) and call `flush` once it holds
    ``flush_at`` values; the numpy buffer doubles when full, so no row is ever lost.
    """

    def __init__(self, n_columns: int, capacity_rows: int, chunk_rows: int) -> None:
        self.n_columns = n_columns
        self.pending: list[float] = []
        self.flush_at = chunk_rows * n_columns
        self._buf: FloatArray = np.empty((max(capacity_rows, 2), n_columns))
        self._stored = 0

    @property
    def rows(self) -> int:
        return self._stored + len(self.pending) // self.n_columns

    def clear(self) -> None:
        self._stored = 0
        self.pending.clear()

    def flush(self) -> None:
        pending = self.pending
        if not pending:
            return
        n = len(pending) // self.n_columns
        end = self._stored + n
        if end > len(self._buf):
            grown = np.empty((max(end, 2 * len(self._buf)), self.n_columns))
            grown[: self._stored] = self._buf[: self._stored]
            self._buf = grown
        # fromiter: np.array would first look at every item's type (ints among floats)
        flat = np.fromiter(pending, np.float64, len(pending))
        self._buf[self._stored:end] = flat.reshape(n, self.n_columns)
        self._stored = end
        pending.clear()

    @property
    def data(self) -> FloatArray:
        """The rows so far (a read-only view, rows x columns)."""
        self.flush()
        view = self._buf[: self._stored]
        view.flags.writeable = False
        return view


class Traceable(Protocol):
    """Something that contributes named float columns to each trace row."""

    @property
    def trace_columns(self) -> tuple[str, ...]:
        """Column names, with units as suffixes."""
        ...

    @property
    def trace_int_columns(self) -> frozenset[str]:
        """Those of ``trace_columns`` that hold whole numbers (stored as int64 on export)."""
        ...

    def trace_row(self) -> tuple[float, ...]:
        """Current values, in ``trace_columns`` order."""
        ...


class TraceRecorder:
    """Observer that records time, command and every source's row after each step.

    The first row is the state at t = 0 (command all zero), recorded at ``start``.
    """

    def __init__(self, sources: Sequence[Traceable], capacity: int = 4096) -> None:
        self.sources = tuple(sources)
        self.columns: tuple[str, ...] = ("time_s", *COMMAND_COLUMNS, *(
            c for s in self.sources for c in s.trace_columns))
        if len(set(self.columns)) != len(self.columns):
            raise ValueError(f"trace columns repeat: {self.columns}")
        self.int_columns = frozenset(c for s in self.sources for c in s.trace_int_columns)
        self._rows = RowBuffer(len(self.columns), capacity, _CHUNK_ROWS)
        self._pending = self._rows.pending          # the same list, bound for the hot path
        self._flush = self._rows.flush
        self._flush_at = self._rows.flush_at
        self._row_fns = tuple(s.trace_row for s in self.sources)

    @property
    def rows(self) -> int:
        """Rows recorded so far."""
        return self._rows.rows

    def start(self, sim: Simulation) -> None:
        self._rows.clear()
        self._record(sim.time_s, (0.0, 0.0, 0.0))

    def after_step(self, sim: Simulation) -> Outcome | None:
        # `_record` inlined: this runs every step.
        pending = self._pending
        pending.append(sim.time_s)
        pending += sim.command
        for row in self._row_fns:
            pending += row()
        if len(pending) >= self._flush_at:
            self._flush()
        return None

    def finish(self, sim: Simulation, outcome: Outcome) -> None:
        """Move the last rows into the numpy buffer."""
        self._flush()

    def _record(self, t_s: float, command: tuple[float, float, float]) -> None:
        pending = self._pending
        pending.append(t_s)
        pending += command
        for row in self._row_fns:
            pending += row()
        if len(pending) >= self._flush_at:
            self._flush()

    @property
    def data(self) -> FloatArray:
        """The recorded rows (a read-only view, rows x columns)."""
        return self._rows.data

    def column(self, name: str) -> FloatArray:
        """One recorded column by name."""
        return self.data[:, self.columns.index(name)]

    def frame(self) -> pd.DataFrame:
        """The trace as a DataFrame (whole-number columns as int64)."""
        import pandas as pd

        df = pd.DataFrame(np.array(self.data), columns=list(self.columns))
        for name in self.int_columns:
            df[name] = df[name].astype(np.int64)
        return df

    def write_parquet(self, path: str | Path) -> None:
        """Write the trace to a Parquet file: the same columns and types as `frame`.

        Straight from numpy buffers into pyarrow: ``pa.array`` would import pandas to check
        its argument, which costs more than the writing.
        """
        import pyarrow as pa
        import pyarrow.parquet as pq

        arrays = []
        for j, name in enumerate(self.columns):
            is_int = name in self.int_columns
            values = np.ascontiguousarray(self.data[:, j], np.int64 if is_int else np.float64)
            arrays.append(pa.Array.from_buffers(pa.int64() if is_int else pa.float64(),
                                                len(values), [None, pa.py_buffer(values)]))
        pq.write_table(pa.Table.from_arrays(arrays, names=list(self.columns)), str(path))
