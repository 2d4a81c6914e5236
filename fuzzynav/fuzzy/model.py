"""The immutable description of a rule base: variables, terms, rule trees, board settings.

A `RuleBase` is what a YAML file (or Python code) describes; it holds no run state.
An engine compiled from it (``rb.engine(mode=...)``) holds the tables and run state.
Names here are still names: the engine resolves them to indices once, at compile time.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, TypeAlias

from fuzzynav.fuzzy.membership import MembershipFunction

if TYPE_CHECKING:
    from fuzzynav.fuzzy.engine import Engine

__all__ = [
    "And",
    "BoardConfig",
    "Consequent",
    "Expr",
    "InputVariable",
    "Is",
    "Mode",
    "Or",
    "OutputVariable",
    "Reduce",
    "Rule",
    "RuleBase",
    "Source",
    "SourceKind",
]


class Mode(enum.Enum):
    """The arithmetic an engine runs: the chip's fixed point, or floating point."""

    BOARD = "board"
    FLOAT = "float"


class SourceKind(enum.Enum):
    """Where a navigator takes an input from (the fuzzy engine does not interpret it)."""

    NAMED = "named"            # supplied by name (--set, a CSV column, a dict key)
    SONAR = "sonar"            # reduce over a set of sonar readings [m]
    GOAL_BEARING = "goal_bearing"    # goal direction in the platform frame [deg]
    GOAL_DISTANCE = "goal_distance"  # distance to the goal [m]
    GOAL_RANGE = "goal_range"        # sonar range toward the goal, between two beams [m]
    GOAL_FREE = "goal_free"          # goal_range - goal distance: > 0 when the way is free [m]
    PREVIOUS = "previous"            # an output's crisp value at the previous inference


class Reduce(enum.Enum):
    MIN = "min"
    MEAN = "mean"


@dataclass(frozen=True)
class Source:
    """Where an input comes from; ``previous`` names the output fed back (PREVIOUS only)."""

    kind: SourceKind = SourceKind.NAMED
    sonar_indices: tuple[int, ...] = ()
    reduce: Reduce = Reduce.MIN
    previous: str | None = None


@dataclass(frozen=True)
class BoardConfig:
    """The emulated board (SPEC section 5); defaults are the recalled 1990 chip."""

    elements: int = 64            # points per universe
    grade_bits: int = 4           # membership grades 0 .. 2**grade_bits - 1
    rules_per_chip: int = 102     # rule slots of one chip
    inputs_per_chip: int = 4      # input ports of one chip: its rules test only these
    outputs_per_chip: int = 2     # output ports of one chip: its rules set only these
    chips: int = 1                # chips on the board, output sets combined by max

    @property
    def max_grade(self) -> int:
        return (1 << self.grade_bits) - 1


@dataclass(frozen=True)
class InputVariable:
    name: str
    lo: float
    hi: float
    terms: Mapping[str, MembershipFunction]
    source: Source = field(default_factory=Source)


@dataclass(frozen=True)
class OutputVariable:
    name: str
    lo: float
    hi: float
    terms: Mapping[str, MembershipFunction]
    default: float
    relative_to: str | None = None   # final value = that input's crisp value + centroid


@dataclass(frozen=True)
class Is:
    """``variable is term`` (``is not`` when negated)."""

    variable: str
    term: str
    negated: bool = False


@dataclass(frozen=True)
class And:
    operands: tuple[Expr, ...]


@dataclass(frozen=True)
class Or:
    operands: tuple[Expr, ...]


Expr: TypeAlias = Is | And | Or


@dataclass(frozen=True)
class Consequent:
    variable: str
    term: str


@dataclass(frozen=True)
class Rule:
    antecedent: Expr
    consequents: tuple[Consequent, ...]
    weight: float = 1.0       # 0 < weight <= 1, multiplies the firing strength
    text: str = ""            # as written, for reports


@dataclass(frozen=True)
class RuleBase:
    """An immutable rule base. ``engine()`` compiles it into a runnable engine."""

    name: str
    inputs: Mapping[str, InputVariable]
    outputs: Mapping[str, OutputVariable]
    rules: tuple[Rule, ...]
    description: str = ""
    mode: Mode = Mode.BOARD
    resolution: int = 101           # float-mode samples per universe
    board: BoardConfig = field(default_factory=BoardConfig)
    file: str | None = None         # where it was loaded from, for reports

    def __post_init__(self) -> None:
        # Freeze the mappings so that a RuleBase can be shared between engines and threads.
        object.__setattr__(self, "inputs", MappingProxyType(dict(self.inputs)))
        object.__setattr__(self, "outputs", MappingProxyType(dict(self.outputs)))

    def engine(self, mode: Mode | str | None = None) -> Engine:
        """Compile an engine in ``mode`` (default: the rule base's own ``mode``)."""
        from fuzzynav.fuzzy.engine import Engine

        return Engine(self, mode if mode is not None else self.mode)
