"""A finished navigation run re-plotted from its files: path, errors and a timeline.

`plot_run(run, out_dir)` reads the run directory (or trace.parquet) and writes into
``out_dir``: path.png (the world when its file is found, the true and dead-reckoned paths,
start, goal), errors.png (dead-reckoning position and heading error over time) and
timeline.png: the rule inputs and outputs over time (each scaled to its span in the run,
so that they share an axis), the strongest rule (the strongest rule's block, by name, when
the run's rule base has named rule blocks, the behaviours), the clearance (footprint to the
nearest obstacle, when the world is found) and the outcome marked at the end.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from fuzzynav.errors import ParameterError
from fuzzynav.sim.navsummary import rule_blocks
from fuzzynav.sim.rundir import RunRecord, load_run, require_navigation, run_rulebase

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from fuzzynav.world.model import World

__all__ = ["plot_run", "run_world"]

_COLOURS = {"goal_reached": "tab:green", "collision": "tab:red", "time_limit": "tab:orange"}
_FOOTPRINT_M = 0.45   # RunConfig's default, for summaries that do not record theirs


def run_world(record: RunRecord) -> World | None:
    """The run's world, if its file (summary's world_file) is found from here."""
    from fuzzynav.world import load_world

    named = record.summary.get("world_file")
    for candidate in ([Path(named), record.directory / named] if named else []):
        if candidate.is_file():
            return load_world(candidate)
    return None


def plot_run(run: str | Path, out_dir: str | Path) -> list[Path]:
    """Write path.png, errors.png and timeline.png of ``run`` into ``out_dir``."""
    record = require_navigation(load_run(run))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    world = run_world(record)
    wanted = ["time_s", "x_m", "y_m", "psi_rad", "est_x_m", "est_y_m", "est_psi_rad"]
    fuzzy = [n for n in record.names if n.startswith(("in_", "out_")) or n == "rule_1"]
    cols = record.columns(wanted + fuzzy)
    written = [out / "path.png", out / "errors.png", out / "timeline.png"]
    _path(cols, record.summary, world, written[0])
    _errors(cols, record.summary, written[1])
    _timeline(cols, record, world, written[2], _blocks(record))
    return written


def _blocks(record: RunRecord) -> dict[str, tuple[int, ...]] | None:
    """The run's rule blocks, None without blocks or when its rule base is not found."""
    try:
        return rule_blocks(run_rulebase(record, None))
    except (ParameterError, OSError):
        return None


def _figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _title(summary: dict[str, Any]) -> str:
    s = summary
    what = f"{s.get('world', '?')}: {s.get('rulebase') or 'teleop'} ({s.get('mode', '?')}, " \
           f"seed {s.get('seed', '?')})"
    return f"{what}, {s.get('outcome', '?')} after {s.get('time_s', float('nan')):.1f} s"


def _path(cols: dict[str, Any], summary: dict[str, Any], world: World | None,
          file: Path) -> None:
    from fuzzynav.viz.navigation import draw_world

    fig = _figure(8.0, 6.5)
    ax = fig.add_subplot()
    if world is not None:
        draw_world(ax, world)
    ax.plot(cols["est_x_m"], cols["est_y_m"], "--", color="tab:purple", lw=1.0,
            label="dead-reckoned path")
    ax.plot(cols["x_m"], cols["y_m"], color="tab:blue", lw=1.5, label="true path")
    ax.plot(cols["x_m"][0], cols["y_m"][0], "o", color="tab:blue", label="start")
    goal = summary.get("goal")
    if isinstance(goal, dict):
        ax.plot(goal["x_m"], goal["y_m"], "*", color="tab:green", ms=14, label="goal")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(_title(summary), fontsize=9)
    fig.savefig(file, dpi=110)


