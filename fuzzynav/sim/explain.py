"""Explain one moment of a run: the inference nearest a time, opened up.

`explain(run, time_s)` finds the inference nearest ``time_s`` in a run (its directory or
trace.parquet), runs the run's rule base (or the one given) once on the recorded inputs
(``in_*``, exact float64, so the same engine gives the same result) and returns:

- each input: its value, whether it was clipped, its grade in every term (the float-mode
  definition; the board quantizes grades to its grade bits);
- each rule that fired, with its strength (after its weight), strongest first; where the
  rule base has named rule blocks (behaviours), each block's strongest firing and the block of
  every fired rule;
- each output: the activation of every term, the aggregate as the run's engine computes it
  (`fuzzynav.fuzzy.aggregate.output_set`: the board's elements and integer grades in board
  mode; the float engine's implication, aggregation and samples, `AGGREGATE_SAMPLES` points
  where it integrates exactly; empty for a Takagi-Sugeno output), the crisp
  value (the engine's: ``heading`` after ``relative_to``) and whether it took its default;
- the readings the navigator held and the estimate it saw (the row before), and
  ``matches_run``: whether the outputs equal the recorded ``out_*`` (false: the rule base
  file changed since the run, or another rule base or mode was given).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.aggregate import output_set
from fuzzynav.sim.navsummary import rule_blocks
from fuzzynav.sim.rundir import RunRecord, load_run, require_navigation, run_rulebase

if TYPE_CHECKING:
    from fuzzynav.fuzzy.model import Mode, RuleBase
    from fuzzynav.fuzzy.result import InferenceResult

__all__ = ["AGGREGATE_SAMPLES", "Explanation", "InputGrades", "OutputAggregate", "explain"]

AGGREGATE_SAMPLES = 401


@dataclass(frozen=True)
class InputGrades:
    name: str
    value: float            # as given to the engine (file units)
    clipped: bool
    lo: float
    hi: float
    grades: dict[str, float]


@dataclass(frozen=True)
class OutputAggregate:
    name: str
    value: float            # the crisp output (file units, after relative_to)
    offset: float           # what relative_to added (0 without it)
    no_rule: bool
    lo: float
    hi: float
    activation: dict[str, float]
    x: FloatArray = field(repr=False)
    aggregate: FloatArray = field(repr=False)


@dataclass(frozen=True)
class Explanation:
    """The inference of trace row ``row`` (module docstring)."""

    time_s: float
    row: int
    rulebase: str
    mode: Mode
    inputs: tuple[InputGrades, ...]
    fired: tuple[tuple[int, float, str], ...]
    outputs: tuple[OutputAggregate, ...]
    readings_m: FloatArray
    estimate: tuple[float, float, float]
    matches_run: bool
    blocks: dict[str, float] = field(default_factory=dict)     # block: strongest firing
    block_of: dict[int, str] = field(default_factory=dict)     # rule: its block

    def block(self, rule: int) -> str | None:
        """The block of ``rule``, None without named blocks."""
        return self.block_of.get(rule)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (no arrays but the readings)."""
        return {
            "time_s": self.time_s, "row": self.row, "rulebase": self.rulebase,
            "mode": self.mode.value, "matches_run": self.matches_run,
            "inputs": [{"name": i.name, "value": i.value, "clipped": i.clipped,
                        "grades": i.grades} for i in self.inputs],
            "fired": [{"rule": r, "strength": s, "text": t,
                       **({"block": self.block_of[r]} if self.block_of else {})}
                      for r, s, t in self.fired],
            **({"blocks": self.blocks} if self.blocks else {}),
            "outputs": [{"name": o.name, "value": o.value, "no_rule": o.no_rule,
                         "activation": o.activation} for o in self.outputs],
            "readings_m": [None if np.isnan(v) else float(v) for v in self.readings_m],
            "estimate": {"x_m": self.estimate[0], "y_m": self.estimate[1],
                         "psi_rad": self.estimate[2]},
        }


