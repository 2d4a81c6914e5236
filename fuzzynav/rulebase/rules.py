"""Check the rules of a rule-base file: grammar, names, weights, pointing at the token.

A rule's problem is reported at the exact token: the rule string's position in the file
plus the token's column in the rule text. That is exact for a rule written on one line,
plain or quoted (without escapes); for folded or escaped strings the position is the
rule's start and the message gives the column inside the rule text.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

from fuzzynav.errors import Problem, did_you_mean
from fuzzynav.fuzzy.model import And, Expr, Is, Or, Rule
from fuzzynav.fuzzy.operators import Hedge
from fuzzynav.rulebase.grammar import ParsedRule, Reference, RuleSyntaxError, parse_rule_located
from fuzzynav.yamlsource import Document, KeyPath, dotted

__all__ = ["RuleChecker"]


class RuleChecker:
    """Parses and checks every rule against the variables' term names."""

    def __init__(self, doc: Document, lines: list[str],
                 inputs: Mapping[str, frozenset[str]],
                 outputs: Mapping[str, frozenset[str]]) -> None:
        self.doc = doc
        self.lines = lines
        self.inputs = inputs
        self.outputs = outputs
        self.problems: list[Problem] = []
        self.base: KeyPath = ("rules",)

    def check(self, rules: Any, broken: Callable[[KeyPath], bool],
              base: KeyPath = ("rules",)) -> tuple[Rule, ...]:
        """Every rule that parses, in order; problems go to ``self.problems``.

        ``broken(path)`` says whether the schema already reported ``path``; ``base`` is
        where the list stands in the file (``rules``, or ``rules.BLOCK.rules``).
        """
        self.base = base
        if not isinstance(rules, list):
            return ()
        parsed = []
        for index, text in enumerate(rules):
            if not isinstance(text, str) or broken((*base, index)):
                continue
            try:
                located = parse_rule_located(text)
            except RuleSyntaxError as exc:
                self.add(index, exc.col, exc.detail)
                continue
            self.check_references(index, located)
            self.check_weight(index, located)
            parsed.append(_any_terms(located.rule, {**self.outputs, **self.inputs}))
        return tuple(parsed)

    # ------------------------------------------------------------ checks

    def check_references(self, index: int, located: ParsedRule) -> None:
        seen: set[str] = set()
        for ref in located.references:
            if ref.in_consequent:
                self.check_consequent(index, ref, seen)
            else:
                self.check_antecedent(index, ref)

    def check_antecedent(self, index: int, ref: Reference) -> None:
        if ref.variable in self.outputs and ref.variable not in self.inputs:
            # A chained engine: the activation of an output's term by earlier rules.
            self.check_term(index, ref, "output", self.outputs[ref.variable])
        elif ref.variable not in self.inputs:
            self.add(index, ref.variable_col,
                     _unknown("input", ref.variable, {**self.inputs, **self.outputs}))
        else:
            self.check_term(index, ref, "input", self.inputs[ref.variable])

    def check_consequent(self, index: int, ref: Reference, seen: set[str]) -> None:
        if ref.variable in self.inputs and ref.variable not in self.outputs:
            self.add(index, ref.variable_col,
                     f"'{ref.variable}' is an input: a consequent sets outputs "
                     f"({_listing(self.outputs)})")
        elif ref.variable not in self.outputs:
            self.add(index, ref.variable_col, _unknown("output", ref.variable, self.outputs))
        elif ref.variable in seen:
            self.add(index, ref.variable_col,
                     f"output '{ref.variable}' is set twice in one rule")
        else:
            self.check_term(index, ref, "output", self.outputs[ref.variable])
        seen.add(ref.variable)

    def check_term(self, index: int, ref: Reference, role: str, terms: frozenset[str]) -> None:
        if terms and ref.term and ref.term not in terms:
            self.add(index, ref.term_col,
                     _unknown("term", ref.term, terms, f" for {role} '{ref.variable}'"))

    def check_weight(self, index: int, located: ParsedRule) -> None:
        weight = located.rule.weight
        if located.weight_col is not None and not 0.0 < weight <= 1.0:
            self.add(index, located.weight_col,
                     f"expected a weight in (0, 1], but got {weight!r}")

    # ------------------------------------------------------------ positions

    def add(self, index: int, col: int, message: str) -> None:
        path = (*self.base, index)
        line, start = self.doc.where(path)
        offset = self.offset_in_file(index)
        if start is not None and offset is not None:
            start += offset + col - 1
        else:
            message = f"column {col} of the rule: {message}"
        self.problems.append(Problem(self.doc.file, line, start, dotted(path), message))

    def offset_in_file(self, index: int) -> int | None:
        """Columns between the YAML scalar's start and the rule text (1 for a quote)."""
        line, start = self.doc.where((*self.base, index))
        if line is None or start is None or not 0 < line <= len(self.lines):
            return None
        raw = self.lines[line - 1][start - 1:]
        node: Any = self.doc.data
        for key in self.base:
            node = node[key]
        text = node[index]
        for offset in (0, 1):
            if raw[offset:offset + len(text)] == text and (offset == 0 or raw[0] in "'\""):
                return offset
        return None


def _any_terms(rule: Rule, terms: Mapping[str, frozenset[str]]) -> Rule:
    """``x is any`` means x's own term 'any' when it declares one, else the hedge."""
    def visit(expr: Expr) -> Expr:
        if isinstance(expr, Is):
            if (not expr.term and expr.hedges[-1:] == (Hedge.ANY,)
                    and "any" in terms.get(expr.variable, ())):
                return Is(expr.variable, "any", expr.negated, expr.hedges[:-1])
            return expr
        ops = tuple(visit(op) for op in expr.operands)
        return And(ops) if isinstance(expr, And) else Or(ops)
    antecedent = visit(rule.antecedent)
    return rule if antecedent == rule.antecedent else replace(rule, antecedent=antecedent)


def _listing(names: Mapping[str, Any] | frozenset[str]) -> str:
    return ", ".join(sorted(names)) or "none declared"


def _unknown(kind: str, name: str, choices: Mapping[str, Any] | frozenset[str],
             owner: str = "") -> str:
    """"unknown term 'nera' for input 'front'; did you mean 'near'?" (or the choices)."""
    hint = did_you_mean(name, sorted(choices))
    return f"unknown {kind} '{name}'{owner}" + (hint or f"; expected one of: {_listing(choices)}")
