"""Wang-Mendel rule generation (Wang & Mendel, IEEE T-SMC 22(6), 1992), with voting.

Each example votes for one rule: per input the term in which it has its highest grade
(the first on ties), per output likewise; its vote weighs the product of those grades
(the example's degree). Examples that share an antecedent are one cell of the rule grid;
a cell becomes one rule whose consequent, per output, is the term with the largest summed
degree. The 1992 paper keeps the single example of highest degree instead; summing is
Ishibuchi's weighted vote, steadier on noisy logs, and equal to the paper's whenever a cell
has one example. A cell whose examples vote for more than one consequent is a *conflict*:
resolved by the vote and reported. The rule's weight is the winner's share of its cell's
votes (its confidence, in (0, 1]; the least share over the outputs). Cells no example
reaches give no rule.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fuzzynav._types import FloatArray

__all__ = ["Conflict", "LearntRule", "wang_mendel"]


@dataclass(frozen=True)
class LearntRule:
    """One rule: a term index per input and per output, weight and summed degree."""

    antecedent: tuple[int, ...]
    consequent: tuple[int, ...]
    weight: float
    support: float
    examples: int


@dataclass(frozen=True)
class Conflict:
    """A cell whose examples disagreed: per output the summed degree of each term."""

    antecedent: tuple[int, ...]
    votes: tuple[tuple[float, ...], ...]
    chosen: tuple[int, ...]


def wang_mendel(input_grades: Sequence[FloatArray], output_grades: Sequence[FloatArray]
                ) -> tuple[list[LearntRule], list[Conflict]]:
    """Rules from (rows, terms) grades per input and per output (module docstring).

    Rules come in the order of their cells (by antecedent term indices), so the result
    does not depend on the order of the examples.
    """
    best_in = [np.argmax(g, axis=1) for g in input_grades]       # first maximum on ties
    best_out = [np.argmax(g, axis=1) for g in output_grades]
    rows = np.arange(len(best_out[0]))
    degree = np.ones(len(rows))
    for g, b in zip([*input_grades, *output_grades], [*best_in, *best_out], strict=True):
        degree = degree * g[rows, b]
    cells = np.column_stack(best_in) if best_in else np.zeros((len(rows), 0), np.int64)
    keys, cell_of = np.unique(cells, axis=0, return_inverse=True)
    cell_of = cell_of.ravel()
    rules: list[LearntRule] = []
    conflicts: list[Conflict] = []
    for c, key in enumerate(keys.tolist()):
        members = cell_of == c
        if not np.any(degree[members] > 0.0):
            continue          # only examples of degree 0 (a grade rounded to 0 on the board)
        votes = [np.bincount(b[members], weights=degree[members], minlength=g.shape[1])
                 for b, g in zip(best_out, output_grades, strict=True)]
        chosen = tuple(int(np.argmax(v)) for v in votes)
        shares = [float(v[k] / v.sum()) for v, k in zip(votes, chosen, strict=True)]
        rules.append(LearntRule(tuple(key), chosen, min(shares),
                                float(degree[members].sum()), int(members.sum())))
        if any(np.count_nonzero(v) > 1 for v in votes):
            conflicts.append(Conflict(tuple(key), tuple(tuple(v.tolist()) for v in votes),
                                      chosen))
    return rules, conflicts
