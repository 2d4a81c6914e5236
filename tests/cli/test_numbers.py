"""Numbers at the edge (issue 12 item 10): summary.json and printed tables rounded to what
means something, no -0.0; the Python API and trace.parquet keep full precision."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner

from fuzzynav.cli import main
from fuzzynav.cli._numbers import edge_rounded, fixed
from fuzzynav.rulebase import load_rulebase
from fuzzynav.sim.navigation import RunConfig, run_navigation
from fuzzynav.world import load_world

ROOT = Path(__file__).resolve().parents[2]


def test_summary_floats_are_rounded_by_the_unit_of_their_name() -> None:
    summary = {
        "time_s": 390.96000000000004, "steps": 39096, "outcome": "goal_reached",
        "heading_odometry_error_deg": -1e-15, "goal_distance_m": None, "terminated": True,
        "final_true_pose": {"x_m": 1.9508210290805437, "y_m": -0.0, "psi_deg": 36.86182231636},
        "end_error_xy_m": [0.00012345649, -4e-7], "turn_rad": 0.12345678949, "rate_rad_s": -3e-10,
        "nan_m": math.nan,
    }
    out = edge_rounded(summary)
    assert out == {
        "time_s": 390.96, "steps": 39096, "outcome": "goal_reached",
        "heading_odometry_error_deg": 0.0, "goal_distance_m": None, "terminated": True,
        "final_true_pose": {"x_m": 1.950821, "y_m": 0.0, "psi_deg": 36.861822},
        "end_error_xy_m": [0.000123, 0.0], "turn_rad": 0.123456789, "rate_rad_s": 0.0,
        "nan_m": out["nan_m"],
    }
    assert math.isnan(out["nan_m"])
    text = json.dumps(out)
    assert "-0.0" not in text and "390.96," in text
    assert summary["time_s"] == 390.96000000000004   # the input is not changed


@pytest.mark.parametrize(("value", "spec", "text"), [
    (-0.0004, ".1f", "0.0"), (-0.0, ".2f", "0.00"), (-0.0004, "+.3f", "+0.000"),
    (-0.06, ".1f", "-0.1"), (-1e-5, ".4g", "-1e-05"), (-0.0, ".4g", "0"),
    (float("-inf"), ".1f", "-inf"), (2.5, "+.3f", "+2.500"),
])
def test_fixed_formats_without_a_negative_zero(value: float, spec: str, text: str) -> None:
    assert fixed(value, spec) == text


def _floats(value: Any, name: str = "") -> list[tuple[str, float]]:
    if isinstance(value, dict):
        return [f for k, v in value.items() for f in _floats(v, k)]
    if isinstance(value, list):
        return [f for v in value for f in _floats(v, name)]
    return [(name, value)] if isinstance(value, float) else []


def test_summary_json_is_rounded_and_the_trace_keeps_full_precision(tmp_path: Path) -> None:
    world = ROOT / "worlds" / "empty.yaml"
    result = CliRunner().invoke(main, ["run", str(world), "--duration", "3", "--seed", "0",
                                       "--out", str(tmp_path), "--quiet"])
    assert result.exit_code == 0, result.output
    written = json.loads((tmp_path / "summary.json").read_text())
    # the same run through the Python API, rounded here independently (round half even)
    api = run_navigation(load_world(world), load_rulebase(ROOT / "rulebases" / "navigator.yaml"),
                         RunConfig(duration_s=3.0), seed=0).summary
    pairs = list(zip(_floats(written), _floats(api), strict=True))
    assert len(pairs) >= 15
    for (name, value), (_, full) in pairs:
        assert value == round(full, 6) + 0.0, name
        assert len(repr(value).split(".")[1]) <= 6, (name, value)
    assert any(value != full for (_, value), (_, full) in pairs)   # something was rounded
    x_m = pq.read_table(tmp_path / "trace.parquet").column("x_m").to_pylist()[-1]
    assert x_m == api["final_true_pose"]["x_m"]                    # bit for bit
