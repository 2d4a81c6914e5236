"""Compare two benches of the same suite run for run: goals by family, the flips, a sign test.

    python benchmarks/bench_compare.py runs/BASE runs/NEW [runs/BASE2 runs/NEW2 ...]

Each pair of folders is what ``fuzzynav bench SUITE --out DIR`` wrote for the same suite
(results.parquet), the shipped navigator and a changed one; several pairs (train sets A, B,
C of ``benchmarks/subgoal``) are pooled. A run is matched by (family, world seed, run seed);
only runs both benches finished count. Printed: goals and collisions per family and in all,
the runs gained and lost, and the two-sided sign test's p on the flips (scipy's binomtest:
with nothing changed but the run seed a quarter to a third of rooms and mazes flip, README
"The sub-goal choice", so a gain of a few runs is noise).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd
from scipy.stats import binomtest  # type: ignore[import-untyped]

_KEY = ["family", "world_seed", "seed"]


def paired(base: Path, new: Path) -> pd.DataFrame:
    """One row a run both benches hold: family, world seed, run seed, the two outcomes."""
    cols = [*_KEY, "outcome"]
    a = pd.read_parquet(base / "results.parquet", columns=cols)
    b = pd.read_parquet(new / "results.parquet", columns=cols)
    return a.merge(b, on=_KEY, suffixes=("_base", "_new"))


def summary(runs: pd.DataFrame) -> pd.DataFrame:
    """Per family (and ``all``): runs, goals and collisions of each, gained, lost, p."""
    rows = []
    groups = [*runs.groupby("family"), ("all", runs)]
    for family, g in groups:
        base_goal = g.outcome_base == "goal_reached"
        new_goal = g.outcome_new == "goal_reached"
        gained, lost = int((new_goal & ~base_goal).sum()), int((base_goal & ~new_goal).sum())
        p = binomtest(gained, gained + lost).pvalue if gained + lost else 1.0
        rows.append({"family": family, "runs": len(g), "goals base": int(base_goal.sum()),
                     "goals new": int(new_goal.sum()),
                     "coll. base": int((g.outcome_base == "collision").sum()),
                     "coll. new": int((g.outcome_new == "collision").sum()),
                     "gained": gained, "lost": lost, "sign test p": round(float(p), 3)})
    return pd.DataFrame(rows).set_index("family")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path, help="BASE NEW [BASE2 NEW2 ...]")
    args = parser.parse_args()
    if len(args.dirs) % 2:
        parser.error("expected pairs of bench folders: BASE NEW [BASE2 NEW2 ...]")
    pairs = list(zip(args.dirs[::2], args.dirs[1::2], strict=True))
    runs = pd.concat([paired(a, b) for a, b in pairs], ignore_index=True)
    print(summary(runs).to_string())


if __name__ == "__main__":
    main()
