"""Safe YAML loading with positions, and schema validation that reports every problem.

A user file is read once into plain Python data (dict, list, str, int, float, bool, None)
plus a table of where each key and value stands, so that any later check can say
``FILE:LINE:COL: key.path: message``. Loading is safe: any tag outside YAML's core
schema (``!!python/object``, ``!foo``...) is refused before anything is constructed;
duplicate keys are errors. Structure is checked against a JSON Schema (the same schema
editors use), and jsonschema's errors are rewritten into our template:
"expected X, but got Y", with the valid names and a did-you-mean.
"""

from __future__ import annotations

import io
import json
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jsonschema
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError
from ruamel.yaml.nodes import MappingNode, Node, SequenceNode

from fuzzynav.errors import Problem, did_you_mean

__all__ = ["Document", "KeyPath", "load_document", "parse_document", "schema_problems"]

KeyPath = tuple[str | int, ...]

_CORE_TAGS = frozenset(
    f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "map", "seq")
)


@dataclass
class Document:
    """Plain data of one file, with the 1-based (line, col) of its keys and values."""

    file: str
    data: Any
    value_pos: dict[KeyPath, tuple[int, int]] = field(default_factory=dict)
    key_pos: dict[KeyPath, tuple[int, int]] = field(default_factory=dict)

    def where(self, path: KeyPath, *, at_key: bool = False) -> tuple[int | None, int | None]:
        """Position of ``path`` (its key with ``at_key``), else of its nearest ancestor."""
        table = self.key_pos if at_key else self.value_pos
        probe = tuple(path)
        if probe in table:
            return table[probe]
        while probe:
            probe = probe[:-1]
            if probe in self.value_pos:
                return self.value_pos[probe]
        return (1, 1) if self.value_pos else (None, None)

    def problem(self, path: KeyPath, message: str, *, at_key: bool = False) -> Problem:
        line, col = self.where(path, at_key=at_key)
        return Problem(self.file, line, col, dotted(path), message)


