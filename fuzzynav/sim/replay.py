"""Replay a rule base over logged readings: a run's trace or a real robot's sonar log.

`replay(log, rulebase, mode=..., goal=...)` runs a `Navigator` over the log's inference
instants, feeding its ``previous`` sources from its own outputs, as in a run:

- a run (its directory or trace.parquet): at every row flagged ``inference`` the rule base
  runs on the readings and estimate of the row before (what the navigator saw at the start
  of that step); with the run's own rule base and mode the outputs are the recorded
  ``out_*`` bit for bit. A trace that has its firings (the ``sonar_groups`` column; older
  traces lack it) is fed group by group as the run fed it, each group at the row it arrived,
  `Navigator.act` at that row's time and estimate: so the memories of the readings
  (``travel_range``'s echo memory, the sonar map behind ``subgoal_*``) are the run's too,
  bit for bit. An older trace is fed all transducers at once, an inference a row: those
  memories are then close to the run's, not equal. Rule base, mode and goal default to
  the run's (summary.json); the navigator's ring and footprint are the run's (the trace's
  metadata keeps them; a trace written before it did replays with the default ones);
- a robot log, CSV or Parquet: ``time_s``, ``sonar_00_m`` .. ``sonar_NN_m`` (index 0 = the
  platform's +x, counter-clockwise at 15 deg for 24) and, when the rule base uses the goal,
  ``est_x_m``, ``est_y_m``, ``est_psi_rad`` (the sub-goal and progress sources need them
  too); one row = one new set of readings = one
  inference. A missing reading (an empty cell, NaN) or one at or beyond the maximum range
  means no echo and reads as the maximum range (``max_range_m``, the ring's 10.7 m).

Result per inference: ``time_s`` (the log row's; for a trace the flagged row's), every
``in_<input>``, ``out_<output>``, ``no_rule_<output>``, ``clipped_<input>``,
``rule_1..3`` / ``strength_1..3`` and ``fired``, the rules that fired, strongest first.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray
from fuzzynav.control.navigator import Navigator
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.model import Mode, RuleBase, SourceKind
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.sim.inferlog import TOP_RULES
from fuzzynav.sim.navtrace import GROUPS_COLUMN
from fuzzynav.sim.rundir import (
    RunRecord,
    load_run,
    parquet_columns,
    parquet_names,
    require_navigation,
    run_rulebase,
)

if TYPE_CHECKING:
    import pandas as pd

    from fuzzynav.fuzzy.engine import Engine, InferenceResult

__all__ = ["ReplayResult", "replay"]

_ESTIMATE = ("est_x_m", "est_y_m", "est_psi_rad")
_GEOMETRY_KEYS = ("ring_radius_m", "half_cone_deg", "footprint_radius_m", "max_range_m")
_GOAL_KINDS = (SourceKind.GOAL_BEARING, SourceKind.GOAL_DISTANCE, SourceKind.GOAL_RANGE,
               SourceKind.GOAL_FREE, SourceKind.GOAL_GAP, SourceKind.STALL_TIME,
               SourceKind.SUBGOAL_BEARING, SourceKind.SUBGOAL_DISTANCE)


@dataclass(frozen=True)
class ReplayResult:
    """One row per inference (module docstring); ``columns`` in output order."""

    rulebase: str
    mode: Mode
    columns: dict[str, npt.NDArray[Any]]

    @property
    def rows(self) -> int:
        return len(self.columns["time_s"])

    def frame(self) -> pd.DataFrame:
        import pandas as pd

        return pd.DataFrame(self.columns)


@dataclass(frozen=True)
class _Feed:
    """A run's firings as its navigator got them: per row where readings arrived its time,
    estimate, the readings held there and the groups handed over (a bit per group)."""

    times_s: FloatArray          # (rows,)
    estimate: FloatArray         # (rows, 3)
    readings: FloatArray         # (rows, transducers) [m]
    groups: npt.NDArray[np.int64]
    members: tuple[tuple[int, ...], ...]


@dataclass(frozen=True)
class _Log:
    times_s: FloatArray          # per inference
    readings: FloatArray         # (inferences, transducers) [m]
    estimate: FloatArray | None  # (inferences, 3): x, y, psi [m, m, rad]
    summary: Mapping[str, Any]
    feed: _Feed | None = None    # a trace's firings, group by group (None: an older trace)


def replay(log: str | Path, rulebase: str | Path | RuleBase | None = None, *,
           mode: Mode | str | None = None, goal: tuple[float, float] | None = None,
           named_inputs: Mapping[str, float] | None = None,
           max_range_m: float | None = None) -> ReplayResult:
    """Run a rule base over the readings of ``log`` (module docstring)."""
    path = Path(log)
    record = _run_record(path)
    rb = _rulebase(record, rulebase, path)
    engine = rb.engine(mode if mode is not None else
                       record.get("mode") if record is not None else None)
    uses_goal = any(v.source.kind in _GOAL_KINDS for v in rb.inputs.values())
    where = _goal(goal, record, uses_goal, path)
    data = (_trace_log(record) if record is not None
            else _robot_log(path, rb, uses_goal,
                            SonarRing().max_range_m if max_range_m is None else max_range_m))
    nav = Navigator(engine, where, n_transducers=data.readings.shape[1],
                    named_inputs=named_inputs, **_geometry(record))
    return _run(nav, engine, data)


def _geometry(record: RunRecord | None) -> dict[str, Any]:
    """The run's ring and footprint (`navigator_geometry`, in the trace's metadata), so
    a run with its own sonar or footprint replays with them; {} (the defaults) for a
    robot log or a trace written before they were kept."""
    kept = record.metadata.get("geometry") if record is not None else None
    if not isinstance(kept, dict):
        return {}
    return {k: float(v) for k, v in kept.items() if k in _GEOMETRY_KEYS}


def _run_record(path: Path) -> RunRecord | None:
    """The run at ``path``, or None for a robot log (a CSV, or a Parquet file that is not
    a trace: no ``cmd_speed_m_s`` column)."""
    if path.is_dir():
        return require_navigation(load_run(path))
    if path.suffix.lower() == ".parquet":
        if "cmd_speed_m_s" in parquet_names(path):    # a trace fuzzynav wrote
            return require_navigation(load_run(path))
        return None
    if not path.exists():
        raise ParameterError(f"{path}: no such file or directory")
    return None


def _rulebase(record: RunRecord | None, rulebase: str | Path | RuleBase | None,
              path: Path) -> RuleBase:
    if record is not None:
        return run_rulebase(record, rulebase)
    if rulebase is None:
        raise ParameterError(f"{path} is a robot log: give the rule base to run over it "
                             f"(--rulebase RB)")
    return run_rulebase(RunRecord(path.parent, path, {}, ()), rulebase)


def _goal(goal: tuple[float, float] | None, record: RunRecord | None, uses_goal: bool,
          path: Path) -> tuple[float, float]:
    if goal is not None:
        return float(goal[0]), float(goal[1])
    recorded = record.get("goal") if record is not None else None
    if isinstance(recorded, list) and len(recorded) == 2:     # the trace's, exact
        return float(recorded[0]), float(recorded[1])
    if isinstance(recorded, dict) and "x_m" in recorded:      # summary.json's, rounded
        return float(recorded["x_m"]), float(recorded["y_m"])
    if uses_goal:
        raise ParameterError(f"{path}: the rule base steers by the goal, but the log gives "
                             f"none; give it (--set goal=X,Y)")
    return 0.0, 0.0     # never used: no input has a goal source


def _trace_log(record: RunRecord) -> _Log:
    sonar = tuple(n for n in record.names if n.startswith("sonar_") and n.endswith("_m"))
    cols = record.columns(["time_s", "inference", *sonar, *_ESTIMATE])
    rows = np.flatnonzero(cols["inference"])
    if len(rows) == 0:
        raise ParameterError(f"{record.trace_file}: no inference in this run (a teleop run, "
                             f"or one that ended before the ring had reported in full)")
    seen = rows - 1             # the rule base ran on the row before its command's row
    readings = np.column_stack([cols[n][seen] for n in sonar]).astype(np.float64)
    estimate = np.column_stack([cols[n][seen] for n in _ESTIMATE])
    return _Log(cols["time_s"][rows], readings, estimate, record.summary,
                _feed(record, cols, sonar))


def _feed(record: RunRecord, cols: Mapping[str, npt.NDArray[Any]],
          sonar: Sequence[str]) -> _Feed | None:
    """The trace's firings (`_Feed`), None for an older trace without them."""
    members = record.metadata.get(GROUPS_COLUMN)
    if not record.has(GROUPS_COLUMN) or not isinstance(members, list):
        return None
    groups = np.asarray(record.column(GROUPS_COLUMN), dtype=np.int64)
    at = np.flatnonzero(groups[:-1])   # handed over at the last row: never acted on
    return _Feed(np.asarray(cols["time_s"][at], np.float64),
                 np.column_stack([cols[n][at] for n in _ESTIMATE]),
                 np.column_stack([cols[n][at] for n in sonar]).astype(np.float64),
                 groups[at], tuple(tuple(int(i) for i in g) for g in members))


