"""The fuzzy variables in the trace, and replaying a rule base over a run or a robot log."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.errors import InputFileError, ParameterError
from fuzzynav.rulebase import load_rulebase
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.sim.navigation import NavigationResult, RunConfig, run_navigation
from fuzzynav.sim.replay import replay
from fuzzynav.sim.shipped import shipped_rulebase
from fuzzynav.world import load_world

ROOT = Path(__file__).resolve().parents[2]
# The default navigator: goal, sonar and previous-output sources only. The opt-in
# navigator_deliberate.yaml keeps a sonar map and an echo memory: its replay is bit for bit
# only fed group by group from the trace's firings (``sonar_groups``, fuzzynav.sim.replay).
NAVIGATOR = load_rulebase(shipped_rulebase())
AVOID = load_rulebase(ROOT / "rulebases" / "avoid.yaml")
OFFICE = load_world(ROOT / "worlds" / "office.yaml")


def _write(result: NavigationResult, out: Path) -> Path:
    out.mkdir()
    (out / "summary.json").write_text(json.dumps(result.summary), encoding="utf-8")
    result.trace.write_parquet(out / "trace.parquet")
    return out


@pytest.fixture(scope="module", params=["board", "float"])
def run_dir(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
            ) -> tuple[NavigationResult, Path]:
    # a 5 m ring: some readings are "no echo" (the maximum range) in the office
    cfg = RunConfig(duration_s=12.0, mode=request.param, sonar=SonarRing(max_range_m=5.0))
    res = run_navigation(OFFICE, NAVIGATOR, cfg, seed=2)
    return res, _write(res, tmp_path_factory.mktemp(request.param) / "run")


def test_replay_with_the_runs_own_rule_base_gives_the_recorded_outputs_bit_for_bit(
        run_dir: tuple[NavigationResult, Path]) -> None:
    res, out = run_dir
    frame = res.trace.frame()
    flagged = frame[frame["inference"]]
    for log in (out, out / "trace.parquet"):
        rep = replay(log)
        assert rep.rows == res.summary["inferences"] == len(flagged) > 100
        assert rep.mode.value == res.summary["mode"]
        for name in NAVIGATOR.outputs:
            assert rep.columns[f"out_{name}"].tobytes() == \
                flagged[f"out_{name}"].to_numpy().tobytes(), name
        for name in NAVIGATOR.inputs:   # previous sources fed from the replay's own outputs
            assert rep.columns[f"in_{name}"].tobytes() == \
                flagged[f"in_{name}"].to_numpy().tobytes(), name
        for k in (1, 2, 3):
            assert np.array_equal(rep.columns[f"rule_{k}"], flagged[f"rule_{k}"])
        assert np.array_equal(rep.columns["time_s"], flagged["time_s"])
    # the command column is the heading output in radians, exactly
    assert np.array_equal(np.radians(flagged["out_heading"]), flagged["cmd_theta_rad"])


def test_the_trace_rules_and_flags_agree_with_single_row_inference(
        run_dir: tuple[NavigationResult, Path]) -> None:
    res, _ = run_dir
    engine = NAVIGATOR.engine(res.summary["mode"])
    frame = res.trace.frame()
    flagged = frame[frame["inference"]]
    for _, row in flagged.iloc[::17].iterrows():
        result = engine.infer({n: row[f"in_{n}"] for n in engine.input_names})
        fired = result.fired_rules()[:3]
        assert [row[f"rule_{k + 1}"] for k in range(len(fired))] == [r for r, _ in fired]
        assert [row[f"strength_{k + 1}"] for k in range(len(fired))] == [s for _, s in fired]
        assert {n for n in engine.output_names if row[f"no_rule_{n}"]} == result.no_rule_fired
        assert {n for n in engine.input_names if row[f"clipped_{n}"]} == result.clipped
    # values are held between inferences; before the first, NaN / -1 / false
    first = int(np.flatnonzero(frame["inference"])[0])
    assert frame["in_front"].iloc[:first].isna().all()
    assert (frame["rule_1"].iloc[:first] == -1).all()
    held = frame.iloc[first:first + 3]
    assert (held["out_speed"] == held["out_speed"].iloc[0]).all()


def test_the_summary_shares_add_up_to_the_rows_held(
        run_dir: tuple[NavigationResult, Path]) -> None:
    res, _ = run_dir
    s = res.summary
    rule = res.trace.column("rule_1")
    for entry in s["strongest_rule_share"]:
        assert entry["share"] == pytest.approx(np.mean(rule == entry["rule"]), abs=1e-15)
        assert entry["text"] == NAVIGATOR.rules[entry["rule"]].text
    assert s["no_rule_share"] == pytest.approx(np.mean(rule == -1), abs=1e-12)
    shares = [e["share"] for e in s["strongest_rule_share"]]
    assert shares == sorted(shares, reverse=True)
    assert sum(shares) + s["no_rule_share"] == pytest.approx(1.0)


def test_a_robot_csv_log_replays_like_the_trace(tmp_path: Path,
                                                run_dir: tuple[NavigationResult, Path]) -> None:
    # The run's readings as a robot would log them: one row per inference, no-echo
    # readings (the maximum range) left empty, numbers in round-trip form.
    res, out = run_dir
    frame = res.trace.frame()
    rows = np.flatnonzero(frame["inference"])
    seen = frame.iloc[rows - 1]
    sonar = [f"sonar_{i:02d}_m" for i in range(24)]
    lines = [",".join(["time_s", *sonar, "est_x_m", "est_y_m", "est_psi_rad"])]
    for t, (_, row) in zip(frame["time_s"].iloc[rows], seen.iterrows(), strict=True):
        cells = ["" if row[c] >= 5.0 else repr(float(row[c])) for c in sonar]
        est = [repr(float(row[c])) for c in ("est_x_m", "est_y_m", "est_psi_rad")]
        lines.append(",".join([repr(float(t)), *cells, *est]))
    log = tmp_path / "robot.csv"
    log.write_text("\n".join(lines) + "\n", encoding="utf-8")
    goal = (res.summary["goal"]["x_m"], res.summary["goal"]["y_m"])
    rep = replay(log, NAVIGATOR.file, mode=res.summary["mode"], goal=goal, max_range_m=5.0)
    for name in NAVIGATOR.outputs:
        assert rep.columns[f"out_{name}"].tobytes() == replay(out).columns[
            f"out_{name}"].tobytes()
    assert any("" in line.split(",") for line in lines[1:])   # empty cells were exercised
    # the same log as Parquet, the readings at max range written out instead of empty
    import pandas as pd

    table = seen[[*sonar, "est_x_m", "est_y_m", "est_psi_rad"]].copy()
    table.insert(0, "time_s", frame["time_s"].iloc[rows].to_numpy())
    table.to_parquet(tmp_path / "robot.parquet")
    again = replay(tmp_path / "robot.parquet", NAVIGATOR.file, mode=res.summary["mode"],
                   goal=goal, max_range_m=5.0)
    assert again.columns["out_turn_rate"].tobytes() == rep.columns["out_turn_rate"].tobytes()
    assert isinstance(again.frame(), pd.DataFrame)


def test_another_rule_base_shows_what_it_would_have_commanded(
        run_dir: tuple[NavigationResult, Path]) -> None:
    res, out = run_dir
    rep = replay(out, ROOT / "rulebases" / "avoid.yaml", mode="float")
    assert rep.rulebase == "avoid-obstacles" and rep.rows == res.summary["inferences"]
    engine = AVOID.engine("float")
    k = rep.rows // 2
    one = engine.infer({n: rep.columns[f"in_{n}"][k] for n in engine.input_names})
    assert rep.columns["out_speed"][k] == one.outputs["speed"]
    assert rep.columns["fired"][k] == " ".join(str(r) for r, _ in one.fired_rules())


def test_bad_logs_name_what_is_missing(tmp_path: Path) -> None:
    log = tmp_path / "robot.csv"
    log.write_text("time_s,sonar_00_m\n0.0,1.0\n", encoding="utf-8")
    with pytest.raises(InputFileError, match="sonar_01_m") as info:
        replay(log, shipped_rulebase(), goal=(1.0, 1.0))
    assert any("est_x_m" in str(p) for p in info.value.problems)
    with pytest.raises(ParameterError, match="robot log: give the rule base"):
        replay(log)
    sonar_only = tmp_path / "front.csv"
    sonar_only.write_text("time_s," + ",".join(f"sonar_{i:02d}_m" for i in range(24)) +
                          "\n0.0" + ",1.0" * 24 + "\n", encoding="utf-8")
    with pytest.raises(ParameterError, match=r"steers by the goal.*--set goal=X,Y"):
        replay(sonar_only, shipped_rulebase())
    # sonar inputs only: no goal, no estimate needed; only the transducers it reads
    wall = tmp_path / "wall.csv"
    wall.write_text("time_s,sonar_00_m,sonar_22_m,sonar_23_m,sonar_17_m,sonar_18_m,"
                    "sonar_19_m\n0.0,1.0,2.0,,0.5,0.7,0.9\n", encoding="utf-8")
    rep = replay(wall, ROOT / "rulebases" / "wall_follow.yaml")
    assert rep.rows == 1 and rep.columns["in_front"][0] == 1.0
    assert rep.columns[[c for c in rep.columns if c.startswith("in_")][1]][0] == 2.0
    (tmp_path / "empty").mkdir()
    with pytest.raises(ParameterError, match=r"is not a run directory: it holds no "
                                             r"trace\.parquet"):
        replay(tmp_path / "empty")
    (tmp_path / "x.parquet").write_text("not parquet", encoding="utf-8")
    with pytest.raises(ParameterError, match="not a Parquet file"):
        replay(tmp_path / "x.parquet")


def test_rule_blocks_are_read_as_consecutive_rules() -> None:
    from dataclasses import dataclass

    from fuzzynav.sim.navsummary import rule_blocks

    @dataclass
    class Block:
        name: str
        rules: tuple[object, ...]

    @dataclass
    class WithBlocks:
        blocks: tuple[Block, ...]

    rules = NAVIGATOR.rules
    blocks = WithBlocks((Block("memory", rules[:3]), Block("avoid", rules[3:10]),
                         Block("ids", (11, 12))))
    assert rule_blocks(blocks) == {"memory": (0, 1, 2), "avoid": tuple(range(3, 10)),  # type: ignore[arg-type]
                                   "ids": (11, 12)}
    assert rule_blocks(NAVIGATOR) is None


def test_the_exact_goal_and_rule_base_travel_in_the_trace_not_the_rounded_summary(
        tmp_path: Path) -> None:
    # summary.json is rounded for reading; the trace's metadata keeps the goal exact, so
    # the replay of a trace alone (or beside a rounded summary) is still bit for bit.
    from tests.sim.navbases import room

    goal = (5.0 + 1 / 3, 1.0 + 1 / 7)
    res = run_navigation(room(), NAVIGATOR, RunConfig(duration_s=4.0, goal=goal), seed=1)
    out = tmp_path / "run"
    out.mkdir()
    rounded = dict(res.summary, goal={"x_m": round(goal[0], 6), "y_m": round(goal[1], 6)})
    (out / "summary.json").write_text(json.dumps(rounded), encoding="utf-8")
    res.trace.write_parquet(out / "trace.parquet")
    alone = tmp_path / "alone.parquet"
    res.trace.write_parquet(alone)
    flagged = res.trace.frame().query("inference")
    for log in (out, alone):
        rep = replay(log)
        assert rep.columns["out_heading"].tobytes() == \
            flagged["out_heading"].to_numpy().tobytes()
        assert rep.columns["in_goal_bearing"].tobytes() == \
            flagged["in_goal_bearing"].to_numpy().tobytes()


def test_the_sub_goal_navigator_replays_bit_for_bit_fed_group_by_group(tmp_path: Path) -> None:
    """Its echo memory, sonar map and plans are rebuilt from the firings as the run had
    them (``sonar_groups``); fed all 24 readings a row instead (a trace without the column,
    as older traces are) the memories differ and so do the inputs."""
    deliberate = load_rulebase(shipped_rulebase("navigator_deliberate.yaml"))
    res = run_navigation(OFFICE, deliberate, RunConfig(duration_s=15.0), seed=3)
    frame = res.trace.frame()
    assert (frame["sonar_groups"] > 0).sum() == res.summary["sonar_firings"]
    flagged = frame[frame["inference"]]
    out = _write(res, tmp_path / "run")
    rep = replay(out)
    assert rep.rows == res.summary["inferences"] == len(flagged) > 100
    for name in deliberate.inputs:
        assert rep.columns[f"in_{name}"].tobytes() == \
            flagged[f"in_{name}"].to_numpy().tobytes(), name
    for name in deliberate.outputs:
        assert rep.columns[f"out_{name}"].tobytes() == \
            flagged[f"out_{name}"].to_numpy().tobytes(), name
    # the sub-goal moved during the run: the plans were replayed, not a constant
    assert np.ptp(rep.columns["in_sub"]) > 20.0
    # an older trace (no firings): all at once, close but not the run's own inputs
    import pyarrow.parquet as pq

    table = pq.read_table(out / "trace.parquet")
    old = tmp_path / "old.parquet"
    pq.write_table(table.drop(["sonar_groups"]), old)
    before = replay(old)
    assert before.rows == len(flagged)
    assert not np.array_equal(before.columns["in_travel"], flagged["in_travel"].to_numpy())


def test_groups_handed_over_in_one_row_are_fed_in_firing_order() -> None:
    """Two firings whose echoes reach the navigator in the same step: fed in the order
    they fired (cyclic: after group 5 comes group 0), then one act."""
    from fuzzynav.sim.replay import _fed, _Feed

    class Recorder:
        inferences = 0
        last_result = None

        def __init__(self) -> None:
            self.calls: list[tuple[str, object]] = []

        def sense(self, indices: tuple[int, ...], ranges: list[float]) -> None:
            self.calls.append(("sense", (indices, ranges)))

        def act(self, t_s: float, x: float, y: float, psi: float) -> None:
            self.calls.append(("act", t_s))

    members = ((0, 3), (1, 4), (2, 5))
    readings = np.arange(12, dtype=float).reshape(2, 6)
    feed = _Feed(np.array([0.5, 0.6]), np.zeros((2, 3)), readings,
                 np.array([0b011, 0b101]), members)
    nav = Recorder()
    assert list(_fed(nav, feed)) == []          # type: ignore[arg-type]
    assert nav.calls == [("sense", ((0, 3), [0.0, 3.0])), ("sense", ((1, 4), [1.0, 4.0])),
                         ("act", 0.5),
                         ("sense", ((2, 5), [8.0, 11.0])), ("sense", ((0, 3), [6.0, 9.0])),
                         ("act", 0.6)]


def test_a_run_with_its_own_ring_and_footprint_replays_with_them(tmp_path: Path) -> None:
    """The trace keeps the navigator's geometry (ring radius, cone, footprint, range): the
    sub-goal navigator's travel test and map depend on it, so a run on another ring
    replays bit for bit only with it; without it (an older trace) the inputs differ."""
    import pyarrow.parquet as pq

    deliberate = load_rulebase(shipped_rulebase("navigator_deliberate.yaml"))
    ring = SonarRing(ring_radius_m=0.25, beam_width_deg=24.0, max_range_m=6.0)
    cfg = RunConfig(duration_s=12.0, sonar=ring, footprint_radius_m=0.38)
    res = run_navigation(OFFICE, deliberate, cfg, seed=4)
    out = _write(res, tmp_path / "run")
    assert res.trace.metadata["geometry"] == {
        "ring_radius_m": 0.25, "half_cone_deg": 12.0, "footprint_radius_m": 0.38,
        "max_range_m": 6.0}
    flagged = res.trace.frame().query("inference")
    rep = replay(out)
    for name in (*deliberate.inputs, *(f"out_{n}" for n in deliberate.outputs)):
        column = name if name.startswith("out_") else f"in_{name}"
        assert rep.columns[column].tobytes() == flagged[column].to_numpy().tobytes(), name
    table = pq.read_table(out / "trace.parquet")
    kept = json.loads(table.schema.metadata[b"fuzzynav"])
    del kept["geometry"]
    old = tmp_path / "old.parquet"
    pq.write_table(table.replace_schema_metadata({"fuzzynav": json.dumps(kept)}), old)
    assert not np.array_equal(replay(old).columns["in_travel"], flagged["in_travel"].to_numpy())
