"""fuzzylite's FLL format (``.fll``), read and written.

FLL is line based: a section line (``Engine:``, ``InputVariable: name``,
``OutputVariable: name``, ``RuleBlock: name``) and its properties (``range: 0 10``,
``term: poor Triangle 0 0 5``, ``rule: if ... then ...``); ``#`` starts a comment. Its rule
text is our grammar (without hedges), so rules pass through unchanged and their problems
point at the exact column.

What we run is Mamdani min/max with centroid. Read: conjunction Minimum (or none),
disjunction Maximum (or none), implication Minimum, aggregation Maximum, activation General,
defuzzifier Centroid N (N becomes engine.resolution; a bare Centroid takes fuzzylite's
default, 1000); terms Triangle, Trapezoid, Gaussian, Rectangle, Ramp, Discrete (height 1;
like fuzzylite's, its first and last grades hold beyond its first and last points).
Anything else is refused with what it is, every problem at once.
fuzzylite's ``default: nan`` (its answer when no rule fires) has no counterpart: our
outputs need a number, so the middle of the range is taken, with a warning.
``lock-range`` is not read: fuzzynav always clips an input to its range (and flags it).
Written: inputs with ``lock-range: true``, which makes fuzzylite clip too.
"""

from __future__ import annotations

import math
import re
from typing import Any

from fuzzynav.fuzzy.membership import Gaussian, MembershipFunction, Points, Trapezoid, Triangle
from fuzzynav.fuzzy.model import RuleBase, SourceKind
from fuzzynav.rulebase.fmt import rule_text
from fuzzynav.rulebase.interchange._common import (
    ConversionError,
    Draft,
    build,
    common_limits,
    feed,
    num,
    number,
    points_or_shape,
)
from fuzzynav.rulebase.interchange._lossy import relative_note, source_note

__all__ = ["FUZZYLITE_RESOLUTION", "read_fll", "term_spec", "write_fll"]

#: fuzzylite's centroid resolution where a file gives none (pyfuzzylite 8's default).
FUZZYLITE_RESOLUTION = 1000

_SECTIONS = ("Engine", "InputVariable", "OutputVariable", "RuleBlock")
_ALLOWED = {"conjunction": ("Minimum", "none", ""), "disjunction": ("Maximum", "none", ""),
            "implication": ("Minimum",), "activation": ("General", "none", ""),
            "aggregation": ("Maximum",)}
_IGNORED = ("enabled", "lock-range", "lock-valid", "description")
_HEDGES = re.compile(r"\b(very|somewhat|seldom|extremely|any)\b")
_ARITY = {"Triangle": 3, "Trapezoid": 4, "Gaussian": 2, "Rectangle": 2, "Ramp": 2}


