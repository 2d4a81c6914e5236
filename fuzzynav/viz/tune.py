"""The optimisation history of a tune: each finished trial's objective and the best so far."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["plot_tune_history"]


def plot_tune_history(points: Sequence[tuple[int, float]], file: str | Path) -> None:
    """Draw (trial number, objective) ``points`` and the best-so-far line into ``file``
    (PNG); the objective axis is logarithmic when the values span two decades."""
    fig = Figure(figsize=(7.0, 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    numbers = np.array([n for n, _ in points], dtype=float)
    values = np.array([v for _, v in points], dtype=float)
    if len(values):
        ax.plot(numbers, values, "o", color="tab:blue", alpha=0.6, label="trial")
        ax.step(numbers, np.minimum.accumulate(values), where="post", color="tab:red",
                label="best so far")
        ax.plot(numbers[:1], values[:1], "s", color="black", label="start (trial 0)")
        positive = values[values > 0]
        if len(positive) and positive.max() / positive.min() > 100:
            ax.set_yscale("log")
        ax.legend()
    ax.set_xlabel("trial")
    ax.set_ylabel("objective on the training suite (lower is better)")
    ax.set_title("fuzzynav tune: optimisation history")
    ax.grid(alpha=0.3)
    fig.savefig(file, dpi=100)
