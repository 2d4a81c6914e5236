"""Worlds (L2, shapely): what the robot moves in and its sonars see.

`load_world` reads a YAML (SPEC section 7) or GeoJSON file into an immutable `World`;
`random_world_yaml` writes a seeded random one whose start and goal are connected for the
robot's footprint. The World derives its free space, oriented wall segments and a prepared
geometry once, for collision tests (`World.collides`, `World.clearance`) and ray casting.
"""

from __future__ import annotations

from fuzzynav.world.generate import random_world_yaml
from fuzzynav.world.io import load_world, read_world, world_from_document
from fuzzynav.world.model import DEFAULT_FOOTPRINT_RADIUS_M, World

__all__ = [
    "DEFAULT_FOOTPRINT_RADIUS_M",
    "World",
    "load_world",
    "random_world_yaml",
    "read_world",
    "world_from_document",
]
