"""Run functions injected into sweeps by the tests (module level: workers import them)."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

FAIL_SEED = 3


@dataclass(frozen=True)
class FakeTrace:
    rows: int

    def write_parquet(self, path: str | Path) -> None:
        pd.DataFrame({"step": np.arange(self.rows)}).to_parquet(path)


@dataclass(frozen=True)
class FakeResult:
    summary: dict[str, Any]
    trace: FakeTrace = field(default_factory=lambda: FakeTrace(3))


def fake_run(world: Any, engine: Any, config: Any, *, seed: int) -> FakeResult:
    """A deterministic stand-in for run_navigation; seed FAIL_SEED raises."""
    if seed == FAIL_SEED:
        raise RuntimeError(f"seed {seed} is cursed")
    rng = np.random.default_rng(seed)
    draw = float(rng.random())
    log = os.environ.get("FUZZYNAV_FAKE_LOG")
    if log:  # one line per call, so tests can count the runs really executed
        with open(log, "a", encoding="utf-8") as handle:
            handle.write(f"{seed}\n")
    return FakeResult({
        "outcome": "goal_reached" if draw < 0.7 else "time_limit",
        "time_s": round(config.duration_s * draw, 6),
        "min_clearance_m": draw + config.sonar.noise,
        "final_true_pose": {"x_m": draw, "y_m": 2 * draw, "psi_deg": 0.0},  # as pose_fields
        "seed": seed,                 # the same as the sweep's column: not repeated
        "world": world.name,          # differs from the sweep's label: kept as summary.world
        "mode": engine.mode.value,
    })


def slow_fake_run(world: Any, engine: Any, config: Any, *, seed: int) -> FakeResult:
    time.sleep(0.05)
    return fake_run(world, engine, config, seed=seed + 1000)


def crashing_run(world: Any, engine: Any, config: Any, *, seed: int) -> FakeResult:
    """Seed 2 takes its worker process down with it (as a segfault or the OOM killer would)."""
    if seed == 2:
        os._exit(3)
    return fake_run(world, engine, config, seed=seed)


def logged_finish(result: Any) -> Any:
    """A `Lockstep.finish` that leaves the result as it is and logs each run a batch
    finished (to FUZZYNAV_FAKE_LOG, in the worker), so a test knows what had finished.
    Once any run is logged, each later one first waits FUZZYNAV_FAKE_PAUSE_S [s] (default
    0): a Ctrl-C sent at the first finished run then finds the batches still in flight,
    however fast the runs are and however late the signal comes on a loaded machine."""
    log = Path(os.environ["FUZZYNAV_FAKE_LOG"])
    if log.is_file() and log.read_text(encoding="utf-8"):
        time.sleep(float(os.environ.get("FUZZYNAV_FAKE_PAUSE_S", "0")))
    with open(log, "a", encoding="utf-8") as handle:
        handle.write(f"{result.summary['seed']}\n")
    return result


class BatchSpy:
    """Counts the robots of each lockstep batch that steps (`batches._stepped`), from its
    making on (in the process that makes it: ``workers=1``)."""

    def __init__(self, monkeypatch: Any) -> None:
        from fuzzynav.batch import batches as batches_module

        self.sizes: list[int] = []
        real = batches_module._stepped

        def spy(batch: Any, *args: Any) -> Any:
            self.sizes.append(len(batch.robots))
            return real(batch, *args)

        monkeypatch.setattr(batches_module, "_stepped", spy)
