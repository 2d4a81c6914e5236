"""The calibration procedure in its world: the strip, the runs' end poses, their offsets."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from fuzzynav.viz.world import draw_world

if TYPE_CHECKING:
    from fuzzynav.sim.calibrate import CalibrationResult
    from fuzzynav.world.model import World

__all__ = ["plot_calibration"]

_MAGNIFY = 20.0  # the measured-minus-dead-reckoned offsets are millimetres: drawn 20x


def plot_calibration(result: CalibrationResult, world: World, file: str | Path) -> None:
    """Write a PNG of the strip, every run's end points and its offset (magnified 20x)."""
    xmin, ymin, xmax, ymax = world.bounds
    fig = Figure(figsize=(8.0, max(3.0, min(8.0, 8.0 * (ymax - ymin) / (xmax - xmin))) + 0.6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_world(ax, replace(world, start=None, goal=None))  # the runs, not a robot's cones
    for run in result.runs:
        points = run.path.points
        ax.plot(points[:, 0], points[:, 1], color="0.7", lw=0.8)
        ex, ey, _ = run.estimated_end
        dx, dy, _ = run.offset
        ax.plot(ex, ey, marker=".", color="tab:blue", ms=5)
        ax.annotate("", (ex + _MAGNIFY * dx, ey + _MAGNIFY * dy), (ex, ey),
                    arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 0.8})
    cal = result.calibration
    ax.set_title(f"{world.name}: calibration of a {cal.kind.value} platform, "
                 f"{len(result.runs)} runs (offsets measured - dead reckoned, x{_MAGNIFY:g})")
    fig.tight_layout()
    fig.savefig(file, dpi=110)
