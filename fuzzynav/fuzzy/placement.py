"""Rules onto chips: each chip's rules use only that chip's input and output ports.

The 1990 chip's "4 inputs, 2 outputs" are its ports (SPEC section 5): a chip holds
``rules_per_chip`` rules over ``inputs_per_chip`` input ports and ``outputs_per_chip`` output
ports, and every rule on it stores a term (or "any") for each port. A chip rule (a rule's OR
term after DNF) can go on a chip whose input ports include every input it tests. Its
consequents may be split between chips (``A -> X and Y`` is ``A -> X`` plus ``A -> Y``: the host
combines the chips' output sets for the same output by max, which is also how each chip
aggregates), at the price of one more rule slot.

The algorithm is a deterministic greedy bin packing: chip rules are grouped by their
(inputs, outputs) port sets, the groups taken largest port sets first, and each group goes
onto the open chip whose port sets it grows least (first such chip on ties), else onto a new
chip. It is correct (every placement it returns respects every port and rule limit) but not
optimal: packing under port constraints is NP-hard, so it may use more chips than the least
possible. `Placement.lower_bound` is a bound no placement can beat.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from fuzzynav.errors import BoardCapacityError
from fuzzynav.fuzzy.compile import CompiledRuleBase
from fuzzynav.fuzzy.model import BoardConfig

__all__ = ["Chip", "ChipRule", "Placement", "board_capacity_problems", "check_board_capacity",
           "place_rules"]


@dataclass(frozen=True)
class ChipRule:
    """One rule slot of a chip: chip rule ``chip_rule`` of rule ``rule``, setting ``outputs``
    (output indices; all of the rule's consequents unless they were split between chips)."""

    rule: int
    chip_rule: int
    outputs: tuple[int, ...]


@dataclass(frozen=True)
class Chip:
    """The ports one chip uses (input and output indices, sorted) and the rules it holds."""

    inputs: tuple[int, ...]
    outputs: tuple[int, ...]
    rules: tuple[ChipRule, ...]


@dataclass(frozen=True)
class Placement:
    """Where each chip rule sits. ``chips`` may exceed the board's: then it does not fit."""

    chips: tuple[Chip, ...]
    unplaceable: tuple[str, ...]     # chip rules no chip can hold, and why
    lower_bound: int                 # no placement needs fewer chips than this

    @property
    def chips_needed(self) -> int:
        return max(1, len(self.chips))

    def rules_of_chip(self, chip: int) -> tuple[int, ...]:
        """The rule index of each slot of ``chip``, in slot order."""
        return tuple(slot.rule for slot in self.chips[chip].rules)


class _OpenChip:
    """A chip being filled; its port sets as bit masks (bit i: input or output i)."""

    def __init__(self) -> None:
        self.inputs = 0
        self.outputs = 0
        self.n_in = 0
        self.n_out = 0
        self.full = False             # every rule slot taken
        self.rules: list[ChipRule] = []

    def add(self, ins: int, outs: int, slots: list[ChipRule], rules_per_chip: int) -> None:
        self.inputs |= ins
        self.outputs |= outs
        self.n_in, self.n_out = self.inputs.bit_count(), self.outputs.bit_count()
        self.rules += slots
        self.full = len(self.rules) >= rules_per_chip

    def freeze(self) -> Chip:
        slots = sorted(self.rules, key=lambda s: (s.chip_rule, s.outputs))   # file order
        return Chip(_bits(self.inputs), _bits(self.outputs), tuple(slots))


def _bits(mask: int) -> tuple[int, ...]:
    return tuple(i for i in range(mask.bit_length()) if mask >> i & 1)


def _best(chips: list[_OpenChip], ins: int, outs: int, board: BoardConfig) -> int:
    """The chip this group grows least (the first on ties), or -1 when none can take it."""
    best, best_growth = -1, 1 << 30
    free_in, free_out = board.inputs_per_chip, board.outputs_per_chip
    for n, chip in enumerate(chips):
        if chip.full:
            continue
        new_in = (ins & ~chip.inputs).bit_count()
        if new_in > free_in - chip.n_in:
            continue
        growth = new_in + (outs & ~chip.outputs).bit_count()
        if growth < best_growth and growth - new_in <= free_out - chip.n_out:
            best, best_growth = n, growth
            if growth == 0:
                break
    return best


def _label(compiled: CompiledRuleBase, chip: int) -> str:
    r = compiled.chip_rule_owner[chip]
    chips = compiled.rule_chips[r]
    if len(chips) == 1:
        return f"rule {r}"
    return f"rule {r} (or-term {chips.index(chip) + 1} of {len(chips)})"


def _items(compiled: CompiledRuleBase, board: BoardConfig
           ) -> tuple[list[tuple[frozenset[int], frozenset[int], ChipRule]], list[str]]:
    """Every slot to place (a chip rule with a chunk of its outputs) and what cannot be."""
    items, unplaceable = [], []
    for c, conj in enumerate(compiled.chip_rules):
        ins = frozenset(compiled.literal_input[lit] for lit in conj)
        r = compiled.chip_rule_owner[c]
        if len(ins) > board.inputs_per_chip:
            unplaceable.append(
                f"{_label(compiled, c)} tests {len(ins)} inputs, a chip has "
                f"{board.inputs_per_chip} input ports ({len(ins) - board.inputs_per_chip} "
                "too many): split the rule")
            continue
        outs = sorted(dict.fromkeys(o for o, _ in compiled.rule_consequents[r]))
        step = board.outputs_per_chip
        for k in range(0, len(outs), step):
            chunk = tuple(outs[k:k + step])
            items.append((ins, frozenset(chunk), ChipRule(r, c, chunk)))
    return items, unplaceable


def place_rules(compiled: CompiledRuleBase, board: BoardConfig) -> Placement:
    """Place every chip rule of ``compiled`` onto chips of ``board``'s kind (as many chips as
    it takes; compare `Placement.chips_needed` with ``board.chips``)."""
    items, unplaceable = _items(compiled, board)
    groups: dict[tuple[tuple[int, ...], tuple[int, ...]], list[ChipRule]] = {}
    for ins, outs, slot in items:
        groups.setdefault((tuple(sorted(ins)), tuple(sorted(outs))), []).append(slot)
    order = sorted(groups, key=lambda k: (-(len(k[0]) + len(k[1])), -len(groups[k]), k))
    chips: list[_OpenChip] = []
    for key in order:
        in_mask = sum(1 << i for i in key[0])
        out_mask = sum(1 << o for o in key[1])
        todo = groups[key]
        while todo:                   # as many of the group as fit on the best chip, again
            n = _best(chips, in_mask, out_mask, board)
            if n < 0:
                chips.append(_OpenChip())
                n = len(chips) - 1
            target = chips[n]
            room = board.rules_per_chip - len(target.rules)
            target.add(in_mask, out_mask, todo[:room], board.rules_per_chip)
            todo = todo[room:]
    return Placement(tuple(c.freeze() for c in chips), tuple(unplaceable),
                     _lower_bound(items, board))


def _lower_bound(items: list[tuple[frozenset[int], frozenset[int], ChipRule]],
                 board: BoardConfig) -> int:
    used_in = set().union(*(i for i, _, _ in items)) if items else set()
    used_out = set().union(*(o for _, o, _ in items)) if items else set()
    return max(1, math.ceil(len(items) / board.rules_per_chip),
               math.ceil(len(used_in) / board.inputs_per_chip),
               math.ceil(len(used_out) / board.outputs_per_chip))


def board_capacity_problems(compiled: CompiledRuleBase, board: BoardConfig,
                            placement: Placement | None = None) -> list[str]:
    """What of ``compiled`` does not fit ``board``, each with by how much ([] when it fits)."""
    placement = placement or place_rules(compiled, board)
    hint = _wider_chips(compiled, board) if placement.unplaceable else ""
    problems = [why + hint for why in placement.unplaceable]
    needed = placement.chips_needed
    if needed > board.chips:
        slots = sum(len(c.rules) for c in placement.chips)
        expanded = (" after expanding OR" if len(compiled.chip_rules) != len(compiled.rule_chips)
                    else "")
        bound = placement.lower_bound
        floor = f" (no placement takes fewer than {bound})" if bound < needed else ""
        problems.append(
            f"{slots} rule slots{expanded} on chips of {board.rules_per_chip} rules, "
            f"{board.inputs_per_chip} input and {board.outputs_per_chip} output ports take "
            f"{needed} chips{floor}, the board has {board.chips}: set board.chips to {needed}")
    return problems


def _wider_chips(compiled: CompiledRuleBase, board: BoardConfig) -> str:
    """", or ..." : the chip's other configuration (half the rules, twice the ports: the same
    memory, 51 x 8 x 4 for the 1990 chip) and the chips it would take, when it holds all."""
    wide = dataclasses.replace(board, rules_per_chip=max(1, board.rules_per_chip // 2),
                               inputs_per_chip=2 * board.inputs_per_chip,
                               outputs_per_chip=2 * board.outputs_per_chip)
    other = place_rules(compiled, wide)
    if other.unplaceable:
        return ""
    return (f", or configure the chips {wide.rules_per_chip} x {wide.inputs_per_chip} x "
            f"{wide.outputs_per_chip} (rules x inputs x outputs, the same memory: "
            f"board.rules_per_chip {wide.rules_per_chip}, inputs_per_chip "
            f"{wide.inputs_per_chip}, outputs_per_chip {wide.outputs_per_chip}), which takes "
            f"{other.chips_needed} chip{'s' if other.chips_needed != 1 else ''}")


def check_board_capacity(compiled: CompiledRuleBase, board: BoardConfig) -> Placement:
    """The placement; `BoardCapacityError` listing every violation when it does not fit."""
    placement = place_rules(compiled, board)
    problems = board_capacity_problems(compiled, board, placement)
    if problems:
        raise BoardCapacityError(problems)
    return placement
