"""IEC 61131-7 FCL written (`fuzzynav.rulebase.interchange.fcl` reads it).

IEC point lists only (every reader takes them), RANGE in every block, METHOD COG, the
rule block MIN/MIN/MAX. A gaussian has no point list: refused, or with ``lossy`` written as
points with the largest difference stated; a vertical edge inside the range is refused.
"""

from __future__ import annotations

import re

from fuzzynav.fuzzy.membership import Gaussian
from fuzzynav.fuzzy.model import InputVariable, OutputVariable, RuleBase, SourceKind
from fuzzynav.rulebase.fmt import rule_text
from fuzzynav.rulebase.interchange._common import ConversionError, as_points, common_limits, num
from fuzzynav.rulebase.interchange._lossy import (
    LOSSY,
    gaussian_points,
    relative_note,
    source_note,
)

__all__ = ["write_fcl"]


def _note(v: InputVariable | OutputVariable) -> str:
    if isinstance(v, InputVariable):
        return source_note(v) if v.source.kind is not SourceKind.NAMED else ""
    return relative_note(v) if v.relative_to is not None else ""


def _block(rb: RuleBase, out: list[str], reasons: list[str], losses: list[str] | None
           ) -> None:
    """FUZZIFY and DEFUZZIFY blocks; ``losses`` None: not lossy."""
    for kind, variables in (("FUZZIFY", rb.inputs), ("DEFUZZIFY", rb.outputs)):
        for v in variables.values():
            out.append(f"{kind} {v.name}")
            if _note(v):
                out.append(f"    (* {_note(v)} *)")
            for term, mf in v.terms.items():
                pts, why = as_points(mf, v.lo, v.hi)
                where = f"{'input' if kind == 'FUZZIFY' else 'output'} '{v.name}', term '{term}'"
                if why and losses is not None and isinstance(mf, Gaussian):
                    pts, error = gaussian_points(mf, v.lo, v.hi)
                    losses.append(f"{LOSSY}{where}: a gaussian is not piecewise linear; written "
                                  f"as {len(pts)} points, at most {error:.2g} from it on the "
                                  "range")
                elif why:
                    reasons.append(f"{where}: {why}; FCL terms are point lists")
                out.append(f"    TERM {term} := " + " ".join(f"({num(x)}, {num(m)})"
                                                             for x, m in pts) + ";")
            out.append(f"    RANGE := ({num(v.lo)} .. {num(v.hi)});")
            if kind == "DEFUZZIFY":
                out += ["    METHOD : COG;", f"    DEFAULT := {num(v.default)};"]  # type: ignore[union-attr]
            out += [f"END_{kind}", ""]


def write_fcl(rb: RuleBase, lossy: bool = False) -> tuple[str, list[str]]:
    """FCL text of ``rb`` and warnings; `ConversionError` for what FCL cannot hold
    (``lossy``: sources and relative_to become comments, gaussians points, each said)."""
    reasons, warnings = common_limits(rb, "FCL", lossy, "a (* comment *)")
    name = re.sub(r"\W", "_", rb.name).strip("_") or "rulebase"    # an FCL identifier
    out = [f"FUNCTION_BLOCK {'_' + name if name[0].isdigit() else name}", ""]
    if rb.description:
        out += [f"(* {rb.description.replace('*)', '* )')} *)", ""]
    for kind, variables in (("VAR_INPUT", rb.inputs), ("VAR_OUTPUT", rb.outputs)):
        out += [kind, *[f"    {n} : REAL;" for n in variables], "END_VAR", ""]
    _block(rb, out, reasons, warnings if lossy else None)
    if reasons:
        raise ConversionError("FCL", reasons)
    if rb.resolution != 101:
        warnings.append(f"FCL has no resolution: engine.resolution {rb.resolution} is not "
                        "written (a reader samples COG its own way)")
    keywords = {w: w.upper() for w in ("if", "then", "and", "or", "is", "not", "with")}
    out += ["RULEBLOCK rules", "    AND : MIN;", "    ACT : MIN;", "    ACCU : MAX;"]
    out += [f"    RULE {k + 1} : {rule_text(r, keywords)};" for k, r in enumerate(rb.rules)]
    out += ["END_RULEBLOCK", "", "END_FUNCTION_BLOCK"]
    return "\n".join(out) + "\n", warnings
