"""What ``fuzzynav check`` says about a rule base that loads: board fit and warnings.

Loading already refused everything that is wrong. Here are the things that are legal but
likely unintended (warnings: unused names, an angular output that averages across
±180°), and whether the rule base fits the emulated board, which is an error only when
the file asks for board mode.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

from fuzzynav.errors import BoardCapacityError, Problem
from fuzzynav.fuzzy.features import float_only
from fuzzynav.fuzzy.model import And, Expr, Is, Mode, Or, OutputVariable, RuleBase
from fuzzynav.yamlsource import Document, KeyPath, dotted

__all__ = ["board_problems", "rulebase_warnings"]

WARNING = "warning: "
_FULL_TURN_DEG = 360.0
_RULE_NUMBER = re.compile(r"^rule (\d+) ")   # how the engine names a rule in a violation


def board_problems(rb: RuleBase, doc: Document | None = None) -> list[Problem]:
    """Why ``rb`` does not fit its board, one problem per violation, at the rule when one
    is named: errors when the rule base runs in board mode, warnings in float mode. A rule
    base using float-only features gets one warning at each (the loader has refused them
    already where the file's mode is board)."""
    features = float_only(rb)
    if features:
        return [_problem(rb, doc, path, f"{WARNING}float mode only: board mode cannot {why}")
                for path, why in features]
    try:
        rb.engine(Mode.BOARD)
    except BoardCapacityError as exc:
        prefix = "" if rb.mode is Mode.BOARD else WARNING
        suffix = "" if rb.mode is Mode.BOARD else " (float mode only)"
        found = []
        for violation in exc.violations:
            rule = _RULE_NUMBER.match(violation)
            path: KeyPath = ("rules", int(rule.group(1))) if rule else ("board", "chips")
            found.append(_problem(rb, doc, path, f"{prefix}does not fit the fuzzy board: "
                                                 f"{violation}{suffix}"))
        return found
    return []


def rulebase_warnings(rb: RuleBase, doc: Document | None = None) -> list[Problem]:
    """Legal but suspicious things in ``rb``, as problems whose message starts 'warning:'."""
    tested: set[tuple[str, str]] = set()
    for rule in rb.rules:
        tested.update((leaf.variable, leaf.term) for leaf in _leaves(rule.antecedent))
    found = [_problem(rb, doc, ("outputs", o.name), WARNING + text)
             for o in rb.outputs.values() if (text := _wraparound(o))]
    set_terms = {(c.variable, c.term) for rule in rb.rules for c in rule.consequents}
    for section, variables, used, verb in (("inputs", rb.inputs, tested, "tested"),
                                           ("outputs", rb.outputs, set_terms, "set")):
        for name, variable in variables.items():
            if not any(v == name for v, _ in used):
                role = section[:-1]
                found.append(_problem(rb, doc, (section, name),
                                      f"{WARNING}{role} '{name}' is {verb} by no rule"
                                      + (": it always takes its default"
                                         if section == "outputs" else ""), at_key=True))
                continue
            found.extend(
                _problem(rb, doc, (section, name, "terms", term),
                         f"{WARNING}term '{term}' of {section[:-1]} '{name}' is used by no rule",
                         at_key=True)
                for term in variable.terms if (name, term) not in used)
    return found


def _wraparound(output: OutputVariable) -> str:
    """Why centroid may average across ±180° on ``output`` ("" when it cannot)."""
    if output.relative_to is not None or output.hi - output.lo < _FULL_TURN_DEG - 1e-9:
        return ""
    at_lo = [t for t, mf in output.terms.items() if mf.scalar(output.lo) > 0.0]
    at_hi = [t for t, mf in output.terms.items() if mf.scalar(output.hi) > 0.0]
    if not (at_lo and at_hi):
        return ""
    return (f"output '{output.name}' spans a full turn with terms at both ends "
            f"({at_lo[0]} at {output.lo:g}, {at_hi[0]} at {output.hi:g}); if it is an angle, "
            "centroid averages across +-180 deg (both ends together give about 0): declare "
            "it relative_to an input and keep its range inside (-180, 180)")


def _leaves(expr: Expr) -> Iterator[Is]:
    if isinstance(expr, Is):
        yield expr
    elif isinstance(expr, And | Or):
        for operand in expr.operands:
            yield from _leaves(operand)


def _problem(rb: RuleBase, doc: Document | None, path: KeyPath, message: str, *,
             at_key: bool = False) -> Problem:
    if doc is not None:
        return doc.problem(path, message, at_key=at_key)
    return Problem(rb.file or rb.name, None, None, dotted(path), message)
