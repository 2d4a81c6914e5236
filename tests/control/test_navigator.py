"""The navigator: rule inputs from sources, the sonar-rate hold, output conversion, errors."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.control.navigator import Navigator
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.model import Source, SourceKind
from fuzzynav.rulebase import load_rulebase, rulebase_from_dict
from tests.sim.navbases import cruise_dict

ROOT = Path(__file__).resolve().parents[2]
AVOID = load_rulebase(ROOT / "rulebases" / "avoid.yaml")


def _full_ring(nav: Navigator, readings: np.ndarray) -> None:
    for g in range(6):
        idx = list(range(g, 24, 6))
        nav.sense(idx, readings[idx].tolist())


def test_sonar_inputs_reduce_as_declared() -> None:
    data = cruise_dict()
    data["inputs"]["nearest"] = {"range": [0, 11], "source": {"sonar": [3, 4, 5], "reduce": "min"},
                                 "terms": {"any": {"trapezoid": [0, 0, 11, 11]}}}
    data["inputs"]["average"] = {"range": [0, 11],
                                 "source": {"sonar": [3, 4, 5], "reduce": "mean"},
                                 "terms": {"any": {"trapezoid": [0, 0, 11, 11]}}}
    data["inputs"]["single"] = {"range": [0, 11], "source": {"sonar": [7], "reduce": "mean"},
                                "terms": {"any": {"trapezoid": [0, 0, 11, 11]}}}
    nav = Navigator(rulebase_from_dict(data).engine(), (5.0, 0.0))
    readings = np.linspace(0.5, 3.0, 24)
    _full_ring(nav, readings)
    got = nav.rule_inputs(0.0, 0.0, 0.0)
    assert got["single"] == readings[7]
    assert got["nearest"] == readings[3]
    assert got["average"] == pytest.approx(float(np.mean(readings[3:6])), abs=1e-15)


@pytest.mark.parametrize(("pose", "goal", "bearing", "distance"), [
    ((0.0, 0.0, 0.0), (3.0, 4.0), math.degrees(math.atan2(4, 3)), 5.0),
    ((1.0, 1.0, math.pi / 2), (1.0, 3.0), 0.0, 2.0),        # straight ahead
    ((1.0, 1.0, math.pi / 2), (3.0, 1.0), -90.0, 2.0),      # to the right
    ((0.0, 0.0, 0.0), (-2.0, -0.0001), -179.99713, 2.0),    # just past behind: wraps
    ((0.0, 0.0, 7 * math.pi), (0.0, 2.0), -90.0, 2.0),      # unwrapped heading
])
def test_goal_bearing_and_distance_from_the_estimate(
        pose: tuple[float, float, float], goal: tuple[float, float], bearing: float,
        distance: float) -> None:
    nav = Navigator(AVOID.engine(), goal)
    kinds = {p.name: p.kind for p in nav.plan}
    assert kinds["goal_bearing"] is SourceKind.GOAL_BEARING
    _full_ring(nav, np.full(24, 2.0))
    got = nav.rule_inputs(*pose)
    assert got["goal_bearing"] == pytest.approx(bearing, abs=1e-4)
    d = Navigator(rulebase_from_dict(cruise_dict()).engine(), goal).rule_inputs(*pose)
    assert d["goal_distance"] == pytest.approx(distance, abs=1e-3)


@settings(deadline=None, max_examples=50)
@given(st.floats(-20, 20), st.floats(-20, 20), st.floats(-50, 50))
def test_goal_bearing_is_the_goal_direction_in_the_platform_frame(
        x: float, y: float, psi: float) -> None:
    goal = (1.5, -2.0)
    nav = Navigator(AVOID.engine(), goal)
    _full_ring(nav, np.full(24, 2.0))
    b = math.radians(nav.rule_inputs(x, y, psi)["goal_bearing"])
    assert -math.pi <= b <= math.pi
    r = math.hypot(goal[0] - x, goal[1] - y)
    # rotating the platform's x axis by psi + bearing points at the goal
    assert x + r * math.cos(psi + b) == pytest.approx(goal[0], abs=1e-8)
    assert y + r * math.sin(psi + b) == pytest.approx(goal[1], abs=1e-8)


def test_holds_still_until_the_ring_has_reported_in_full() -> None:
    nav = Navigator(AVOID.engine(), (9.0, 7.0))
    for g in range(5):
        nav.sense(list(range(g, 24, 6)), [2.0] * 4)
        assert nav.act(0.1 * g, 1.0, 1.0, 0.0) == (0.0, 0.0, 0.0)
        assert nav.inferences == 0 and not nav.ready
    nav.sense([5, 11, 17, 23], [2.0] * 4)
    assert nav.ready
    assert nav.act(0.6, 1.0, 1.0, 0.0) != (0.0, 0.0, 0.0)
    assert nav.inferences == 1


def test_infers_once_per_batch_of_readings_and_holds_in_between() -> None:
    nav = Navigator(AVOID.engine(), (9.0, 7.0))
    _full_ring(nav, np.full(24, 3.0))
    first = nav.act(0.0, 1.0, 1.0, 0.0)
    # the estimate moves, but no readings came: the command is held, no inference
    assert nav.act(0.01, 2.0, 3.0, 1.0) == first
    assert nav.inferences == 1
    nav.sense([0, 6, 12, 18], [0.3, 3.0, 3.0, 3.0])
    assert nav.act(0.02, 2.0, 3.0, 1.0) != first
    assert nav.inferences == 2


def test_outputs_become_si_with_heading_relative_to_the_goal_bearing() -> None:
    engine = AVOID.engine("float")
    nav = Navigator(engine, (9.0, 7.0))
    readings = np.linspace(0.4, 4.0, 24)
    _full_ring(nav, readings)
    pose = (2.0, 1.0, 0.3)
    speed, theta, psidot = nav.act(0.0, *pose)
    inputs = nav.rule_inputs(*pose)
    res = engine.infer(inputs)
    # independent: the engine's relative heading plus the bearing, in radians
    bearing = math.atan2(7.0 - 1.0, 9.0 - 2.0) - 0.3
    assert speed == res.outputs["speed"]
    assert theta == pytest.approx(bearing + math.radians(
        res.outputs["heading"] - inputs["goal_bearing"]), abs=1e-12)
    assert psidot == math.radians(res.outputs["turn_rate"])
    assert nav.last_inputs == tuple(inputs[n] for n in engine.input_names)


def test_reset_forgets_readings_and_command() -> None:
    nav = Navigator(AVOID.engine(), (9.0, 7.0))
    _full_ring(nav, np.full(24, 3.0))
    nav.act(0.0, 1.0, 1.0, 0.0)
    nav.reset()
    assert not nav.ready and nav.command == (0.0, 0.0, 0.0) and nav.inferences == 0
    assert all(math.isnan(r) for r in nav.readings)


def test_a_rule_base_without_the_navigator_outputs_is_refused() -> None:
    data = cruise_dict()
    data["outputs"]["turn"] = data["outputs"].pop("turn_rate")
    data["rules"][1] = "if goal_distance is any then turn is set"
    with pytest.raises(ParameterError, match=r"missing output 'turn_rate'; did you mean "
                       r"'turn'\?.*needs outputs speed \[m/s\], heading \[deg\], "
                       r"turn_rate \[deg/s\]"):
        Navigator(rulebase_from_dict(data).engine(), (1.0, 1.0))


def test_named_inputs_need_values_and_unknown_ones_are_named() -> None:
    data = cruise_dict()
    data["inputs"]["gain"] = {"range": [0, 1], "terms": {"any": {"trapezoid": [0, 0, 1, 1]}}}
    engine = rulebase_from_dict(data).engine()
    with pytest.raises(ParameterError, match="input 'gain' has no source"):
        Navigator(engine, (1.0, 1.0))
    nav = Navigator(engine, (1.0, 1.0), named_inputs={"gain": 0.5})
    assert nav.rule_inputs(0.0, 0.0, 0.0)["gain"] == 0.5
    with pytest.raises(ParameterError, match="unknown input 'gian'; did you mean 'gain'"):
        Navigator(engine, (1.0, 1.0), named_inputs={"gain": 0.5, "gian": 1.0})


def test_sonar_indices_beyond_the_ring_are_refused() -> None:
    with pytest.raises(ParameterError, match=r"input 'front': sonar indices \[22, 23, 0, 1, "
                       r"2\] must be 0..11"):
        Navigator(AVOID.engine(), (1.0, 1.0), n_transducers=12)


def _with_inputs(**inputs: str | dict[str, object]) -> Navigator:
    data = cruise_dict(0.3, 0.0, 5.0)
    for name, source in inputs.items():
        data["inputs"][name] = {"range": [-20, 20], "source": source,
                                "terms": {"any": {"trapezoid": [-20, -20, 20, 20]}}}
    return Navigator(rulebase_from_dict(data).engine(), (10.0, 0.0))


@pytest.mark.parametrize(("bearing_deg", "weights"), [
    (0.0, {0: 1.0}),
    (22.5, {1: 0.5, 2: 0.5}),
    (-5.0, {23: 1 / 3, 0: 2 / 3}),
    (180.0, {12: 1.0}),
    (100.0, {6: 1 / 3, 7: 2 / 3}),
])
def test_goal_range_interpolates_between_the_beams_around_the_goal(
        bearing_deg: float, weights: dict[int, float]) -> None:
    nav = _with_inputs(ahead="goal_range", margin="goal_free")
    readings = np.arange(24) * 0.25 + 0.5
    _full_ring(nav, readings)
    # the platform at the origin, turned so that the goal (10, 0) lies at bearing_deg
    got = nav.rule_inputs(0.0, 0.0, math.radians(-bearing_deg))
    expected = sum(w * readings[i] for i, w in weights.items())
    assert got["ahead"] == pytest.approx(expected, abs=1e-12)
    # goal_free: the echo's distance from the centre (the ring is 0.30 m out) vs the goal's
    assert got["margin"] == pytest.approx(expected + 0.30 - 10.0, abs=1e-12)


def test_previous_feeds_back_the_last_output_and_the_default_before() -> None:
    nav = _with_inputs(was={"previous": "turn_rate"})
    assert nav.plan[-1].kind is SourceKind.PREVIOUS
    _full_ring(nav, np.full(24, 2.0))
    default = nav.engine.rulebase.outputs["turn_rate"].default
    assert nav.rule_inputs(0.0, 0.0, 0.0)["was"] == default
    nav.act(0.0, 0.0, 0.0, 0.0)
    assert nav.inferences == 1
    assert nav.last_inputs[-1] == default
    turn = nav.last_result.outputs["turn_rate"] if nav.last_result else math.nan
    assert turn == pytest.approx(5.0, abs=0.05)
    assert nav.rule_inputs(0.0, 0.0, 0.0)["was"] == turn
    nav.reset()
    assert nav.rule_inputs(0.0, 0.0, 0.0)["was"] == default


def test_previous_of_an_unknown_output_is_refused() -> None:
    # (the loader refuses it in a file; a rule base built in Python meets the navigator's check)
    rb = _with_inputs(was={"previous": "turn_rate"}).engine.rulebase
    was = dataclasses.replace(rb.inputs["was"], source=Source(SourceKind.PREVIOUS,
                                                              previous="turn_rat"))
    bad = dataclasses.replace(rb, inputs={**rb.inputs, "was": was})
    with pytest.raises(ParameterError, match=r"input 'was': previous: unknown output "
                       r"'turn_rat'; did you mean 'turn_rate'\?"):
        Navigator(bad.engine(), (1.0, 1.0))
