"""The bounds every YAML document must keep, checked before anything walks it.

At most `MAX_DOCUMENT_BYTES` of text, and `MAX_DOCUMENT_NODES` nodes once aliases are
expanded. libyaml shares an aliased node, so a "billion laughs" file (nine levels of nine
aliases of the level before: 9^9 strings in 384 bytes) parses in milliseconds, but every walk
over the data (building it, schema validation, positions) expands it. It is refused at the
alias that crosses the bound, after one pass over the parser's events that costs about as much
as parsing; an alias inside the node it names (a cycle) is refused too. The parser (libyaml's,
by PyYAML) lives here because that pass uses the same one as `fuzzynav.yamlsource`.
"""

from __future__ import annotations

import yaml

try:  # libyaml's C parser: ~100x faster than a pure-Python one on a 250-rule file
    from yaml.cyaml import CParser as YamlParser  # type: ignore[attr-defined]
except ImportError:  # pragma: no cover - wheels ship it; a source build may not
    from yaml.composer import Composer as _Composer
    from yaml.parser import Parser as _PyParser
    from yaml.reader import Reader as _Reader
    from yaml.scanner import Scanner as _Scanner

    class YamlParser(_Reader, _Scanner, _PyParser, _Composer):  # type: ignore[no-redef]
        def __init__(self, stream: str) -> None:
            _Reader.__init__(self, stream)
            _Scanner.__init__(self)
            _PyParser.__init__(self)
            _Composer.__init__(self)

from fuzzynav.errors import Problem

__all__ = ["MAX_DOCUMENT_BYTES", "MAX_DOCUMENT_NODES", "YamlParser", "byte_position",
           "bytes_problem", "size_problem"]

#: The most bytes a YAML/JSON file may hold (shipped files hold at most ~10 KB).
MAX_DOCUMENT_BYTES = 4 * 1024 * 1024
#: The most nodes (scalars, lists, mappings, keys included) a document may expand to, an alias
#: counting as the size of what it names (shipped files: at most ~600). Building and checking
#: this many takes seconds; a 20,000-edge world is ~60,000.
MAX_DOCUMENT_NODES = 250_000


def size_problem(text: str, file: str) -> Problem | None:
    """The problem of ``text`` when it passes a bound, located where it does; else None."""
    if len(text) > MAX_DOCUMENT_BYTES // 4:  # a character is at most 4 bytes
        data = text.encode("utf-8", errors="replace")
        if len(data) > MAX_DOCUMENT_BYTES:
            return bytes_problem(file, data)
    # Aliases are written '*name'; without one, a document has at most ~1 node a byte.
    if "*" in text or len(text) > MAX_DOCUMENT_NODES // 2:
        return _expansion_problem(text, file)
    return None


def bytes_problem(file: str, data: bytes) -> Problem:
    """The file is longer than the bound: located at its first byte beyond it."""
    line, col = byte_position(data, MAX_DOCUMENT_BYTES)
    return Problem(file, line, col, "", f"expected a file of at most {MAX_DOCUMENT_BYTES:,} "
                                        "bytes (4 MiB), but it goes on past that here")


def byte_position(data: bytes, offset: int) -> tuple[int, int]:
    """1-based (line, column in characters) of byte ``offset`` of UTF-8 ``data``."""
    before = data[:offset].decode("utf-8", errors="replace").removeprefix("\ufeff")  # unseen
    return before.count("\n") + 1, len(before) - (before.rfind("\n") + 1) + 1


def _expansion_problem(text: str, file: str) -> Problem | None:
    """The problem of a document whose expanded size passes `MAX_DOCUMENT_NODES` (or that
    holds an alias inside the node it names, a cycle), at the alias or node that does it.

    One pass over the parser's events, which share nothing: an anchored node's expanded
    size is recorded when it ends, and an alias adds that size. A syntax error is left for
    the composer to report."""
    parser = YamlParser(text)
    sizes: dict[str, int] = {}
    open_nodes: list[tuple[str | None, int]] = []  # (anchor, count before it)
    count = 0
    try:
        while (event := parser.get_event()) is not None:
            if isinstance(event, yaml.AliasEvent):
                anchor = str(event.anchor)
                if any(a == anchor for a, _ in open_nodes):
                    return _node_problem(file, event, f"alias '*{anchor}' stands inside the "
                                         "node it names: a cycle, which plain data cannot hold")
                count += sizes.get(anchor, 1)
            elif isinstance(event, yaml.ScalarEvent | yaml.CollectionStartEvent):
                count += 1
                if isinstance(event, yaml.CollectionStartEvent):
                    open_nodes.append((event.anchor, count - 1))
                elif event.anchor is not None:
                    sizes[event.anchor] = 1
            elif isinstance(event, yaml.CollectionEndEvent):
                opened, before = open_nodes.pop()
                if opened is not None:
                    sizes[opened] = count - before
            if count > MAX_DOCUMENT_NODES:
                return _node_problem(file, event, _too_many(event, sizes))
    except yaml.YAMLError:
        return None
    finally:
        parser.dispose()
    return None


def _too_many(event: yaml.Event, sizes: dict[str, int]) -> str:
    bound = f"expected at most {MAX_DOCUMENT_NODES:,} nodes once aliases are expanded"
    if isinstance(event, yaml.AliasEvent):
        return (f"{bound}, but alias '*{event.anchor}' here (a node of "
                f"{sizes.get(str(event.anchor), 1):,}) brings the document past that")
    return f"{bound}, but the document goes on past that here"


def _node_problem(file: str, event: yaml.Event, message: str) -> Problem:
    mark = event.start_mark  # the parser marks every event
    line, col = (mark.line + 1, mark.column + 1) if mark is not None else (None, None)
    return Problem(file, line, col, "", message)
