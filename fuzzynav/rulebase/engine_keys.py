"""The float engine's keys of a rule-base file: operators, rule blocks, output settings.

Kept beside the loader (which calls these): ``engine`` gives the default operators,
``rules`` is a list (one block) or named blocks each overriding some operators, and an
output names its defuzzifier, resolution, aggregation and lock-previous. The schema has
checked types and names of choices already; here names become enums (aliases resolved) and
the meaning a schema cannot state is checked: which terms a defuzzifier can use, which role
a term plays (Takagi-Sugeno consequent or membership function) and what a function reads.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

from fuzzynav.errors import ParameterError, did_you_mean
from fuzzynav.fuzzy.membership import MONOTONIC, Constant, Function, Linear, OutputTerm
from fuzzynav.fuzzy.model import Defuzzifier, Operators, OutputVariable, Rule, RuleBlock
from fuzzynav.fuzzy.operators import ALIASES, Activation, SNorm, TNorm
from fuzzynav.rulebase.rules import RuleChecker
from fuzzynav.yamlsource import KeyPath

__all__ = ["check_role", "linear_term", "operators_from", "output_settings",
           "output_term_problems", "read_rules", "weighted"]

_T_KEYS = ("conjunction", "implication")
_S_KEYS = ("disjunction", "aggregation")


def norm(name: str, kind: type[TNorm] | type[SNorm]) -> TNorm | SNorm:
    """An operator by its file name or an alias (``min``, ``probor``...)."""
    return kind(ALIASES.get(name, name))


def operators_from(spec: Mapping[str, Any], base: Operators) -> Operators:
    """``base`` with the operator keys of ``spec`` (schema-checked) applied."""
    changes: dict[str, Any] = {}
    for key in _T_KEYS:
        if key in spec:
            changes[key] = norm(spec[key], TNorm)
    for key in _S_KEYS:
        if key in spec:
            changes[key] = norm(spec[key], SNorm)
    if "activation" in spec:
        changes["activation"] = Activation(spec["activation"])
    if "threshold" in spec:
        changes["threshold"] = float(spec["threshold"])
    return replace(base, **changes)


def read_rules(data: Any, checker: RuleChecker, broken: Callable[[KeyPath], bool],
               defaults: Operators, check_name: Callable[[KeyPath, str], None]
               ) -> tuple[tuple[Rule, ...], tuple[RuleBlock, ...]]:
    """The rules of a file, and its blocks when ``rules`` names them."""
    if not isinstance(data, dict):
        return checker.check(data, broken), ()
    blocks = []
    for name, spec in data.items():
        path: KeyPath = ("rules", name)
        check_name(path, "a rule block")
        if not isinstance(spec, dict) or broken(path):
            continue
        rules = checker.check(spec.get("rules"), broken, (*path, "rules"))
        blocks.append(RuleBlock(str(name), rules, operators_from(spec, defaults),
                                str(spec.get("description", ""))))
    return tuple(r for b in blocks for r in b.rules), tuple(blocks)


def output_settings(spec: Mapping[str, Any]) -> dict[str, Any]:
    """The OutputVariable keyword arguments of an output's float-engine keys."""
    out: dict[str, Any] = {}
    if "defuzzifier" in spec:
        out["defuzzifier"] = Defuzzifier(spec["defuzzifier"])
    if "resolution" in spec:
        out["resolution"] = int(spec["resolution"])
    if "aggregation" in spec:
        out["aggregation"] = norm(spec["aggregation"], SNorm)
    if "lock_previous" in spec:
        out["lock_previous"] = bool(spec["lock_previous"])
    return out


def output_term_problems(out: OutputVariable) -> list[tuple[KeyPath, str]]:
    """Terms the output's defuzzifier cannot use, as (path inside the output, message)."""
    problems: list[tuple[KeyPath, str]] = []
    for name, term in out.terms.items():
        sugeno = isinstance(term, Constant | Linear) or (
            isinstance(term, Function) and out.defuzzifier.weighted)
        if out.defuzzifier.weighted and not (sugeno or isinstance(term, MONOTONIC)):
            problems.append((("terms", name), f"a {term.kind.replace('_', ' ')} term cannot "
                             f"give a crisp value to {out.defuzzifier.value}: expected "
                             "constant, linear, function (Takagi-Sugeno) or a monotonic term "
                             "(ramp, sigmoid, s_shape, z_shape, concave: Tsukamoto)"))
        elif sugeno and not out.defuzzifier.weighted:
            problems.append((("terms", name), f"a {term.kind} term is a Takagi-Sugeno "
                             f"consequent: it needs defuzzifier weighted_average or "
                             f"weighted_sum, not {out.defuzzifier.value}"))
    return problems


def weighted(spec: Mapping[str, Any]) -> bool:
    """Does an output's spec name a weighted defuzzifier (its terms give crisp values)?"""
    return spec.get("defuzzifier") in ("weighted_average", "weighted_sum")


def check_role(term: OutputTerm, on_output: bool, is_weighted: bool,
                readable: tuple[list[str], list[str]]) -> bool:
    """Is ``term`` a Takagi-Sugeno consequent? Refuses one on an input, and a function that
    reads names it cannot (a membership function reads only x; a weighted output's
    function reads the inputs and the outputs before it, fuzzylite's order)."""
    inputs, earlier = readable
    sugeno = isinstance(term, Constant | Linear) or (
        on_output and is_weighted and isinstance(term, Function))
    if sugeno and not on_output:
        raise ParameterError(f"{term.kind}: a Takagi-Sugeno consequent belongs to an output; "
                             "an input's terms are membership functions")
    if isinstance(term, Function):
        allowed = {*inputs, *earlier} if sugeno else {"x"}
        extra = sorted(term.names - allowed)
        if extra:
            what = (f"the inputs ({', '.join(inputs)}) and the outputs before it"
                    if sugeno else "x (the value)")
            raise ParameterError(f"function: unknown variable '{extra[0]}'"
                                 f"{did_you_mean(extra[0], allowed)}; it may read {what}")
    return sugeno


def linear_term(params: Any, inputs: list[str]) -> Linear:
    if isinstance(params, dict):
        coefficients = params.get("coefficients", {})
        unknown = [n for n in coefficients if n not in inputs]
        if unknown:
            raise ParameterError(f"linear: unknown input '{unknown[0]}'"
                                 f"{did_you_mean(unknown[0], inputs)}; expected inputs of "
                                 f"this rule base: {', '.join(inputs)}")
        return Linear(tuple((str(n), float(c)) for n, c in coefficients.items()),
                      float(params.get("constant", 0.0)))
    if len(params) not in (len(inputs), len(inputs) + 1):
        raise ParameterError(f"linear: expected {len(inputs) + 1} numbers (a coefficient for "
                             f"each input: {', '.join(inputs)}; then the constant), but got "
                             f"{len(params)}")
    constant = float(params[len(inputs)]) if len(params) > len(inputs) else 0.0
    return Linear(tuple((n, float(c)) for n, c in zip(inputs, params, strict=False)), constant)
