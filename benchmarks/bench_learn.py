"""Learning wall following from a sonar log: fuzzynav learn on the board against a tree.

    OMP_NUM_THREADS=1 taskset -c 0 python benchmarks/bench_learn.py [--log LOG.csv]
        [--seeds 0,1,2] [--method tree] [--template T.yaml] [--fresh]
        [--uci sensor_readings_24.data]

The log (default: built by `wallfollow_logs.build`, the shipped wall follower on 12
worlds) is split in time: the first 75 % of the rows train, the last 25 % test (whole
worlds the learner never saw). ``fuzzynav.learn_rulebase`` (``--method``, default
``tree``; template ``templates/wall_follow_right_tree.yaml`` for the tree methods,
``templates/wall_follow_right.yaml`` for the others) learns on the board; a held-out row
counts as right when the learnt base's turn rate, on the board, is nearest the row's own
action's rate. The anchor is a crisp decision tree (scikit-learn, the ``bench`` extra) on
the same inputs quantised to the board's elements, trained on the same rows. Learning
time is CPU time of this process (``time.process_time``; run with one thread for one
core). Targets (issue 17): >= 95 % held out, within 2 points of the tree, <= 102 rules,
<= 60 s. ``--fresh``: the same learnt base and anchor also classify a second log, of six
other generated worlds (`wallfollow_logs.FRESH`) that no choice was made on.

``--uci [FILE]``: the UCI "Wall-Following Robot Navigation" data (24 ultrasound readings and
the class per line, 5456 rows; default ``data/sensor_readings_24.data``, see
``data/README.md``), its classes mapped to turn rates (`UCI_RATES`), US1..US24 taken as
sonar indices 0..23 in the file's order, template ``templates/uci_wall_follow.yaml``
(chosen on the training rows alone: its header says how, `uci_arcs.py` repeats it).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from wallfollow_logs import ACTIONS, build  # the script's own folder is on sys.path

from fuzzynav import RuleBase, learn_rulebase
from fuzzynav.learn.examples import Examples, read_examples

HERE = Path(__file__).resolve().parent

UCI_RATES = {"Move-Forward": 0.0, "Slight-Right-Turn": -18.0, "Sharp-Right-Turn": -41.0,
             "Slight-Left-Turn": 18.0}
HOLDOUT = 0.25
UCI_FILE = "sensor_readings_24.data"


def uci_log(path: Path, out: Path) -> tuple[Path, dict[str, float]]:
    """The UCI file as a log of ``sonar_NN_m`` columns and ``turn_rate``."""
    raw = pd.read_csv(path, header=None, comment="#")
    if not str(raw.iloc[0, 0]).replace(".", "", 1).isdigit():   # a copy with a header line
        raw = raw.iloc[1:].reset_index(drop=True)
    log = pd.DataFrame({f"sonar_{i:02d}_m": raw[i].astype(float) for i in range(24)})
    log["turn_rate"] = raw[24].str.strip().map(UCI_RATES)
    log.to_csv(out, index=False)
    return out, UCI_RATES


def quantised(x: np.ndarray, ranges: list[tuple[float, float]], elements: int) -> np.ndarray:
    """Inputs as the board sees them: the nearest of ``elements`` (half up)."""
    return np.column_stack([np.clip(np.floor((x[:, k] - lo) * (elements - 1) / (hi - lo) + 0.5),
                                    0, elements - 1) for k, (lo, hi) in enumerate(ranges)])


def anchor_tree(q: np.ndarray, y: np.ndarray) -> Any:
    """A crisp decision tree (scikit-learn) on board-quantised inputs."""
    try:
        from sklearn.tree import DecisionTreeClassifier
    except ImportError:
        sys.exit("the tree anchor needs scikit-learn: pip install '.[bench]'")
    return DecisionTreeClassifier(random_state=0).fit(q, y)


def right_share(rb: RuleBase, log: Path, rates: dict[str, float]
                ) -> tuple[np.ndarray, Examples]:
    """Per row of ``log``: is the base's turn rate (board) nearest the row's action? And
    the examples as the base reads them."""
    ex = read_examples(log, rb)
    out = rb.engine("board").infer_batch(
        {n: ex.inputs[:, k] for k, n in enumerate(rb.inputs)})["turn_rate"]
    values = np.array(sorted(rates.values()))
    nearest = values[np.argmin(np.abs(out[:, None] - values[None, :]), axis=1)]
    return nearest == ex.targets[:, 0], ex


def one(log: Path, template: Path, rates: dict[str, float], *, seed: int, method: str,
        fresh: Path | None) -> dict[str, object]:
    start = time.process_time()
    result = learn_rulebase(log, template, method=method, holdout=HOLDOUT, seed=seed)
    seconds = time.process_time() - start
    rb = result.rulebase
    right, ex = right_share(rb, log, rates)
    cut = ex.rows - round(ex.rows * HOLDOUT)
    ranges = [(v.lo, v.hi) for v in rb.inputs.values()]
    q = quantised(ex.inputs, ranges, rb.board.elements)
    tree = anchor_tree(q[:cut], ex.targets[:cut, 0])
    row: dict[str, object] = {
        "seed": seed, "rows": ex.rows, "rules": len(rb.rules),
        "train_%": 100 * right[:cut].mean(), "test_%": 100 * right[cut:].mean(),
        "tree_test_%": 100 * np.mean(tree.predict(q[cut:]) == ex.targets[cut:, 0]),
        "no_rule_test": result.no_rule_rows[1], "cpu_s": seconds}
    if fresh is not None:
        right_f, ex_f = right_share(rb, fresh, rates)
        q_f = quantised(ex_f.inputs, ranges, rb.board.elements)
        row["fresh_%"] = 100 * right_f.mean()
        row["tree_fresh_%"] = 100 * np.mean(tree.predict(q_f) == ex_f.targets[:, 0])
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log", type=Path)
    parser.add_argument("--uci", type=Path, nargs="?", const=HERE / "data" / UCI_FILE)
    parser.add_argument("--seeds", default="0,1,2")
    parser.add_argument("--method", default="tree")
    parser.add_argument("--template", type=Path)
    parser.add_argument("--fresh", action="store_true",
                        help="also classify the log of the FRESH worlds")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    tree = args.method.startswith("tree")
    with tempfile.TemporaryDirectory() as tmp:
        fresh = None
        if args.uci is not None:
            log, rates = uci_log(args.uci, Path(tmp) / "uci.csv")
            template = HERE / "templates" / "uci_wall_follow.yaml"
        else:
            log, rates = args.log or Path(tmp) / "log.csv", ACTIONS
            if args.log is None:
                build().to_csv(log, index=False, float_format="%.6g")
            template = HERE / "templates" / ("wall_follow_right_tree.yaml" if tree
                                             else "wall_follow_right.yaml")
            if args.fresh:
                fresh = Path(tmp) / "fresh.csv"
                build(fresh=True).to_csv(fresh, index=False, float_format="%.6g")
        table = pd.DataFrame([one(log, args.template or template, rates, seed=s, method=args.method,
                                  fresh=fresh)
                              for s in seeds])
    table["gap_points"] = table["tree_test_%"] - table["test_%"]
    print(f"method {args.method}, template {(args.template or template).name}")
    print(table.to_string(index=False, float_format=lambda v: f"{v:.2f}"))


if __name__ == "__main__":
    main()
