"""Glyph outlines of a text as plain polylines, for the paper's handwriting test.

matplotlib's `TextPath` gives the outline of each glyph as lines and Bezier curves; the
curves are flattened finely here (the path is resampled at ~3 cm later, in
`fuzzynav.control.paths.framed_path`, which knows nothing of fonts). This lives in viz
because only cli and viz may import matplotlib.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any, cast

import numpy as np
from matplotlib.font_manager import FontProperties
from matplotlib.path import Path
from matplotlib.textpath import TextPath

from fuzzynav._types import FloatArray
from fuzzynav.control.follower import FollowerParams
from fuzzynav.control.paths import ViaPointPath, framed_path
from fuzzynav.errors import ParameterError

__all__ = ["TEXT_LIMITS", "text_path", "text_strokes"]

#: Follower settings of the handwriting test: points ~3 cm apart, switch within 1 cm.
TEXT_LIMITS = {"speed_max_mps": 0.2, "accel_mps2": 0.5, "r_slow_m": 0.03, "r_new_m": 0.01}

_POINTS_PER_CURVE = 12


def text_strokes(text: str, *, family: str = "DejaVu Sans") -> list[FloatArray]:
    """The outline contours of ``text`` (1 unit = the font size), each closed, in order.

    Raises ParameterError when the text draws nothing (empty or only spaces).
    """
    if not text.strip():  # TextPath itself fails on blank text
        raise ParameterError(f"text {text!r} draws nothing: expected at least one visible "
                             "character")
    path = TextPath((0.0, 0.0), text, size=1.0, prop=FontProperties(family=family))
    strokes: list[FloatArray] = []
    current: list[FloatArray] = []
    t = np.linspace(0.0, 1.0, _POINTS_PER_CURVE + 1)[1:]
    # matplotlib's stubs type iter_bezier as yielding segments; it yields (segment, code).
    pieces = cast(Iterator[tuple[Any, int]], path.iter_bezier())
    for segment, code in pieces:
        if code == Path.MOVETO:
            _flush(current, strokes)
            current = [segment.control_points[-1:]]
        elif code == Path.CLOSEPOLY:
            if current:
                current.append(current[0][:1])
            _flush(current, strokes)
            current = []
        elif segment.degree == 1:
            current.append(segment.control_points[-1:])
        else:
            current.append(np.asarray(segment(t), dtype=np.float64))
    _flush(current, strokes)
    if not strokes:
        raise ParameterError(f"text {text!r} draws nothing: expected at least one visible "
                             "character")
    return strokes


def _flush(current: list[FloatArray], strokes: list[FloatArray]) -> None:
    if len(current) > 1:
        strokes.append(np.vstack(current).astype(np.float64))


def text_path(text: str, *, length_m: float = 6.0, spacing_m: float = 0.03) -> ViaPointPath:
    """The paper's handwriting test for ``text``: outlines, framed, back to the start."""
    points = framed_path(text_strokes(text), length_m=length_m, spacing_m=spacing_m)
    return ViaPointPath(f"text '{text}'", points, FollowerParams(**TEXT_LIMITS))
