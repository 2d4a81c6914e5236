"""Benchmarks of navigation (L4): suites of generated and given worlds, run as sweeps.

`load_suite` reads a suite file, `run_bench` generates its worlds, runs them on the sweep
machinery (resumable; a process pool or a Dask cluster) and tabulates the outcome by family
with one score (`fuzzynav.bench.table`).
"""

from __future__ import annotations

from fuzzynav.bench.navigation import bench_navigation, plan_via_points
from fuzzynav.bench.runner import BenchReport, run_bench, suite_worlds
from fuzzynav.bench.suite import SUITE_SCHEMA, FamilyPlan, Suite, load_suite
from fuzzynav.bench.table import FamilyRow, family_table, score

__all__ = [
    "SUITE_SCHEMA",
    "BenchReport",
    "FamilyPlan",
    "FamilyRow",
    "Suite",
    "bench_navigation",
    "family_table",
    "load_suite",
    "plan_via_points",
    "run_bench",
    "score",
    "suite_worlds",
]
