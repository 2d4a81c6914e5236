"""Our own YAML rule-base format, written from a `RuleBase` (reading is the loader's).

The text is in the canonical form of `fuzzynav.rulebase.fmt` (``fuzzynav fmt`` leaves it
unchanged), after optional comment lines (``header``).
"""

from __future__ import annotations

from typing import Any

from ruamel.yaml.comments import CommentedMap, CommentedSeq

from fuzzynav.fuzzy.membership import Gaussian, Linear, OutputTerm, Points
from fuzzynav.fuzzy.model import (
    BoardConfig,
    Defuzzifier,
    InputVariable,
    Integration,
    Operators,
    OutputVariable,
    RuleBase,
    SourceKind,
)
from fuzzynav.rulebase.fmt import dump_canonical, format_text, rule_text

__all__ = ["write_yaml"]


def _number(value: float) -> int | float:
    return int(value) if float(value).is_integer() and abs(value) < 1e15 else float(value)


def _flow(items: list[Any]) -> CommentedSeq:
    seq = CommentedSeq(items)
    seq.fa.set_flow_style()
    return seq


def _map(**items: Any) -> CommentedMap:
    out = CommentedMap(items)
    out.fa.set_flow_style()
    return out


def _term(mf: OutputTerm) -> CommentedMap:
    if isinstance(mf, Gaussian):
        return _map(gaussian=_map(mean=_number(mf.mean), sigma=_number(mf.sigma)))
    if isinstance(mf, Points):
        return _map(points=_flow([_flow([_number(x), _number(m)])
                                  for x, m in zip(mf.xs, mf.mus, strict=True)]))
    if isinstance(mf, Linear):
        return _map(linear=_map(coefficients=_map(**{n: _number(c) for n, c in mf.coefficients}),
                                constant=_number(mf.constant)))
    params = mf.params()
    if isinstance(params, list):
        return _map(**{mf.kind: _flow([_number(v) for v in params])})
    return _map(**{mf.kind: _number(params) if isinstance(params, float) else params})


def _source(v: InputVariable) -> Any:
    src = v.source
    if src.kind is SourceKind.SONAR:
        return _map(sonar=_flow(list(src.sonar_indices)), reduce=src.reduce.value)
    if src.kind is SourceKind.PREVIOUS:
        return _map(previous=src.previous)
    return src.kind.value


def _variable(v: Any, extra: dict[str, Any]) -> CommentedMap:
    out = CommentedMap()
    out["range"] = _flow([_number(v.lo), _number(v.hi)])
    out.update(extra)
    out["terms"] = CommentedMap((t, _term(mf)) for t, mf in v.terms.items())
    return out


def _operators(ops: Operators, base: Operators) -> dict[str, Any]:
    """The operator keys where ``ops`` differs from ``base``."""
    out: dict[str, Any] = {}
    for key in ("conjunction", "disjunction", "implication", "aggregation", "activation",
                "threshold"):
        value = getattr(ops, key)
        if value != getattr(base, key):
            out[key] = value if isinstance(value, float) else value.value
    return out


def _engine_extra(rb: RuleBase) -> dict[str, Any]:
    extra = _operators(rb.operators, Operators())
    if rb.integration is not Integration.EXACT:
        extra["integration"] = rb.integration.value
    return extra


def _output_extra(o: OutputVariable) -> dict[str, Any]:
    extra: dict[str, Any] = {}
    if o.defuzzifier is not Defuzzifier.CENTROID:
        extra["defuzzifier"] = o.defuzzifier.value
    if o.resolution is not None:
        extra["resolution"] = o.resolution
    if o.aggregation is not None:
        extra["aggregation"] = o.aggregation.value
    if o.lock_previous:
        extra["lock_previous"] = True
    return extra


def write_yaml(rb: RuleBase, header: str = "") -> str:
    """The rule base as a YAML file (canonical form), ``header`` as comments on top."""
    data = CommentedMap()
    data["name"] = rb.name
    if rb.description:
        data["description"] = rb.description
    data["engine"] = _map(mode=rb.mode.value, resolution=rb.resolution,
                          **_engine_extra(rb))
    if rb.board != BoardConfig():
        b = rb.board
        data["board"] = _map(elements=b.elements, grade_bits=b.grade_bits,
                             rules_per_chip=b.rules_per_chip, inputs_per_chip=b.inputs_per_chip,
                             outputs_per_chip=b.outputs_per_chip, chips=b.chips)
    data["inputs"] = CommentedMap(
        (n, _variable(v, {} if v.source.kind is SourceKind.NAMED else {"source": _source(v)}))
        for n, v in rb.inputs.items())
    data["outputs"] = CommentedMap(
        (n, _variable(o, {"default": _number(o.default),
                          **({"relative_to": o.relative_to} if o.relative_to else {}),
                          **_output_extra(o)}))
        for n, o in rb.outputs.items())
    if rb.blocks:
        data["rules"] = CommentedMap(
            (b.name, CommentedMap([*(("description", b.description) for _ in [0]
                                     if b.description),
                                   *_operators(b.operators, rb.operators).items(),
                                   ("rules", CommentedSeq(rule_text(r) for r in b.rules))]))
            for b in rb.blocks)
    else:
        data["rules"] = CommentedSeq(rule_text(r) for r in rb.rules)
    comments = "".join(f"# {line}".rstrip() + "\n" for line in header.splitlines())
    text = comments + dump_canonical(data)
    return format_text(text, f"<{rb.name}>")
