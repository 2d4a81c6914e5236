"""Sweeps (L4): many navigation runs over worlds, rule bases, modes, seeds and parameters.

`load_sweep` reads a sweep file, `expand` gives its runs, `run_sweep` runs the unfinished
ones on this process, a local process pool or a Dask cluster, and stores each row the moment
it finishes (`ResultsStore`); DIR/results.parquet holds one row per run.
"""

from __future__ import annotations

from fuzzynav.batch.executors import DaskExecutor, LocalPool, Serial, make_executor
from fuzzynav.batch.grid import RunSpec, expand
from fuzzynav.batch.runner import Progress, SweepReport, run_sweep
from fuzzynav.batch.store import ResultsStore
from fuzzynav.batch.sweepfile import SWEEP_SCHEMA, InputFile, Sweep, load_sweep
from fuzzynav.batch.worker import RunRecord, execute_run

__all__ = [
    "SWEEP_SCHEMA",
    "DaskExecutor",
    "InputFile",
    "LocalPool",
    "Progress",
    "ResultsStore",
    "RunRecord",
    "RunSpec",
    "Serial",
    "Sweep",
    "SweepReport",
    "execute_run",
    "expand",
    "load_sweep",
    "make_executor",
    "run_sweep",
]
