"""IEC 61131-7 Fuzzy Control Language (``.fcl``), read and written.

A ``FUNCTION_BLOCK`` with ``VAR_INPUT``/``VAR_OUTPUT`` declarations, a ``FUZZIFY`` block per
input and a ``DEFUZZIFY`` block per output (``TERM t := (x, mu) (x, mu) ...;``, ``RANGE := (lo
.. hi);``, ``METHOD : COG;``, ``DEFAULT := v;``) and ``RULEBLOCK``s (``AND : MIN;``,
``ACT : MIN;``, ``ACCU : MAX;``, ``RULE 1 : IF x IS a AND y IS NOT b THEN z IS c WITH 0.5;``).
Keywords are case-insensitive; comments are ``(* ... *)`` (and ``//`` as jFuzzyLogic has it).

Read: point-list terms (piecewise linear, constant beyond the end points: the standard's
meaning and ours), jFuzzyLogic's ``trian``, ``trape``, ``gauss``, and fuzzylite's dialect
(``TERM low := Triangle 0.0 0.25 0.5;``: its FLL term kinds, read as `read_fll` reads them;
``ENABLED : TRUE;``, ``LOCK : RANGE;``, ``DEFAULT := nan;`` taken as the middle of the range,
rules without the closing ``;``); ``NOT (...)`` is pushed to the literals (De Morgan, exact
for min/max). Refused, each located, all at once: other methods than COG, other operators
than MIN/MAX, singletons (COGS), term kinds not run here (jFuzzyLogic's gbell, sigm, ...).
An input without RANGE takes its terms' extent (the memberships are constant beyond it).
Written: IEC point lists only (a gaussian, or a vertical edge inside the range, cannot be
written), RANGE in every block.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from fuzzynav.fuzzy.model import And, Consequent, Expr, Is, Or, Rule, RuleBase
from fuzzynav.rulebase.fmt import rule_text
from fuzzynav.rulebase.interchange._common import (
    Draft,
    build,
    num,
    points_or_shape,
    push_not,
)
from fuzzynav.rulebase.interchange.fll import term_spec

__all__ = ["read_fcl"]

_TOKEN = re.compile(
    r"(?P<comment>\(\*.*?\*\)|//[^\n]*)|(?P<op>:=|\.\.)"
    r"|(?P<num>[-+]?(?:\d+(?:\.\d+)?|\.\d+)(?:[eE][-+]?\d+)?)"
    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<punct>[();:,])|(?P<bad>\S)", re.DOTALL)
_SHAPES = {"TRIAN": ("triangle", 3), "TRAPE": ("trapezoid", 4), "GAUSS": ("gaussian", 2)}
# jFuzzyLogic's other term kinds (not run here yet), by their FCL names
_JFUZZY = {"GBELL": "generalized bell", "SIGM": "sigmoid", "DSIGM": "difference of sigmoids",
           "COSINE": "cosine", "FREEFORM": "free-form", "SINGLETONS": "singletons"}
# fuzzylite's FCL terms are its FLL term kinds ("TERM low := Triangle 0 0.25 0.5;")
_FUZZYLITE = ("Triangle", "Trapezoid", "Gaussian", "Rectangle", "Ramp", "Discrete", "Bell",
              "Sigmoid", "SigmoidDifference", "SigmoidProduct", "GaussianProduct", "PiShape",
              "SShape", "ZShape", "Cosine", "Concave", "Spike", "Binary", "Constant", "Linear",
              "Function", "Arc", "SemiEllipse")
_OPERATORS = {"AND": "MIN", "OR": "MAX", "ACT": "MIN", "ACCU": "MAX"}


@dataclass(frozen=True)
class _Tok:
    kind: str
    text: str
    line: int
    col: int

    @property
    def word(self) -> str:
        return self.text.upper() if self.kind == "name" else self.text


class _FclSyntaxError(Exception):
    def __init__(self, tok: _Tok, expected: str) -> None:
        self.tok, self.expected = tok, expected
        super().__init__(expected)


def _tokens(text: str) -> list[_Tok]:
    out = []
    line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
    line = 0
    for m in _TOKEN.finditer(text):
        while line + 1 < len(line_starts) and line_starts[line + 1] <= m.start():
            line += 1
        if m.lastgroup != "comment":
            out.append(_Tok(m.lastgroup or "bad", m.group(), line + 1,
                            m.start() - line_starts[line] + 1))
    end_line = len(line_starts)
    out.append(_Tok("end", "end of file", end_line, len(text) - line_starts[-1] + 1))
    return out


class _Parser:
    def __init__(self, tokens: list[_Tok], draft: Draft) -> None:
        self.toks, self.pos, self.d = tokens, 0, draft
        self.data: dict[str, Any] = draft.data
        self.rules: list[str] = []

    # ---- tokens
    def peek(self) -> _Tok:
        return self.toks[self.pos]

    def take(self, *words: str, what: str = "") -> _Tok:
        tok = self.peek()
        if (words and tok.word not in words) or tok.kind == "end":
            raise _FclSyntaxError(tok, what or " or ".join(f"'{w}'" for w in words) or "more")
        self.pos += 1
        return tok

    def name(self, what: str) -> _Tok:
        tok = self.peek()
        if tok.kind != "name":
            raise _FclSyntaxError(tok, what)
        self.pos += 1
        return tok

    def number(self) -> float:
        tok = self.peek()
        if tok.kind != "num":
            raise _FclSyntaxError(tok, "a number")
        self.pos += 1
        return float(tok.text)

    # ---- blocks
    def block(self) -> None:
        self.take("FUNCTION_BLOCK")
        if self.peek().kind == "name" and self.peek().word not in _BLOCKS:
            self.data["name"] = self.name("a name").text
        while self.peek().word != "END_FUNCTION_BLOCK":
            word = self.peek().word
            if word not in _BLOCKS:
                raise _FclSyntaxError(self.peek(), "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, "
                                           "RULEBLOCK or END_FUNCTION_BLOCK")
            _BLOCKS[word](self)
        self.take("END_FUNCTION_BLOCK")

    def declarations(self) -> None:
        self.take()
        while self.peek().word != "END_VAR":
            self.name("a variable name or END_VAR")
            self.take(":")
            self.take("REAL", what="REAL")
            self.take(";")
        self.take("END_VAR")

    def fuzzify(self) -> None:
        group = "inputs" if self.take().word == "FUZZIFY" else "outputs"
        end = "END_FUZZIFY" if group == "inputs" else "END_DEFUZZIFY"
        tok = self.name("a variable name")
        spec: dict[str, Any] = {"terms": {}}
        self.data.setdefault(group, {})[tok.text] = spec
        self.d.at((group, tok.text), tok.line, tok.col)
        while self.peek().word != end:
            self.variable_item(group, tok.text, spec)
        self.take(end)
        if spec.get("default") == "nan":
            del spec["default"]
            spec["_nan"] = True
        _finish_variable(self.d, group, tok, spec)

    def variable_item(self, group: str, var: str, spec: dict[str, Any]) -> None:
        tok = self.take("TERM", "RANGE", "METHOD", "DEFAULT", "ACCU", "ENABLED", "LOCK",
                        what="TERM, RANGE, METHOD, DEFAULT or END")
        if tok.word == "TERM":
            name = self.name("a term name")
            self.take(":=")
            term = self.membership()
            if term is None:
                self.d.unread_term(group, var, name.text)
            else:
                spec["terms"][name.text] = term
            self.d.at((group, var, "terms", name.text), name.line, name.col)
        elif tok.word in ("ENABLED", "LOCK"):
            self.flag(tok)
        elif tok.word == "RANGE":
            self.take(":=")
            self.take("(")
            lo = self.number()
            self.take("..")
            spec["range"] = [lo, self.number()]
            self.take(")")
            self.d.at((group, var, "range"), tok.line, tok.col)
        elif tok.word == "DEFAULT":
            self.take(":=")
            at = self.peek()
            if at.word in ("NC", "NAN"):
                self.pos += 1
                if at.word == "NC":
                    self.d.error(at.line, at.col, "DEFAULT := NC keeps the last value, which "
                                 "fuzzynav does not do: give a number")
                else:
                    spec["default"], spec["_default_line"] = "nan", at.line
            else:
                spec["default"] = self.number()
                self.d.at((group, var, "default"), at.line, at.col)
        else:
            self.operator(tok, "COG" if tok.word == "METHOD" else _OPERATORS[tok.word])
        self.take(";")

    def flag(self, tok: _Tok) -> None:
        """fuzzylite's ``ENABLED : TRUE;`` and ``LOCK : RANGE;`` (inputs are clipped anyway)."""
        self.take(":")
        value = self.name("TRUE, FALSE or a lock")
        if tok.word == "ENABLED" and value.word == "FALSE":
            self.d.error(value.line, value.col, "a disabled block cannot be imported: remove it")
        elif tok.word == "LOCK" and value.word != "RANGE":
            self.d.error(value.line, value.col, f"LOCK : {value.text} is not supported (only "
                         "RANGE: fuzzynav clips inputs to their range)")

    def operator(self, tok: _Tok, expected: str) -> None:
        self.take(":")
        value = self.name(f"'{expected}'")
        if value.word != expected:
            self.d.error(value.line, value.col, f"{tok.word} : {value.text} is not supported: "
                         f"fuzzynav runs Mamdani max-min with centroid (expected {expected})")

    def membership(self) -> dict[str, Any] | None:
        """A term's spec; None when it cannot be read here (the problem noted)."""
        tok = self.peek()
        if tok.kind == "name" and tok.word in _SHAPES:
            self.pos += 1
            kind, arity = _SHAPES[tok.word]
            params = [self.number() for _ in range(arity)]
            return {kind: params} if kind != "gaussian" else {
                "gaussian": {"mean": params[0], "sigma": params[1]}}
        if tok.kind == "name":
            return self.named_term(tok)
        if tok.kind == "num":
            self.number()
            self.d.error(tok.line, tok.col, "a singleton term (jFuzzyLogic, defuzzified by "
                         "COGS: a Takagi-Sugeno constant) is not supported: fuzzynav runs "
                         "Mamdani with centroid")
            return None
        points = []
        while self.peek().text == "(":
            self.take("(")
            x = self.number()
            self.take(",")
            points.append((x, self.number()))
            self.take(")")
        if not points:
            raise _FclSyntaxError(self.peek(), "a point list '(x, mu) ...' or trian/trape/gauss")
        return {"_points": points}

    def named_term(self, tok: _Tok) -> dict[str, Any] | None:
        """fuzzylite's ``Triangle 0 0.25 0.5``, or a jFuzzyLogic kind not run here."""
        self.pos += 1
        params = []
        while self.peek().kind == "num":
            params.append(self.number())
        kinds = {k.upper(): k for k in _FUZZYLITE}
        if tok.word in kinds:
            spec = term_spec(kinds[tok.word], params)
            if not isinstance(spec, str):
                return spec
            why = spec
        elif tok.word in _JFUZZY:
            why = f"jFuzzyLogic's {tok.text} ({_JFUZZY[tok.word]}) terms are not supported"
        else:
            why = (f"unknown term kind '{tok.text}' (expected a point list, jFuzzyLogic's "
                   "trian, trape, gauss, or fuzzylite's Triangle, Trapezoid, Gaussian, ...)")
        self.d.error(tok.line, tok.col, why)
        return None

    def ruleblock(self) -> None:
        self.take("RULEBLOCK")
        if self.peek().kind == "name" and self.peek().word not in _RULEBLOCK_ITEMS:
            self.pos += 1
        while self.peek().word != "END_RULEBLOCK":
            tok = self.take(*_RULEBLOCK_ITEMS, what="AND, OR, ACT, ACCU, RULE or END_RULEBLOCK")
            if tok.word == "RULE":
                self.rule(tok)
                if self.peek().text == ";":    # fuzzylite ends its rules without one
                    self.take(";")
                continue
            if tok.word == "ENABLED":
                self.flag(tok)
            else:
                self.operator(tok, _OPERATORS[tok.word])
            self.take(";")
        self.take("END_RULEBLOCK")

    def rule(self, tok: _Tok) -> None:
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
        self.d.at(("rules", len(self.rules)), tok.line, tok.col)
        self.rules.append(rule_text(Rule(antecedent, tuple(cons), weight)))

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
        return Is(var.text, self.name("a term name").text, negated)

    def consequent(self) -> Consequent:
        var = self.name("an output name")
        self.take("IS")
        return Consequent(var.text, self.name("a term name").text)


