"""Numbers where a person reads them: summary.json and the printed tables.

The Python API keeps full precision (``result.summary``), and so do the data files (CSV in
shortest round-trip form, Parquet as float64). At the edge a person reads, a number is
rounded to what means something, and never reads ``-0.0``:

- summary.json: every float to `DECIMALS` places of the unit its name carries: 1 µm, 1 µs,
  1e-6 deg, 1 µm/s, 1e-6 % (the loop runs at 10 ms, dead reckoning drifts by mm), and values
  in radians (``_rad``, ``_rad_s``) to `RAD_DECIMALS` (1e-9 rad, 6e-8 deg). So 390.96 s, not
  390.96000000000004, and a heading error of -1e-15 deg reads 0.0.
- printed tables: `fixed` formats as ``format`` does, without a negative zero.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

__all__ = ["DECIMALS", "RAD_DECIMALS", "edge_rounded", "fixed"]

DECIMALS = 6
RAD_DECIMALS = 9
_RAD_SUFFIXES = ("_rad", "_rad_s", "_radps")


def edge_rounded(value: Any, name: str = "") -> Any:
    """``value`` (a summary: mappings, lists, numbers) with every float rounded for
    summary.json by the unit of its name (a list's items by the list's name)."""
    if isinstance(value, Mapping):
        return {key: edge_rounded(item, str(key)) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [edge_rounded(item, name) for item in value]
    if isinstance(value, float) and math.isfinite(value):
        places = RAD_DECIMALS if name.endswith(_RAD_SUFFIXES) else DECIMALS
        return round(value, places) + 0.0  # + 0.0: -0.0 becomes 0.0
    return value


def fixed(value: float, spec: str) -> str:
    """``format(value, spec)`` without a negative zero: ``fixed(-0.0004, ".1f")`` is "0.0"
    (and "+0.0" with a sign in ``spec``)."""
    text = format(value, spec)
    if (math.isfinite(value) and text.startswith("-")
            and not any(c in "123456789" for c in text.split("e")[0])):
        text = format(0.0, spec)
    return text