def _robot_log(path: Path, rb: RuleBase, uses_goal: bool, max_range_m: float) -> _Log:
    n = SonarRing().n_transducers
    needed = _needed_sonar(rb, n)
    names = ["time_s", *(f"sonar_{i:02d}_m" for i in needed),
             *(_ESTIMATE if uses_goal else ())]
    cols = _read_robot(path, names, [f"sonar_{i:02d}_m" for i in needed], rb)
    readings = np.full((len(cols["time_s"]), n), max_range_m)
    for i in needed:
        r = cols[f"sonar_{i:02d}_m"]
        readings[:, i] = np.where(np.isnan(r) | (r >= max_range_m), max_range_m, r)
    estimate = np.column_stack([cols[c] for c in _ESTIMATE]) if uses_goal else None
    return _Log(cols["time_s"], readings, estimate, {})


def _needed_sonar(rb: RuleBase, n: int) -> list[int]:
    """The transducers the rule base reads (all of them for goal_range / goal_free)."""
    kinds = {v.source.kind for v in rb.inputs.values()}
    if kinds & {SourceKind.GOAL_RANGE, SourceKind.GOAL_FREE}:
        return list(range(n))
    return sorted({i for v in rb.inputs.values() if v.source.kind is SourceKind.SONAR
                   for i in v.source.sonar_indices})


