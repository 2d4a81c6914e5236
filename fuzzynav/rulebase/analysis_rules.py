"""The static part of `fuzzynav.rulebase.analysis`: what the rules say, without a grid.

All of it works on the compiled form (`CompiledRuleBase`): every antecedent as a set of
conjunctions of literals (its disjunctive normal form), so that ``a and b`` and ``b and a``
are the same antecedent.

* conflicts: two rules with the same antecedent that set one output to different terms;
* redundant rules: a rule none of whose consequents changes any output, because for each
  another rule concludes the same term at least as strongly *everywhere*: each of its
  conjunctions contains all literals of one of the other rule's conjunctions (min over more
  literals is never larger) and its weight is not larger. Exact in both arithmetics: max
  aggregation ignores a contribution that another one dominates;
* rules that can never fire, in float mode (exact for piecewise linear membership: a
  conjunction's literals on one input are sampled at every breakpoint and between them) and
  on the board (the tabulated grades over all elements, and the weight's rounding);
* board fit: chips needed, chip rules per chip, what does not fit.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.fuzzy.compile import CompiledRuleBase
from fuzzynav.fuzzy.membership import Gaussian, MembershipFunction, Points, Trapezoid, Triangle
from fuzzynav.fuzzy.model import Expr, Is, RuleBase
from fuzzynav.fuzzy.placement import Placement, board_capacity_problems, place_rules

__all__ = ["BoardFit", "Conflict", "DeadRule", "Redundancy", "Unused", "board_fit",
           "conflicts", "dead_rules", "redundancies", "unused"]

_Conj = tuple[int, ...]


@dataclass(frozen=True)
class Conflict:
    """Rules ``rules`` have the same antecedent and set ``output`` to ``terms``."""

    rules: tuple[int, int]
    output: str
    terms: tuple[str, str]


@dataclass(frozen=True)
class Redundancy:
    """Rule ``rule`` changes no output: rules ``by`` dominate each of its consequents."""

    rule: int
    by: tuple[int, ...]
    reason: str            # "duplicate" (same antecedent) or "subsumed"


@dataclass(frozen=True)
class DeadRule:
    """Rule ``rule`` can never fire in ``modes`` ("float", "board"), and why."""

    rule: int
    modes: tuple[str, ...]
    reason: str


@dataclass(frozen=True)
class Unused:
    """Names no rule uses: (variable, term) pairs, and whole variables."""

    input_terms: tuple[tuple[str, str], ...]
    output_terms: tuple[tuple[str, str], ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]


@dataclass(frozen=True)
class BoardFit:
    """How the rule base sits on its board (chip rules: rules after expanding OR)."""

    fits: bool
    chips: int                         # chips the board has
    rules_per_chip: int
    inputs_per_chip: int
    outputs_per_chip: int
    chip_rules: int
    chips_needed: int
    per_chip: tuple[int, ...]          # rule slots on each chip needed, in order
    overflow_rules: tuple[int, ...]    # rules with a slot on a chip beyond the board's
    problems: tuple[str, ...]          # what does not fit, and by how much
    placement: Placement               # which rules on which chip, with its ports
    port_names: tuple[tuple[str, ...], tuple[str, ...]]    # input and output names

    def placement_dict(self) -> list[dict[str, Any]]:
        """JSON-ready placement: per chip its ports (names) and rule slots."""
        names_in, names_out = self.port_names
        return [{"chip": k, "inputs": [names_in[i] for i in chip.inputs],
                 "outputs": [names_out[o] for o in chip.outputs],
                 "rules": [{"rule": s.rule, "outputs": [names_out[o] for o in s.outputs]}
                           for s in chip.rules]}
                for k, chip in enumerate(self.placement.chips)]


def _antecedent(compiled: CompiledRuleBase, r: int) -> frozenset[_Conj]:
    return frozenset(compiled.chip_rules[c] for c in compiled.rule_chips[r])


def conflicts(compiled: CompiledRuleBase) -> list[Conflict]:
    """Pairs of rules with the same antecedent that set an output to different terms."""
    by_antecedent: dict[frozenset[_Conj], list[int]] = {}
    for r in range(len(compiled.rule_chips)):
        by_antecedent.setdefault(_antecedent(compiled, r), []).append(r)
    found = []
    for rules in by_antecedent.values():
        for k, a in enumerate(rules):
            for b in rules[k + 1:]:
                sets_b = dict(compiled.rule_consequents[b])
                for o, t in compiled.rule_consequents[a]:
                    if o in sets_b and sets_b[o] != t:
                        terms = compiled.output_terms[o]
                        found.append(Conflict((a, b), compiled.output_names[o],
                                              (terms[t], terms[sets_b[o]])))
    return sorted(found, key=lambda c: c.rules)


def _dominates(compiled: CompiledRuleBase, a: int, b: int) -> bool:
    """Is rule a's firing >= rule b's everywhere (weights included)?"""
    if compiled.rule_weights[a] < compiled.rule_weights[b]:
        return False
    ants = [set(compiled.chip_rules[c]) for c in compiled.rule_chips[a]]
    return all(any(ca <= set(compiled.chip_rules[c]) for ca in ants)
               for c in compiled.rule_chips[b])


def redundancies(compiled: CompiledRuleBase) -> list[Redundancy]:
    """Rules that change no output, each with the rules that make it so."""
    n = len(compiled.rule_chips)
    found = []
    for b in range(n):
        by: list[int] = []
        for cons in compiled.rule_consequents[b]:
            winners = [a for a in range(n) if a != b and cons in compiled.rule_consequents[a]
                       and _dominates(compiled, a, b)
                       and (a < b or not _dominates(compiled, b, a))]
            if not winners:
                break
            by.append(winners[0])
        else:
            same = all(_antecedent(compiled, a) == _antecedent(compiled, b) for a in by)
            found.append(Redundancy(b, tuple(sorted(set(by))), "duplicate" if same
                                    else "subsumed"))
    return found


def unused(rb: RuleBase) -> Unused:
    """Terms and variables that no rule uses."""
    tested = {(leaf.variable, leaf.term) for rule in rb.rules
              for leaf in _leaves(rule.antecedent)}
    set_terms = {(c.variable, c.term) for rule in rb.rules for c in rule.consequents}
    return Unused(
        input_terms=tuple((v, t) for v, var in rb.inputs.items() for t in var.terms
                          if (v, t) not in tested),
        output_terms=tuple((v, t) for v, var in rb.outputs.items() for t in var.terms
                           if (v, t) not in set_terms),
        inputs=tuple(v for v in rb.inputs if not any(name == v for name, _ in tested)),
        outputs=tuple(v for v in rb.outputs if not any(name == v for name, _ in set_terms)))


def _leaves(expr: Expr) -> Iterator[Is]:
    if isinstance(expr, Is):
        yield expr
    else:
        for operand in expr.operands:
            yield from _leaves(operand)


def _samples(mfs: Sequence[MembershipFunction], lo: float, hi: float) -> FloatArray:
    """Every breakpoint inside [lo, hi], the ends, and the midpoints between them: where
    a piecewise linear function is positive somewhere, it is positive at one of these."""
    points = {lo, hi}
    for mf in mfs:
        if isinstance(mf, Gaussian):
            points.add(mf.mean)
        elif isinstance(mf, Points):
            points.update(mf.xs)
        elif isinstance(mf, Triangle):
            points.update((mf.a, mf.b, mf.c))
        elif isinstance(mf, Trapezoid):
            points.update((mf.a, mf.b, mf.c, mf.d))
    xs = np.array(sorted(p for p in points if lo <= p <= hi))
    return np.sort(np.concatenate([xs, 0.5 * (xs[1:] + xs[:-1])]))


def _conj_max(rb: RuleBase, compiled: CompiledRuleBase, conj: _Conj,
              board: bool) -> tuple[float, str]:
    """The strongest value of a conjunction anywhere (board: a grade), and on zero the
    input where its literals never overlap."""
    inputs = list(rb.inputs.values())
    by_input: dict[int, list[int]] = {}
    for lit in conj:
        by_input.setdefault(compiled.literal_input[lit], []).append(lit)
    best = math.inf
    for i, lits in by_input.items():
        var = inputs[i]
        mfs = [var.terms[compiled.input_terms[i][compiled.literal_term[lit]]] for lit in lits]
        if board:
            xs = np.linspace(var.lo, var.hi, rb.board.elements)
            top = rb.board.max_grade
            grades = [np.clip(np.floor(mf(xs) * top + 0.5), 0, top) for mf in mfs]
            rows = [top - g if compiled.literal_negated[lit] else g
                    for g, lit in zip(grades, lits, strict=True)]
        else:
            xs = _samples(mfs, var.lo, var.hi)
            rows = [1.0 - mf(xs) if compiled.literal_negated[lit] else mf(xs)
                    for mf, lit in zip(mfs, lits, strict=True)]
        value = float(np.min(rows, axis=0).max())
        if value <= 0.0:
            return 0.0, " and ".join(compiled.literal_text(lit) for lit in lits)
        best = min(best, value)
    return best, ""


def _rule_best(rb: RuleBase, compiled: CompiledRuleBase, r: int, board: bool
               ) -> tuple[float, str]:
    """Rule r's strongest firing anywhere (board: a grade), and why it is 0 when it is."""
    best, reason = 0.0, ""
    for c in compiled.rule_chips[r]:
        value, why = _conj_max(rb, compiled, compiled.chip_rules[c], board)
        best, reason = max(best, value), reason or why
    if best <= 0.0:
        return 0.0, f"{reason} is 0 everywhere" + (" after board quantization" if board else "")
    weight = compiled.rule_weights[r]
    if board and math.floor(best * weight + 0.5) == 0:
        return 0.0, (f"its strongest grade {int(best)} times its weight {weight:g} "
                     "rounds to 0 on the board")
    return best, ""