def explain(run: str | Path, time_s: float, *, rulebase: str | Path | RuleBase | None = None,
            mode: Mode | str | None = None) -> Explanation:
    """The inference of ``run`` nearest ``time_s`` (module docstring)."""
    record = require_navigation(load_run(run))
    row = _nearest_inference(record, time_s)
    rb = run_rulebase(record, rulebase)
    engine = rb.engine(mode if mode is not None else record.get("mode"))
    names = [f"in_{n}" for n in engine.input_names]
    outs = [f"out_{n}" for n in engine.output_names]
    missing = [n for n in (*names, *outs) if not record.has(n)]
    if missing:
        raise ParameterError(f"{record.trace_file}: the rule base '{rb.name}' has inputs or "
                             f"outputs the run did not record: {', '.join(missing)}")
    sonar = [n for n in record.names if n.startswith("sonar_") and n.endswith("_m")]
    cols = record.columns(["time_s", *names, *outs, *sonar, "est_x_m", "est_y_m",
                           "est_psi_rad"])
    values = [float(cols[n][row]) for n in names]
    result = engine.infer_row(values)
    matches = all(result.outputs[n] == float(cols[f"out_{n}"][row]) for n in engine.output_names)
    texts = engine.compiled.rule_texts
    fired = result.fired_rules()
    by_name = dict(zip(engine.input_names, values, strict=True))
    seen = row - 1
    return Explanation(
        time_s=float(cols["time_s"][row]), row=row, rulebase=rb.name, mode=engine.mode,
        inputs=tuple(_input(rb, n, v) for n, v in zip(engine.input_names, values, strict=True)),
        fired=tuple((r, s, texts[r]) for r, s in fired),
        outputs=tuple(_output(rb, engine.mode, n, result, by_name) for n in engine.output_names),
        readings_m=np.array([float(cols[n][seen]) for n in sonar]),
        estimate=(float(cols["est_x_m"][seen]), float(cols["est_y_m"][seen]),
                  float(cols["est_psi_rad"][seen])),
        matches_run=matches, **_blocks(rb, fired))


def _blocks(rb: RuleBase, fired: list[tuple[int, float]]) -> dict[str, Any]:
    """``blocks`` and ``block_of`` of `Explanation` (empty without named blocks)."""
    named = rule_blocks(rb)
    if named is None:
        return {}
    block_of = {r: name for name, rules in named.items() for r in rules}
    strongest = dict.fromkeys(named, 0.0)
    for r, strength in fired:
        strongest[block_of[r]] = max(strongest[block_of[r]], strength)
    return {"blocks": strongest, "block_of": block_of}


def _nearest_inference(record: RunRecord, time_s: float) -> int:
    cols = record.columns(["time_s", "inference"])
    t, rows = cols["time_s"], np.flatnonzero(cols["inference"])
    if not len(rows):
        raise ParameterError(f"{record.trace_file}: the rule base never ran in this run")
    if not np.isfinite(time_s) or not t[0] <= time_s <= t[-1]:
        raise ParameterError(f"--time {time_s:g} s is outside the run: it lasted "
                             f"{t[0]:g} .. {t[-1]:g} s (inferences from {t[rows[0]]:g} s)")
    return int(rows[np.argmin(np.abs(t[rows] - time_s))])


def _input(rb: RuleBase, name: str, value: float) -> InputGrades:
    var = rb.inputs[name]
    x = min(max(value, var.lo), var.hi)
    grades = {term: float(np.asarray(mf(x))) for term, mf in var.terms.items()}
    return InputGrades(name, value, x != value, var.lo, var.hi, grades)


def _output(rb: RuleBase, mode: Mode, name: str, result: InferenceResult,
            values: dict[str, float]) -> OutputAggregate:
    var = rb.outputs[name]
    value, no_rule = result.outputs[name], name in result.no_rule_fired
    activation = result.activation[name]
    offset = values[var.relative_to] if var.relative_to else 0.0
    x, agg = output_set(rb, mode, name, activation, AGGREGATE_SAMPLES)
    return OutputAggregate(name, value, offset, no_rule, var.lo, var.hi, dict(activation), x,
                           agg)
