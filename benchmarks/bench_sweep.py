"""Sweep throughput: runs/s in one process, on 2 local workers, and on a local Dask cluster.

    python benchmarks/bench_sweep.py [--seeds N] [--repeats R] [--duration S]

The anchor is one worker (runs one after another in this process). Every executor is
started and warmed first (processes up, world and rule base parsed and compiled in each
worker); then the same kind of sweep (2 worlds x 2 modes x N seeds of the real navigation
run, new seeds each time) is timed on each executor in turn, R rounds, so that the load of
other users of the machine falls on all of them alike; the table gives medians. Not pinned
to one core: the point is the scaling. Besides runs/s it reports the mean time one run
takes inside its worker and the runs in flight on average (sum of run times / elapsed):
2 workers that are never idle show ~2.0 in flight, and any shortfall of the speed-up beyond
that is the run time growing, i.e. the cores being shared with other processes. The last
column, slots / CPU seconds a run, is the throughput the same workers would reach on cores
of their own.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import pandas as pd

from fuzzynav.batch import LocalPool, Serial, load_sweep, run_sweep
from fuzzynav.batch.executors import DaskExecutor, Executor, available_cpus

ROOT = Path(__file__).resolve().parents[1]


def _sweep_file(folder: Path, seeds: int, start: int, duration_s: float) -> Path:
    path = folder / f"bench-{start}.yaml"
    path.write_text(
        f"name: bench\nworlds: [{ROOT}/worlds/office.yaml, {ROOT}/worlds/cluttered.yaml]\n"
        f"rulebases: [{ROOT}/rulebases/avoid.yaml]\nmodes: [board, float]\n"
        f"seeds: {{start: {start}, count: {seeds}}}\nduration: {duration_s}\n",
        encoding="utf-8")
    return path


def _timed(executor: Executor, sweep_file: Path, out: Path) -> tuple[float, ...]:
    """Of one sweep: runs/s, mean wall and CPU time of a run in its worker [s], runs in
    flight on average."""
    sweep = load_sweep(sweep_file)
    started = time.perf_counter()
    report = run_sweep(sweep, out, executor=executor)
    elapsed = time.perf_counter() - started
    table = pd.read_parquet(out / "results.parquet")
    wall, cpu = table["wall_s"], table["cpu_s"]
    return (report.ran / elapsed, float(wall.mean()), float(cpu.mean()),
            float(wall.sum()) / elapsed)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="seeds per world and mode")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=30.0, help="simulated s per run")
    args = parser.parse_args()
    from distributed import LocalCluster

    print(f"CPUs available: {available_cpus()}; load average before: "
          f"{', '.join(f'{v:.2f}' for v in os.getloadavg())}")
    with tempfile.TemporaryDirectory() as tmp, LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
            host="127.0.0.1") as cluster:
        folder = Path(tmp)
        executors: dict[str, Executor] = {
            "1 worker (this process) [anchor]": Serial(),
            "2 local workers (process pool)": LocalPool(2),
            "local Dask cluster, 2 workers x 1 thread": DaskExecutor(cluster.scheduler_address),
        }
        results: dict[str, list[tuple[float, ...]]] = {k: [] for k in executors}
        try:
            for k, executor in enumerate(executors.values()):
                _timed(executor, _sweep_file(folder, 4, 90_000, args.duration),
                       folder / f"warm-{k}")
            for r in range(args.repeats):
                for k, (name, executor) in enumerate(executors.items()):
                    seeds = _sweep_file(folder, args.seeds, 1000 * r, args.duration)
                    results[name].append(_timed(executor, seeds, folder / f"out-{r}-{k}"))
        finally:
            for executor in executors.values():
                executor.close()
    anchor = statistics.median(x[0] for x in next(iter(results.values())))
    print(f"{4 * args.seeds} runs a sweep (2 worlds x 2 modes x {args.seeds} seeds, "
          f"{args.duration:g} s simulated each), median of {args.repeats} interleaved rounds")
    print("| executor | runs/s | vs 1 worker | wall s a run | CPU s a run | runs in flight |"
          " runs/s on free cores |")
    print("|---|---|---|---|---|---|---|")
    for (name, rows), executor in zip(results.items(), executors.values(), strict=True):
        rate, wall, cpu, flight = (statistics.median(x[i] for x in rows) for i in range(4))
        free = executor.slots / cpu  # what the slots would do if the cores were ours
        print(f"| {name} | {rate:.2f} | {rate / anchor:.2f}x | {wall:.3f} | {cpu:.3f} | "
              f"{flight:.2f} | {free:.2f} |")
    print(f"load average after: {', '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
