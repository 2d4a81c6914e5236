"""What an inference returns: crisp outputs, flags, and which rules fired how strongly."""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from fuzzynav._types import BoolArray, FloatArray, IntArray
from fuzzynav.fuzzy.compile import CompiledRuleBase
from fuzzynav.fuzzy.model import Mode

__all__ = ["BatchResult", "InferenceResult"]


class _Source(Protocol):
    def firing(self, state: Any) -> Sequence[float]: ...

    def activations(self, state: Any) -> Sequence[float]: ...


#: (input names, the values given, the values used): an input was clipped where they differ.
_Clipping = tuple[Sequence[str], Sequence[float], Sequence[float]]


class InferenceResult:
    """One inference: ``outputs`` by name, flags, and introspection (read-only).

    ``no_rule_fired``: outputs that took their declared default (the aggregate was empty).
    ``clipped``: inputs that were outside their range and were clipped to it (found when
    first asked for, from the given and the clipped values).
    ``firing``: per rule (rule-base order) the firing strength after its weight, in [0, 1]
    (board grades divided by the maximum grade). ``activation``: per output and term, the
    strongest firing of the rules that conclude it. Both are computed when first asked for.
    """

    __slots__ = ("_clipped", "_compiled", "_empty", "_firing", "_mode", "_outputs",
                 "_scale", "_source", "_state")

    def __init__(  # noqa: PLR0917 (positional: this runs once per inference)
            self, outputs: dict[str, float], no_rule_fired: frozenset[str],
            clipped: frozenset[str] | _Clipping, mode: Mode, scale: float,
            compiled: CompiledRuleBase, source: _Source, state: Any) -> None:
        self._outputs = outputs
        self._empty = no_rule_fired
        self._clipped = clipped
        self._mode = mode
        self._scale = scale
        self._compiled = compiled
        self._source = source
        self._state = state
        self._firing: tuple[float, ...] | None = None

    @property
    def outputs(self) -> dict[str, float]:
        return self._outputs

    @property
    def no_rule_fired(self) -> frozenset[str]:
        return self._empty

    @property
    def clipped(self) -> frozenset[str]:
        clipped = self._clipped
        if not isinstance(clipped, frozenset):
            names, given, used = clipped
            clipped = frozenset(n for n, a, b in zip(names, given, used, strict=True) if a != b)
            self._clipped = clipped
        return clipped

    @property
    def mode(self) -> Mode:
        return self._mode

    @property
    def firing(self) -> tuple[float, ...]:
        if self._firing is None:
            raw = self._source.firing(self._state)
            scale = self._scale
            self._firing = tuple(float(f) / scale for f in raw)
        return self._firing

    @property
    def activation(self) -> dict[str, dict[str, float]]:
        acts = iter(self._source.activations(self._state))
        scale = self._scale
        return {out: {term: float(next(acts)) / scale for term in terms}
                for out, terms in zip(self._compiled.output_names, self._compiled.output_terms,
                                      strict=True)}

    def fired_rules(self, threshold: float = 0.0) -> list[tuple[int, float]]:
        """(rule index, strength) of the rules stronger than ``threshold``, strongest first."""
        fired = [(r, s) for r, s in enumerate(self.firing) if s > threshold]
        return sorted(fired, key=lambda rs: (-rs[1], rs[0]))

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready summary: outputs, flags, per-term activation and the fired rules."""
        texts = self._compiled.rule_texts
        return {
            "mode": self._mode.value,
            "outputs": dict(self._outputs),
            "no_rule_fired": sorted(self._empty),
            "clipped": sorted(self.clipped),
            "activation": self.activation,
            "fired": [{"rule": r, "strength": s, "text": texts[r]}
                      for r, s in self.fired_rules()],
        }

    def __repr__(self) -> str:
        return (f"InferenceResult(outputs={self._outputs!r}, no_rule_fired="
                f"{set(self._empty) or '{}'}, clipped={set(self.clipped) or '{}'})")


@dataclass(frozen=True, eq=False)
class BatchResult(Mapping[str, FloatArray]):
    """A batch inference; behaves as a read-only mapping of output name -> values (N,).

    ``no_rule_fired[out]`` and ``clipped[inp]`` are boolean rows; ``strongest_rule`` holds
    the index of the strongest rule per row (the first on ties), -1 where no rule fired.
    """

    outputs: Mapping[str, FloatArray]
    no_rule_fired: Mapping[str, BoolArray]
    clipped: Mapping[str, BoolArray]
    strongest_rule: IntArray
    mode: Mode

    def __getitem__(self, name: str) -> FloatArray:
        return self.outputs[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self.outputs)

    def __len__(self) -> int:
        return len(self.outputs)

    @property
    def n_rows(self) -> int:
        return int(self.strongest_rule.shape[0])
