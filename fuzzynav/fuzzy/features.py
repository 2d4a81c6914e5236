"""What of a rule base only float mode can run (the chip is max-min Mamdani, SPEC 5).

`float_only` lists every such use with where it stands in a rule-base file (a key path), so
that board mode refuses a rule base with every reason at once, located, and the engine knows
which float path to take: the max-min fast path when the list is empty, the general one
otherwise. (Float resolution and integration are host settings: both paths honour them.)
"""

from __future__ import annotations

from fuzzynav.fuzzy.membership import Constant, Function, Linear
from fuzzynav.fuzzy.model import And, Defuzzifier, Expr, Is, Operators, Or, RuleBase

__all__ = ["float_only"]

KeyPath = tuple[str | int, ...]
_CHIP = Operators()


def float_only(rb: RuleBase) -> list[tuple[KeyPath, str]]:
    """(key path, what) for every float-only feature ``rb`` uses, in file order."""
    reasons: list[tuple[KeyPath, str]] = []
    outputs = set(rb.outputs)
    start = 0
    for block in rb.rule_blocks:
        base: KeyPath = ("rules", block.name) if rb.blocks else ("engine",)
        for key in ("conjunction", "disjunction", "implication", "aggregation"):
            value, chip = getattr(block.operators, key), getattr(_CHIP, key)
            if value != chip:
                reasons.append(((*base, key), f"use {key} {value.value} (the chip computes "
                                              f"{chip.value} only)"))
        if block.operators.threshold:
            reasons.append(((*base, "threshold"), "use an activation threshold (the chip "
                                                  "fires every nonzero grade)"))
        for r, rule in enumerate(block.rules):
            path: KeyPath = (*base, "rules", r) if rb.blocks else ("rules", start + r)
            reasons += [(path, why) for why in _antecedent(rule.antecedent, outputs)]
            reasons += [(path, f"apply the hedge '{' '.join(h.value for h in c.hedges)}' to "
                               f"a consequent (in '{c.variable} is ...')")
                        for c in rule.consequents if c.hedges]
        start += len(block.rules)
    for name, out in rb.outputs.items():
        if out.defuzzifier is not Defuzzifier.CENTROID:
            reasons.append((("outputs", name, "defuzzifier"), f"defuzzify by "
                            f"{out.defuzzifier.value} (the host computes the centroid)"))
        if out.aggregation is not None and out.aggregation != _CHIP.aggregation:
            reasons.append((("outputs", name, "aggregation"), f"aggregate by "
                            f"{out.aggregation.value} (the chip takes the max)"))
        for term, mf in out.terms.items():
            if isinstance(mf, Constant | Linear) or (isinstance(mf, Function)
                                                     and mf.names - {"x"}):
                reasons.append((("outputs", name, "terms", term), f"hold a {mf.kind} "
                                "Takagi-Sugeno consequent (the chip's outputs are fuzzy sets)"))
    return reasons


def _antecedent(expr: Expr, outputs: set[str]) -> list[str]:
    if isinstance(expr, And | Or):
        return [why for op in expr.operands for why in _antecedent(op, outputs)]
    assert isinstance(expr, Is)
    found = []
    if expr.hedges:
        words = " ".join(h.value for h in expr.hedges)
        found.append(f"apply the hedge '{words}' (in '{expr.variable} is ...'; the chip has "
                     "no hedges)")
    if expr.variable in outputs:
        found.append(f"test the output '{expr.variable}' in an antecedent (a chained engine; "
                     "the chip's outputs leave the chip)")
    return found
