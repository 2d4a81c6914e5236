"""Learning wall following from a sonar log: fuzzynav learn on the board against a tree.

    OMP_NUM_THREADS=1 python benchmarks/bench_learn.py [--log LOG.csv] [--seeds 0,1,2]
        [--uci sensor_readings_24.data]

The log (default: built by `wallfollow_logs.build`, the shipped wall follower on 12
worlds) is split in time: the first 75 % of the rows train, the last 25 % test (whole
worlds the learner never saw). ``fuzzynav.learn_rulebase`` (wang-mendel+fit, template
``templates/wall_follow_right.yaml``) learns on the board; a held-out row counts as right
when the learnt base's turn rate, on the board, is nearest the row's own action's rate.
The anchor is a crisp decision tree (scikit-learn, the ``bench`` extra) on the same
inputs quantised to the board's elements. Learning time is CPU time of this process
(``time.process_time``; run with one thread for one core). Targets (issue 17): >= 95 %
held out, within 2 points of the tree, <= 102 rules, <= 60 s.

``--uci FILE``: the UCI "Wall-Following Robot Navigation" data (24 ultrasound readings and
the class per line, 5456 rows), its classes mapped to turn rates (`UCI_RATES`), US1..US24
taken as sonar indices 0..23 (US1 faces forward; counter-clockwise assumed), template
``templates/wall_follow_left.yaml``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
from wallfollow_logs import ACTIONS, build  # the script's own folder is on sys.path

from fuzzynav import learn_rulebase
from fuzzynav.learn.examples import read_examples

HERE = Path(__file__).resolve().parent

UCI_RATES = {"Move-Forward": 0.0, "Slight-Right-Turn": -18.0, "Sharp-Right-Turn": -41.0,
             "Slight-Left-Turn": 18.0}
HOLDOUT = 0.25


def uci_log(path: Path, out: Path) -> tuple[Path, dict[str, float]]:
    """The UCI file as a log of ``sonar_NN_m`` columns and ``turn_rate``."""
    raw = pd.read_csv(path, header=None)
    log = pd.DataFrame({f"sonar_{i:02d}_m": raw[i].astype(float) for i in range(24)})
    log["turn_rate"] = raw[24].str.strip().map(UCI_RATES)
    log.to_csv(out, index=False)
    return out, UCI_RATES


def tree_accuracy(x: np.ndarray, y: np.ndarray, cut: int, ranges: list[tuple[float, float]],
                  elements: int) -> float:
    """A crisp decision tree on the board-quantised inputs: its held-out accuracy."""
    try:
        from sklearn.tree import DecisionTreeClassifier
    except ImportError:
        sys.exit("the tree anchor needs scikit-learn: pip install '.[bench]'")
    q = np.column_stack([np.clip(np.floor((x[:, k] - lo) * (elements - 1) / (hi - lo) + 0.5),
                                 0, elements - 1) for k, (lo, hi) in enumerate(ranges)])
    tree = DecisionTreeClassifier(random_state=0).fit(q[:cut], y[:cut])
    return float(np.mean(tree.predict(q[cut:]) == y[cut:]))


def one(log: Path, template: Path, rates: dict[str, float], seed: int) -> dict[str, object]:
    start = time.process_time()
    result = learn_rulebase(log, template, holdout=HOLDOUT, seed=seed)
    seconds = time.process_time() - start
    rb = result.rulebase
    ex = read_examples(log, rb)
    cut = ex.rows - round(ex.rows * HOLDOUT)
    out = rb.engine("board").infer_batch({n: ex.inputs[:, k]
                                          for k, n in enumerate(rb.inputs)})["turn_rate"]
    values = np.array(sorted(rates.values()))
    nearest = values[np.argmin(np.abs(out[:, None] - values[None, :]), axis=1)]
    right = nearest == ex.targets[:, 0]
    ranges = [(v.lo, v.hi) for v in rb.inputs.values()]
    return {"seed": seed, "rows": ex.rows, "rules": len(rb.rules),
            "train_%": 100 * right[:cut].mean(), "test_%": 100 * right[cut:].mean(),
            "tree_test_%": 100 * tree_accuracy(ex.inputs, ex.targets[:, 0], cut, ranges,
                                                rb.board.elements),
            "cpu_s": seconds}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log", type=Path)
    parser.add_argument("--uci", type=Path)
    parser.add_argument("--seeds", default="0,1,2")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        if args.uci is not None:
            log, rates = uci_log(args.uci, Path(tmp) / "uci.csv")
            template = HERE / "templates" / "wall_follow_left.yaml"
        else:
            log, rates = args.log or Path(tmp) / "log.csv", ACTIONS
            if args.log is None:
                build().to_csv(log, index=False, float_format="%.6g")
            template = HERE / "templates" / "wall_follow_right.yaml"
        table = pd.DataFrame([one(log, template, rates, s) for s in seeds])
    table["gap_points"] = table["tree_test_%"] - table["test_%"]
    print(table.to_string(index=False, float_format=lambda v: f"{v:.1f}"))


if __name__ == "__main__":
    main()
