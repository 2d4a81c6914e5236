"""The UCI wall-following log shipped for issue 17's acceptance benchmark is whole."""

from __future__ import annotations

import hashlib
from collections import Counter
from pathlib import Path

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
