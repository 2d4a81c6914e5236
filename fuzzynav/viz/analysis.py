"""Pictures of a rule-base analysis: where no rule fires, over pairs of inputs.

Built on `matplotlib.figure.Figure` directly (no pyplot, no global state, no display).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from fuzzynav.rulebase.analysis import CoverageMap

__all__ = ["draw_coverage_map", "plot_coverage_map", "plot_coverage_maps"]

_COLUMNS = 3


def draw_coverage_map(ax: Axes, cmap: CoverageMap) -> None:
    """The uncovered fraction over ``cmap.x`` (horizontal) and ``cmap.y`` (vertical)."""
    image = ax.pcolormesh(cmap.x_values, cmap.y_values, cmap.uncovered, shading="nearest",
                          cmap="magma_r", vmin=0.0, vmax=1.0)
    ax.set_xlabel(cmap.x)
    ax.set_ylabel(cmap.y)
    ax.set_title(f"no rule fires: {cmap.y} over {cmap.x}", fontsize=9)
    ax.figure.colorbar(image, ax=ax, label="fraction of the other inputs' grid")


def plot_coverage_map(cmap: CoverageMap) -> Figure:
    """One coverage map as a figure."""
    fig = Figure(figsize=(5.2, 4.2), layout="constrained")
    draw_coverage_map(fig.add_subplot(1, 1, 1), cmap)
    return fig


def plot_coverage_maps(maps: Sequence[CoverageMap], title: str = "") -> Figure:
    """Several coverage maps side by side (three a row)."""
    rows = max(1, math.ceil(len(maps) / _COLUMNS))
    cols = min(_COLUMNS, max(1, len(maps)))
    fig = Figure(figsize=(4.6 * cols, 3.8 * rows), layout="constrained")
    if title:
        fig.suptitle(title)
    for k, cmap in enumerate(maps):
        draw_coverage_map(fig.add_subplot(rows, cols, k + 1), cmap)
    return fig
