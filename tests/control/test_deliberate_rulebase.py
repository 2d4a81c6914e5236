"""The opt-in sub-goal navigator (rulebases/navigator_deliberate.yaml, issue 14 item 4):
its rules on the board and in float mode, and one run of it in the U-shaped trap."""

from __future__ import annotations

from pathlib import Path

import pytest

from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.model import BoardConfig, Mode
from fuzzynav.rulebase import load_rulebase
from fuzzynav.sim.loop import Outcome
from fuzzynav.sim.navigation import RunConfig, run_navigation
from fuzzynav.world import load_world

ROOT = Path(__file__).resolve().parents[2]
DELIBERATE = ROOT / "rulebases" / "navigator_deliberate.yaml"
_OPEN = {"sub": 0.0, "sub_dist": 1.5, "closest": 2.0, "travel": 2.0}


def _engine(mode: str) -> Engine:
    return load_rulebase(DELIBERATE).engine(mode)


def test_it_fits_the_two_chips_it_declares() -> None:
    rb = load_rulebase(DELIBERATE)
    assert rb.board == BoardConfig(chips=2)
    assert rb.engine(Mode.BOARD).chips_used == 2


@pytest.mark.parametrize("mode", ["board", "float"])
@pytest.mark.parametrize("sub", [-150.0, -60.0, -10.0, 0.0, 30.0, 120.0])
def test_it_travels_at_the_sub_goal_and_turns_toward_it(mode: str, sub: float) -> None:
    """Holonomic: the heading is the sub-goal's bearing (relative_to), at full speed where
    the way is open, whatever way the body faces; the body turns toward it meanwhile."""
    out = _engine(mode).infer(dict(_OPEN, sub=sub)).outputs
    assert out["heading"] == pytest.approx(sub, abs=1.0)
    assert out["speed"] >= 0.43 and out["speed_limit"] >= 0.45
    assert (out["turn_rate"] > 5.0, out["turn_rate"] < -5.0) == (sub > 4.0, sub < -4.0)


@pytest.mark.parametrize("mode", ["board", "float"])
@pytest.mark.parametrize(("travel", "closest", "most_m_s"), [
    (0.02, 2.0, 0.0),     # blocked along the heading: an exact stop (centroid < 0)
    (0.10, 2.0, 0.2),     # tight: a crawl
    (0.20, 2.0, 0.4),     # close: slow
    (2.00, 0.10, 0.4),    # open, but something within 10 cm of the footprint: slow
])
def test_its_safety_bound_dominates(mode: str, travel: float, closest: float,
                                    most_m_s: float) -> None:
    out = _engine(mode).infer(dict(_OPEN, travel=travel, closest=closest)).outputs
    assert min(out["speed"], max(out["speed_limit"], 0.0)) <= most_m_s
    if most_m_s == 0.0:
        assert out["speed_limit"] < 0.0


def test_it_leaves_the_u_trap_by_its_sonar_map() -> None:
    world = load_world(ROOT / "worlds" / "u_trap.yaml")
    result = run_navigation(world, load_rulebase(DELIBERATE), RunConfig(), seed=0)
    assert result.outcome is Outcome.GOAL_REACHED
    assert result.summary["time_s"] < 60.0
