"""Wang-Mendel on a rule base's terms: grades in its arithmetic, rules that fit its board."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.fuzzy.model import And, Consequent, Is, Mode, Rule, RuleBase
from fuzzynav.learn.partition import memberships
from fuzzynav.learn.wangmendel import Conflict, LearntRule, wang_mendel

__all__ = ["GeneratedRules", "generate_rules"]


@dataclass(frozen=True)
class GeneratedRules:
    """The rules kept, the cells that conflicted, and the rules dropped to fit the board
    (the least supported), as rule text."""

    rules: tuple[Rule, ...]
    conflicts: tuple[str, ...]
    dropped: tuple[str, ...]
    supported_cells: int


def generate_rules(rb: RuleBase, x: FloatArray, y: FloatArray) -> GeneratedRules:
    """Wang-Mendel rules for ``rb``'s terms from inputs ``x`` and targets ``y`` (as the
    output terms see them: after ``relative_to``), graded in ``rb.mode``'s arithmetic."""
    grade_in = [memberships(x[:, k], name, rb) for k, name in enumerate(rb.inputs)]
    # the targets are examples, not engine inputs: their grades are the terms' own
    grade_out = [np.column_stack([mf(np.clip(y[:, k], v.lo, v.hi)) for mf in v.terms.values()])
                 for k, v in enumerate(rb.outputs.values())]
    learnt, conflicts = wang_mendel(grade_in, grade_out)
    kept, dropped = _fit_board(rb, learnt)
    rules = tuple(_rule(rb, r) for r in kept)
    return GeneratedRules(rules, tuple(_conflict_text(rb, c) for c in conflicts),
                          tuple(_text(rb, _rule(rb, r)) for r in dropped), len(learnt))


def _fit_board(rb: RuleBase, rules: list[LearntRule]
               ) -> tuple[list[LearntRule], list[LearntRule]]:
    """On the board, the best supported rules that its slots hold (in cell order)."""
    capacity = rb.board.rules_per_chip * rb.board.chips
    if rb.mode is not Mode.BOARD or len(rules) <= capacity:
        return rules, []
    ranked = sorted(range(len(rules)), key=lambda i: (-rules[i].support, i))
    keep = set(ranked[:capacity])
    return ([r for i, r in enumerate(rules) if i in keep],
            [r for i, r in enumerate(rules) if i not in keep])


def _rule(rb: RuleBase, r: LearntRule) -> Rule:
    ins = [(name, list(var.terms)) for name, var in rb.inputs.items()]
    outs = [(name, list(var.terms)) for name, var in rb.outputs.items()]
    literals = tuple(Is(name, terms[k]) for (name, terms), k in zip(ins, r.antecedent,
                                                                     strict=True))
    antecedent = literals[0] if len(literals) == 1 else And(literals)
    consequents = tuple(Consequent(name, terms[k]) for (name, terms), k in zip(
        outs, r.consequent, strict=True))
    return Rule(antecedent, consequents, round(r.weight, 2))


def _text(rb: RuleBase, rule: Rule) -> str:
    from fuzzynav.rulebase.fmt import rule_text

    return rule_text(rule)


def _conflict_text(rb: RuleBase, c: Conflict) -> str:
    """``if ... : turn_rate t1 2.5, t2 1.0 -> t1``: each output's votes by term."""
    ins = [(name, list(var.terms)) for name, var in rb.inputs.items()]
    cond = " and ".join(f"{n} is {terms[k]}" for (n, terms), k in zip(ins, c.antecedent,
                                                                      strict=True))
    parts = []
    for (name, var), votes, k in zip(rb.outputs.items(), c.votes, c.chosen, strict=True):
        names = list(var.terms)
        shown = ", ".join(f"{names[t]} {v:.3g}" for t, v in enumerate(votes) if v > 0)
        parts.append(f"{name} {shown} -> {names[k]}")
    return f"if {cond}: " + "; ".join(parts)
