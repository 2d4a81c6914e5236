"""What the fit minimises, and the class figures of outputs whose targets are discrete.

An output whose training targets take at most `MAX_CLASSES` distinct values (four turn
rates, say) is a *class output*: a prediction is right when it is nearer its target than
any other of those values (the row is classified by nearest value). Its loss is the
squared distance by which a prediction lies outside its target's cell (zero inside), plus
`GUIDE` times the squared error, which keeps a slope on the plateaus between cells; other
outputs count their squared error. Every term is relative to the output's range, and the
loss is their mean over rows and outputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzynav._types import FloatArray

__all__ = ["GUIDE", "MAX_CLASSES", "Objective"]

#: The most distinct target values an output may take and count as a class output.
MAX_CLASSES = 16
#: Weight of the squared error beside the outside-the-cell distance of a class output.
GUIDE = 0.05


@dataclass(frozen=True)
class Objective:
    """The loss over outputs (module docstring); ``classes[j]`` None for a plain output."""

    spans: FloatArray
    classes: tuple[FloatArray | None, ...]

    @classmethod
    def for_targets(cls, y: FloatArray, spans: FloatArray) -> Objective:
        found = []
        for j in range(y.shape[1]):
            values = np.unique(y[:, j])
            found.append(values if 2 <= len(values) <= MAX_CLASSES else None)
        return cls(np.asarray(spans, dtype=np.float64), tuple(found))

    def __call__(self, predicted: FloatArray, y: FloatArray) -> float:
        total = 0.0
        for j, values in enumerate(self.classes):
            err = (predicted[:, j] - y[:, j]) / self.spans[j]
            if values is None:
                total += float(np.mean(err ** 2))
                continue
            lo, hi = _cell(values, y[:, j])
            outside = np.maximum(0.0, np.maximum(lo - predicted[:, j], predicted[:, j] - hi))
            total += float(np.mean((outside / self.spans[j]) ** 2 + GUIDE * err ** 2))
        return total / len(self.classes)

    def accuracy(self, predicted: FloatArray, y: FloatArray) -> dict[int, float]:
        """Per class output (by index) the share of rows nearest their own target."""
        out = {}
        for j, values in enumerate(self.classes):
            if values is not None and len(y):
                nearest = values[np.argmin(np.abs(predicted[:, j, None] - values[None, :]),
                                           axis=1)]
                out[j] = float(np.mean(nearest == y[:, j]))
        return out


def _cell(values: FloatArray, target: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The bounds of each target's cell: half-way to its neighbouring values."""
    k = np.searchsorted(values, target)
    mids = (values[1:] + values[:-1]) / 2.0
    lo = np.concatenate([[-np.inf], mids])[k]
    hi = np.concatenate([mids, [np.inf]])[k]
    return lo, hi
