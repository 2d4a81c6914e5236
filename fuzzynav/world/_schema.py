"""JSON Schemas of the two world formats (structure only; meaning is checked in io.py)."""

from __future__ import annotations

from typing import Any

__all__ = ["DIFFICULTY_KEYS", "GEOJSON_SCHEMA", "WORLD_SCHEMA"]

_NUMBER = {"type": "number"}
_POINT = {"type": "array", "items": _NUMBER, "minItems": 2, "maxItems": 2}
_POSITIVE = {"type": "number", "exclusiveMinimum": 0}
_NONNEGATIVE = {"type": "number", "minimum": 0}
#: The figures a generated world records under ``difficulty:`` (fuzzynav.world.planning).
DIFFICULTY_KEYS = ("shortest_path_m", "straight_line_m", "narrowest_passage_m", "clutter",
                   "footprint_radius_m")


def _closed(properties: dict[str, Any], required: list[str] | None = None) -> dict[str, Any]:
    schema: dict[str, Any] = {"type": "object", "additionalProperties": False,
                              "properties": properties}
    if required:
        schema["required"] = required
    return schema


_OBSTACLE = {
    "type": "object",
    "additionalProperties": False,
    "minProperties": 1,
    "maxProperties": 1,
    "properties": {
        "polygon": {"type": "array", "items": _POINT, "minItems": 3},
        "circle": _closed({"center": _POINT, "radius": _POSITIVE}, ["center", "radius"]),
        "wall": _closed({"from": _POINT, "to": _POINT, "thickness": _POSITIVE},
                        ["from", "to", "thickness"]),
        "wkt": {"type": "string"},
    },
}

#: The YAML world format (SPEC section 7). Angles in degrees, lengths in metres.
WORLD_SCHEMA: dict[str, Any] = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    "title": "fuzzynav world",
    **_closed({
        "name": {"type": "string"},
        "description": {"type": "string"},
        "bounds": {"type": "array", "items": _NUMBER, "minItems": 4, "maxItems": 4},
        "obstacles": {"type": "array", "items": _OBSTACLE},
        "start": _closed({"x": _NUMBER, "y": _NUMBER, "psi": _NUMBER}, ["x", "y"]),
        "goal": _closed({"x": _NUMBER, "y": _NUMBER}, ["x", "y"]),
        "via_points": {"type": "array", "items": _POINT},
        "difficulty": _closed({key: _NONNEGATIVE for key in DIFFICULTY_KEYS}),
        "generator": _closed({
            "family": {"type": "string"},
            "seed": {"type": "integer", "minimum": 0},
            "size": {"type": "array", "items": _POSITIVE, "minItems": 2, "maxItems": 2},
            "options": {"type": "object"},
            "map": {"type": "string"},
        }),
    }, ["bounds"]),
}

_GEOMETRY = _closed({
    "type": {"enum": ["Point", "LineString", "Polygon", "MultiPolygon"]},
    "coordinates": {"type": "array"},
}, ["type", "coordinates"])

_PROPERTIES = {
    "type": ["object", "null"],  # additionalProperties applies to objects only
    "additionalProperties": False,
    "properties": {
        "role": {"enum": ["start", "goal", "via"]},
        "radius": _POSITIVE,
        "thickness": _POSITIVE,
        "psi": _NUMBER,
        "name": {"type": "string"},
        "id": {"type": ["string", "integer"]},
        "description": {"type": "string"},
    },
}

#: A world as GeoJSON: a FeatureCollection whose ``bbox`` is the outer walls.
GEOJSON_SCHEMA: dict[str, Any] = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    "title": "fuzzynav world (GeoJSON)",
    **_closed({
        "type": {"enum": ["FeatureCollection"]},
        "name": {"type": "string"},
        "description": {"type": "string"},
        "bbox": {"type": "array", "items": _NUMBER, "minItems": 4, "maxItems": 4},
        "features": {"type": "array", "items": _closed({
            "type": {"enum": ["Feature"]},
            "id": {"type": ["string", "integer"]},
            "geometry": _GEOMETRY,
            "properties": _PROPERTIES,
        }, ["type", "geometry"])},
    }, ["type", "bbox", "features"]),
}