def _errors(cols: dict[str, Any], summary: dict[str, Any], file: Path) -> None:
    t = cols["time_s"]
    fig = _figure(8.0, 4.5)
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.plot(t, 100 * np.hypot(cols["x_m"] - cols["est_x_m"], cols["y_m"] - cols["est_y_m"]))
    top.set_ylabel("position error [cm]")
    wrapped = np.remainder(cols["est_psi_rad"] - cols["psi_rad"] + math.pi, 2 * math.pi) - math.pi
    bottom.plot(t, np.degrees(wrapped))
    bottom.set_ylabel("heading error [deg]")
    bottom.set_xlabel("t [s]")
    top.set_title(f"dead reckoning - truth; {_title(summary)}", fontsize=9)
    fig.savefig(file, dpi=110)


def _timeline(cols: dict[str, Any], record: RunRecord, world: World | None,
              file: Path, blocks: dict[str, tuple[int, ...]] | None = None) -> None:
    t = cols["time_s"]
    fig = _figure(10.0, 9.0)
    axes = fig.subplots(4, 1, sharex=True)
    _shares(axes[0], t, cols, "in_", "inputs (min..max of the run)")
    _shares(axes[1], t, cols, "out_", "outputs (min..max of the run)")
    if "rule_1" in cols:
        _strongest(axes[2], t, np.asarray(cols["rule_1"]), blocks)
    else:
        axes[2].set_ylabel("strongest rule")
    if world is not None:
        footprint = float(record.summary.get("footprint_radius_m", _FOOTPRINT_M))
        step = max(1, len(t) // 4000)      # shapely per point: a few thousand are plenty
        gap = np.atleast_1d(world.clearance(cols["x_m"][::step], cols["y_m"][::step]))
        axes[3].plot(t[::step], gap - footprint, color="tab:blue")
        axes[3].axhline(0.0, color="tab:red", lw=0.8)
    axes[3].set_ylabel("clearance [m]")
    axes[3].set_xlabel("t [s]")
    outcome = str(record.summary.get("outcome", ""))
    for ax in axes:
        ax.axvline(t[-1], color=_COLOURS.get(outcome, "0.3"), lw=2)
    axes[3].annotate(outcome, (t[-1], 1.0), xycoords=("data", "axes fraction"),
                     ha="right", va="top", color=_COLOURS.get(outcome, "0.3"), fontsize=9)
    axes[0].set_title(f"{_title(record.summary)} (end marked)", fontsize=9)
    fig.savefig(file, dpi=110)


def _strongest(ax: Axes, t: np.ndarray, rule: np.ndarray,
               blocks: dict[str, tuple[int, ...]] | None) -> None:
    """The strongest rule over time, or its block (one row per block, named)."""
    if not blocks:
        ax.plot(t, np.where(rule >= 0, rule, np.nan), ".", ms=1.5, color="tab:purple")
        ax.set_ylabel("strongest rule")
        return
    block_of = np.full(max((max(r) for r in blocks.values() if r), default=-1) + 1, np.nan)
    for k, rules in enumerate(blocks.values()):
        block_of[list(rules)] = k
    drawn = np.where(rule >= 0, block_of[np.clip(rule, 0, max(len(block_of) - 1, 0))]
                     if len(block_of) else np.nan, np.nan)   # -1: no rule fired
    ax.plot(t, drawn, ".", ms=1.5, color="tab:purple")
    ax.set_yticks(range(len(blocks)), list(blocks), fontsize=7)
    ax.set_ylim(-0.5, len(blocks) - 0.5)
    ax.set_ylabel("strongest block")


def _shares(ax: Axes, t: np.ndarray, cols: dict[str, Any], prefix: str, label: str) -> None:
    names = [n for n in cols if n.startswith(prefix)]
    for name in names:
        v = np.asarray(cols[name], dtype=float)
        finite = v[np.isfinite(v)]
        lo, hi = (float(finite.min()), float(finite.max())) if len(finite) else (0.0, 1.0)
        ax.plot(t, (v - lo) / (hi - lo) if hi > lo else v * 0.0 + 0.5, lw=0.8,
                label=name[len(prefix):])
    ax.set_ylabel(label)
    if names:
        ax.legend(fontsize=6, ncol=min(6, len(names)), loc="upper left")
