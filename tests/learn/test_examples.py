"""Examples: a run's trace as it stands, inputs computed as the navigator computes them,
``previous`` sources by teacher forcing, goal sources from the estimate."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner

from fuzzynav import ExamplesError, learn_rulebase
from fuzzynav.cli import main
from fuzzynav.learn.examples import read_examples
from fuzzynav.learn.template import load_template

ROOT = Path(__file__).resolve().parents[2]

WALL_TEMPLATE = """\
name: wall-learnt
engine: {mode: board}
inputs:
  front: {range: [0, 4], source: {sonar: [0], reduce: min}, terms: 3}
  front_right: {range: [0, 4], source: {sonar: [22, 23], reduce: min}, terms: 3}
  right: {range: [0, 4], source: {sonar: [17, 18, 19], reduce: mean}, terms: 3}
outputs:
  turn_rate: {range: [-60, 60], default: 0, terms: 4}
"""


@pytest.fixture(scope="module")
def trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("learn") / "run"
    r = CliRunner().invoke(main, ["run", str(ROOT / "worlds" / "office.yaml"), "--rulebase",
                                  str(ROOT / "rulebases" / "wall_follow.yaml"), "--duration",
                                  "8", "--seed", "2", "--out", str(out), "--quiet"])
    assert r.exit_code == 0, r.output
    return out / "trace.parquet"


def test_a_trace_gives_what_the_navigator_saw(trace: Path, tmp_path: Path) -> None:
    tpl = tmp_path / "tpl.yaml"
    # right as a mean where the run's rule base takes the min: computed, not copied
    tpl.write_text(WALL_TEMPLATE, encoding="utf-8")
    ex = read_examples(trace, load_template(tpl).rulebase)
    table = pq.read_table(trace).to_pandas()
    rows = np.flatnonzero(table["inference"].to_numpy())
    assert ex.rows == len(rows) > 50
    assert ex.derived == ("front", "front_right", "right")
    np.testing.assert_array_equal(ex.inputs[:, 0], table["in_front"].to_numpy()[rows])
    np.testing.assert_array_equal(ex.inputs[:, 1], table["in_front_right"].to_numpy()[rows])
    seen = table.iloc[rows - 1]           # the readings of the row before the command's
    mean = (seen["sonar_17_m"] + seen["sonar_18_m"] + seen["sonar_19_m"]).to_numpy() / 3
    np.testing.assert_allclose(ex.inputs[:, 2], mean, rtol=1e-15)
    np.testing.assert_array_equal(ex.targets[:, 0], table["out_turn_rate"].to_numpy()[rows])
    result = learn_rulebase(trace, tpl, holdout=0.25, max_evaluations=100)
    assert "Data: " in result.text and "inputs computed as the navigator does: front, " \
                                      "front_right, right" in result.text


def test_previous_is_teacher_forced_and_goal_from_the_estimate(tmp_path: Path) -> None:
    tpl = tmp_path / "tpl.yaml"
    tpl.write_text("""\
name: memory
engine: {mode: float}
inputs:
  last: {range: [-1, 1], source: {previous: u}, terms: 2}
  bearing: {range: [-180, 180], source: goal_bearing, terms: 3}
  distance: {range: [0, 20], source: goal_distance, terms: 2}
outputs:
  u: {range: [-1, 1], default: 0.25, terms: 2}
""", encoding="utf-8")
    ex_file = tmp_path / "ex.csv"
    ex_file.write_text("est_x_m,est_y_m,est_psi_rad,u\n0,0,0,0.5\n1,2,0.5,-0.5\n3,-1,-1,1\n",
                       encoding="utf-8")
    rb = load_template(tpl).rulebase
    with pytest.raises(ExamplesError, match="goal_bearing\\) needs the goal"):
        read_examples(ex_file, rb)
    ex = read_examples(ex_file, rb, goal=(4.0, 4.0))
    np.testing.assert_array_equal(ex.inputs[:, 0], [0.25, 0.5, -0.5])   # default, then y[k-1]
    est = [(0, 0, 0), (1, 2, 0.5), (3, -1, -1)]
    bearing = [math.degrees(math.remainder(math.atan2(4 - y, 4 - x) - p, 2 * math.pi))
               for x, y, p in est]
    np.testing.assert_allclose(ex.inputs[:, 1], bearing, rtol=1e-14)
    np.testing.assert_allclose(ex.inputs[:, 2], [math.hypot(4 - x, 4 - y) for x, y, _ in est],
                               rtol=1e-15)


def test_missing_sonar_columns_are_listed(tmp_path: Path) -> None:
    tpl = tmp_path / "tpl.yaml"
    tpl.write_text(WALL_TEMPLATE, encoding="utf-8")
    ex_file = tmp_path / "ex.csv"
    ex_file.write_text("sonar_00_m,sonar_22_m,turn_rate\n1,2,0\n", encoding="utf-8")
    with pytest.raises(ExamplesError) as err:
        read_examples(ex_file, load_template(tpl).rulebase)
    text = str(err.value)
    assert "missing column 'front_right' for input 'front_right', or the columns it is " \
           "computed from: sonar_23_m" in text
    assert "input 'right', or the columns it is computed from: sonar_17_m, sonar_18_m, " \
           "sonar_19_m" in text
    assert "'front'" not in text


def test_a_teleoperated_run_gives_the_operators_commands(tmp_path: Path) -> None:
    joystick = tmp_path / "joy.csv"
    joystick.write_text("t,vx,vy,psidot_deg_s\n0,0.2,0,0\n2,0.2,0,20\n4,0.3,0.1,-10\n",
                        encoding="utf-8")
    out = tmp_path / "tele"
    r = CliRunner().invoke(main, ["teleop", str(ROOT / "worlds" / "office.yaml"), "--script",
                                  str(joystick), "--duration", "5", "--out", str(out),
                                  "--quiet"])
    assert r.exit_code == 0, r.output
    tpl = tmp_path / "tpl.yaml"
    tpl.write_text("""\
name: tele
engine: {mode: board}
inputs:
  front: {range: [0, 4], source: {sonar: [0, 1], reduce: min}, terms: 3}
outputs:
  speed: {range: [0, 0.5], default: 0, terms: 3}
  turn_rate: {range: [-30, 30], default: 0, terms: 3}
""", encoding="utf-8")
    ex = read_examples(out / "trace.parquet", load_template(tpl).rulebase)
    table = pq.read_table(out / "trace.parquet").to_pandas()
    first = int(np.flatnonzero(np.isfinite(table["sonar_00_m"]) &
                               np.isfinite(table["sonar_01_m"]))[0])
    assert ex.rows == len(table) - first
    np.testing.assert_array_equal(ex.targets[:, 0], table["cmd_speed_m_s"].to_numpy()[first:])
    np.testing.assert_allclose(ex.targets[:, 1],
                               np.degrees(table["cmd_psidot_rad_s"].to_numpy()[first:]))
    np.testing.assert_array_equal(ex.inputs[:, 0], np.minimum(
        table["sonar_00_m"].to_numpy(), table["sonar_01_m"].to_numpy())[first:])
    assert set(np.round(ex.targets[:, 1], 9)) <= {0.0, 20.0, -10.0}
