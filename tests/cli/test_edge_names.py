"""The naming rule at the file edge: every angle or rate name carries its unit.

A bare angle is in degrees; a name with a suffix is in that unit. Here: every summary.json
key and trace column of run, teleop and track that names an angle or a rate ends in a unit
suffix, and speeds and rates are spelled one way (``_m_s``, ``_rad_s``, never mps/radps).
The trace's fuzzy variables (``in_<input>``, ``out_<output>``, ``no_rule_*``, ``clipped_*``)
are named after the rule base's own variables and hold their file units (a bare angle is
degrees), as the rule base declares them.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
from click.testing import CliRunner

from fuzzynav.cli import main

ROOT = Path(__file__).resolve().parents[2]
ANGLE = re.compile(r"psi|theta|heading|rotation|bearing|angle|psidot|turn")
UNIT = re.compile(r"_(deg|rad|rad_s|deg_s|pct)$")
FUZZY = re.compile(r"^(in|out|no_rule|clipped)_")     # the rule base's names (docstring)


def _names(value: Any, prefix: str = "") -> list[str]:
    if isinstance(value, dict):
        return [n for k, v in value.items() for n in [prefix + k, *_names(v, prefix + k + ".")]]
    return []


def _outputs(tmp_path: Path) -> dict[str, tuple[list[str], list[str]]]:
    joy = tmp_path / "joy.csv"
    joy.write_text("t,vx,vy,psidot_deg_s\n0,0.2,0,10\n")
    runs = {
        "run": ["run", str(ROOT / "worlds" / "empty.yaml"), "--duration", "1"],
        "teleop": ["teleop", str(ROOT / "worlds" / "empty.yaml"), "--script", str(joy)],
        "track": ["track", str(ROOT / "worlds" / "trajectories" / "square.yaml"),
                  "--duration", "1"],
    }
    out = {}
    for name, args in runs.items():
        r = CliRunner().invoke(main, [*args, "--quiet", "--out", str(tmp_path / name)])
        assert r.exit_code == 0, r.stderr
        summary = json.loads((tmp_path / name / "summary.json").read_text())
        columns = pq.read_schema(tmp_path / name / "trace.parquet").names
        out[name] = (_names(summary), columns)
    return out


def test_angles_and_rates_carry_units_in_summaries_and_traces(tmp_path: Path) -> None:
    seen = 0
    for command, (keys, columns) in _outputs(tmp_path).items():
        for name in [*keys, *columns]:
            leaf = name.rsplit(".", 1)[-1]
            assert not re.search(r"mps|radps", leaf), (command, name)
            if ANGLE.search(leaf) and leaf not in ("final_true_pose", "final_estimated_pose") \
                    and not FUZZY.match(leaf):
                assert UNIT.search(leaf), (command, name)
                seen += 1
    assert seen > 20   # the test saw the angle names it is about
