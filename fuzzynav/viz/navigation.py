"""Pictures of a navigation run: the world, the true and dead-reckoned paths, the sonar hits.

A sonar hit is where an echo came from: the transducer's position at its firing pose plus
the reading along its axis (readings at maximum range, no echo, are left out). Drawn from
the true firing pose, the hits trace the walls the robot actually saw.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import shapely
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, PathPatch
from matplotlib.path import Path as MplPath

from fuzzynav._types import FloatArray
from fuzzynav.viz.animation import animate_navigation

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from fuzzynav.sim.navigation import NavigationResult
    from fuzzynav.world.model import World

__all__ = ["animate_navigation", "draw_world", "navigation_figure", "plot_navigation",
           "sonar_hits"]

_COLOURS = {"goal_reached": "tab:green", "collision": "tab:red"}


def sonar_hits(result: NavigationResult) -> FloatArray:
    """(x, y) [m] of every echo of the run, shape (N, 2), from the true firing poses."""
    ring = result.config.sonar
    log = result.trace.firings
    data = log.data
    if len(data) == 0:
        return np.empty((0, 2))
    members = np.array(ring.schedule.groups)[data[:, 1].astype(np.int64)]   # (firings, k)
    facing = data[:, [5]] + ring.angles_rad[members]                       # (firings, k)
    ranges = data[:, 6:6 + members.shape[1]]
    reach = ring.ring_radius_m + ranges
    x = data[:, [3]] + reach * np.cos(facing)
    y = data[:, [4]] + reach * np.sin(facing)
    echo = ranges < ring.max_range_m
    return np.column_stack([x[echo], y[echo]])


def navigation_figure(world: World) -> tuple[Figure, Axes]:
    xmin, ymin, xmax, ymax = world.bounds
    aspect = (ymax - ymin) / (xmax - xmin)
    fig = Figure(figsize=(8.0, max(3.0, min(8.0, 8.0 * aspect)) + 0.8), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def draw_world(ax: Axes, world: World) -> None:
    xmin, ymin, xmax, ymax = world.bounds
    for poly in shapely.get_parts(world.obstacles):
        if poly.is_empty:
            continue
        rings = [np.asarray(poly.exterior.coords)] + [np.asarray(r.coords)
                                                      for r in poly.interiors]
        codes = np.concatenate([[MplPath.MOVETO] + [MplPath.LINETO] * (len(r) - 2)
                                + [MplPath.CLOSEPOLY] for r in rings])
        ax.add_patch(PathPatch(MplPath(np.concatenate(rings), codes), facecolor="0.6",
                               edgecolor="0.25", lw=0.8))
    ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin], color="0.1", lw=2)
    ax.set_xlim(xmin - 0.3, xmax + 0.3)
    ax.set_ylim(ymin - 0.3, ymax + 0.3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def _draw_run(ax: Axes, result: NavigationResult, world: World) -> None:
    col = result.trace.steps.column
    s = result.summary
    hits = sonar_hits(result)
    ax.plot(hits[:, 0], hits[:, 1], ",", color="tab:orange", alpha=0.5)
    ax.plot([], [], ".", color="tab:orange", label="sonar hits")
    ax.plot(col("est_x_m"), col("est_y_m"), "--", color="tab:purple", lw=1.0,
            label="dead-reckoned path")
    ax.plot(col("x_m"), col("y_m"), color="tab:blue", lw=1.5, label="true path")
    ax.plot(s["start"]["x_m"], s["start"]["y_m"], "o", color="tab:blue", ms=6, label="start")
    if s["goal"] is not None:
        gx, gy = s["goal"]["x_m"], s["goal"]["y_m"]
        ax.add_patch(Circle((gx, gy), result.config.goal_radius_m, color="tab:green",
                            alpha=0.3, lw=0))
        ax.plot(gx, gy, "*", color="tab:green", ms=14, label="goal")
    x, y = s["final_true_pose"]["x_m"], s["final_true_pose"]["y_m"]
    ax.add_patch(Circle((x, y), result.config.footprint_radius_m, fill=False, lw=1.5,
                        color=_COLOURS.get(s["outcome"], "0.3")))
    ax.legend(loc="upper right", fontsize=7)


def plot_navigation(result: NavigationResult, world: World, file: str | Path,
                    title: str = "") -> None:
    """World, sonar hits, true and dead-reckoned paths, final footprint, to a PNG file."""
    fig, ax = navigation_figure(world)
    draw_world(ax, world)
    _draw_run(ax, result, world)
    s = result.summary
    ax.set_title(f"{title}\n{s['outcome']} after {s['time_s']:.1f} s, "
                 f"{s['path_length_m']:.1f} m, min clearance {100 * s['min_clearance_m']:.0f} cm",
                 fontsize=9)
    fig.savefig(file, dpi=120)
