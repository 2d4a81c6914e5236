"""How a navigator computes each rule input: the per-input plan, compiled once.

`input_plan` turns the rule base's declared sources into `InputPlan` entries (with every
problem named at once); `kind_plan` groups them by kind, the form the per-inference code
walks without any lookup by name. The sources themselves are described in
`fuzzynav.control.navigator`.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fuzzynav.errors import did_you_mean
from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.model import Reduce, RuleBase, SourceKind

__all__ = ["NAVIGATOR_OUTPUTS", "SENSED", "InputPlan", "KindPlan", "input_plan", "kind_plan",
           "output_problems", "sonar_column", "sonar_inputs"]

#: The outputs a navigation rule base must declare, and their units at the file edge.
NAVIGATOR_OUTPUTS = {"speed": "m/s", "heading": "deg", "turn_rate": "deg/s"}

#: Codes of the source kinds in the per-inference plan.
(BEARING, DISTANCE, RANGE, FREE, PREVIOUS, NAMED, TRAVEL, GAP, STALL, SUB_BEARING,
 SUB_DISTANCE) = range(11)
CODES = {SourceKind.GOAL_BEARING: BEARING, SourceKind.GOAL_DISTANCE: DISTANCE,
         SourceKind.GOAL_RANGE: RANGE, SourceKind.GOAL_FREE: FREE,
         SourceKind.PREVIOUS: PREVIOUS, SourceKind.NAMED: NAMED,
         SourceKind.TRAVEL_RANGE: TRAVEL, SourceKind.GOAL_GAP: GAP,
         SourceKind.STALL_TIME: STALL, SourceKind.SUBGOAL_BEARING: SUB_BEARING,
         SourceKind.SUBGOAL_DISTANCE: SUB_DISTANCE}
#: The kinds computed from memories and the map (`Navigator._sensed`).
SENSED = (TRAVEL, GAP, STALL, SUB_BEARING, SUB_DISTANCE)
_Picker = Callable[[list[float]], Sequence[float]]
#: Input positions by source kind: (position, picker) of sonar mins, (position, picker,
#: count) of sonar means, positions of goal bearing, distance, range and free, and
#: (position, output) of fed-back outputs, (position, code) of the sensed sources.
KindPlan = tuple[tuple[tuple[int, _Picker], ...], tuple[tuple[int, _Picker, int], ...],
                 tuple[int, ...], tuple[int, ...], tuple[int, ...], tuple[int, ...],
                 tuple[tuple[int, str], ...], tuple[tuple[int, int], ...]]


@dataclass(frozen=True)
class InputPlan:
    """How one rule input is computed: its name, source kind, sonar indices and reduction."""

    name: str
    kind: SourceKind
    indices: tuple[int, ...] = ()
    mean: bool = False
    value: float = 0.0          # the constant of a named input
    previous: str = ""          # the output fed back (PREVIOUS)


def output_problems(engine: Engine) -> list[str]:
    names = engine.output_names
    missing = [n for n in NAVIGATOR_OUTPUTS if n not in names]
    if not missing:
        return []
    hints = "".join(did_you_mean(n, names) for n in missing)
    wanted = ", ".join(f"{n} [{u}]" for n, u in NAVIGATOR_OUTPUTS.items())
    return [f"missing output{'s' if len(missing) > 1 else ''} "
            f"{', '.join(repr(n) for n in missing)}{hints}; a navigator needs outputs "
            f"{wanted}, but the rule base has {', '.join(names) or 'none'}"]


def input_plan(engine: Engine, n_transducers: int,
                named: dict[str, float]) -> tuple[tuple[InputPlan, ...], list[str]]:
    rb = engine.rulebase
    plan, problems = [], []
    for name in engine.input_names:
        source = rb.inputs[name].source
        kind = source.kind
        if kind is SourceKind.SONAR:
            bad = [i for i in source.sonar_indices if not 0 <= i < n_transducers]
            if bad or not source.sonar_indices:
                problems.append(f"input '{name}': sonar indices {list(source.sonar_indices)} "
                                f"must be 0..{n_transducers - 1} (and at least one)")
            plan.append(InputPlan(name, kind, tuple(source.sonar_indices),
                                  mean=source.reduce is Reduce.MEAN))
        elif kind is SourceKind.NAMED:
            if name not in named:
                problems.append(f"input '{name}' has no source (sonar, goal_bearing, ...) "
                                f"and no value in named_inputs")
                continue
            plan.append(InputPlan(name, kind, value=float(named.pop(name))))
        elif kind is SourceKind.PREVIOUS:
            out = source.previous or ""
            if out not in engine.output_names:
                problems.append(f"input '{name}': previous: unknown output '{out}'"
                                f"{did_you_mean(out, engine.output_names)} (outputs: "
                                f"{', '.join(engine.output_names)})")
            plan.append(InputPlan(name, kind, previous=out))
        elif kind in CODES:
            plan.append(InputPlan(name, kind))
        else:
            problems.append(f"input '{name}': source '{kind.value}' is not one a navigator "
                            f"can supply")
    problems += [f"named_inputs: unknown input '{k}'{did_you_mean(k, engine.input_names)}"
                 for k in named]
    return tuple(plan), problems


def kind_plan(plan: Sequence[InputPlan]) -> KindPlan:
    """The per-inference form of the plan: the input positions of each source kind."""
    mins, means = [], []
    by_code: dict[int, list[int]] = {code: [] for code in (BEARING, DISTANCE, RANGE, FREE)}
    previous, sensed = [], []
    for k, p in enumerate(plan):
        if p.kind is SourceKind.SONAR:
            idx = p.indices
            pick = operator.itemgetter(*idx) if len(idx) > 1 else _one(idx[0])
            if p.mean:
                means.append((k, pick, len(idx)))
            else:
                mins.append((k, pick))
        elif p.kind is SourceKind.PREVIOUS:
            previous.append((k, p.previous))
        elif p.kind is not SourceKind.NAMED:
            code = CODES[p.kind]
            if code in SENSED:
                sensed.append((k, code))
            else:
                by_code[code].append(k)
    return (tuple(mins), tuple(means), tuple(by_code[BEARING]), tuple(by_code[DISTANCE]),
            tuple(by_code[RANGE]), tuple(by_code[FREE]), tuple(previous), tuple(sensed))


def _one(index: int) -> Callable[[list[float]], Sequence[float]]:
    """A picker of one reading, as a 1-tuple (itemgetter of one index gives a scalar)."""
    def pick(readings: list[float]) -> Sequence[float]:
        return (readings[index],)
    return pick


def sonar_column(index: int) -> str:
    """The name of transducer ``index``'s reading column in logs and CSV files."""
    return f"sonar_{index:02d}_m"


def sonar_inputs(rulebase: RuleBase, readings: Mapping[int, npt.ArrayLike]
                 ) -> dict[str, npt.NDArray[np.float64]]:
    """The sonar-sourced inputs of ``rulebase`` from reading columns [m] by transducer
    (min or mean of the indices, as the navigator reduces them); inputs whose transducers
    are not all given are left out."""
    out: dict[str, npt.NDArray[np.float64]] = {}
    for name, var in rulebase.inputs.items():
        src = var.source
        if src.kind is not SourceKind.SONAR or not src.sonar_indices or \
                any(i not in readings for i in src.sonar_indices):
            continue
        block = np.vstack([np.asarray(readings[i], dtype=np.float64) for i in src.sonar_indices])
        out[name] = block.mean(axis=0) if src.reduce is Reduce.MEAN else block.min(axis=0)
    return out