def _read_robot(path: Path, names: Sequence[str], sonar: Sequence[str],
                rb: RuleBase) -> dict[str, FloatArray]:
    if path.suffix.lower() == ".parquet":
        have = parquet_names(path)
        missing = [c for c in names if c not in have]
        if missing:
            raise ParameterError(f"{path}: the rule base '{rb.name}' needs column"
                                 f"{'s' if len(missing) > 1 else ''} {', '.join(missing)}, "
                                 f"which the log lacks")
        cols = parquet_columns(path, names)
        return {k: np.asarray(v, dtype=np.float64) for k, v in cols.items()}
    from fuzzynav.csvsource import read_numeric_csv

    return dict(read_numeric_csv(path, names, allow_extra=True, empty_ok=sonar).columns)


def _inferences(nav: Navigator, data: _Log) -> Iterator[InferenceResult]:
    """The navigator's inferences over the log: a trace's firings fed group by group, as
    the run fed them (the same memories: echo memory, sonar map), else one full set of
    readings an inference."""
    if data.feed is not None:
        yield from _fed(nav, data.feed)
        return
    n = len(data.times_s)
    est = data.estimate if data.estimate is not None else np.zeros((n, 3))
    readings = data.readings.tolist()
    times = [float(t) for t in data.times_s]
    for k in range(n):
        x, y, psi = est[k].tolist()
        yield nav.infer_at(readings[k], x, y, psi, t_s=times[k])