class _Reader:
    def __init__(self, draft: Draft) -> None:
        self.d = draft
        self.section: tuple[str, str] | None = None
        self.data = draft.data
        self.rules: list[str] = []

    def line(self, no: int, raw: str) -> None:
        text = raw.split("#", 1)[0].rstrip()
        if not text.strip():
            return
        col = len(text) - len(text.lstrip()) + 1
        key, sep, value = text.strip().partition(":")
        if not sep:
            self.d.error(no, col, f"expected 'key: value', but got '{text.strip()}'")
            self.d.incomplete = True      # a line not understood: only the reading's problems
            return
        value_col = col + len(key) + 1 + (len(value) - len(value.lstrip()))
        value = value.strip()
        if key in _SECTIONS:
            self.open(no, col, key, value)
        elif self.section is None:
            self.d.error(no, col, f"expected a section ({', '.join(_SECTIONS)}), but got "
                                  f"'{key}'")
            self.d.incomplete = True
        else:
            self.prop(no, value_col, key, value)

    def open(self, no: int, col: int, kind: str, name: str) -> None:
        self.section = (kind, name)
        if kind == "Engine":
            self.data["name"] = name or "fll"
        elif kind in ("InputVariable", "OutputVariable"):
            group = "inputs" if kind == "InputVariable" else "outputs"
            self.data.setdefault(group, {})[name] = {"terms": {}}
            self.d.at((group, name), no, col)

    def prop(self, no: int, col: int, key: str, value: str) -> None:
        kind, name = self.section or ("", "")
        if kind == "Engine" and key == "description":
            self.data["description"] = value
        elif kind == "RuleBlock":
            self.rule_block(no, col, key, value)
        elif kind in ("InputVariable", "OutputVariable"):
            group = "inputs" if kind == "InputVariable" else "outputs"
            self.variable(no, col, (group, name), key, value)
        elif key not in _IGNORED:
            self.d.error(no, col, f"unknown {kind} property '{key}'")

    def rule_block(self, no: int, col: int, key: str, value: str) -> None:
        if key == "rule":
            hedge = _HEDGES.search(value)
            if hedge:
                self.d.error(no, col + hedge.start(), f"hedge '{hedge.group(1)}' is not "
                             "supported (fuzzynav rules have only 'not')")
                self.d.unread(("rules", len(self.rules)))
                return
            self.d.at(("rules", len(self.rules)), no, col)
            self.rules.append(value)
        elif key in _ALLOWED:
            self.check_allowed(no, col, key, value)
        elif key == "enabled" and value == "false":
            self.d.error(no, col, "a disabled rule block cannot be imported: remove it")
        elif key not in _IGNORED:
            self.d.error(no, col, f"unknown RuleBlock property '{key}'; expected one of: "
                                  f"{', '.join(['rule', *_ALLOWED, 'enabled'])}")

    def check_allowed(self, no: int, col: int, key: str, value: str) -> None:
        allowed = _ALLOWED[key]
        if value not in allowed:
            self.d.error(no, col, f"{key} {value or 'none'} is not supported: fuzzynav runs "
                                  f"Mamdani max-min (expected {allowed[0]})")

    def variable(self, no: int, col: int, path: tuple[str, str], key: str, value: str) -> None:
        spec = self.data[path[0]][path[1]]
        if key == "range":
            parts = [number(p) for p in value.split()]
            if len(parts) != 2 or None in parts:
                self.d.error(no, col, f"expected 'range: LO HI', but got '{value}'")
                self.d.unread((*path, "range"))
                return
            spec["range"] = parts
            self.d.at((*path, "range"), no, col)
        elif key == "term":
            self.term(no, col, path, value)
        elif key == "enabled" and value == "false":
            self.d.error(no, col, f"variable '{path[1]}' is disabled: remove it to import")
        elif path[0] == "outputs" and key in ("aggregation", "defuzzifier", "default",
                                              "lock-previous"):
            self.output_prop(no, col, path, key, value)
        elif key not in _IGNORED:
            self.d.error(no, col, f"unknown variable property '{key}'")

    def output_prop(self, no: int, col: int, path: tuple[str, str], key: str,
                    value: str) -> None:
        if key == "aggregation":
            self.check_allowed(no, col, key, value)
        elif key == "defuzzifier":
            parts = value.split()
            if not parts or parts[0] != "Centroid":
                self.d.error(no, col, f"defuzzifier {value or 'none'} is not supported "
                                      "(expected Centroid)")
            elif len(parts) == 1:
                self.resolution(no, FUZZYLITE_RESOLUTION)
            elif len(parts) > 1:
                resolution = number(parts[1])
                if resolution is None or resolution < 2:
                    self.d.error(no, col + len(parts[0]) + 1,
                                 f"expected a resolution >= 2, but got '{parts[1]}'")
                else:
                    self.resolution(no, int(resolution))
        elif key == "default":
            self.default(no, col, path, value)
        elif key == "lock-previous" and value == "true":
            self.d.warn(no, f"output '{path[1]}': lock-previous is not supported; where no "
                            "rule fires the output takes its default")

    def resolution(self, no: int, resolution: int) -> None:
        engine = self.data.setdefault("engine", {"mode": "float", "integration": "midpoint"})
        if engine.get("resolution", resolution) != resolution:
            self.d.warn(no, f"outputs have different centroid resolutions; using the "
                            f"largest, {max(resolution, engine['resolution'])}")
        engine["resolution"] = max(resolution, engine.get("resolution", resolution))

    def default(self, no: int, col: int, path: tuple[str, str], value: str) -> None:
        spec = self.data[path[0]][path[1]]
        parsed = number(value)
        if parsed is None and value.lower() == "nan":
            spec["default"] = "nan"        # resolved once the range is known
            spec["_default_line"] = no
        elif parsed is None:
            self.d.error(no, col, f"expected a number or nan, but got '{value}'")
            self.d.unread((*path, "default"))
        else:
            spec["default"] = parsed
            self.d.at((*path, "default"), no, col)

    def term(self, no: int, col: int, path: tuple[str, str], value: str) -> None:
        parts = value.split()
        if len(parts) < 2:
            self.d.error(no, col, f"expected 'term: NAME KIND PARAMETERS', but got '{value}'")
            self.d.incomplete = True
            return
        name, kind, raw = parts[0], parts[1], parts[2:]
        params = [number(p) for p in raw]
        where = col + value.index(kind, len(name))
        if None in params:
            self.d.error(no, where, f"term '{name}': expected numbers, but got '{' '.join(raw)}'")
            self.d.unread_term(*path, name)
            return
        spec = term_spec(kind, [p for p in params if p is not None])
        if isinstance(spec, str):
            self.d.error(no, where, f"term '{name}': {spec}")
            self.d.unread_term(*path, name)
            return
        self.data[path[0]][path[1]]["terms"][name] = spec
        self.d.at((*path, "terms", name), no, col)


