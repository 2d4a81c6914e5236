"""One policy per row, in single and batch calls: defaults, clipping, bad inputs, names."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fuzzynav.errors import InferenceInputError, ParameterError
from fuzzynav.fuzzy.engine import BatchResult, InferenceResult
from fuzzynav.fuzzy.membership import Triangle
from fuzzynav.fuzzy.model import InputVariable, Is, Mode, OutputVariable, RuleBase
from tests.fuzzy.bases import obstacle, rule, tipping

MODES = [Mode.BOARD, Mode.FLOAT]
ROW = {"front": 1.2, "left": 3.0, "right": 0.3, "goal_bearing": 20.0}


def _gap_base() -> RuleBase:
    """A rule base with a hole: x in (4, 6) fires no rule."""
    x = InputVariable("x", 0.0, 10.0, {"low": Triangle(0, 0, 4), "high": Triangle(6, 10, 10)})
    y = OutputVariable("y", 0.0, 1.0, {"a": Triangle(0, 0, 0.5), "b": Triangle(0.5, 1, 1)},
                       default=0.25)
    z = OutputVariable("z", -1.0, 1.0, {"c": Triangle(-1, 0, 1)}, default=0.5,
                       relative_to="x")
    rules = (rule(Is("x", "low"), ("y", "a")), rule(Is("x", "high"), ("y", "b"), ("z", "c")))
    return RuleBase("gap", {"x": x}, {"y": y, "z": z}, rules)


@pytest.mark.parametrize("mode", MODES)
def test_no_rule_fired_gives_the_default_and_a_flag(mode: Mode) -> None:
    eng = _gap_base().engine(mode)
    res = eng.infer({"x": 5.0})
    assert res.outputs == {"y": 0.25, "z": 5.0 + 0.5}       # z's default is relative to x
    assert res.no_rule_fired == {"y", "z"}
    assert res.fired_rules() == []
    out = eng.infer_batch({"x": [1.0, 5.0, 8.0]})
    assert out["y"][1] == 0.25 and out["z"][1] == 5.5
    np.testing.assert_array_equal(out.no_rule_fired["y"], [False, True, False])
    np.testing.assert_array_equal(out.no_rule_fired["z"], [True, True, False])
    assert out["z"][0] == 1.0 + 0.5                          # z concluded by no fired rule
    np.testing.assert_array_equal(out.strongest_rule, [0, -1, 1])
    assert not np.isnan(out["y"]).any() and not np.isnan(out["z"]).any()


@pytest.mark.parametrize("mode", MODES)
def test_inputs_outside_their_range_are_clipped_and_flagged(mode: Mode) -> None:
    eng = obstacle().engine(mode)
    res = eng.infer({**ROW, "front": 9.0, "goal_bearing": -500.0})
    assert res.clipped == {"front", "goal_bearing"}
    clipped_row = eng.infer({**ROW, "front": 4.0, "goal_bearing": -180.0})
    assert clipped_row.clipped == frozenset()
    assert res.outputs["speed"] == clipped_row.outputs["speed"]
    # heading is relative to the *given* bearing (-500), its centroid that of the clipped one
    assert res.outputs["heading"] - (-500.0) == pytest.approx(
        clipped_row.outputs["heading"] - (-180.0), abs=1e-9)
    out = eng.infer_batch({**ROW, "front": np.array([9.0, 1.0, -0.5])})
    np.testing.assert_array_equal(out.clipped["front"], [True, False, True])
    np.testing.assert_array_equal(out.clipped["left"], [False, False, False])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_inputs_name_the_input_and_the_row(mode: Mode, bad: float) -> None:
    eng = obstacle().engine(mode)
    with pytest.raises(InferenceInputError, match=r"input 'left' is (nan|inf|-inf): expected "
                                                  r"a finite number in \[0.0, 4.0\]") as err:
        eng.infer({**ROW, "left": bad})
    assert err.value.input_name == "left" and err.value.row is None
    left = np.full(10, 1.0)
    left[[6, 8]] = bad
    with pytest.raises(InferenceInputError,
                       match=r"input 'left' is (nan|inf|-inf) at row 6 \(and 1 more rows\)") as e2:
        eng.infer_batch({**ROW, "left": left})
    assert e2.value.input_name == "left" and e2.value.row == 6


@pytest.mark.parametrize("mode", MODES)
def test_missing_and_unknown_names_list_the_valid_ones(mode: Mode) -> None:
    eng = obstacle().engine(mode)
    typo = {k: v for k, v in ROW.items() if k != "front"} | {"fornt": 1.0}
    msg = (r"unknown input 'fornt'; did you mean 'front'\?; missing input 'front' "
           r"\(inputs: front, left, right, goal_bearing\)")
    for call in (eng.infer, eng.infer_batch):
        with pytest.raises(InferenceInputError, match=msg):
            call(typo)
    with pytest.raises(InferenceInputError, match=r"^missing input 'right' \(inputs:"):
        eng.infer({k: v for k, v in ROW.items() if k != "right"})
    with pytest.raises(InferenceInputError, match=r"^unknown input 'speed' \(inputs:"):
        eng.infer({**ROW, "speed": 1.0})
    with pytest.raises(InferenceInputError, match=r"input 'left': expected a number, but got 'x'"):
        eng.infer({**ROW, "left": "x"})


def test_batch_shapes_and_broadcasting() -> None:
    eng = obstacle().engine("float")
    out = eng.infer_batch({**ROW, "front": np.linspace(0, 4, 7)})       # scalars broadcast
    assert out["speed"].shape == (7,) and out["speed"].dtype == np.float64
    one = eng.infer_batch(ROW)                                         # all scalars: one row
    assert one.n_rows == 1 and one["speed"][0] == eng.infer(ROW).outputs["speed"]
    with pytest.raises(InferenceInputError, match=r"expected columns of one length, but got "
                                                  r"front: 3, left: 2"):
        eng.infer_batch({**ROW, "front": [1.0, 2.0, 3.0], "left": [1.0, 2.0]})
    with pytest.raises(InferenceInputError, match=r"input 'front': expected a scalar or a 1-d"):
        eng.infer_batch({**ROW, "front": np.ones((2, 2))})
    empty = eng.infer_batch({**ROW, "front": np.array([])})
    assert empty["speed"].shape == (0,) and empty.strongest_rule.shape == (0,)


def test_bad_mode_lists_the_choices() -> None:
    with pytest.raises(ParameterError, match=r"mode: expected one of board, float, but got "
                                             r"'borad'; did you mean 'board'\?"):
        obstacle().engine("borad")
    assert obstacle().engine().mode is Mode.BOARD            # the rule base's own mode
    assert tipping().engine(None).mode is Mode.FLOAT
    assert obstacle().engine(Mode.FLOAT).mode is Mode.FLOAT


def test_introspection_values() -> None:
    rb = tipping()
    eng = rb.engine("float")
    assert eng.rulebase is rb
    assert eng.input_names == ("quality", "service") and eng.output_names == ("tip",)
    res = eng.infer({"quality": 6.5, "service": 9.8})
    assert isinstance(res, InferenceResult)
    # quality 6.5: poor 0, average 0.7, good 0.3; service 9.8: poor 0, average 0.04, good 0.96
    assert res.firing == pytest.approx((0.0, 0.04, 0.96))
    assert res.activation == {"tip": pytest.approx({"low": 0.0, "medium": 0.04, "high": 0.96})}
    assert [r for r, _ in res.fired_rules()] == [2, 1]
    assert [r for r, _ in res.fired_rules(threshold=0.5)] == [2]
    d = json.loads(json.dumps(res.to_dict()))
    assert d["mode"] == "float" and d["outputs"] == res.outputs
    assert d["fired"][0] == {"rule": 2, "strength": pytest.approx(0.96),
                             "text": "if service is good or quality is good then tip is high"}
    with pytest.raises(AttributeError):
        res.outputs = {}  # type: ignore[misc]


def test_board_introspection_is_in_grades_over_max() -> None:
    eng = tipping().engine("board")
    res = eng.infer({"quality": 6.5, "service": 9.8})
    assert all(abs(f * 15 - round(f * 15)) < 1e-12 for f in res.firing)
    assert res.activation["tip"]["high"] == max(res.firing[2], 0.0)
    out = eng.infer_batch({"quality": [6.5, 0.0], "service": [9.8, 0.0]})
    assert isinstance(out, BatchResult) and list(out) == ["tip"] and len(out) == 1
    assert out["tip"] is out.outputs["tip"]
    np.testing.assert_array_equal(out.strongest_rule, [2, 0])
    assert out.mode is Mode.BOARD and eng.chips_used == 1
    assert eng.chip_layout == ((0, 0, 1, 2, 2),)            # OR rules take two chip rules
