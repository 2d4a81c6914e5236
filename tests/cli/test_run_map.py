"""`fuzzynav run WORLD --map`: the map-aided mode of the bench, on a single run."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner

from fuzzynav import RunConfig, load_rulebase, load_world, run_map_aided, shipped_rulebase
from fuzzynav.bench.navigation import plan_via_points
from fuzzynav.cli import main

ROOT = Path(__file__).resolve().parents[2]
U_TRAP = ROOT / "worlds" / "u_trap.yaml"


def test_run_map_follows_the_planners_via_points_as_the_python_api_does(tmp_path: Path) -> None:
    r = CliRunner().invoke(main, ["run", str(U_TRAP), "--map", "--seed", "4", "--duration",
                                  "20", "--out", str(tmp_path / "run"), "--quiet"])
    assert r.exit_code == 0, r.output
    summary = json.loads((tmp_path / "run" / "summary.json").read_text(encoding="utf-8"))
    world = load_world(U_TRAP)
    assert world.start is not None and world.goal is not None
    route = plan_via_points(world, world.start[:2], world.goal, RunConfig().footprint_radius_m)
    assert route is not None
    via = summary["via_points_m"]
    assert np.allclose(via[-1], world.goal, atol=1e-6) and len(via) >= 2
    # every via point is a point of the planner's route (summary.json rounds to 1 um), in order
    points = np.asarray(route.points)
    at = [int(np.argmin(np.hypot(*(points - p).T))) for p in via]
    assert all(np.allclose(points[k], p, atol=1e-6) for k, p in zip(at, via, strict=True))
    assert at == sorted(at) and len(set(at)) == len(at)
    mine = run_map_aided(world, load_rulebase(shipped_rulebase()),
                         RunConfig(duration_s=20.0), seed=4)
    assert (mine.summary["outcome"], mine.summary["steps"], mine.summary["via_points_reached"]) \
        == (summary["outcome"], summary["steps"], summary["via_points_reached"])
    assert np.allclose(mine.summary["via_points_m"], via, atol=1e-6)


def test_map_with_a_controller_is_a_usage_error(tmp_path: Path) -> None:
    r = CliRunner().invoke(main, ["run", str(U_TRAP), "--map", "--controller",
                                  "fuzzynav.control.vfh:make_vfh", "--out", str(tmp_path)])
    assert r.exit_code == 2 and "--map" in r.output and "Traceback" not in r.output
