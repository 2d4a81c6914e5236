"""The rule grammar: rule text -> a `Rule` tree, by a tokenizer and recursive descent.

::

    rule        := "if" or_expr "then" consequent ("and" consequent)* ["with" NUMBER] END
    or_expr     := and_expr ("or" and_expr)*
    and_expr    := atom ("and" atom)*
    atom        := "(" or_expr ")" | NAME "is" ["not"] hedge* (NAME | "any")
    hedge       := "very" | "somewhat" | "extremely" | "seldom" | "not"
    consequent  := NAME "is" hedge* NAME

Hedges (fuzzylite's) apply right to left: ``x is not very near`` is 1 - near(x)^2; ``any``
stands for the whole universe (grade 1) and takes no term. A hedge word is a hedge when a
term follows it, else it is the term itself (a variable may have a term named ``any``: the
loader then reads ``x is any`` as that term). ``and`` binds tighter than ``or``; chains
flatten (``a and b and c`` is one `And` of three). Keywords are lower case and reserved;
names are identifiers. Errors are `RuleSyntaxError` with the 1-based column of the
offending token inside the rule text, so a loader can point at FILE:LINE:COL. Nothing
here knows which names exist: the loader checks names against the rule base.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import NamedTuple

from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.model import And, Consequent, Expr, Is, Or, Rule
from fuzzynav.fuzzy.operators import Hedge

__all__ = [
    "HEDGE_WORDS",
    "KEYWORDS",
    "NAME_PATTERN",
    "ParsedRule",
    "Reference",
    "RuleSyntaxError",
    "Token",
    "parse_rule",
    "parse_rule_located",
    "tokenize",
]

KEYWORDS = frozenset({"if", "then", "and", "or", "is", "not", "with"})
#: Hedges written before a term (``not`` is one too, and a keyword).
HEDGE_WORDS = frozenset(h.value for h in Hedge) - {"not"}
_HEDGE_OR_NOT = frozenset(h.value for h in Hedge)
#: What a variable or term name looks like (also used by the JSON Schema).
NAME_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*$"

# One match per token, leading blanks skipped; the last group catches anything else.
_TOKEN = re.compile(
    r"([A-Za-z_][A-Za-z0-9_]*)"
    r"|([()])"
    r"|([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?(?![A-Za-z0-9_]))"
    r"|(\S)"
)


class RuleSyntaxError(ParameterError):
    """Rule text that does not follow the grammar; ``col`` is 1-based in the rule text."""

    def __init__(self, message: str, col: int) -> None:
        self.col = col
        self.detail = message
        super().__init__(f"column {col}: {message}")


class Token(NamedTuple):
    """One token: ``kind`` is a keyword itself, "name", "number", "(", ")" or "end"."""

    kind: str
    text: str
    col: int          # 1-based column in the rule text

    def describe(self) -> str:
        return "the end of the rule" if self.kind == "end" else f"'{self.text}'"


class Reference(NamedTuple):
    """A ``variable is term`` in the text, with the columns a checker needs to point at."""

    variable: str
    variable_col: int
    term: str
    term_col: int
    in_consequent: bool


@dataclass(frozen=True)
class ParsedRule:
    """A rule with the positions of its names and weight (1-based columns in the text)."""

    rule: Rule
    references: tuple[Reference, ...]
    weight_col: int | None


def tokenize(text: str) -> list[Token]:
    """Split rule text into tokens, ending with an "end" token."""
    tokens = _plain_tokens(text)
    if tokens is None:
        tokens = _regex_tokens(text)
    tokens.append(Token("end", "", len(text) + 1))
    return tokens


def _plain_tokens(text: str) -> list[Token] | None:
    """The common case, words between blanks, without the regex (4x faster: a 250-rule
    file loads within its budget); None when a word needs the full tokenizer."""
    tokens: list[Token] = []
    new = tuple.__new__  # Token(...) costs a Python-level __new__ per token
    pos = 0
    for word in text.split():
        if not (word.isascii() and word.isidentifier()):
            return None  # parentheses, numbers, stray characters
        col = text.index(word, pos)
        pos = col + len(word)
        tokens.append(new(Token, (word if word in KEYWORDS else "name", word, col + 1)))
    return tokens


def _regex_tokens(text: str) -> list[Token]:
    tokens: list[Token] = []
    for match in _TOKEN.finditer(text):
        group, word, col = match.lastindex, match.group(), match.start() + 1
        if group == 1:
            tokens.append(Token(word if word in KEYWORDS else "name", word, col))
        elif group == 2:
            tokens.append(Token(word, word, col))
        elif group == 3:
            tokens.append(Token("number", word, col))
        else:
            raise RuleSyntaxError(f"unexpected character '{word}'", col)
    return tokens


def parse_rule(text: str) -> Rule:
    """Parse one rule; raise `RuleSyntaxError` at the first token that does not fit."""
    return _Parser(text).rule().rule


def parse_rule_located(text: str) -> ParsedRule:
    """Like `parse_rule`, keeping where each name and the weight stand in the text."""
    return _Parser(text).rule()


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.tokens = tokenize(text)
        self.pos = 0
        self.references: list[Reference] = []

    # ------------------------------------------------------------ token helpers

    @property
    def peek(self) -> Token:
        return self.tokens[self.pos]

    def advance(self) -> Token:
        token = self.tokens[self.pos]
        if token.kind != "end":
            self.pos += 1
        return token

    def expect(self, kind: str, what: str) -> Token:
        token = self.tokens[self.pos]
        if token.kind != kind:
            raise self.error(what, token)
        if kind != "end":
            self.pos += 1
        return token

    def error(self, expected: str, token: Token) -> RuleSyntaxError:
        found = token.describe()
        if token.kind in KEYWORDS and expected.startswith("a name"):
            found += " (a keyword, which cannot be a name)"
        return RuleSyntaxError(f"expected {expected}, but got {found}", token.col)

    # ------------------------------------------------------------ grammar

    def rule(self) -> ParsedRule:
        self.expect("if", "'if' at the start of the rule")
        antecedent = self.or_expr()
        self.expect("then", "'and', 'or' or 'then'")
        consequents = [self.consequent()]
        while self.peek.kind == "and":
            self.advance()
            consequents.append(self.consequent())
        weight, weight_col = 1.0, None
        if self.peek.kind == "with":
            self.advance()
            number = self.expect("number", "a weight (a number in (0, 1])")
            weight, weight_col = float(number.text), number.col
        if self.peek.kind != "end":
            raise self.error("'and', 'with' or the end of the rule", self.peek)
        rule = Rule(antecedent, tuple(consequents), weight, self.text)
        return ParsedRule(rule, tuple(self.references), weight_col)

    def or_expr(self) -> Expr:
        operands = [self.and_expr()]
        while self.peek.kind == "or":
            self.advance()
            operands.append(self.and_expr())
        return operands[0] if len(operands) == 1 else Or(tuple(_flatten(operands, Or)))

    def and_expr(self) -> Expr:
        operands = [self.atom()]
        while self.peek.kind == "and":
            self.advance()
            operands.append(self.atom())
        return operands[0] if len(operands) == 1 else And(tuple(_flatten(operands, And)))

    def atom(self) -> Expr:
        if self.peek.kind == "(":
            opening = self.advance()
            inner = self.or_expr()
            if self.peek.kind != ")":
                raise RuleSyntaxError(
                    f"expected ')' to close the '(' at column {opening.col}, but got "
                    f"{self.peek.describe()}", self.peek.col)
            self.advance()
            return inner
        variable = self.expect("name", "a name or '('")
        self.expect("is", f"'is' after '{variable.text}'")
        negated = False
        if self.peek.kind == "not":
            self.advance()
            negated = True
        hedges: list[Hedge] = []
        while self.peek.kind in ("name", "not") and self.peek.text in _HEDGE_OR_NOT:
            following = self.tokens[self.pos + 1]
            if self.peek.text == "any" and following.kind != "name":
                self.advance()
                hedges.append(Hedge.ANY)
                self.references.append(Reference(variable.text, variable.col, "", 0,
                                                 in_consequent=False))
                return Is(variable.text, "", negated, tuple(hedges))
            if following.kind not in ("name", "not"):
                break           # the last word is the term (a term may be named 'very')
            hedges.append(Hedge(self.advance().text))
        term = self.expect("name", "a name of a term")
        self.references.append(Reference(variable.text, variable.col, term.text, term.col,
                                         in_consequent=False))
        return Is(variable.text, term.text, negated, tuple(hedges))

    def consequent(self) -> Consequent:
        variable = self.expect("name", "a name of an output")
        self.expect("is", f"'is' after '{variable.text}'")
        if self.peek.kind == "not":
            raise RuleSyntaxError("'not' is not allowed in a consequent: an output is set "
                                  "to a term, never to its complement", self.peek.col)
        hedges: list[Hedge] = []
        while (self.peek.kind == "name" and self.peek.text in HEDGE_WORDS - {"any"}
               and self.tokens[self.pos + 1].kind == "name"):
            hedges.append(Hedge(self.advance().text))     # fuzzylite's: on the activation
        term = self.expect("name", "a name of a term")
        self.references.append(Reference(variable.text, variable.col, term.text, term.col,
                                         in_consequent=True))
        return Consequent(variable.text, term.text, tuple(hedges))


def _flatten(operands: list[Expr], node: type[And] | type[Or]) -> list[Expr]:
    """``(a and b) and c`` -> ``a, b, c``: same meaning, one node."""
    flat: list[Expr] = []
    for op in operands:
        flat.extend(op.operands if isinstance(op, node) else (op,))
    return flat
