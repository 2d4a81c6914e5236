"""The UCI wall-following log shipped for issue 17's acceptance benchmark is whole, and the
acceptance template learns from its training rows what its header says."""

from __future__ import annotations

import hashlib
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fuzzynav import learn_rulebase

DATA = Path(__file__).resolve().parents[2] / "benchmarks" / "data" / "sensor_readings_24.data"
# UCI's published class counts for the 24-sensor file (5456 rows).
UCI_COUNTS = {"Move-Forward": 2205, "Sharp-Right-Turn": 2097, "Slight-Right-Turn": 826,
              "Slight-Left-Turn": 328}


def test_the_log_has_every_row_and_uci_s_class_counts() -> None:
    text = DATA.read_bytes()
    assert hashlib.sha256(text).hexdigest() == (
        "d16340156958f2317c63a93418ab9aa7d60ad0d07869c2e5854d6f14a0755317")
    header, *rows = text.decode("ascii").splitlines()
    assert header == ",".join([*(f"S{i}" for i in range(1, 25)), "OUTPUT"])
    cells = [r.split(",") for r in rows]
    assert all(len(c) == 25 for c in cells)
    readings = [float(v) for c in cells for v in c[:24]]
    assert len(readings) == 5456 * 24 and min(readings) > 0.0 and max(readings) <= 5.1
    assert Counter(c[24] for c in cells) == UCI_COUNTS


TEMPLATE = Path(__file__).resolve().parents[2] / "benchmarks" / "templates" / "uci_wall_follow.yaml"
TRAIN_ROWS = 4092          # the first 75 %: the robot's first three rounds of the room
RATES = {"Sharp-Right-Turn": -41.0, "Slight-Right-Turn": -18.0, "Move-Forward": 0.0,
         "Slight-Left-Turn": 18.0}


def test_the_acceptance_template_on_the_training_rows_alone(tmp_path: Path) -> None:
    # the validation the template was chosen on (the training rows' last quarter); the
    # held-out round is not read
    _, *rows = DATA.read_text(encoding="ascii").splitlines()
    cells = [r.split(",") for r in rows[:TRAIN_ROWS]]
    sonar = np.array([[float(v) for v in c[:24]] for c in cells])
    rate = np.array([RATES[c[24]] for c in cells])
    log = tmp_path / "log.csv"
    pd.DataFrame({**{f"sonar_{i:02d}_m": sonar[:, i] for i in range(24)},
                  "turn_rate": rate}).to_csv(log, index=False)
    result = learn_rulebase(log, TEMPLATE, method="tree", holdout=0.25)
    rb = result.rulebase
    assert len(rb.rules) == 48 and result.no_rule_rows == (0, 0)
    # independently of the learner's reading: each input the nearest echo of its arc
    arcs = {"a17_19": [17, 18, 19], "a11_14": [11, 12, 13, 14], "a14_17": [14, 15, 16, 17],
            "a11_12": [11, 12]}
    out = rb.engine("board").infer_batch(
        {name: sonar[:, idx].min(axis=1) for name, idx in arcs.items()})["turn_rate"]
    values = np.array(sorted(RATES.values()))
    right = values[np.argmin(np.abs(out[:, None] - values), axis=1)] == rate
    assert int(right[:3069].sum()) == 3007 and int(right[3069:].sum()) == 989   # 96.68 %
    assert result.holdout_accuracy["turn_rate"] == pytest.approx(989 / 1023)
