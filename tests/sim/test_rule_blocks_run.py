"""A run of a rule base with named blocks reports and draws its behaviours by block."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
from click.testing import CliRunner
from matplotlib.figure import Figure

from fuzzynav import load_rulebase, plot_run, shipped_rulebase
from fuzzynav.cli import main
from fuzzynav.sim.navsummary import rule_blocks
from fuzzynav.viz.runplot import _strongest

ROOT = Path(__file__).resolve().parents[2]


def _avoid_in_blocks(tmp_path: Path) -> Path:
    """avoid.yaml with its rules grouped: the 4 speed rules, then the steering ones."""
    lines = Path(shipped_rulebase("avoid.yaml")).read_text(encoding="utf-8").splitlines()
    at = lines.index("rules:")
    rules = [ln.strip()[2:] for ln in lines[at + 1:] if ln.strip().startswith("- ")]
    body = ["rules:", "  speed:", "    rules:"]
    body += [f"      - {r}" for r in rules[:4]]
    body += ["  steer:", "    rules:"] + [f"      - {r}" for r in rules[4:]]
    out = tmp_path / "avoid_blocks.yaml"
    out.write_text("\n".join(lines[:at] + body) + "\n", encoding="utf-8")
    return out


def test_block_shares_and_the_timeline_by_block(tmp_path: Path) -> None:
    file = _avoid_in_blocks(tmp_path)
    rb = load_rulebase(file)
    assert rule_blocks(rb) == {"speed": (0, 1, 2, 3),
                               "steer": tuple(range(4, len(rb.rules)))}
    run = tmp_path / "run"
    r = CliRunner().invoke(main, ["run", str(ROOT / "worlds" / "office.yaml"), "--rulebase",
                                  str(file), "--duration", "5", "--seed", "1", "--out",
                                  str(run), "--quiet"])
    assert r.exit_code == 0, r.output
    summary = json.loads((run / "summary.json").read_text(encoding="utf-8"))
    by_rule = {s["rule"]: s["share"] for s in summary["strongest_rule_share"]}
    by_block = summary["strongest_block_share"]
    assert set(by_block) == {"speed", "steer"}
    for name, rules in rule_blocks(rb).items():      # type: ignore[union-attr]
        assert by_block[name] == sum(by_rule.get(r, 0.0) for r in rules)
    assert abs(sum(by_block.values()) + summary["no_rule_share"] - 1.0) < 1e-12
    assert (tmp_path / "plots" / "timeline.png") in plot_run(run, tmp_path / "plots")

    trace = pq.read_table(run / "trace.parquet").to_pandas()
    ax = Figure().subplots()
    _strongest(ax, trace["time_s"].to_numpy(), trace["rule_1"].to_numpy(), rule_blocks(rb))
    drawn = np.asarray(ax.lines[0].get_ydata(), dtype=float)
    rule = trace["rule_1"].to_numpy()
    assert np.array_equal(np.isnan(drawn), rule < 0)
    assert np.array_equal(drawn[rule >= 0], (rule[rule >= 0] >= 4).astype(float))
    assert [t.get_text() for t in ax.get_yticklabels()] == ["speed", "steer"]


def test_explain_names_each_fired_rules_block(tmp_path: Path) -> None:
    from fuzzynav import explain

    file = _avoid_in_blocks(tmp_path)
    run = tmp_path / "run"
    r = CliRunner().invoke(main, ["run", str(ROOT / "worlds" / "office.yaml"), "--rulebase",
                                  str(file), "--duration", "3", "--seed", "2", "--out",
                                  str(run), "--quiet"])
    assert r.exit_code == 0, r.output
    ex = explain(run, 2.0)
    assert ex.fired and set(ex.blocks) == {"speed", "steer"}
    for rule, strength, _ in ex.fired:
        name = "speed" if rule < 4 else "steer"
        assert ex.block(rule) == name and ex.blocks[name] >= strength
    for name in ex.blocks:
        mine = [s for rule, s, _ in ex.fired if ex.block(rule) == name]
        assert ex.blocks[name] == max(mine, default=0.0)
    text = CliRunner().invoke(main, ["explain", str(run), "--time", "2"]).output
    assert "blocks (strongest firing)" in text and "[steer]" in text
    data = json.loads(CliRunner().invoke(main, ["explain", str(run), "--time", "2",
                                                "--json"]).output)
    assert data["blocks"] == ex.blocks and {f["block"] for f in data["fired"]} <= {"speed", "steer"}
