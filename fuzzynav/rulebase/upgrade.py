"""Rewrite rule-base files of earlier versions (``fuzzynav fmt --upgrade``), keeping comments.

Version 1 files limited each rule (``board.inputs_per_rule``, ``board.outputs_per_rule``);
the board now has ports per chip (``inputs_per_chip``, ``outputs_per_chip``) and rules are
placed onto chips (`fuzzynav.fuzzy.placement`). The upgrade renames the keys, keeping their
values and comments, and when the rules then take more chips than ``board.chips`` says, sets
``chips`` to the number the placement takes (the file ran on the board before, so it still
does), with a note. The result is in canonical form (`fuzzynav.rulebase.fmt`).
"""

from __future__ import annotations

import io
from pathlib import Path

from ruamel.yaml.comments import CommentedMap

from fuzzynav.errors import RuleBaseError
from fuzzynav.fuzzy.compile import compile_rulebase
from fuzzynav.fuzzy.placement import place_rules
from fuzzynav.rulebase.fmt import _yaml, format_text
from fuzzynav.rulebase.loader import OLD_BOARD_KEYS, rulebase_from_document
from fuzzynav.yamlsource import parse_document

__all__ = ["upgrade_file", "upgrade_text"]


def _rename(board: CommentedMap, notes: list[str]) -> None:
    for old, new in OLD_BOARD_KEYS.items():
        if old not in board:
            continue
        comment = board.ca.items.pop(old, None)
        if new in board:
            del board[old]
            notes.append(f"board.{old} dropped: board.{new} is already set")
            continue
        pos = list(board).index(old)
        value = board.pop(old)
        board.insert(pos, new, value)
        if comment is not None:
            board.ca.items[new] = comment
        notes.append(f"board.{old}: {value} -> board.{new}: {value} (ports per chip)")


def _dump(data: CommentedMap) -> str:
    out = io.StringIO()
    _yaml().dump(data, out)
    return out.getvalue()


def upgrade_text(text: str, file: str = "<string>") -> tuple[str, list[str]]:
    """(upgraded canonical text, notes on what changed); `RuleBaseError` on problems that
    the upgrade does not mend."""
    data = _yaml().load(text)
    notes: list[str] = []
    board = data.get("board") if isinstance(data, CommentedMap) else None
    if isinstance(board, CommentedMap):
        _rename(board, notes)
    renamed = _dump(data) if notes else text
    loaded = parse_document(renamed, file)
    if isinstance(loaded, list):
        raise RuleBaseError(loaded)
    rb = rulebase_from_document(loaded, lines=renamed.splitlines())
    placement = place_rules(compile_rulebase(rb), rb.board)
    if placement.chips_needed > rb.board.chips and not placement.unplaceable:
        if not isinstance(board, CommentedMap):
            board = CommentedMap()
            data["board"] = board
        board["chips"] = placement.chips_needed
        notes.append(f"board.chips: {rb.board.chips} -> {placement.chips_needed} (the rules "
                     f"placed onto chips of {rb.board.inputs_per_chip} input and "
                     f"{rb.board.outputs_per_chip} output ports take "
                     f"{placement.chips_needed})")
        renamed = _dump(data)
    return format_text(renamed, file), notes


def upgrade_file(path: str | Path) -> tuple[str, str, list[str]]:
    """(original, upgraded) text of a rule-base file, and notes on what changed."""
    text = Path(path).read_text(encoding="utf-8")
    upgraded, notes = upgrade_text(text, str(path))
    return text, upgraded, notes
