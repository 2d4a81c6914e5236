"""The numbers of a navigation run (the summary.json fields), computed from its trace.

Units SI, headings in degrees (a file edge). ``min_clearance_m`` is the smallest gap
between the footprint circle and any wall or obstacle over the recorded loop instants
(negative: they overlapped); ``odometry_error_m`` the final distance between the true and
the dead-reckoned position. ``strongest_rule_share``: per rule that was ever the strongest,
the share of the run's rows (time) during which it was, largest first; the rows before the
first inference or where no rule fired count as ``no_rule_share``. A rule base with named
rule blocks adds ``strongest_block_share`` likewise (see `rule_blocks`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.geometry import pose_fields
from fuzzynav.sim.loop import Outcome
from fuzzynav.sim.navtrace import NavigationTrace
from fuzzynav.world.model import World

if TYPE_CHECKING:
    from fuzzynav.fuzzy.engine import Engine
    from fuzzynav.fuzzy.model import RuleBase

__all__ = ["SUMMARY_VERSION", "navigation_summary", "rule_blocks"]

#: summary.json's shape, for readers of old files: 2 has poses as {x_m, y_m, psi_deg} objects
#: (1, unmarked, had bare lists) and, for navigation, the ray caster used; 3 names speeds
#: ``_m_s`` (mean_speed_m_s, was mean_speed_mps) and counts the commands clipped to the
#: preset limits (command_limits, clipped_commands, clipped_fraction); 4 adds the
#: strongest-rule shares, footprint and goal radii (and the trace its fuzzy variables).
SUMMARY_VERSION = 4
_CHUNK = 65_536
_STRIDE = 16        # rows between the exact clearances the minimum search starts from
_SLACK_M = 1e-9     # [m] against rounding in the lower bounds (far above it, far below mm)


def navigation_summary(trace: NavigationTrace, world: World, outcome: Outcome, *,
                       start: tuple[float, float, float], goal: tuple[float, float] | None,
                       footprint_radius_m: float,
                       engine: Engine | None = None) -> dict[str, Any]:
    """The summary fields of a run (without the run's identity: rule base, seed, ...)."""
    col = trace.steps.column
    x, y, psi = col("x_m"), col("y_m"), col("psi_rad")
    ex, ey, epsi = col("est_x_m"), col("est_y_m"), col("est_psi_rad")
    time_s = float(col("time_s")[-1])
    path_m = float(np.sum(np.hypot(np.diff(x), np.diff(y))))
    clearance = _min_clearance(world, x, y) - footprint_radius_m
    log = trace.inferences
    summary = {
        "summary_version": SUMMARY_VERSION,
        "outcome": outcome.value,
        "terminated": outcome.terminated,
        "time_s": time_s,
        "steps": trace.rows - 1,
        "path_length_m": path_m,
        "mean_speed_m_s": path_m / time_s if time_s > 0 else 0.0,
        "min_clearance_m": clearance,
        "odometry_error_m": float(math.hypot(x[-1] - ex[-1], y[-1] - ey[-1])),
        "heading_odometry_error_deg": math.degrees(float(epsi[-1] - psi[-1])),
        "goal_distance_m": None if goal is None else float(math.hypot(x[-1] - goal[0],
                                                                     y[-1] - goal[1])),
        "start": pose_fields(*start),
        "goal": None if goal is None else pose_fields(*goal),
        "final_true_pose": pose_fields(x[-1], y[-1], psi[-1]),
        "final_estimated_pose": pose_fields(ex[-1], ey[-1], epsi[-1]),
        "sonar_firings": trace.firings.rows,
        "inferences": trace.inferences.rows,
        "inferences_with_default": int(np.sum(np.any(log.no_rule(), axis=1))),
    }
    if engine is not None:
        summary.update(_shares(trace, engine.rulebase))
    return summary


def rule_blocks(rulebase: RuleBase) -> dict[str, tuple[int, ...]] | None:
    """Named rule blocks as {name: rule indices}, None for a rule base without blocks.

    The hook for rule blocks (issue 13): ``rulebase.blocks``, a sequence of blocks with a
    ``name`` and their ``rules`` (the rule base's rules in order, block after block, so a
    block's rules are consecutive indices; or the indices themselves).
    """
    blocks = getattr(rulebase, "blocks", None)
    if not blocks:
        return None
    out: dict[str, tuple[int, ...]] = {}
    first = 0
    for block in blocks:
        rules = tuple(block.rules)
        if all(isinstance(r, int) for r in rules):
            out[str(block.name)] = tuple(int(r) for r in rules)
        else:
            out[str(block.name)] = tuple(range(first, first + len(rules)))
        first += len(rules)
    return out


def _shares(trace: NavigationTrace, rulebase: RuleBase) -> dict[str, Any]:
    """Share of the run's rows each rule (and block) was the strongest (module docstring)."""
    log = trace.inferences
    total = max(trace.rows, 1)
    held = log.held_rows(trace.rows)
    top = log.top_rules[:, 0] if len(log.top_rules) else np.empty(0, dtype=np.int64)
    n_rules = len(rulebase.rules)
    rows_by_rule = np.bincount(top[top >= 0], weights=held[top >= 0], minlength=n_rules)
    shares = [{"rule": r, "text": rulebase.rules[r].text, "share": float(rows_by_rule[r] / total)}
              for r in np.argsort(-rows_by_rule, kind="stable").tolist() if rows_by_rule[r] > 0]
    out: dict[str, Any] = {
        "strongest_rule_share": shares,
        "no_rule_share": float(1.0 - np.sum(rows_by_rule) / total),
    }
    blocks = rule_blocks(rulebase)
    if blocks is not None:
        by_block = {name: float(sum(rows_by_rule[r] for r in rules) / total)
                    for name, rules in blocks.items()}
        out["strongest_block_share"] = dict(sorted(by_block.items(), key=lambda kv: -kv[1]))
    return out


def _min_clearance(world: World, x: FloatArray, y: FloatArray) -> float:
    """min over the rows of ``world.clearance`` (signed), exactly, without evaluating most
    rows: the signed distance is 1-Lipschitz, so from exact values at every `_STRIDE`-th
    row, a row ``d`` metres from one has at least that value minus ``d``. Only rows whose
    bound falls below the least exact value are evaluated too (in chunks: an hour is
    360,000 rows)."""
    n = len(x)
    anchors = np.unique(np.r_[np.arange(0, n, _STRIDE), n - 1])
    at = _clearance(world, x[anchors], y[anchors])
    least = float(np.min(at))
    candidates = []
    for start in range(0, n, _CHUNK):
        rows = np.arange(start, min(start + _CHUNK, n))
        # each row against the anchors before and after it (the better bound of the two)
        before = np.minimum(rows // _STRIDE, len(anchors) - 1)
        after = np.minimum(before + 1, len(anchors) - 1)
        bound = np.maximum(
            at[before] - np.hypot(x[rows] - x[anchors[before]], y[rows] - y[anchors[before]]),
            at[after] - np.hypot(x[rows] - x[anchors[after]], y[rows] - y[anchors[after]]))
        candidates.append(rows[bound - _SLACK_M < least])
    rows = np.concatenate(candidates)
    if len(rows):
        least = min(least, float(np.min(_clearance(world, x[rows], y[rows]))))
    return least


def _clearance(world: World, x: FloatArray, y: FloatArray) -> FloatArray:
    """``world.clearance`` of many points, in chunks (shapely makes one Point a row)."""
    return np.concatenate([np.atleast_1d(world.clearance(x[i:i + _CHUNK], y[i:i + _CHUNK]))
                           for i in range(0, len(x), _CHUNK)])
