"""FCL's tokens and rule grammar (`fcl` parses the blocks around them).

``RULE n : IF x IS [NOT] [hedges] a AND (y IS b OR ...) THEN z IS c [AND ...] [WITH w]``;
keywords case-insensitive; ``NOT (...)`` pushed to the literals (De Morgan); hedges
(fuzzylite's dialect) and ``any`` before a term; a hedge in a consequent is refused.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from fuzzynav.fuzzy.model import And, Consequent, Expr, Is, Or, Rule
from fuzzynav.fuzzy.operators import Hedge
from fuzzynav.rulebase.fmt import rule_text
from fuzzynav.rulebase.interchange._common import Draft, push_not
from fuzzynav.rulebase.interchange.fll_terms import fuzzylite_consequents

__all__ = ["FclSyntaxError", "Tok", "TokenParser", "tokens"]

_TOKEN = re.compile(
    r"(?P<comment>\(\*.*?\*\)|//[^\n]*)|(?P<op>:=|\.\.|\|)"
    r"|(?P<num>[-+]?(?:\d+(?:\.\d+)?|\.\d+)(?:[eE][-+]?\d+)?)"
    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<punct>[();:,])|(?P<bad>\S)", re.DOTALL)
# fuzzylite's FCL terms are its FLL term kinds ("TERM low := Triangle 0 0.25 0.5;")
_HEDGES = {h.value.upper() for h in Hedge} - {"NOT"}
_ENDS = {"AND", "OR", "THEN", "WITH", "END_RULEBLOCK", "RULE"}


@dataclass(frozen=True)
class Tok:
    kind: str
    text: str
    line: int
    col: int

    @property
    def word(self) -> str:
        return self.text.upper() if self.kind == "name" else self.text


class FclSyntaxError(Exception):
    def __init__(self, tok: Tok, expected: str) -> None:
        self.tok, self.expected = tok, expected
        super().__init__(expected)


def tokens(text: str) -> list[Tok]:
    out = []
    line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
    line = 0
    for m in _TOKEN.finditer(text):
        while line + 1 < len(line_starts) and line_starts[line + 1] <= m.start():
            line += 1
        if m.lastgroup != "comment":
            out.append(Tok(m.lastgroup or "bad", m.group(), line + 1,
                            m.start() - line_starts[line] + 1))
    end_line = len(line_starts)
    out.append(Tok("end", "end of file", end_line, len(text) - line_starts[-1] + 1))
    return out


class TokenParser:
    """Tokens, and the rules of a block (``self.block`` names it for positions)."""

    def __init__(self, toks: list[Tok], draft: Draft) -> None:
        self.toks, self.pos, self.d = toks, 0, draft
        self.block = ""

    # ---- tokens
    def peek(self) -> Tok:
        return self.toks[self.pos]

    def take(self, *words: str, what: str = "") -> Tok:
        tok = self.peek()
        if (words and tok.word not in words) or tok.kind == "end":
            raise FclSyntaxError(tok, what or " or ".join(f"'{w}'" for w in words) or "more")
        self.pos += 1
        return tok

    def name(self, what: str) -> Tok:
        tok = self.peek()
        if tok.kind != "name":
            raise FclSyntaxError(tok, what)
        self.pos += 1
        return tok

    def number(self) -> float:
        tok = self.peek()
        if tok.kind != "num":
            raise FclSyntaxError(tok, "a number")
        self.pos += 1
        return float(tok.text)

    def rule(self, tok: Tok, block: dict[str, Any]) -> None:
        while self.peek().text != ":":
            self.take()                       # the rule's number or name
        self.take(":")
        self.take("IF")
        antecedent = self.or_expr()
        self.take("THEN")
        cons = [self.consequent()]
        while self.peek().word == "AND":
            self.take()
            cons.append(self.consequent())
        weight = 1.0
        if self.peek().word == "WITH":
            self.take()
            weight = self.number()
        self.d.at(("rules", self.block, "rules", len(block["rules"])), tok.line, tok.col)
        text = rule_text(Rule(antecedent, tuple(cons), weight))
        carried = fuzzylite_consequents(text)       # hedged consequents: fuzzylite's dialect
        if carried is not None:
            self.d.warn(tok.line, "fuzzylite keeps a consequent's hedges for the consequents "
                                  f"after it: read as '{carried}'")
        block["rules"].append(carried or text)

    def or_expr(self) -> Expr:
        parts = [self.and_expr()]
        while self.peek().word == "OR":
            self.take()
            parts.append(self.and_expr())
        return parts[0] if len(parts) == 1 else Or(tuple(parts))

    def and_expr(self) -> Expr:
        parts = [self.unary()]
        while self.peek().word == "AND":
            self.take()
            parts.append(self.unary())
        return parts[0] if len(parts) == 1 else And(tuple(parts))

    def unary(self) -> Expr:
        if self.peek().word == "NOT":
            self.take()
            return push_not(self.unary())
        if self.peek().text == "(":
            self.take("(")
            inner = self.or_expr()
            self.take(")")
            return inner
        var = self.name("an input name, NOT or '('")
        self.take("IS")
        negated = self.peek().word == "NOT"
        if negated:
            self.take()
        hedges = []
        while self.peek().word in _HEDGES and self.toks[self.pos + 1].kind == "name" \
                and self.toks[self.pos + 1].word not in _ENDS:
            hedges.append(Hedge(self.take().text.lower()))
        if self.peek().word == "ANY" and self.toks[self.pos + 1].word in _ENDS:
            self.take()
            return Is(var.text, "", negated, (*hedges, Hedge.ANY))
        return Is(var.text, self.name("a term name").text, negated, tuple(hedges))

    def consequent(self) -> Consequent:
        var = self.name("an output name")
        self.take("IS")
        hedges = []
        while (self.peek().word in _HEDGES - {"ANY"} and self.toks[self.pos + 1].kind == "name"
               and self.toks[self.pos + 1].word not in _ENDS):
            hedges.append(Hedge(self.take().text.lower()))    # fuzzylite's dialect
        return Consequent(var.text, self.name("a term name").text, tuple(hedges))
