"""How `templates/uci_wall_follow.yaml`'s inputs were chosen, on the training rows alone.

    OMP_NUM_THREADS=1 taskset -c 0 python benchmarks/uci_arcs.py [sensor_readings_24.data]

The UCI robot went round its room four times, 1364 rows a round: the first three rounds
(the first 75 % of the rows, `bench_learn.HOLDOUT`) train, the fourth is held out and is
never read here. Candidates: the nearest echo (minimum) over every arc of 1 to 7 adjacent
transducers (168), board-quantised (`bench_learn.quantised`). Score: leave-one-round-out
on the three training rounds (a crisp scikit-learn tree of <= 102 leaves trained on two,
its share right on the third, the mean of the three). Every pair is scored; from each of
the two best, greedy forward selection up to the chip's 4 input ports. Then the shipped
template, learnt by ``fuzzynav learn --method tree`` on two training rounds, classifies the
third (rounds reordered so that it comes last and is the ``holdout``: the tree does not
depend on the order of its rows).
"""

from __future__ import annotations

import itertools
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
from bench_learn import (  # the script's own folder is on sys.path
    HERE,
    UCI_FILE,
    UCI_RATES,
    quantised,
    right_share,
    uci_log,
)

from fuzzynav import learn_rulebase

ROUND = 1364
TRAIN_ROUNDS = 3
Arc = tuple[int, int]              # first transducer (US index - 1), number of transducers


def training_rows(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """The readings (rows, 24) and classes of the first three rounds only."""
    raw = pd.read_csv(path, header=0).iloc[:ROUND * TRAIN_ROUNDS]
    labels = raw.iloc[:, 24].str.strip().map(UCI_RATES).to_numpy()
    return raw.iloc[:, :24].to_numpy(np.float64), labels


def arcs(readings: np.ndarray) -> dict[Arc, np.ndarray]:
    """Every arc's minimum, quantised to the board's 64 elements over [0, 5] m."""
    return {(first, n): quantised(readings[:, [(first + d) % 24 for d in range(n)]]
                                  .min(axis=1)[:, None], [(0.0, 5.0)], 64)[:, 0]
            for n in range(1, 8) for first in range(24)}


def score(codes: dict[Arc, np.ndarray], chosen: list[Arc], labels: np.ndarray) -> float:
    from sklearn.tree import DecisionTreeClassifier

    x = np.column_stack([codes[a] for a in chosen])
    rounds = np.arange(len(labels)) // ROUND
    shares = [np.mean(DecisionTreeClassifier(random_state=0, max_leaf_nodes=102)
                      .fit(x[rounds != r], labels[rounds != r]).predict(x[rounds == r])
                      == labels[rounds == r]) for r in range(TRAIN_ROUNDS)]
    return 100.0 * float(np.mean(shares))


def main() -> None:
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "data" / UCI_FILE
    readings, labels = training_rows(path)
    codes = arcs(readings)
    pairs = sorted(((score(codes, [a, b], labels), a, b)
                    for a, b in itertools.combinations(codes, 2)), reverse=True)
    for pair_share, a, b in pairs[:2]:
        chosen = [a, b]
        print(f"pair {chosen}: {pair_share:.2f} %")
        while len(chosen) < 4:
            share, arc = max((score(codes, [*chosen, c], labels), c)
                             for c in codes if c not in chosen)
            chosen.append(arc)
            print(f"  + {arc}: {share:.2f} %")
    template = HERE / "templates" / "uci_wall_follow.yaml"
    print(f"{template.name}, method tree, validation round 1, 2, 3:",
          " ".join(f"{s:.2f} %" for s in learnt_by_round(path, template)))


def learnt_by_round(path: Path, template: Path) -> list[float]:
    """Per training round, the share of its rows right by the base learnt on the other two."""
    lines = path.read_text(encoding="ascii").splitlines()
    header, rows = lines[0], lines[1:1 + ROUND * TRAIN_ROUNDS]
    shares = []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(TRAIN_ROUNDS):
            held = rows[r * ROUND:(r + 1) * ROUND]
            order = rows[:r * ROUND] + rows[(r + 1) * ROUND:] + held
            data = Path(tmp) / f"round{r}.data"
            data.write_text("\n".join([header, *order]) + "\n", encoding="ascii")
            log, rates = uci_log(data, Path(tmp) / f"round{r}.csv")
            rb = learn_rulebase(log, template, method="tree", holdout=1 / 3).rulebase
            right, _ = right_share(rb, log, rates)
            shares.append(100.0 * float(right[-ROUND:].mean()))
    return shares


if __name__ == "__main__":
    main()
