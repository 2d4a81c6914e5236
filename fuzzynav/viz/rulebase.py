"""Pictures of a rule base: membership functions of every variable, a control surface.

Figures are built on `matplotlib.figure.Figure` directly (no pyplot, no global state, no
display): ``plot_rulebase(rb).savefig("rb.png")`` works on a headless machine.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from fuzzynav.errors import ParameterError, did_you_mean
from fuzzynav.fuzzy.membership import MembershipFunction
from fuzzynav.fuzzy.model import InputVariable, Mode, OutputVariable, RuleBase

__all__ = ["plot_membership", "plot_rulebase", "surface_grid"]

_CURVE_POINTS = 401
_COLUMNS = 3


def plot_membership(ax: Axes, name: str, lo: float, hi: float,
                    terms: Mapping[str, MembershipFunction], *, board_elements: int | None = None,
                    max_grade: int = 15) -> None:
    """Draw the terms of one variable; with ``board_elements``, also the chip's grades."""
    xs = np.linspace(lo, hi, _CURVE_POINTS)
    for term, mf in terms.items():
        line = ax.plot(xs, mf(xs), label=term)[0]
        if board_elements is not None:
            grid = np.linspace(lo, hi, board_elements)
            grades = np.round(mf(grid) * max_grade) / max_grade
            ax.step(grid, grades, where="mid", color=line.get_color(), alpha=0.35, lw=0.8)
    ax.set_title(name, fontsize=10)
    ax.set_xlim(lo, hi)
    ax.set_ylim(-0.03, 1.05)
    ax.set_ylabel("μ")
    ax.legend(fontsize=7, loc="best")


def surface_grid(rb: RuleBase, first: str, second: str, output: str, *,
                 mode: Mode | str | None = None, points: int = 41,
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(X, Y, Z) over two inputs (the others at mid-range), Z from ``infer_batch``."""
    _check_names(rb, (first, second), rb.inputs, "input")
    _check_names(rb, (output,), rb.outputs, "output")
    if first == second:
        raise ParameterError(f"surface: expected two different inputs, but got '{first}' twice")
    a, b = rb.inputs[first], rb.inputs[second]
    X, Y = np.meshgrid(np.linspace(a.lo, a.hi, points), np.linspace(b.lo, b.hi, points))
    columns = {n: np.full(X.size, 0.5 * (v.lo + v.hi)) for n, v in rb.inputs.items()}
    columns[first], columns[second] = X.ravel(), Y.ravel()
    Z = rb.engine(mode).infer_batch(columns).outputs[output].reshape(X.shape)
    return X, Y, Z


def plot_rulebase(rb: RuleBase, *, surface: tuple[str, str] | None = None,
                  output: str | None = None, mode: Mode | str | None = None,
                  points: int = 41) -> Figure:
    """Every variable's membership functions, then a control surface.

    ``surface`` names two inputs (default: the first two); ``output`` the output drawn
    (default: the first). With a single input there is no surface.
    """
    engine_mode = Mode(mode) if isinstance(mode, str) else (mode or rb.mode)
    variables: list[InputVariable | OutputVariable] = [*rb.inputs.values(),
                                                       *rb.outputs.values()]
    names = list(rb.inputs)
    if surface is None and len(names) >= 2:
        surface = (names[0], names[1])
    panels = len(variables) + (1 if surface else 0)
    rows = math.ceil(panels / _COLUMNS)
    fig = Figure(figsize=(4.2 * _COLUMNS, 3.2 * rows), layout="constrained")
    fig.suptitle(f"{rb.name} ({engine_mode.value} mode)")
    elements = rb.board.elements if engine_mode is Mode.BOARD else None
    for k, var in enumerate(variables):
        ax = fig.add_subplot(rows, _COLUMNS, k + 1)
        kind = "input" if var.name in rb.inputs else "output"
        plot_membership(ax, f"{kind} {var.name}", var.lo, var.hi, var.terms,
                        board_elements=elements, max_grade=rb.board.max_grade)
    if surface:
        out = output or next(iter(rb.outputs))
        X, Y, Z = surface_grid(rb, surface[0], surface[1], out, mode=engine_mode, points=points)
        ax3 = fig.add_subplot(rows, _COLUMNS, panels, projection="3d")
        ax3.plot_surface(X, Y, Z, cmap="viridis", linewidth=0, antialiased=True)
        ax3.set_xlabel(surface[0])
        ax3.set_ylabel(surface[1])
        ax3.set_zlabel(out)
        ax3.set_title(f"{out} over {surface[0]}, {surface[1]}", fontsize=10)
    return fig


def _check_names(rb: RuleBase, names: tuple[str, ...], valid: Mapping[str, object],
                 kind: str) -> None:
    for name in names:
        if name not in valid:
            hint = did_you_mean(name, list(valid))
            raise ParameterError(f"surface: unknown {kind} '{name}'"
                                 + (hint or f"; expected one of: {', '.join(valid)}"))
