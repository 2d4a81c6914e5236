"""World families: seeded generators of worlds the footprint can always solve.

`generate_world(family, seed)` draws a layout with ``numpy.random.default_rng(seed)`` (the
same seed, options and size give the same bytes), checks that the footprint can get from
start to goal (`fuzzynav.world.planning`) and draws again if not (up to `MAX_ATTEMPTS`);
parameters that can never give such a world are refused first, with the reason. The world
file records its ``difficulty`` figures and the ``generator`` that made it.

Families: forest, rooms, maze, field, trap, clutter (``random`` is its alias). A family is a
`Family` (options, default size, a draw function); `FAMILIES` is the registry.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from fuzzynav.errors import ParameterError, did_you_mean
from fuzzynav.world._layout import Layout, emit_yaml
from fuzzynav.world.families._base import Family
from fuzzynav.world.families._options import Option, parse_value, resolve_options
from fuzzynav.world.families.clutter import CLUTTER
from fuzzynav.world.families.field import FIELD
from fuzzynav.world.families.forest import FOREST
from fuzzynav.world.families.maze import MAZE
from fuzzynav.world.families.rooms import ROOMS
from fuzzynav.world.families.trap import TRAP
from fuzzynav.world.model import DEFAULT_FOOTPRINT_RADIUS_M, World
from fuzzynav.world.planning import Difficulty, Route, difficulty, shortest_route

__all__ = ["FAMILIES", "MAX_ATTEMPTS", "Family", "GeneratedWorld", "Option", "family",
           "generate_world", "parse_value"]

#: The world families by name.
FAMILIES: dict[str, Family] = {f.name: f for f in (FOREST, ROOMS, MAZE, FIELD, TRAP, CLUTTER)}
_ALIASES = {"random": "clutter"}
#: Layouts drawn before a family gives up on finding one with a path.
MAX_ATTEMPTS = 25
_SIZE_LIMIT_M = 200.0  # [m] a larger room is a mistake (and a slow route search)


@dataclass(frozen=True)
class GeneratedWorld:
    """A generated world: its YAML text and what it was made from."""

    text: str
    family: str
    seed: int
    size_m: tuple[float, float]
    options: dict[str, Any]
    difficulty: Difficulty
    route: Route = dataclasses.field(repr=False)
    attempts: int = 1

    def world(self) -> World:
        """The world the text describes (parsed, as a file would be)."""
        from fuzzynav.world.io import world_from_document
        from fuzzynav.yamlsource import parse_document

        doc = parse_document(self.text, f"<{self.family} {self.seed}>")
        if isinstance(doc, list):  # pragma: no cover - the text is ours
            raise ParameterError("generated text does not parse")
        return world_from_document(doc, footprint_radius_m=self.difficulty.footprint_radius_m)


def family(name: str) -> Family:
    """The family called ``name`` (or an alias of one); `ParameterError` with a
    did-you-mean otherwise."""
    found = FAMILIES.get(_ALIASES.get(name, name))
    if found is None:
        names = [*FAMILIES, *_ALIASES]
        raise ParameterError(f"unknown world family '{name}'{did_you_mean(name, names)} "
                             f"(families: {', '.join(FAMILIES)})")
    return found


def generate_world(family_name: str, seed: int, *, size_m: tuple[float, float] | None = None,
                   options: Mapping[str, Any] | None = None,
                   footprint_radius_m: float = DEFAULT_FOOTPRINT_RADIUS_M,
                   name: str | None = None) -> GeneratedWorld:
    """A world of ``family_name`` drawn from ``seed`` (module docstring).

    ``size_m`` (W, H) defaults to the family's; ``options`` override its defaults (each
    checked against its range). `ParameterError` names every refused option, or why the
    parameters cannot give a world the footprint can solve.
    """
    fam = family(family_name)
    opts = resolve_options(fam.name, fam.options, dict(options or {}))
    size = _size(size_m if size_m is not None else fam.default_size_m)
    r = float(footprint_radius_m)
    if not isinstance(seed, int | np.integer) or isinstance(seed, bool) or seed < 0:
        raise ParameterError(f"seed: expected a whole number >= 0, but got {seed!r}")
    reasons = fam.refusals(size, opts, r)
    if reasons:
        raise ParameterError(f"world family '{fam.name}' cannot give a world the footprint "
                             f"(radius {r:g} m) can cross: " + "; ".join(reasons))
    rng = np.random.default_rng(int(seed))
    for attempt in range(1, MAX_ATTEMPTS + 1):
        layout = fam.draw(rng, size, opts, r)
        world = _world(layout, name or f"{fam.name}-{seed}")
        route = shortest_route(world.free_space, layout.start[:2], layout.goal, r)
        figures = None if route is None else difficulty(world, r, route)
        if route is not None and figures is not None:
            text = _text(fam, layout, seed=int(seed), size=size, opts=opts, figures=figures,
                         attempts=attempt, name=name or f"{fam.name}-{seed}")
            return GeneratedWorld(text,
                                  fam.name, int(seed), size, opts, figures, route, attempt)
    hint = f" ({fam.hint})" if fam.hint else ""
    raise ParameterError(f"world family '{fam.name}': none of {MAX_ATTEMPTS} layouts drawn "
                         f"from seed {seed} has a way from start to goal for the footprint "
                         f"(radius {r:g} m) with these options{hint}")


def _size(size_m: tuple[float, float]) -> tuple[float, float]:
    try:
        width, height = (float(v) for v in size_m)
    except (TypeError, ValueError):
        raise ParameterError(f"size_m: expected (width, height) [m], but got {size_m!r}") \
            from None
    if not (0.0 < width <= _SIZE_LIMIT_M and 0.0 < height <= _SIZE_LIMIT_M):
        raise ParameterError(f"size_m: expected a width and height in (0, {_SIZE_LIMIT_M:g}] "
                             f"m, but got {width:g} x {height:g}")
    return width, height


def _world(layout: Layout, name: str) -> World:
    union = shapely.union_all([g for _, g in layout.obstacles]) if layout.obstacles \
        else shapely.Polygon()
    sx, sy, spsi = layout.start
    return World(name, (0.0, 0.0, *layout.size_m), union, (sx, sy, float(np.radians(spsi))),
                 layout.goal)


def _text(fam: Family, layout: Layout, *, seed: int, size: tuple[float, float],
          opts: dict[str, Any], figures: Difficulty, attempts: int, name: str) -> str:
    changed = [f" --set {k}={v}" for k, v in opts.items() if v != fam.option(k).default]
    command = (f"fuzzynav world generate {fam.name} --seed {seed}"
               + ("" if size == fam.default_size_m else f" --size {size[0]:g},{size[1]:g}")
               + "".join(changed))
    header = [f"World family '{fam.name}': {fam.summary}.",
              f"Made by: {command}",
              f"Solvable for a footprint of radius {figures.footprint_radius_m:g} m "
              f"(layout {attempts} drawn from this seed); difficulty: figures of the "
              "shortest route."]
    generator = {"family": fam.name, "seed": seed, "size": list(size), "options": opts}
    return emit_yaml(layout, name=name, header=header, difficulty=figures.as_dict(),
                     generator=generator)
