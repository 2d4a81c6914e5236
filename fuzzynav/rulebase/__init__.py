"""Rule-base files: the rule grammar, the JSON Schema, the loader and check's warnings.

``load_rulebase(path)`` is the entry point; see SPEC section 6 for the file format.
"""

from __future__ import annotations

from fuzzynav.rulebase.grammar import RuleSyntaxError, parse_rule
from fuzzynav.rulebase.loader import (
    load_rulebase,
    read_rulebase,
    rulebase_from_dict,
    rulebase_from_document,
)
from fuzzynav.rulebase.schema import rulebase_schema

__all__ = [
    "RuleSyntaxError",
    "load_rulebase",
    "parse_rule",
    "read_rulebase",
    "rulebase_from_dict",
    "rulebase_from_document",
    "rulebase_schema",
]