def _fed(nav: Navigator, feed: _Feed) -> Iterator[InferenceResult]:
    """The run's steps where readings arrived: its groups handed over (several in one row
    in firing order: cyclic, after the last one), then `Navigator.act` on the row's time
    and estimate, as the simulator does at the next step."""
    last = len(feed.members) - 1
    n_groups = len(feed.members)
    readings = feed.readings.tolist()
    for k, bits in enumerate(feed.groups.tolist()):
        for g in [(last + 1 + d) % n_groups for d in range(n_groups)]:
            if bits >> g & 1:
                nav.sense(feed.members[g], [readings[k][i] for i in feed.members[g]])
                last = g
        before = nav.inferences
        nav.act(float(feed.times_s[k]), *feed.estimate[k].tolist())
        if nav.inferences > before:
            assert nav.last_result is not None
            yield nav.last_result


def _run(nav: Navigator, engine: Engine, data: _Log) -> ReplayResult:
    n = len(data.times_s)
    ins = np.empty((n, len(engine.input_names)))
    outs = np.empty((n, len(engine.output_names)))
    empty = np.zeros((n, len(engine.output_names)), dtype=bool)
    k = -1
    for k, result in enumerate(_inferences(nav, data)):
        if k >= n:
            break
        ins[k] = nav.last_inputs
        outs[k] = list(result.outputs.values())
        empty[k] = [name in result.no_rule_fired for name in engine.output_names]
    if k + 1 < n:
        raise ParameterError(f"the log's firings give {k + 1} inferences, its rows {n}: "
                             f"not a trace fuzzynav wrote")
    columns: dict[str, npt.NDArray[Any]] = {"time_s": np.asarray(data.times_s, np.float64)}
    columns.update({f"in_{name}": ins[:, j] for j, name in enumerate(engine.input_names)})
    columns.update({f"out_{name}": outs[:, j] for j, name in enumerate(engine.output_names)})
    columns.update({f"no_rule_{name}": empty[:, j]
                    for j, name in enumerate(engine.output_names)})
    columns.update(_rule_columns(engine, ins))
    return ReplayResult(engine.rulebase.name, engine.mode, columns)


def _rule_columns(engine: Engine, ins: FloatArray) -> dict[str, npt.NDArray[Any]]:
    rb = engine.rulebase
    names = engine.input_names
    lo = np.array([rb.inputs[n].lo for n in names])
    hi = np.array([rb.inputs[n].hi for n in names])
    out: dict[str, npt.NDArray[Any]] = {f"clipped_{n}": (ins[:, j] < lo[j]) | (ins[:, j] > hi[j])
                                        for j, n in enumerate(names)}
    firing = (engine.firing_batch({n: ins[:, j] for j, n in enumerate(names)}) if len(ins)
              else np.empty((0, len(rb.rules))))
    order = np.argsort(-firing, axis=1, kind="stable")
    strength = np.take_along_axis(firing, order, axis=1)
    for k in range(TOP_RULES):
        has = k < firing.shape[1]
        out[f"rule_{k + 1}"] = (np.where(strength[:, k] > 0, order[:, k], -1) if has
                                else np.full(len(ins), -1))
        out[f"strength_{k + 1}"] = strength[:, k] if has else np.zeros(len(ins))
    out["fired"] = np.array([" ".join(str(r) for r, s in zip(o, f, strict=True) if s > 0)
                             for o, f in zip(order.tolist(), strength.tolist(), strict=True)],
                            dtype=object)
    return out