def term_spec(kind: str, p: list[float]) -> dict[str, Any] | str:
    """Our spec for an FLL term (also fuzzylite's FCL terms), or why it cannot be read."""
    if kind == "Discrete":
        if len(p) < 2 or len(p) % 2:
            return f"Discrete: expected x y pairs, but got {len(p)} numbers"
        xs, ys = p[0::2], p[1::2]
        # fuzzylite keeps the end grades beyond the ends, as our points do: a shape is used
        # only where it is the same function everywhere (no shoulders made from end grades)
        return points_or_shape(xs, ys, -math.inf, math.inf)
    if kind not in _ARITY:
        return (f"{kind} terms are not supported (expected one of: Discrete, "
                f"{', '.join(_ARITY)})")
    n = _ARITY[kind]
    if len(p) not in (n, n + 1):
        return f"{kind}: expected {n} parameters, but got {len(p)}"
    if len(p) == n + 1 and p[-1] != 1.0:
        return f"{kind}: term height {num(p[-1])} is not supported (only 1)"
    p = p[:n]
    if kind == "Gaussian":
        return {"gaussian": {"mean": p[0], "sigma": p[1]}}
    if kind == "Rectangle":
        return {"trapezoid": [p[0], p[0], p[1], p[1]]}
    if kind == "Ramp":      # 0 at start, 1 at end, constant beyond: two points
        start, end = p
        return {"points": [[start, 0.0], [end, 1.0]] if start < end
                else [[end, 1.0], [start, 0.0]]}
    return {kind.lower(): p}


def read_fll(text: str, file: str = "<fll>") -> tuple[RuleBase, list[str]]:
    """Parse FLL text into a rule base; (rule base, warnings). `RuleBaseError` on problems."""
    draft = Draft(file)
    reader = _Reader(draft)
    lines = feed(text, reader.line)
    draft.data["rules"] = reader.rules
    draft.data.setdefault("name", "fll")
    draft.data.setdefault("engine", {"mode": "float", "integration": "midpoint"})
    for name, spec in draft.data.get("outputs", {}).items():
        line = spec.pop("_default_line", None)
        if spec.get("default") == "nan" and "range" in spec:
            lo, hi = spec["range"]
            spec["default"] = 0.5 * (lo + hi)
            draft.warn(line, f"output '{name}': default nan (fuzzylite's no-rule value) has no "
                             f"counterpart; using the middle of the range, {num(0.5 * (lo + hi))}")
        elif "default" not in spec and "range" in spec:
            lo, hi = spec["range"]
            spec["default"] = 0.5 * (lo + hi)
            draft.warn(None, f"output '{name}': no default given; using the middle of the "
                             f"range, {num(0.5 * (lo + hi))}")
    return build(draft, lines), draft.warnings


def _term_line(name: str, mf: MembershipFunction) -> str:
    if isinstance(mf, Triangle):
        return f"term: {name} Triangle {num(mf.a)} {num(mf.b)} {num(mf.c)}"
    if isinstance(mf, Trapezoid):
        return f"term: {name} Trapezoid {num(mf.a)} {num(mf.b)} {num(mf.c)} {num(mf.d)}"
    if isinstance(mf, Gaussian):
        return f"term: {name} Gaussian {num(mf.mean)} {num(mf.sigma)}"
    assert isinstance(mf, Points)
    pairs = " ".join(f"{num(x)} {num(m)}" for x, m in zip(mf.xs, mf.mus, strict=True))
    return f"term: {name} Discrete {pairs}"


def write_fll(rb: RuleBase, lossy: bool = False) -> tuple[str, list[str]]:
    """FLL text of ``rb`` and warnings; `ConversionError` for what FLL cannot hold
    (``lossy``: sources and relative_to are written as variable descriptions, and said)."""
    reasons, warnings = common_limits(rb, "FLL", lossy, "its description")
    if reasons:
        raise ConversionError("FLL", reasons)
    out = [f"Engine: {rb.name}"]
    if rb.description:
        out.append(f"  description: {' '.join(rb.description.split())}")
    for v in rb.inputs.values():
        out.append(f"InputVariable: {v.name}")
        if v.source.kind is not SourceKind.NAMED:
            out.append(f"  description: {source_note(v)}")
        out += ["  enabled: true", f"  range: {num(v.lo)} {num(v.hi)}", "  lock-range: true"]
        out += [f"  {_term_line(t, mf)}" for t, mf in v.terms.items()]
    for o in rb.outputs.values():
        out.append(f"OutputVariable: {o.name}")
        if o.relative_to is not None:
            out.append(f"  description: {relative_note(o)}")
        out += ["  enabled: true",
                f"  range: {num(o.lo)} {num(o.hi)}", "  lock-range: false",
                "  aggregation: Maximum", f"  defuzzifier: Centroid {rb.resolution}",
                f"  default: {num(o.default)}", "  lock-previous: false"]
        out += [f"  {_term_line(t, mf)}" for t, mf in o.terms.items()]
    out += ["RuleBlock: rules", "  enabled: true", "  conjunction: Minimum",
            "  disjunction: Maximum", "  implication: Minimum", "  activation: General"]
    out += [f"  rule: {rule_text(r)}" for r in rb.rules]
    return "\n".join(out) + "\n", warnings
