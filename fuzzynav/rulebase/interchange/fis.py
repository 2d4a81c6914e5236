"""MATLAB's Fuzzy Logic Toolbox format (``.fis``), read and written.

Sections ``[System]``, ``[Input1]``..., ``[Output1]``..., ``[Rules]``; ``Key=value`` lines;
membership functions ``MF1='poor':'gaussmf',[1.5 0]``; rules as indices
``1 1, 1 (1) : 2``: one term index per input (0: not tested, negative: ``not``), a comma,
one per output, the weight in parentheses, and 1 (AND) or 2 (OR) after the colon.

What we run is Mamdani min/max with centroid: Type 'mamdani', AndMethod 'min', OrMethod 'max',
ImpMethod 'min', AggMethod 'max', DefuzzMethod 'centroid'; trimf, trapmf, gaussmf
([sigma mean], MATLAB's order). MATLAB has no output default: where no rule fires it returns
the middle of the output range, so that is the default read, and a written rule base must
have it. MATLAB defuzzifies over 101 points, so the engine resolution read is 101. Comment
lines start with ``%`` (MATLAB) or ``#`` (fuzzylite writes ``#Code automatically generated
with fuzzylite 6.0.`` first); fuzzylite's own MF names ``rectmf``, ``rampmf`` and
``discretemf`` (its FIS export of Rectangle, Ramp, Discrete) are read as FLL reads them.
A FIS rule is one AND or one OR of literals, each input at most
once: a nested rule is written as one FIS rule per OR term of its expansion (exact under
max-min with max aggregation).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

from fuzzynav.fuzzy.membership import Gaussian, MembershipFunction, Trapezoid, Triangle
from fuzzynav.fuzzy.model import (
    Expr,
    InputVariable,
    Is,
    Or,
    OutputVariable,
    Rule,
    RuleBase,
    SourceKind,
)
from fuzzynav.rulebase.interchange._common import (
    ConversionError,
    Draft,
    build,
    common_limits,
    feed,
    num,
    number,
)
from fuzzynav.rulebase.interchange._lossy import LOSSY, relative_note, source_note
from fuzzynav.rulebase.interchange.fll import term_spec

__all__ = ["MATLAB_POINTS", "read_fis", "write_fis"]

MATLAB_POINTS = 101       # evalfis' default NumSamplePoints
_SECTION = re.compile(r"^\[(System|Input(\d+)|Output(\d+)|Rules)\]$")
_MF = re.compile(r"^'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]$")
_RULE = re.compile(r"^([-\d\s.]+),([-\d\s.]+)\(([^)]*)\)\s*:\s*(\d+)$")
_METHODS = {"Type": "mamdani", "AndMethod": "min", "OrMethod": "max", "ImpMethod": "min",
            "AggMethod": "max", "DefuzzMethod": "centroid"}
_ARITY = {"trimf": 3, "trapmf": 4, "gaussmf": 2}


def _value(text: str) -> Any:
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] == "'":
        return text[1:-1]
    if text.startswith("[") and text.endswith("]"):
        return [number(p) for p in text[1:-1].replace(",", " ").split()]
    return number(text)


class _Reader:
    def __init__(self, draft: Draft) -> None:
        self.d = draft
        self.system: dict[str, Any] = {}
        self.vars: dict[tuple[str, int], dict[str, Any]] = {}
        self.rules: list[tuple[int, int, str]] = []   # (line, col, text)
        self.section: tuple[str, int] | None = None

    def line(self, no: int, raw: str) -> None:
        text = raw.split("%", 1)[0].strip()
        if not text or text.startswith("#"):    # fuzzylite writes a '#' comment first
            return
        col = raw.index(text[0]) + 1
        head = _SECTION.match(text)
        if head:
            kind = head.group(1).rstrip("0123456789")
            index = int(head.group(2) or head.group(3) or 0)
            self.section = (kind, index)
            if kind in ("Input", "Output"):
                self.vars[(kind, index)] = {"line": no, "col": col, "mfs": []}
            return
        if self.section is None:
            self.d.error(no, col, f"expected a section such as [System], but got '{text}'")
            self.d.incomplete = True      # a line not understood: only the reading's problems
        elif self.section[0] == "Rules":
            self.rules.append((no, col, text))
        else:
            self.key_value(no, col, text)

    def key_value(self, no: int, col: int, text: str) -> None:
        key, sep, value = text.partition("=")
        key = key.strip()
        if not sep:
            self.d.error(no, col, f"expected Key=value, but got '{text}'")
            self.d.incomplete = True
            return
        value_col = col + text.index("=") + 1
        assert self.section is not None
        if self.section[0] == "System":
            self.system[key] = (_value(value), no, value_col)
            return
        spec = self.vars[self.section]
        if re.fullmatch(r"MF\d+", key):
            spec["mfs"].append((no, value_col, value.strip()))
        else:
            spec[key] = (_value(value), no, value_col)

    def check_counts(self) -> None:
        """NumInputs, NumOutputs, NumRules and every NumMFs against what the file holds."""
        found = {"NumInputs": sum(k == "Input" for k, _ in self.vars),
                 "NumOutputs": sum(k == "Output" for k, _ in self.vars),
                 "NumRules": len(self.rules)}
        for key, count in found.items():
            value, no, col = self.system.get(key, (count, None, None))
            if value != count:
                self.d.error(no, col, f"{key}={_shown(value)}, but the file has {count}")
        for spec in self.vars.values():
            value, no, col = spec.get("NumMFs", (len(spec["mfs"]), None, None))
            if value != len(spec["mfs"]):
                self.d.error(no, col, f"NumMFs={_shown(value)}, but the section has "
                                      f"{len(spec['mfs'])} MF lines")

    def check_system(self) -> None:
        for key, expected in _METHODS.items():
            value, no, col = self.system.get(key, (expected, None, None))
            if str(value).lower() != expected:
                what = ("Sugeno (Takagi-Sugeno-Kang) systems" if key == "Type"
                        else f"{key} '{value}'")
                self.d.error(no, col, f"{what} cannot run in fuzzynav: it runs Mamdani "
                                      f"max-min with centroid (expected {key}='{expected}')")


def _shown(value: Any) -> str:
    return num(value) if isinstance(value, float) else str(value)


# fuzzylite's own FIS names for its FLL terms (what its FIS exporter writes)
_FUZZYLITE_MF = {"rectmf": "Rectangle", "rampmf": "Ramp", "discretemf": "Discrete"}


def _mf(kind: str, params: list[float | None]) -> dict[str, Any] | str:
    if kind in _FUZZYLITE_MF and None not in params:
        return term_spec(_FUZZYLITE_MF[kind], [float(v) for v in params if v is not None])
    if kind not in _ARITY:
        return f"membership function '{kind}' is not supported (expected one of: " \
               f"{', '.join([*_ARITY, *_FUZZYLITE_MF])})"
    if len(params) != _ARITY[kind] or None in params:
        return f"{kind}: expected {_ARITY[kind]} numbers, but got {params}"
    p = [float(v) for v in params if v is not None]
    if kind == "gaussmf":
        return {"gaussian": {"mean": p[1], "sigma": p[0]}}
    return {"triangle" if kind == "trimf" else "trapezoid": p}


def _variable(reader: _Reader, kind: str, spec: dict[str, Any], data: dict[str, Any]
              ) -> tuple[str, list[str]]:
    """Add one variable to ``data``; (its name, its term names by MF number: a term that
    could not be read is '?', so that rules using it raise no second problem)."""
    d = reader.d
    name, _, _ = spec.get("Name", (None, spec["line"], spec["col"]))
    if not isinstance(name, str):
        d.error(spec["line"], spec["col"], f"[{kind}]: expected Name='...'")
        d.incomplete = True
        return "", ["?"] * len(spec["mfs"])
    group = "inputs" if kind == "Input" else "outputs"
    out: dict[str, Any] = {"terms": {}}
    rng, no, col = spec.get("Range", (None, spec["line"], spec["col"]))
    if not (isinstance(rng, list) and len(rng) == 2 and None not in rng):
        d.error(no, col, f"{kind.lower()} '{name}': expected Range=[lo hi]")
        d.unread((group, name, "range"))
    else:
        out["range"] = rng
        d.at((group, name, "range"), no, col)
        if group == "outputs":
            out["default"] = 0.5 * (rng[0] + rng[1])
    names: list[str] = []
    for no, col, text in spec["mfs"]:
        m = _MF.match(text)
        names.append(m.group(1) if m else f"mf{len(names) + 1}")
        if not m:
            d.error(no, col, f"expected 'name':'kind',[parameters], but got {text}")
            d.unread_term(group, name, names[-1])
            continue
        parsed = _mf(m.group(2), [number(p) for p in m.group(3).replace(",", " ").split()])
        if isinstance(parsed, str):
            d.error(no, col, f"term '{m.group(1)}': {parsed}")
            d.unread_term(group, name, names[-1])
            continue
        out["terms"][m.group(1)] = parsed
        d.at((group, name, "terms", m.group(1)), no, col)
    data.setdefault(group, {})[name] = out
    d.at((group, name), spec["line"], spec["col"])
    return name, names


def _rule(d: Draft, where: tuple[int, int], text: str, inputs: list[tuple[str, list[str]]],
          outputs: list[tuple[str, list[str]]]) -> str | None:
    """Our rule text for one FIS rule line, or None (the problem noted)."""
    no, col = where
    m = _RULE.match(text)
    if not m:
        d.error(no, col, f"expected a rule 'i1 i2 ..., o1 ... (weight) : 1|2', but got '{text}'")
        return None
    ants = [number(p) for p in m.group(1).split()]
    cons = [number(p) for p in m.group(2).split()]
    weight, connection = number(m.group(3)), m.group(4)
    if len(ants) != len(inputs) or len(cons) != len(outputs) or None in ants + cons:
        d.error(no, col, f"expected {len(inputs)} input and {len(outputs)} output indices, "
                         f"but got {len(ants)} and {len(cons)}")
        return None
    if connection not in ("1", "2") or weight is None:
        d.error(no, col + text.index(":"), "expected a weight and a connection 1 (and) or 2 (or)")
        return None
    words = []
    for (name, terms), k in zip(inputs, ants, strict=True):
        if k and 0 < abs(int(k or 0)) <= len(terms):
            words.append(f"{name} is {'not ' if k < 0 else ''}{terms[abs(int(k)) - 1]}")
        elif k:
            d.error(no, col, f"input '{name}' has {len(terms)} terms, but the rule uses "
                             f"{num(abs(k))}")
    then = []
    for (name, terms), k in zip(outputs, cons, strict=True):
        if k and k < 0:
            d.error(no, col, f"output '{name}': negated consequents are not supported")
        elif k and k <= len(terms):
            then.append(f"{name} is {terms[int(k) - 1]}")
        elif k:
            d.error(no, col, f"output '{name}' has {len(terms)} terms, but the rule uses "
                             f"{num(k)}")
    if not words or not then:
        d.error(no, col, "a rule needs at least one input and one output index")
        return None
    glue = " and " if connection == "1" else " or "
    tail = "" if weight == 1.0 else f" with {num(weight)}"
    return f"if {glue.join(words)} then {' and '.join(then)}{tail}"


def read_fis(text: str, file: str = "<fis>") -> tuple[RuleBase, list[str]]:
    """Parse FIS text into a rule base; (rule base, warnings). `RuleBaseError` on problems."""
    draft = Draft(file)
    reader = _Reader(draft)
    lines = feed(text, reader.line)
    reader.check_system()
    reader.check_counts()
    data = draft.data
    name = reader.system.get("Name", ("fis",))[0]
    data.update(name=name if isinstance(name, str) and name else "fis",
                engine={"mode": "float", "resolution": MATLAB_POINTS,
                        "integration": "samples"})
    declared: dict[str, list[tuple[str, list[str]]]] = {"Input": [], "Output": []}
    for (kind, _), spec in sorted(reader.vars.items()):
        declared[kind].append(_variable(reader, kind, spec, data))
    rules: list[str] = []
    for no, col, rule_line in reader.rules:
        rule = _rule(draft, (no, col), rule_line, declared["Input"], declared["Output"])
        if rule is not None:
            draft.at(("rules", len(rules)), no, col)
            rules.append(rule)
        else:
            draft.unread(("rules", len(rules)))
    data["rules"] = rules
    return build(draft, lines), draft.warnings


def _mf_text(term: str, mf: MembershipFunction) -> str | None:
    if isinstance(mf, Triangle):
        return f"'{term}':'trimf',[{num(mf.a)} {num(mf.b)} {num(mf.c)}]"
    if isinstance(mf, Trapezoid):
        return f"'{term}':'trapmf',[{num(mf.a)} {num(mf.b)} {num(mf.c)} {num(mf.d)}]"
    if isinstance(mf, Gaussian):
        return f"'{term}':'gaussmf',[{num(mf.sigma)} {num(mf.mean)}]"
    return None


_MAX_SPLIT = 64      # FIS lines one nested rule may become


def _conjunctions(expr: Expr) -> list[tuple[Is, ...]]:
    """The antecedent as an OR of ANDs of literals (exact under max-min: the OR terms of a
    rule are rules of their own, as max aggregation combines them)."""
    if isinstance(expr, Is):
        return [(expr,)]
    parts = [_conjunctions(op) for op in expr.operands]
    if isinstance(expr, Or):
        return list(dict.fromkeys(c for part in parts for c in part))
    out: list[tuple[Is, ...]] = [()]
    for part in parts:
        out = [tuple(dict.fromkeys(a + b)) for a in out for b in part][:_MAX_SPLIT + 1]
    return out


def _line(rb: RuleBase, rule: Rule, literals: Sequence[Is], connection: str) -> str:
    by_input = {x.variable: x for x in literals}
    ants = []
    for name, var in rb.inputs.items():
        lit = by_input.get(name)
        k = 0 if lit is None else list(var.terms).index(lit.term) + 1
        ants.append(str(-k if lit is not None and lit.negated else k))
    sets = {c.variable: c.term for c in rule.consequents}
    cons = [str(list(o.terms).index(sets[n]) + 1) if n in sets else "0"
            for n, o in rb.outputs.items()]
    return f"{' '.join(ants)}, {' '.join(cons)} ({num(rule.weight)}) : {connection}"


def _rule_indices(rb: RuleBase, r: int, rule: Rule) -> tuple[list[str], str]:
    """(FIS rule lines, why not) of one rule: one line for a literal, an AND or an OR of
    literals; a nested antecedent one line per OR term."""
    expr: Expr = rule.antecedent
    flat = [expr] if isinstance(expr, Is) else list(expr.operands)
    if all(isinstance(x, Is) for x in flat):
        literals = [x for x in flat if isinstance(x, Is)]
        if len({x.variable for x in literals}) == len(literals):
            return [_line(rb, rule, literals, "2" if isinstance(expr, Or) else "1")], ""
    conjunctions = _conjunctions(expr)
    if len(conjunctions) > _MAX_SPLIT:
        return [], f"rule {r}: more than {_MAX_SPLIT} OR terms once its nesting is expanded"
    for conj in conjunctions:
        if len({x.variable for x in conj}) != len(conj):
            return [], (f"rule {r}: FIS tests each input at most once in a rule (after its OR "
                        "terms are split into rules of their own)")
    return [_line(rb, rule, conj, "1") for conj in conjunctions], ""


def _reasons(rb: RuleBase, lossy: bool) -> tuple[list[str], list[str]]:
    reasons, warnings = common_limits(rb, "FIS", lossy, "a % comment line")
    for o in rb.outputs.values():
        mid = 0.5 * (o.lo + o.hi)
        if o.default != mid:
            why = (f"output '{o.name}' has default {num(o.default)}: FIS has no default "
                   f"(MATLAB returns the middle of the range, {num(mid)}, where no rule fires)")
            if lossy:
                warnings.append(f"{LOSSY}{why}; where no rule fires it gives {num(mid)}, "
                                f"{num(mid - o.default)} from the default")
            else:
                reasons.append(why)
    for kind, variables in (("input", rb.inputs), ("output", rb.outputs)):
        for v in variables.values():
            reasons += [f"{kind} '{v.name}', term '{t}': points terms have no FIS "
                        "counterpart (trimf, trapmf, gaussmf only)"
                        for t, mf in v.terms.items() if _mf_text(t, mf) is None]
    if rb.resolution != MATLAB_POINTS:
        warnings.append(f"FIS has no resolution: MATLAB defuzzifies over {MATLAB_POINTS} "
                        f"points, the rule base over {rb.resolution}")
    return reasons, warnings


def _note(v: InputVariable | OutputVariable) -> str:
    """What FIS cannot say about a variable (written lossy, as a comment), or ""."""
    if isinstance(v, InputVariable):
        return source_note(v) if v.source.kind is not SourceKind.NAMED else ""
    return relative_note(v) if v.relative_to is not None else ""


def write_fis(rb: RuleBase, lossy: bool = False) -> tuple[str, list[str]]:
    """FIS text of ``rb`` and warnings; `ConversionError` for what FIS cannot hold
    (``lossy``: sources and relative_to become comment lines, defaults the middle of the
    range, each said)."""
    reasons, warnings = _reasons(rb, lossy)
    indices = [_rule_indices(rb, r, rule) for r, rule in enumerate(rb.rules)]
    reasons += [why for _, why in indices if why]
    lines = [text for texts, _ in indices for text in texts]
    if reasons:
        raise ConversionError("FIS", reasons)
    out = ["[System]", f"Name='{rb.name}'", "Type='mamdani'", "Version=2.0",
           f"NumInputs={len(rb.inputs)}", f"NumOutputs={len(rb.outputs)}",
           f"NumRules={len(lines)}", "AndMethod='min'", "OrMethod='max'", "ImpMethod='min'",
           "AggMethod='max'", "DefuzzMethod='centroid'"]
    blocks: list[tuple[str, list[InputVariable | OutputVariable]]] = [
        ("Input", list(rb.inputs.values())), ("Output", list(rb.outputs.values()))]
    for kind, variables in blocks:
        for k, v in enumerate(variables, start=1):
            out.append("")
            note = _note(v)
            if note:
                out.append(f"% {kind.lower()} '{v.name}': {note}")
            out += [f"[{kind}{k}]", f"Name='{v.name}'", f"Range=[{num(v.lo)} {num(v.hi)}]",
                    f"NumMFs={len(v.terms)}"]
            out += [f"MF{j}={_mf_text(t, mf)}" for j, (t, mf) in enumerate(v.terms.items(), 1)]
    out += ["", "[Rules]", *lines]
    return "\n".join(out) + "\n", warnings

