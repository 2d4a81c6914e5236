"""Draw a world: walls, obstacles, start, goal, and the robot with its sonar cones."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import shapely
from matplotlib.figure import Figure
from matplotlib.patches import Circle, PathPatch, Wedge
from matplotlib.path import Path as MplPath

from fuzzynav.world.model import DEFAULT_FOOTPRINT_RADIUS_M

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from fuzzynav._types import ArrayLike
    from fuzzynav.sensors.sonar import SonarRing
    from fuzzynav.world.model import World

__all__ = ["draw_world", "plot_world"]


def plot_world(world: World, pose: ArrayLike | None = None, ring: SonarRing | None = None,
               footprint_radius_m: float = DEFAULT_FOOTPRINT_RADIUS_M) -> Figure:
    """A figure of ``world``; with a pose (default: the start), the robot and its cones."""
    xmin, ymin, xmax, ymax = world.bounds
    aspect = (ymax - ymin) / (xmax - xmin)
    fig = Figure(figsize=(8.0, max(3.0, min(8.0, 8.0 * aspect)) + 0.6))
    ax = fig.add_subplot()
    draw_world(ax, world, pose, ring, footprint_radius_m)
    fig.tight_layout()
    return fig


def draw_world(ax: Axes, world: World, pose: ArrayLike | None = None,
               ring: SonarRing | None = None,
               footprint_radius_m: float = DEFAULT_FOOTPRINT_RADIUS_M) -> None:
    """Draw ``world`` on ``ax`` (see `plot_world`)."""
    xmin, ymin, xmax, ymax = world.bounds
    for poly in shapely.get_parts(world.obstacles):
        ax.add_patch(PathPatch(_path(poly), facecolor="0.55", edgecolor="0.2", lw=0.8))
    ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin], color="0.1",
            lw=2.0)
    for x, y in world.via_points:
        ax.plot(x, y, marker="o", ms=4, color="tab:purple")
    if world.goal is not None:
        ax.plot(*world.goal, marker="*", ms=14, color="tab:green", label="goal")
    if world.start is not None:
        sx, sy, spsi = world.start
        ax.plot(sx, sy, marker="o", ms=6, color="tab:blue", label="start")
        ax.annotate("", (sx + 0.6 * math.cos(spsi), sy + 0.6 * math.sin(spsi)), (sx, sy),
                    arrowprops={"arrowstyle": "->", "color": "tab:blue"})
    robot = pose if pose is not None else world.start_pose
    if robot is not None:
        _draw_robot(ax, world, np.asarray(robot, dtype=float), ring, footprint_radius_m)
    ax.set_xlim(xmin - 0.3, xmax + 0.3)
    ax.set_ylim(ymin - 0.3, ymax + 0.3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(world.name)
    if world.start is not None or world.goal is not None:
        ax.legend(loc="upper right", fontsize=8)


def _draw_robot(ax: Axes, world: World, pose: np.ndarray, ring: SonarRing | None,
                radius_m: float) -> None:
    from fuzzynav.sensors.sonar import SonarRing

    sonar = ring if ring is not None else SonarRing()
    x, y, psi = (float(v) for v in pose)
    readings = sonar.scan(world, pose)
    half = sonar.beam_width_deg / 2.0
    for i, (angle, reading) in enumerate(zip(sonar.angles_rad, readings, strict=True)):
        heading = psi + float(angle)
        ox = x + sonar.ring_radius_m * math.cos(heading)
        oy = y + sonar.ring_radius_m * math.sin(heading)
        echo = reading < sonar.max_range_m
        ax.add_patch(Wedge((ox, oy), float(reading), math.degrees(heading) - half,
                           math.degrees(heading) + half, alpha=0.12 if echo else 0.04,
                           color="tab:orange", lw=0))
        tip = float(reading) if echo else 0.8
        ax.text(ox + (tip + 0.15) * math.cos(heading), oy + (tip + 0.15) * math.sin(heading),
                f"{i}:{reading:.2f}", fontsize=5, ha="center", va="center", color="0.3")
    collides = world.collides(x, y, radius_m)
    ax.add_patch(Circle((x, y), radius_m, fill=False, lw=1.5,
                        color="tab:red" if collides else "tab:blue"))
    ax.plot([x, x + radius_m * math.cos(psi)], [y, y + radius_m * math.sin(psi)],
            color="tab:blue", lw=1.5)


def _path(poly: shapely.Polygon) -> MplPath:
    """A polygon (with holes) as a matplotlib path."""
    rings = [np.asarray(poly.exterior.coords)] + [np.asarray(r.coords) for r in poly.interiors]
    vertices = np.concatenate(rings)
    codes = np.concatenate([[MplPath.MOVETO] + [MplPath.LINETO] * (len(r) - 2)
                            + [MplPath.CLOSEPOLY] for r in rings])
    return MplPath(vertices, codes)
