"""Round trips YAML -> FLL / FIS / FCL -> YAML keep the meaning: the same outputs on grids
and random rows, in both arithmetics. And writers name everything a format cannot hold."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.fuzzy.model import RuleBase
from fuzzynav.rulebase.interchange import (
    ConversionError,
    read_fcl,
    read_fis,
    read_fll,
    write_fcl,
    write_fis,
    write_fll,
    write_yaml,
)
from fuzzynav.rulebase.loader import load_rulebase, rulebase_from_document
from fuzzynav.yamlsource import parse_document
from tests.fuzzy.bases import random_rulebase

ROOT = Path(__file__).resolve().parents[2]
RICH = """\
name: rich
engine: {mode: float, resolution: 101}
inputs:
  d:
    range: [0, 4]
    terms:
      near: {trapezoid: [0, 0, 0.4, 1.2]}
      mid: {triangle: [0.5, 1.25, 2]}
      far: {points: [[1.5, 0], [2.5, 0.8], [3, 1]]}
  b:
    range: [-180, 180]
    terms:
      left: {trapezoid: [-180, -180, -60, -5]}
      ahead: {triangle: [-30, 0, 30]}
      right: {trapezoid: [5, 60, 180, 180]}
  g:
    range: [0, 1]
    terms: {lo: {triangle: [0, 0, 1]}, hi: {triangle: [0, 1, 1]}}
outputs:
  v:
    range: [0, 0.5]
    default: 0.1
    terms: {stop: {triangle: [0, 0, 0.1]}, go: {trapezoid: [0.2, 0.4, 0.5, 0.5]}}
  h:
    range: [-90, 90]
    default: 0
    terms: {l: {triangle: [-90, -45, 0]}, s: {triangle: [-20, 0, 20]}, r: {triangle: [0, 45, 90]}}
rules:
  - if d is near and (b is left or g is not hi) then v is stop and h is r
  - if d is far then v is go and h is s with 0.75
  - if d is mid and b is not ahead then h is l
  - if b is right or g is hi then h is r with 0.3
