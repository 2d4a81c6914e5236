"""The shipped rule bases navigate (issue 6, item 4), in the full loop, in CI time.

Ten seeds per world in board mode and three in float mode (the full 20-seed table is
``python benchmarks/nav_success.py``); every run is `run_navigation` with the default
`RunConfig`: platform dynamics, the sonar schedule and noise, dead reckoning. The bar is the
issue's: at least 90 % reach the goal and none collides. The U-shaped trap is in the list
like any other world: the navigator's wall following gets out of it (see navigator.yaml).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.model import BoardConfig, Mode
from fuzzynav.rulebase import load_rulebase
from fuzzynav.sim.loop import Outcome
from fuzzynav.sim.navigation import RunConfig, run_navigation
from fuzzynav.world import load_world

ROOT = Path(__file__).resolve().parents[1]
RULEBASES = ROOT / "rulebases"
WORLDS = ROOT / "worlds"
BOARD_SEEDS = 10
FLOAT_SEEDS = 3

GOAL_WORLDS = ["empty", "corridor", "cluttered", "doorway", "u_trap", "office"]


def _engine(mode: str) -> Engine:
    return load_rulebase(RULEBASES / "navigator.yaml").engine(mode)


def _outcomes(world_name: str, mode: str, seeds: int) -> list[Outcome]:
    world = load_world(WORLDS / f"{world_name}.yaml")
    engine = _engine(mode)
    return [run_navigation(world, engine, RunConfig(), seed=s).outcome for s in range(seeds)]


@pytest.mark.parametrize("world_name", GOAL_WORLDS)
def test_board_mode_reaches_the_goal_without_collision(world_name: str) -> None:
    outcomes = _outcomes(world_name, "board", BOARD_SEEDS)
    assert Outcome.COLLISION not in outcomes
    assert outcomes.count(Outcome.GOAL_REACHED) >= 0.9 * BOARD_SEEDS, outcomes


@pytest.mark.parametrize("world_name", GOAL_WORLDS)
def test_float_mode_reaches_the_goal_without_collision(world_name: str) -> None:
    outcomes = _outcomes(world_name, "float", FLOAT_SEEDS)
    assert Outcome.COLLISION not in outcomes
    assert outcomes.count(Outcome.GOAL_REACHED) >= 0.9 * FLOAT_SEEDS, outcomes


def test_every_goal_world_is_covered() -> None:
    """A world added with a goal must be added to this test (and to the table)."""
    with_goal = {p.stem for p in WORLDS.glob("*.yaml") if load_world(p).goal is not None}
    assert with_goal == set(GOAL_WORLDS)


@pytest.mark.parametrize("name", ["navigator", "goal_seek", "wall_follow", "avoid"])
def test_behaviours_fit_the_chips_they_declare(name: str) -> None:
    rb = load_rulebase(RULEBASES / f"{name}.yaml")
    chips = {"navigator": 9, "goal_seek": 2, "wall_follow": 2, "avoid": 3}[name]
    assert rb.board == BoardConfig(chips=chips)     # the 1990 chip, as many as it takes
    engine = rb.engine(Mode.BOARD)            # refuses a rule base that does not fit
    assert engine.chips_used == chips


def test_goal_seek_alone_crosses_the_empty_room() -> None:
    world = load_world(WORLDS / "empty.yaml")
    rb = load_rulebase(RULEBASES / "goal_seek.yaml")
    result = run_navigation(world, rb, RunConfig(), seed=0)
    assert result.outcome is Outcome.GOAL_REACHED
    # Holonomic: it travels at the goal from the first move, so the path is near straight.
    straight_m = 10.0  # |(9, 7) - (1, 1)|
    assert result.summary["path_length_m"] < 1.05 * straight_m


def test_wall_follow_alone_keeps_to_the_corridor_wall() -> None:
    """In the S-corridor the follower runs a minute without touching a wall and gets far
    along it (no goal: the run ends on the time limit)."""
    world = load_world(WORLDS / "corridor.yaml")
    rb = load_rulebase(RULEBASES / "wall_follow.yaml")
    result = run_navigation(world, rb, RunConfig(duration_s=60.0), seed=0)
    assert result.outcome is Outcome.TIME_LIMIT
    assert result.summary["min_clearance_m"] > 0.05
    assert result.summary["path_length_m"] > 15.0


_OPEN = {"front": 4.0, "front_left": 4.0, "front_right": 4.0, "left": 4.0, "right": 0.45,
         "goal_bearing": 0.0, "goal_fine": 0.0, "turning": 0.0}


@pytest.mark.parametrize("mode", ["board", "float"])
@pytest.mark.parametrize(("following", "goal_range", "goal_free", "follows"), [
    (0.0, 3.0, -2.0, False),   # blocked far ahead: keep seeking the goal
    (0.0, 0.4, -2.0, True),    # blocked close ahead: start following the wall
    (1.0, 3.0, -2.0, True),    # following, still blocked: memory keeps it following
    (1.0, 3.0, 1.0, False),    # following, the way to the goal is free: leave the wall
    (0.0, 0.4, 1.0, False),    # close, but the goal is nearer than the obstacle: seek
])
def test_navigator_arbitration_has_memory(mode: str, following: float, goal_range: float,
                                          goal_free: float, follows: bool) -> None:
    """The follow/seek switch is a rule-written hysteresis on {previous: follow}."""
    engine = _engine(mode)
    row = dict(_OPEN, following=following, goal_range=goal_range, goal_free=goal_free)
    assert (engine.infer(row).outputs["follow"] > 0.5) is follows
