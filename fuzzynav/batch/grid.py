"""The run grid of a sweep: one `RunSpec` per point of the cross product.

A run's identity (`RunSpec.run_id`) is a digest of everything that decides its result: the
world and rule-base *contents* (so an edited rule base gives new runs, never stale rows),
their labels, the mode, the seed, the duration and the override values. Reruns skip the ids
already in the results store. A controller (``module:factory``) is known by its name only,
not its code: after editing one, run into a new folder (or delete its rows).
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass
from typing import Any

from fuzzynav.batch.sweepfile import InputFile, Sweep
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.model import Mode
from fuzzynav.sim.runconfig import RunConfig

__all__ = ["RunSpec", "expand"]


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: what ``fuzzynav run`` would be given."""

    world: InputFile
    rulebase: InputFile | None               # None: a controller drives (``controller``)
    mode: Mode | None
    seed: int
    duration_s: float | None = None
    overrides: tuple[tuple[str, Any], ...] = ()
    #: Extra identity columns (a bench's family, world seed, ...): part of the run's id
    #: and of its row; none for a sweep.
    tags: tuple[tuple[str, Any], ...] = ()
    #: A controller ``module:factory`` in place of the rule base (`fuzzynav.sim.controllers`).
    controller: str | None = None

    @property
    def driver(self) -> str:
        """What drives the run, as its ``rulebase`` column names it: the rule base's label
        or the controller's ``module:factory``."""
        return self.controller or (self.rulebase.label if self.rulebase else "")

    def __post_init__(self) -> None:
        if (self.rulebase is None) == (self.controller is None):
            raise ParameterError("RunSpec: expected a rule base or a controller, one of them")

    @property
    def run_id(self) -> str:
        """A stable 20-hex-digit identity (module docstring)."""
        ident = {
            "world": [self.world.label, self.world.sha256],
            "rulebase": None if self.rulebase is None else [self.rulebase.label,
                                                            self.rulebase.sha256],
            "mode": None if self.mode is None else self.mode.value,
            "seed": self.seed,
            "duration_s": self.duration_s,
            "overrides": [[k, _plain(v)] for k, v in self.overrides],
        }
        if self.controller is not None:  # absent for rule bases: their ids stay as they were
            ident["controller"] = self.controller
        if self.tags:  # absent for sweeps: their ids stay what they were
            ident["tags"] = [[k, _plain(v)] for k, v in self.tags]
        text = json.dumps(ident, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]

    def config(self, base: RunConfig | None = None) -> RunConfig:
        """The RunConfig of this run: ``base`` (default ``RunConfig()``) with its settings."""
        changes: dict[str, Any] = {key: _plain(value) for key, value in self.overrides}
        if self.duration_s is not None:
            changes["duration_s"] = self.duration_s
        if self.mode is not None:
            changes["mode"] = self.mode.value
        return (base or RunConfig()).with_overrides(changes)

    def identity(self) -> dict[str, Any]:
        """The leading columns of this run's row: tags, world, rulebase, mode, seed,
        overrides."""
        row: dict[str, Any] = {key: _plain(value) for key, value in self.tags}
        row.update({
            "world": self.world.label,
            "rulebase": self.driver,
            "mode": None if self.mode is None else self.mode.value,
            "seed": self.seed,
        })
        row.update((key, _plain(value)) for key, value in self.overrides)
        return row


def expand(sweep: Sweep) -> list[RunSpec]:
    """Every run of ``sweep``, in file order with seeds varying fastest."""
    keys = sweep.override_keys
    value_lists = [values for _, values in sweep.overrides]
    drivers: list[tuple[InputFile | None, Mode | None, str | None]] = [
        (rulebase, mode, None) for rulebase in sweep.rulebases for mode in sweep.modes]
    drivers += [(None, None, controller) for controller in sweep.controllers]
    specs = []
    for world, (rulebase, mode, controller), combo, seed in itertools.product(
            sweep.worlds, drivers, itertools.product(*value_lists), sweep.seeds):
        specs.append(RunSpec(world, rulebase, mode, seed, sweep.duration_s,
                             tuple(zip(keys, combo, strict=True)), controller=controller))
    return specs


def _plain(value: Any) -> Any:
    """Tuples back to lists (what the file said; what JSON and Parquet hold)."""
    return [_plain(v) for v in value] if isinstance(value, tuple) else value
