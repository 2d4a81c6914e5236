"""What a family draws (obstacles, start, goal) and the YAML text it becomes.

Every coordinate is rounded to the millimetre *before* any check, and each obstacle keeps the
geometry the loader will build from its text (circles as the loader's 32-gons, walls as
flat-ended rectangles), so the world that is checked is exactly the world written.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import shapely
from shapely.geometry.base import BaseGeometry

__all__ = ["Layout", "box_at", "circle", "emit_yaml", "mm", "num", "polygon", "wall"]

_CIRCLE_QUAD_SEGS = 8  # as fuzzynav.world.io builds circles


def mm(value: float) -> float:
    """Rounded to the millimetre (what the file holds)."""
    return round(float(value), 3)


def num(value: float) -> str:
    """A number as the file writes it: mm precision, no trailing ``.0``."""
    text = repr(round(float(value), 3) + 0.0)  # + 0.0: no "-0"
    return text[:-2] if text.endswith(".0") else text


def _point(x: float, y: float) -> str:
    return f"[{num(x)}, {num(y)}]"


def circle(cx: float, cy: float, radius: float) -> tuple[str, BaseGeometry]:
    """A circle obstacle: (YAML flow text, the geometry the loader builds)."""
    cx, cy, radius = mm(cx), mm(cy), mm(radius)
    geom = shapely.Point(cx, cy).buffer(radius, quad_segs=_CIRCLE_QUAD_SEGS)
    return f"circle: {{center: {_point(cx, cy)}, radius: {num(radius)}}}", geom


def polygon(points: Sequence[tuple[float, float]]) -> tuple[str, BaseGeometry]:
    """A polygon obstacle from its corners (rounded; must stay valid: convex or simple)."""
    pts = [(mm(x), mm(y)) for x, y in points]
    text = ", ".join(_point(x, y) for x, y in pts)
    return f"polygon: [{text}]", shapely.Polygon(pts)


def box_at(cx: float, cy: float, half_w: float, half_h: float,
           theta_rad: float = 0.0) -> tuple[str, BaseGeometry]:
    """A rectangle centred on (cx, cy), turned by ``theta_rad``."""
    c, s = math.cos(theta_rad), math.sin(theta_rad)
    corners = [(-half_w, -half_h), (half_w, -half_h), (half_w, half_h), (-half_w, half_h)]
    return polygon([(cx + c * x - s * y, cy + s * x + c * y) for x, y in corners])


def wall(x0: float, y0: float, x1: float, y1: float,
         thickness: float) -> tuple[str, BaseGeometry]:
    """A wall from (x0, y0) to (x1, y1): a flat-ended rectangle of ``thickness``."""
    x0, y0, x1, y1, thickness = mm(x0), mm(y0), mm(x1), mm(y1), mm(thickness)
    geom = shapely.LineString([(x0, y0), (x1, y1)]).buffer(
        thickness / 2.0, cap_style="flat", join_style="mitre")
    return (f"wall: {{from: {_point(x0, y0)}, to: {_point(x1, y1)}, "
            f"thickness: {num(thickness)}}}"), geom


@dataclass
class Layout:
    """A drawn world: size [m] (the bounds are [0, 0, W, H]), obstacles, start, goal."""

    size_m: tuple[float, float]
    start: tuple[float, float, float]   # x [m], y [m], psi [deg]
    goal: tuple[float, float]
    obstacles: list[tuple[str, BaseGeometry]] = field(default_factory=list)
    origin_m: tuple[float, float] = (0.0, 0.0)   # lower-left corner of the bounds [m]

    def __post_init__(self) -> None:
        self.start = (mm(self.start[0]), mm(self.start[1]), mm(self.start[2]))
        self.goal = (mm(self.goal[0]), mm(self.goal[1]))


def emit_yaml(layout: Layout, *, name: str, header: Sequence[str],
              difficulty: Mapping[str, float] | None,
              generator: Mapping[str, Any] | None, start: bool = True,
              goal: bool = True) -> str:
    """The world file: comment header, name, bounds, obstacles, start, goal (unless told
    not to), then the ``difficulty`` figures and the ``generator`` that made it (both known
    to the schema)."""
    x0, y0 = layout.origin_m
    width, height = layout.size_m
    sx, sy, spsi = layout.start
    lines = [*(f"# {line}" for line in header), f"name: {name}",
             f"bounds: [{num(x0)}, {num(y0)}, {num(x0 + width)}, {num(y0 + height)}]",
             "obstacles:" + ("" if layout.obstacles else " []"),
             *(f"  - {text}" for text, _ in layout.obstacles)]
    if start:
        lines.append(f"start: {{x: {num(sx)}, y: {num(sy)}, psi: {num(spsi)}}}")
    if goal:
        lines.append(f"goal: {{x: {num(layout.goal[0])}, y: {num(layout.goal[1])}}}")
    if difficulty is not None:
        lines.append("difficulty: {" + ", ".join(
            f"{k}: {_figure(v)}" for k, v in difficulty.items()) + "}")
    if generator is not None:
        lines.append("generator:")
        lines += [f"  {k}: {_flow(v)}" for k, v in generator.items()]
    return "\n".join(lines) + "\n"


def _figure(value: float) -> str:
    return f"{float(value):.4g}" if abs(value) < 1 else num(value)


def _flow(value: Any) -> str:
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return num(value)
    return str(value)