def dead_rules(rb: RuleBase, compiled: CompiledRuleBase) -> list[DeadRule]:
    """Rules that can never fire, in float mode, on the board, or both."""
    found = []
    for r in range(len(compiled.rule_chips)):
        best_f, why_f = _rule_best(rb, compiled, r, board=False)
        best_b, why_b = _rule_best(rb, compiled, r, board=True)
        modes = tuple(m for m, best in (("float", best_f), ("board", best_b)) if best <= 0.0)
        if modes:
            found.append(DeadRule(r, modes, why_f or why_b))
    return found


def board_fit(rb: RuleBase, compiled: CompiledRuleBase) -> BoardFit:
    """Chips needed, rule slots per chip, and what does not fit the configured board."""
    board = rb.board
    placement = place_rules(compiled, board)
    overflow = sorted({slot.rule for chip in placement.chips[board.chips:] for slot in chip.rules})
    problems = board_capacity_problems(compiled, board, placement)
    return BoardFit(fits=not problems, chips=board.chips, rules_per_chip=board.rules_per_chip,
                    inputs_per_chip=board.inputs_per_chip,
                    outputs_per_chip=board.outputs_per_chip,
                    chip_rules=len(compiled.chip_rules), chips_needed=placement.chips_needed,
                    per_chip=tuple(len(c.rules) for c in placement.chips),
                    overflow_rules=tuple(overflow), problems=tuple(problems),
                    placement=placement,
                    port_names=(compiled.input_names, compiled.output_names))
