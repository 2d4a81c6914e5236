"""The JSON Schemas of the file formats, by kind: one registry for ``fuzzynav schema KIND``.

Each kind maps to (module, attribute) of its schema (a dict, or a function returning one),
imported when asked for, so adding a format (a suite, a calibration file) is one line
here. A schema is a JSON-ready dict (JSON Schema draft 7), for editors through the YAML
language server.
"""

from __future__ import annotations

import copy
import importlib
from typing import Any

from fuzzynav.errors import ParameterError, did_you_mean

__all__ = ["SCHEMAS", "file_schema"]

#: kind -> (module, attribute holding the schema dict).
SCHEMAS: dict[str, tuple[str, str]] = {
    "rulebase": ("fuzzynav.rulebase.schema", "rulebase_schema"),
    "world": ("fuzzynav.world._schema", "WORLD_SCHEMA"),
    "viapoints": ("fuzzynav.control.paths", "VIA_POINTS_SCHEMA"),
    "sweep": ("fuzzynav.batch.sweepfile", "SWEEP_SCHEMA"),
    "calibration": ("fuzzynav.calibfile", "SCHEMA"),
    "suite": ("fuzzynav.bench.suite", "SUITE_SCHEMA"),
    "tune": ("fuzzynav.tune.spec", "SPEC_SCHEMA"),
    "map": ("fuzzynav.world.mapimport", "MAP_SCHEMA"),   # ROS map_server YAML (from-map)
}


def file_schema(kind: str) -> dict[str, Any]:
    """The JSON Schema of ``kind`` files (a copy: callers may change it)."""
    if kind not in SCHEMAS:
        raise ParameterError(f"kind: expected one of {', '.join(SCHEMAS)}, but got "
                             f"{kind!r}{did_you_mean(kind, list(SCHEMAS))}")
    module, name = SCHEMAS[kind]
    found = getattr(importlib.import_module(module), name)
    schema: dict[str, Any] = found() if callable(found) else found
    return copy.deepcopy(schema)