def dotted(path: KeyPath) -> str:
    """``("inputs", "front", "terms", 0)`` -> ``inputs.front.terms[0]``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def load_document(path: str | Path) -> Document | list[Problem]:
    """Read a YAML (or JSON, which is YAML) file; a list of problems when it cannot be read."""
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        return [Problem(name, None, None, "", "no such file")]
    except (OSError, UnicodeDecodeError) as exc:
        return [Problem(name, None, None, "", f"cannot read file: {exc}")]
    return parse_document(text, name)


def parse_document(text: str, file: str = "<string>") -> Document | list[Problem]:
    """Parse YAML text safely; a list of problems on syntax errors or forbidden tags."""
    yaml = YAML(typ="rt")
    try:
        root = yaml.compose(io.StringIO(text))
        tag_problems = [
            Problem(file, n.start_mark.line + 1, n.start_mark.column + 1, "",
                    f"tag '{_short_tag(n.tag)}' is not allowed: rule-base and world files "
                    "hold plain data only")
            for n in _walk_nodes(root)
            if str(n.tag) not in _CORE_TAGS
        ]
        if tag_problems:
            return tag_problems
        loaded = yaml.load(io.StringIO(text))
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark is not None else (None, None)
        what = " ".join(str(s) for s in (exc.context, exc.problem) if s)
        if "duplicate key" in str(exc.problem or ""):
            what = str(exc.problem).split(" with value")[0]
        return [Problem(file, line, col, "", f"invalid YAML: {what}")]
    doc = Document(file, None)
    doc.data = _plain(loaded, (), doc)
    if doc.data is not None and () not in doc.value_pos:
        doc.value_pos[()] = (1, 1)
    return doc


def _short_tag(tag: object) -> str:
    text = str(tag)
    return text.replace("tag:yaml.org,2002:", "!!")


def _walk_nodes(node: Node | None) -> Iterator[Node]:
    if node is None:
        return
    yield node
    if isinstance(node, MappingNode):
        for key, value in node.value:
            yield from _walk_nodes(key)
            yield from _walk_nodes(value)
    elif isinstance(node, SequenceNode):
        for item in node.value:
            yield from _walk_nodes(item)


def _plain(value: Any, path: KeyPath, doc: Document) -> Any:
    """Convert ruamel containers to dict/list, recording positions as we go."""
    if isinstance(value, CommentedMap):
        if path == ():
            doc.value_pos[()] = (value.lc.line + 1, value.lc.col + 1)
        out: dict[str, Any] = {}
        for key in value:
            sub = (*path, str(key))
            kl, kc = value.lc.key(key)
            doc.key_pos[sub] = (kl + 1, kc + 1)
            vl, vc = value.lc.value(key)
            doc.value_pos[sub] = (vl + 1, vc + 1)
            out[str(key)] = _plain(value[key], sub, doc)
        return out
    if isinstance(value, CommentedSeq):
        items = []
        for i, item in enumerate(value):
            sub = (*path, i)
            il, ic = value.lc.item(i)
            doc.value_pos[sub] = doc.key_pos[sub] = (il + 1, ic + 1)
            items.append(_plain(item, sub, doc))
        return items
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value)
    return str(value)


# ---------------------------------------------------------------- schema validation


def schema_problems(doc: Document, schema: Mapping[str, Any]) -> list[Problem]:
    """Every structural problem of ``doc`` against ``schema``, in our message template.

    Write schemas so that errors stay specific: a closed object (``additionalProperties:
    false``) with ``minProperties``/``maxProperties`` rather than ``oneOf`` where a value
    is "exactly one of these keys".
    """
    validator_cls = jsonschema.validators.validator_for(schema)
    validator = validator_cls(schema)
    problems: list[Problem] = []
    for error in validator.iter_errors(doc.data):
        problems.extend(_rewrite(doc, error))
    return problems


def _rewrite(doc: Document, error: jsonschema.ValidationError) -> list[Problem]:
    path: KeyPath = tuple(error.absolute_path)
    kind = error.validator
    expected: Any = error.validator_value
    schema = error.schema if isinstance(error.schema, Mapping) else {}
    found = _describe(error.instance)
    if kind == "additionalProperties" and isinstance(error.instance, Mapping):
        allowed = sorted(schema.get("properties", {}))
        return [
            doc.problem((*path, key),
                        f"unknown key '{key}'; expected one of: {', '.join(allowed)}"
                        + did_you_mean(str(key), allowed), at_key=True)
            for key in error.instance
            if key not in allowed
        ]
    if kind == "required":
        missing = str(error.message).split("'")[1] if "'" in error.message else error.message
        return [doc.problem(path, f"missing required key '{missing}'")]
    if kind == "enum":
        choices = [str(c) for c in expected]
        return [doc.problem(path, f"expected one of: {', '.join(choices)}, but got {found}"
                            + did_you_mean(str(error.instance), choices))]
    if kind == "type":
        return [doc.problem(path, f"expected {_type_words(expected)}, "
                                  f"but got {found}")]
    if kind in ("minItems", "maxItems"):
        instance: Any = error.instance
        n = len(instance)
        bound = "at least" if kind == "minItems" else "at most"
        return [doc.problem(path, f"expected {bound} {expected} items, but got {n}")]
    if kind in ("minProperties", "maxProperties") and isinstance(error.instance, Mapping):
        keys = sorted(schema.get("properties", {}))
        return [doc.problem(path, f"expected exactly one of: {', '.join(keys)}, but got "
                                  f"{len(error.instance)} keys")]
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        words = {"minimum": ">=", "maximum": "<=", "exclusiveMinimum": ">",
                 "exclusiveMaximum": "<"}[kind]
        return [doc.problem(path, f"expected a number {words} {expected}, "
                                  f"but got {found}")]
    if kind in ("oneOf", "anyOf") and error.context:
        best = jsonschema.exceptions.best_match(error.context)
        return _rewrite(doc, best)
    if kind == "pattern":
        return [doc.problem(path, f"expected text matching {expected!r}, "
                                  f"but got {found}")]
    return [doc.problem(path, error.message)]


def _type_words(expected: str | Sequence[str]) -> str:
    names = {"number": "a number", "integer": "an integer", "string": "text",
             "object": "a mapping", "array": "a list", "boolean": "true or false",
             "null": "nothing"}
    if isinstance(expected, str):
        return names.get(expected, expected)
    return " or ".join(names.get(e, e) for e in expected)


def _describe(value: Any) -> str:
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "nothing"
    if isinstance(value, str):
        return f"text '{value}'"
    return json.dumps(value)