_BLOCKS: dict[str, Any] = {"VAR_INPUT": _Parser.declarations, "VAR_OUTPUT": _Parser.declarations,
                           "FUZZIFY": _Parser.fuzzify, "DEFUZZIFY": _Parser.fuzzify,
                           "RULEBLOCK": _Parser.ruleblock}
_RULEBLOCK_ITEMS = ("AND", "OR", "ACT", "ACCU", "RULE", "ENABLED")


def _finish_variable(d: Draft, group: str, tok: _Tok, spec: dict[str, Any]) -> None:
    """Range from the terms when not given; point lists to our specs."""
    pts = [p for t in spec["terms"].values() for p in t.get("_points", [])]
    if "range" not in spec:
        if not pts:
            d.error(tok.line, tok.col, f"'{tok.text}': expected RANGE := (lo .. hi)")
            return
        spec["range"] = [min(x for x, _ in pts), max(x for x, _ in pts)]
    lo, hi = spec["range"]
    for name, term in spec["terms"].items():
        if "_points" in term:
            xs, mus = zip(*term["_points"], strict=True)
            spec["terms"][name] = points_or_shape(list(xs), list(mus), lo, hi)
    line = spec.pop("_default_line", tok.line)
    if spec.pop("_nan", False):
        spec["default"] = 0.5 * (lo + hi)
        d.warn(line, f"output '{tok.text}': DEFAULT := nan (fuzzylite's no-rule value) has no "
                     f"counterpart; using the middle of the range, {num(0.5 * (lo + hi))}")
    elif group == "outputs" and "default" not in spec:
        d.error(tok.line, tok.col, f"output '{tok.text}': expected DEFAULT := value (fuzzynav "
                                   "needs the value taken where no rule fires)")


def read_fcl(text: str, file: str = "<fcl>") -> tuple[RuleBase, list[str]]:
    """Parse FCL text into a rule base; (rule base, warnings). `RuleBaseError` on problems."""
    draft = Draft(file)
    draft.data.update(name="fcl", engine={"mode": "float"})
    parser = _Parser(_tokens(text), draft)
    try:
        parser.block()
        if parser.peek().kind != "end":
            raise _FclSyntaxError(parser.peek(), "end of file after END_FUNCTION_BLOCK")
    except _FclSyntaxError as exc:
        draft.error(exc.tok.line, exc.tok.col,
                    f"expected {exc.expected}, but got '{exc.tok.text}'")
        draft.incomplete = True
    draft.data["rules"] = parser.rules
    return build(draft, text.splitlines()), draft.warnings