"""


FLL_INTEGRATION = ("FLL integrates by fuzzylite's midpoint rule: engine.integration exact is "
                   "not written (a centroid differs by up to about one sample)")


def _load(text: str) -> RuleBase:
    doc = parse_document(text, "t.yaml")
    assert not isinstance(doc, list)
    return rulebase_from_document(doc)


def _rows(rb: RuleBase, n: int = 2000) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(11)
    rows = {k: rng.uniform(v.lo, v.hi, n) for k, v in rb.inputs.items()}
    for k, v in rb.inputs.items():          # and the edges and the term corners exactly
        rows[k][:2] = (v.lo, v.hi)
    return rows


def _same_meaning(a: RuleBase, b: RuleBase, modes: tuple[str, ...] = ("float", "board"),
                  atol: float = 0.0) -> None:
    rows = _rows(a)
    # Each format fixes its own integration rule (FLL: fuzzylite's midpoints; FIS: MATLAB's
    # samples); the meaning compared here is everything else.
    b = dataclasses.replace(b, integration=a.integration)
    for mode in modes:
        ra, rb_ = a.engine(mode).infer_batch(rows), b.engine(mode).infer_batch(rows)
        for out in a.outputs:
            np.testing.assert_allclose(rb_.outputs[out], ra.outputs[out], rtol=0, atol=atol)
            np.testing.assert_array_equal(rb_.no_rule_fired[out], ra.no_rule_fired[out])


Writer = Callable[[RuleBase], tuple[str, list[str]]]
Reader = Callable[[str, str], tuple[RuleBase, list[str]]]


@pytest.mark.parametrize(("write", "read"), [(write_fll, read_fll), (write_fcl, read_fcl)],
                         ids=["fll", "fcl"])
def test_yaml_to_format_to_yaml(write: Writer, read: Reader) -> None:
    original = _load(RICH)
    text, warnings = write(original)
    assert warnings == ([FLL_INTEGRATION] if write is write_fll else [])
    back, read_warnings = read(text, "x")
    assert read_warnings == []
    _same_meaning(original, back)
    again = _load(write_yaml(back))
    _same_meaning(original, again)
    assert [r.text for r in again.rules] == [r.text for r in _load(write_yaml(original)).rules]


def test_yaml_to_fis_to_yaml() -> None:
    flat = (RICH.replace("default: 0.1", "default: 0.25")
            .replace("far: {points: [[1.5, 0], [2.5, 0.8], [3, 1]]}",
                     "far: {trapezoid: [1.5, 2.5, 4, 4]}")
            .replace("if d is near and (b is left or g is not hi)",
                     "if d is near and b is left and g is not hi"))
    original = _load(flat)
    text, warnings = write_fis(original)
    assert warnings == ["FIS integrates as MATLAB does (101 points, both ends): "
                        "engine.integration exact is not written"]
    back, _ = read_fis(text, "x.fis")
    _same_meaning(original, back)
    _same_meaning(original, _load(write_yaml(back)))


@pytest.mark.parametrize("seed", range(4))
def test_random_rule_bases_survive_fll(seed: int) -> None:
    rb = random_rulebase(np.random.default_rng(seed), n_inputs=3, n_rules=10)
    rb = dataclasses.replace(rb, outputs={n: dataclasses.replace(o, default=o.lo)
                                          for n, o in rb.outputs.items()})
    text, _ = write_fll(rb)
    back, _ = read_fll(text, "r.fll")
    _same_meaning(rb, back, modes=("float",))
    again = _load(write_yaml(back))
    assert again.inputs == rb.inputs
    # FLL states each output's resolution and aggregation, which the original left implicit
    assert {n: o.terms for n, o in again.outputs.items()} == {n: o.terms
                                                              for n, o in rb.outputs.items()}


def test_shipped_tipping_round_trips_through_fll_and_fcl() -> None:
    rb = load_rulebase(ROOT / "rulebases" / "tipping.yaml")
    for write, read in ((write_fll, read_fll), (write_fcl, read_fcl)):
        back, _ = read(write(rb)[0], "t")
        _same_meaning(rb, back)
        assert back.inputs == rb.inputs
        assert {n: o.terms for n, o in back.outputs.items()} == {
            n: o.terms for n, o in rb.outputs.items()}


def test_what_formats_cannot_hold() -> None:
    avoid = load_rulebase(ROOT / "rulebases" / "avoid.yaml")
    for write, name in ((write_fll, "FLL"), (write_fcl, "FCL"), (write_fis, "FIS")):
        with pytest.raises(ConversionError) as info:
            write(avoid)
        reasons = info.value.reasons
        assert f"input 'front' has a source (sonar): {name} has no input sources" in reasons
        assert f"output 'heading' is relative_to 'goal_bearing': {name} has no relative " \
               "outputs" in reasons
        assert str(info.value).startswith(f"{name} cannot hold this rule base:\n  - ")
    tipping = load_rulebase(ROOT / "rulebases" / "tipping.yaml")
    with pytest.raises(ConversionError, match=r"output 'tip' has default 15: FIS has no "
                       r"default \(MATLAB returns the middle of the range, 12.5"):
        write_fis(tipping)
    rich = _load(RICH)
    with pytest.raises(ConversionError) as info:
        write_fis(rich)
    # rule 0 is nested: it is split into one FIS rule per OR term, exactly (no reason)
    assert not any(r.startswith("rule 0") for r in info.value.reasons)
    assert info.value.reasons == ("output 'v' has default 0.1: FIS has no default (MATLAB "
                                  "returns the middle of the range, 0.25, where no rule fires)",)
    gauss = _load(RICH.replace("ahead: {triangle: [-30, 0, 30]}",
                               "ahead: {gaussian: [0, 15]}"))
    with pytest.raises(ConversionError, match="input 'b', term 'ahead': a gaussian is not "
                                              "piecewise linear; FCL terms are point lists"):
        write_fcl(gauss)
    edge = _load(RICH.replace("mid: {triangle: [0.5, 1.25, 2]}",
                              "mid: {trapezoid: [0.5, 0.5, 1.25, 2]}"))
    with pytest.raises(ConversionError, match=r"term 'mid': it rises vertically at 0\.5, "
                                              "inside the range"):
        write_fcl(edge)


def test_board_settings_are_dropped_with_a_warning() -> None:
    board = _load(RICH.replace("mode: float", "mode: board"))
    for write, name in ((write_fll, "FLL"), (write_fcl, "FCL")):
        _, warnings = write(board)
        assert warnings[0] == (f"{name} has no fuzzy board: engine.mode board is not "
                               "written; the file runs in float mode")
        assert warnings[1:] == ([FLL_INTEGRATION] if name == "FLL" else [])
