"""Compile a `RuleBase` once: names to indices, rules to disjunctive normal form, board layout.

Every antecedent becomes a disjunction of *chip rules*: conjunctions of literals (``X is T`` or
``X is not T``). max/min form a distributive lattice, so evaluating the DNF gives exactly the
value of the tree; and because aggregation is a max, ``A or B -> C`` equals the two chip rules
``A -> C`` and ``B -> C``: that is how the board, which only takes the min over antecedents,
holds a rule with ``or``. Literals on the same variable inside one conjunction fold into one
membership table (the chip's memory holds any table), so a chip rule needs one input slot per
*distinct* variable.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from fuzzynav.errors import ParameterError, did_you_mean
from fuzzynav.fuzzy.model import And, Expr, Is, Or, RuleBase

__all__ = ["CompiledRuleBase", "compile_outline", "compile_rulebase"]

#: Refuse a single rule whose DNF would exceed this many conjunctions (nested or-of-ands).
MAX_DNF_TERMS = 4096

# A conjunction: literal ids, sorted, without repeats.
_Conjunction = tuple[int, ...]


@dataclass(frozen=True)
class CompiledRuleBase:
    """Index tables derived from a rule base (no arithmetic yet).

    Literal id ``l`` stands for ``(literal_input[l], literal_term[l], literal_negated[l])``;
    ids are grouped by input, in input order. ``chip_rules[c]`` is a conjunction of literal
    ids and belongs to rule ``chip_rule_owner[c]``; ``rule_chips[r]`` lists rule r's chip rules.
    """

    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    input_terms: tuple[tuple[str, ...], ...]      # term names per input
    output_terms: tuple[tuple[str, ...], ...]     # term names per output
    literal_input: tuple[int, ...]
    literal_term: tuple[int, ...]
    literal_negated: tuple[bool, ...]
    chip_rules: tuple[_Conjunction, ...]
    chip_rule_owner: tuple[int, ...]
    rule_chips: tuple[tuple[int, ...], ...]
    rule_weights: tuple[float, ...]
    rule_consequents: tuple[tuple[tuple[int, int], ...], ...]   # (output, term) per rule
    rule_texts: tuple[str, ...]
    relative_to: tuple[int | None, ...]                          # input index per output

    @property
    def n_literals(self) -> int:
        return len(self.literal_input)

    def literal_text(self, literal: int) -> str:
        i, t = self.literal_input[literal], self.literal_term[literal]
        neg = " not" if self.literal_negated[literal] else ""
        return f"{self.input_names[i]} is{neg} {self.input_terms[i][t]}"


class _LiteralTable:
    """Assigns literal ids; renumbered by input afterwards so ids group per input."""

    def __init__(self) -> None:
        self.ids: dict[tuple[int, int, bool], int] = {}

    def get(self, key: tuple[int, int, bool]) -> int:
        return self.ids.setdefault(key, len(self.ids))


def _resolve(names: dict[str, int], kind: str, name: str) -> int:
    if name not in names:
        raise ParameterError(
            f"unknown {kind} '{name}'{did_you_mean(name, names)}; "
            f"valid: {', '.join(sorted(names)) or '(none)'}")
    return names[name]


class _Compiler:
    def __init__(self, rb: RuleBase) -> None:
        self.rb = rb
        self.inputs = {n: k for k, n in enumerate(rb.inputs)}
        self.outputs = {n: k for k, n in enumerate(rb.outputs)}
        self.in_terms = [{t: k for k, t in enumerate(v.terms)} for v in rb.inputs.values()]
        self.out_terms = [{t: k for k, t in enumerate(v.terms)} for v in rb.outputs.values()]
        self.literals = _LiteralTable()

    def dnf(self, expr: Expr, rule: int) -> list[_Conjunction]:
        if isinstance(expr, Is):
            i = _resolve(self.inputs, "input", expr.variable)
            t = _resolve(self.in_terms[i], f"term of input '{expr.variable}'", expr.term)
            return [(self.literals.get((i, t, expr.negated)),)]
        parts = [self.dnf(op, rule) for op in expr.operands]
        if isinstance(expr, Or):
            return _unique([c for part in parts for c in part])
        if isinstance(expr, And):
            size = math.prod(len(p) for p in parts)
            if size > MAX_DNF_TERMS:
                raise ParameterError(
                    f"rule {rule}: its antecedent expands to {size} conjunctions "
                    f"(at most {MAX_DNF_TERMS}); split the rule")
            return _unique([tuple(sorted(set(itertools.chain(*combo))))
                            for combo in itertools.product(*parts)])
        raise ParameterError(f"rule {rule}: unknown antecedent node {expr!r}")

    def consequents(self, r: int) -> tuple[tuple[int, int], ...]:
        out: list[tuple[int, int]] = []
        for c in self.rb.rules[r].consequents:
            o = _resolve(self.outputs, "output", c.variable)
            out.append((o, _resolve(self.out_terms[o], f"term of output '{c.variable}'", c.term)))
        return tuple(out)


def _unique(conjunctions: list[_Conjunction]) -> list[_Conjunction]:
    return list(dict.fromkeys(conjunctions))


def _check_rulebase(rb: RuleBase, general: bool = False) -> None:
    """``general``: for the general float engine, where an input may have no terms (one
    that only Takagi-Sugeno consequents read)."""
    for kind, variables in (("input", rb.inputs), ("output", rb.outputs)):
        for name, var in variables.items():
            if not (math.isfinite(var.lo) and math.isfinite(var.hi) and var.lo < var.hi):
                raise ParameterError(f"{kind} '{name}': expected a range lo < hi, "
                                     f"but got [{var.lo}, {var.hi}]")
            if not var.terms and not (general and kind == "input"):
                raise ParameterError(f"{kind} '{name}': expected at least one term")
    if not rb.outputs:
        raise ParameterError("a rule base needs at least one output")
    for r, rule in enumerate(rb.rules):
        if not (0.0 < rule.weight <= 1.0):
            raise ParameterError(f"rule {r}: expected a weight in (0, 1], but got {rule.weight}")
        if not rule.consequents:
            raise ParameterError(f"rule {r}: expected at least one consequent")


def compile_rulebase(rb: RuleBase) -> CompiledRuleBase:
    """Resolve every name of ``rb`` to an index and expand every antecedent to DNF."""
    _check_rulebase(rb)
    comp = _Compiler(rb)
    raw = [comp.dnf(rule.antecedent, r) for r, rule in enumerate(rb.rules)]
    # Renumber literals so that ids are grouped by input (the arithmetics build per-input rows).
    keys = sorted(comp.literals.ids, key=lambda k: (k[0], k[2], k[1]))
    renumber = {comp.literals.ids[k]: new for new, k in enumerate(keys)}
    chip_rules: list[_Conjunction] = []
    owner: list[int] = []
    rule_chips: list[tuple[int, ...]] = []
    for r, conjunctions in enumerate(raw):
        first = len(chip_rules)
        chip_rules += [tuple(sorted(renumber[lit] for lit in c)) for c in conjunctions]
        owner += [r] * len(conjunctions)
        rule_chips.append(tuple(range(first, len(chip_rules))))
    outputs = list(rb.outputs.values())
    return CompiledRuleBase(
        input_names=tuple(rb.inputs), output_names=tuple(rb.outputs),
        input_terms=tuple(tuple(v.terms) for v in rb.inputs.values()),
        output_terms=tuple(tuple(v.terms) for v in outputs),
        literal_input=tuple(k[0] for k in keys), literal_term=tuple(k[1] for k in keys),
        literal_negated=tuple(k[2] for k in keys),
        chip_rules=tuple(chip_rules), chip_rule_owner=tuple(owner), rule_chips=tuple(rule_chips),
        rule_weights=tuple(rule.weight for rule in rb.rules),
        rule_consequents=tuple(comp.consequents(r) for r in range(len(rb.rules))),
        rule_texts=tuple(rule.text for rule in rb.rules),
        relative_to=tuple(None if o.relative_to is None
                          else _resolve(comp.inputs, f"input (relative_to of '{o.name}')",
                                        o.relative_to)
                          for o in outputs))


def compile_outline(rb: RuleBase) -> CompiledRuleBase:
    """Names, terms, weights and consequents of ``rb`` without the max-min DNF tables (no
    literals, no chip rules): what results report for the general float engine."""
    _check_rulebase(rb, general=True)
    comp = _Compiler(rb)
    inputs = {n: k for k, n in enumerate(rb.inputs)}
    return CompiledRuleBase(
        input_names=tuple(rb.inputs), output_names=tuple(rb.outputs),
        input_terms=tuple(tuple(v.terms) for v in rb.inputs.values()),
        output_terms=tuple(tuple(v.terms) for v in rb.outputs.values()),
        literal_input=(), literal_term=(), literal_negated=(), chip_rules=(),
        chip_rule_owner=(), rule_chips=tuple(() for _ in rb.rules),
        rule_weights=tuple(rule.weight for rule in rb.rules),
        rule_consequents=tuple(comp.consequents(r) for r in range(len(rb.rules))),
        rule_texts=tuple(rule.text for rule in rb.rules),
        relative_to=tuple(None if o.relative_to is None else inputs[o.relative_to]
                          for o in rb.outputs.values()))
