"""``convert --lossy``: written anyway, every loss said, and the losses are what they say."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from fuzzynav.cli import main
from fuzzynav.fuzzy.membership import Gaussian, Points
from fuzzynav.rulebase.interchange import (
    ConversionError,
    read_fcl,
    read_fis,
    read_fll,
    write_any,
    write_fcl,
    write_fis,
    write_fll,
)
from fuzzynav.rulebase.loader import load_rulebase, rulebase_from_dict

ROOT = Path(__file__).resolve().parents[2]


def test_sources_and_relative_to_become_plain_and_are_kept_as_text(tmp_path: Path) -> None:
    rb = load_rulebase(ROOT / "rulebases" / "avoid.yaml")
    with pytest.raises(ConversionError, match="convert --lossy writes it anyway"):
        write_any(rb, tmp_path / "avoid.fll")
    text, warnings = write_fll(rb, lossy=True)
    losses = [w for w in warnings if w.startswith("lossy: ")]
    assert len(losses) == 5 + 1                       # five sourced inputs, one relative output
    assert ("lossy: output 'heading' is relative_to 'goal_bearing': FLL has no relative "
            "outputs; written as a plain output, the relation kept in its description") in losses
    assert "description: source: sonar [22, 23, 0, 1, 2] reduce min" in text
    assert "description: relative_to: goal_bearing" in text
    back, _ = read_fll(text, "avoid.fll")
    assert back.outputs["heading"].relative_to is None
    # the FLL reader takes fuzzylite's centroid rule (midpoint); compare like with like
    back = dataclasses.replace(back, integration=rb.integration)
    # the relation as stated: the final heading is goal_bearing plus the plain output
    rng = np.random.default_rng(3)
    rows = {n: rng.uniform(v.lo, v.hi, 200) for n, v in rb.inputs.items()}
    ours = rb.engine("float").infer_batch(rows)
    plain = back.engine("float").infer_batch(rows)
    np.testing.assert_allclose(ours.outputs["heading"],
                               plain.outputs["heading"] + rows["goal_bearing"], atol=1e-9)
    np.testing.assert_allclose(ours.outputs["speed"], plain.outputs["speed"], atol=1e-9)


def test_fis_default_becomes_the_middle_with_the_difference_said() -> None:
    rb = load_rulebase(ROOT / "rulebases" / "tipping.yaml")
    with pytest.raises(ConversionError, match="has default 15: FIS has no default"):
        write_fis(rb)
    text, warnings = write_fis(rb, lossy=True)
    assert warnings == ["lossy: output 'tip' has default 15: FIS has no default (MATLAB "
                        "returns the middle of the range, 12.5, where no rule fires); where no "
                        "rule fires it gives 12.5, -2.5 from the default",
                        "FIS integrates as MATLAB does (101 points, both ends): "
                        "engine.integration exact is not written"]
    back, _ = read_fis(text, "tipping.fis")
    assert back.outputs["tip"].default == 12.5


def _gaussian_base() -> dict[str, object]:
    return {"engine": {"mode": "float"},
            "inputs": {"x": {"range": [0, 10], "terms": {
                "lo": {"gaussian": {"mean": 2, "sigma": 1.5}},
                "hi": {"triangle": [4, 10, 10]}}}},
            "outputs": {"y": {"range": [0, 1], "default": 0, "terms": {
                "a": {"gaussian": {"mean": 0.5, "sigma": 0.2}}}}},
            "rules": ["if x is lo then y is a", "if x is hi then y is a"]}


def test_a_gaussian_into_fcl_becomes_points_with_the_largest_error_said() -> None:
    rb = rulebase_from_dict(_gaussian_base())
    with pytest.raises(ConversionError, match="a gaussian is not piecewise linear"):
        write_fcl(rb)
    text, warnings = write_fcl(rb, lossy=True)
    assert len(warnings) == 2
    back, _ = read_fcl(text, "g.fcl")
    for (var, term, lo, hi), warning in zip([("x", "lo", 0, 10), ("y", "a", 0, 1)], warnings,
                                            strict=True):
        said = re.fullmatch(rf"lossy: (input|output) '{var}', term '{term}': a gaussian is not "
                            r"piecewise linear; written as 49 points, at most (\S+) from it on "
                            r"the range", warning)
        assert said is not None, warning
        variables = {**back.inputs, **back.outputs}
        points = variables[var].terms[term]
        assert isinstance(points, Points)
        original = {**rb.inputs, **rb.outputs}[var].terms[term]
        assert isinstance(original, Gaussian)
        grid = np.linspace(lo, hi, 20001)
        worst = float(np.max(np.abs(points(grid) - original(grid))))
        assert worst == pytest.approx(float(said.group(2)), rel=0.05)    # as said, 2 digits
        assert worst < 0.01


def test_what_has_no_stated_loss_is_refused_even_when_lossy(tmp_path: Path) -> None:
    # a rule that tests one input twice (as "x is not a and x is not b" does)
    rb = rulebase_from_dict({
        "name": "twice",
        "inputs": {"x": {"range": [0, 1], "terms": {"a": {"triangle": [0, 0, 0.5]},
                                                    "b": {"triangle": [0.5, 1, 1]}}}},
        "outputs": {"y": {"range": [0, 1], "default": 0,
                          "terms": {"c": {"triangle": [0, 0.5, 1]}}}},
        "rules": ["if x is not a and x is not b then y is c"]})
    with pytest.raises(ConversionError, match=r"not even with --lossy") as err:
        write_any(rb, tmp_path / "n.fis", lossy=True)
    assert "FIS tests each input at most once in a rule" in str(err.value)
    assert not (tmp_path / "n.fis").exists()


def test_cli_lossy_lists_each_loss(tmp_path: Path) -> None:
    out = tmp_path / "avoid.fcl"
    refused = CliRunner().invoke(main, ["convert", str(ROOT / "rulebases" / "avoid.yaml"),
                                        str(out)])
    assert refused.exit_code == 1 and "--lossy" in refused.output + refused.stderr
    result = CliRunner().invoke(main, ["convert", "--lossy",
                                       str(ROOT / "rulebases" / "avoid.yaml"), str(out)])
    assert result.exit_code == 0, result.output
    assert result.stderr.count("warning: lossy: ") == 6
    assert "(* source: sonar [22, 23, 0, 1, 2] reduce min *)" in out.read_text()


def test_a_nested_rule_becomes_one_fis_rule_per_or_term_with_the_same_outputs() -> None:
    tri = {"triangle": [0, 0.5, 1]}
    rb = rulebase_from_dict({
        "engine": {"mode": "float"},
        "inputs": {v: {"range": [0, 1], "terms": {"lo": {"triangle": [0, 0, 1]}, "mid": tri,
                                                   "hi": {"triangle": [0, 1, 1]}}}
                   for v in ("x", "y", "w")},
        "outputs": {"z": {"range": [0, 1], "default": 0.5, "terms": {
            "a": {"triangle": [0, 0, 0.6]}, "b": {"triangle": [0.4, 1, 1]}}}},
        "rules": ["if x is lo and (y is mid or w is not hi) then z is a with 0.7",
                  "if (x is hi or y is hi) and (w is lo or w is mid) then z is b",
                  "if x is mid then z is b"]})
    text, _ = write_fis(rb)
    assert "NumRules=7" in text                      # 2 + 4 + 1
    back, _ = read_fis(text, "n.fis")
    back = dataclasses.replace(back, integration=rb.integration)  # FIS reads MATLAB's samples
    rng = np.random.default_rng(5)
    rows = {n: rng.uniform(0, 1, 500) for n in rb.inputs}
    np.testing.assert_allclose(back.engine("float").infer_batch(rows).outputs["z"],
                               rb.engine("float").infer_batch(rows).outputs["z"], atol=1e-12)
