"""The rule-viewer picture of one inference, and the sonar ring at that moment.

Inputs: every term's membership function over the universe, the value marked (its grade in
each term in the legend). Outputs: the activation-clipped terms (dashed), their aggregate
(filled) and the crisp value (before ``relative_to`` is added, on the output's universe:
the axis title gives the final value). The ring: each transducer's reading as a cone in
the platform frame (+x up the page is the platform's front, 0 deg), the goal bearing
arrow when the rule base has one.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Wedge

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from fuzzynav.fuzzy.model import RuleBase
    from fuzzynav.sim.explain import Explanation, InputGrades, OutputAggregate

__all__ = ["plot_explanation"]

_COLUMNS = 4
_CONE_DEG = 15.0


def plot_explanation(ex: Explanation, rulebase: RuleBase, file: str | Path,
                     max_range_m: float = 10.7) -> None:
    """Draw ``ex`` (see module docstring) to an image file."""
    n_in, n_out = len(ex.inputs), len(ex.outputs) + 1     # + the ring
    rows_in, rows_out = math.ceil(n_in / _COLUMNS), math.ceil(n_out / _COLUMNS)
    fig = Figure(figsize=(13.0, 2.3 * (rows_in + rows_out) + 0.6), layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(rows_in + rows_out, _COLUMNS)
    for k, inp in enumerate(ex.inputs):
        _draw_input(fig.add_subplot(grid[k // _COLUMNS, k % _COLUMNS]), inp, rulebase)
    for k, out in enumerate(ex.outputs):
        spot = grid[rows_in + k // _COLUMNS, k % _COLUMNS]
        _draw_output(fig.add_subplot(spot), out, rulebase)
    k = len(ex.outputs)
    ring = fig.add_subplot(grid[rows_in + k // _COLUMNS, k % _COLUMNS])
    bearing = next((i.value for i in ex.inputs
                    if rulebase.inputs[i.name].source.kind.value == "goal_bearing"), None)
    _draw_ring(ring, ex.readings_m, max_range_m, bearing)
    fired = "; ".join(f"#{r} {s:.2f}" for r, s, _ in ex.fired[:6]) or "none"
    fig.suptitle(f"{ex.rulebase} ({ex.mode.value}) at t = {ex.time_s:.2f} s: rules fired "
                 f"(strength) {fired}", fontsize=10)
    fig.savefig(file, dpi=100)


def _draw_input(ax: Axes, inp: InputGrades, rb: RuleBase) -> None:
    var = rb.inputs[inp.name]
    x = np.linspace(var.lo, var.hi, 401)
    for term, mf in var.terms.items():
        ax.plot(x, np.asarray(mf(x)), lw=1.2, label=f"{term} {inp.grades[term]:.2f}")
    shown = min(max(inp.value, var.lo), var.hi)
    ax.axvline(shown, color="k", lw=1.5)
    clipped = f" (given {inp.value:.3g}, clipped)" if inp.clipped else ""
    ax.set_title(f"{inp.name} = {shown:.3g}{clipped}", fontsize=8)
    ax.set_ylim(-0.05, 1.1)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=6, loc="upper right")


def _draw_output(ax: Axes, out: OutputAggregate, rb: RuleBase) -> None:
    var = rb.outputs[out.name]
    for term, mf in var.terms.items():
        clipped = np.minimum(out.activation.get(term, 0.0), np.asarray(mf(out.x)))
        ax.plot(out.x, np.asarray(mf(out.x)), lw=0.6, color="0.7")
        ax.plot(out.x, clipped, "--", lw=1.0, label=f"{term} {out.activation.get(term, 0):.2f}")
    ax.fill_between(out.x, out.aggregate, color="tab:orange", alpha=0.4, label="aggregate")
    centroid = out.value - out.offset
    ax.axvline(centroid, color="tab:red", lw=1.5, label="crisp")
    rel = f" ({centroid:.3g} + {out.offset:.3g})" if out.offset else ""
    default = " (no rule: default)" if out.no_rule else ""
    ax.set_title(f"{out.name} = {out.value:.3g}{rel}{default}", fontsize=8)
    ax.set_ylim(-0.05, 1.1)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=6, loc="upper right")


def _draw_ring(ax: Axes, readings_m: np.ndarray, max_range_m: float,
               bearing_deg: float | None) -> None:
    """Cones in the platform frame, front (+x) up the page."""
    n = len(readings_m)
    for i, r in enumerate(readings_m.tolist()):
        if not math.isfinite(r):
            continue
        axis_deg = 90.0 + 360.0 * i / n            # +x drawn upwards
        echo = r < max_range_m
        ax.add_patch(Wedge((0.0, 0.0), r, axis_deg - _CONE_DEG / 2, axis_deg + _CONE_DEG / 2,
                           color="tab:orange" if echo else "0.85", alpha=0.6, lw=0))
    reach = float(np.nanmax(np.minimum(readings_m, max_range_m))) if n else 1.0
    if bearing_deg is not None:
        a = math.radians(90.0 + bearing_deg)
        ax.annotate("", (0.8 * reach * math.cos(a), 0.8 * reach * math.sin(a)), (0.0, 0.0),
                    arrowprops={"arrowstyle": "->", "color": "tab:green", "lw": 2})
    ax.plot(0.0, 0.0, "k^", ms=8)
    ax.set_xlim(-reach * 1.05, reach * 1.05)
    ax.set_ylim(-reach * 1.05, reach * 1.05)
    ax.set_aspect("equal")
    ax.set_title("sonar ring (front up; grey: no echo; green: goal)", fontsize=8)
    ax.tick_params(labelsize=7)
