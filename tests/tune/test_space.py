"""What a tune moves: order by construction, SPEC paths and their errors, the rewritten file."""

from __future__ import annotations

import itertools
import random
import re
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from fuzzynav.errors import InputFileError
from fuzzynav.rulebase.loader import read_rulebase
from fuzzynav.tune.candidate import candidate_text, rulebase_problems
from fuzzynav.tune.space import Group, Knob, build_values, start_units
from fuzzynav.tune.spec import default_groups, load_tune_spec

NAVIGATOR = Path(__file__).resolve().parents[2] / "rulebases" / "navigator.yaml"


@st.composite
def groups(draw: st.DrawFn) -> tuple[Group, dict[str, float]]:
    """A term of 2-5 ordered values (ties allowed), some moving within bounds around
    their start, and the optimiser's units for it."""
    n = draw(st.integers(2, 5))
    start = sorted(draw(st.lists(st.sampled_from([0.0, 0.25, 0.5, 1.0, 1.5, 3.0, 4.0]),
                                 min_size=n, max_size=n)))
    moving = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    knobs = []
    for i in range(n):
        if moving[i] or (i == n - 1 and not knobs):
            low = start[i] - draw(st.sampled_from([0.0, 0.1, 2.0]))
            high = start[i] + draw(st.sampled_from([0.0, 0.3, 2.0]))
            knobs.append(Knob(i, low, high, f"t[{i}]"))
    group = Group(("inputs", "x", "terms", "t", "trapezoid"), "term", tuple(start),
                  tuple(knobs), 3)
    units = {k.name: draw(st.floats(0.0, 1.0)) for k in knobs}
    return group, units


@given(groups())
def test_every_unit_point_gives_an_ordered_term_within_bounds(case: tuple[Group, dict[str, float]]
                                                              ) -> None:
    group, units = case
    values = build_values(group, units)
    assert all(a <= b for a, b in itertools.pairwise(values)), values
    moving = {k.index: k for k in group.knobs}
    for i, value in enumerate(values):
        if i in moving:
            assert moving[i].low - 1e-12 <= value <= moving[i].high + 1e-12
        else:
            assert value == group.start[i]        # a fixed value never moves


@given(groups())
def test_the_start_units_give_back_the_start(case: tuple[Group, dict[str, float]]) -> None:
    group, _ = case
    assert build_values(group, start_units(group)) == pytest.approx(list(group.start),
                                                                    abs=1e-3)


def test_a_hand_worked_group() -> None:
    # near = [0, 0, 0.45, 0.8]; c in [0.2, 0.6] and d in [0.5, 1.2]: u_c = 0.5 puts c at
    # 0.4 (0.2 + 0.5 x 0.4); d then lies in [max(0.5, 0.4), 1.2], u_d = 0.25 -> 0.675.
    group = Group(("inputs", "front", "terms", "near", "trapezoid"), "term",
                  (0.0, 0.0, 0.45, 0.8), (Knob(2, 0.2, 0.6, "c"), Knob(3, 0.5, 1.2, "d")), 3)
    assert build_values(group, {"c": 0.5, "d": 0.25}) == [0.0, 0.0, 0.4, 0.675]
    # c is capped by d's upper bound only when that is lower: here by its own 0.6
    assert build_values(group, {"c": 1.0, "d": 0.0}) == [0.0, 0.0, 0.6, 0.6]


def _spec(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return path


def test_spec_paths_name_terms_breakpoints_weights_and_ranges(tmp_path: Path) -> None:
    doc = read_rulebase(NAVIGATOR)[1]
    spec = load_tune_spec(_spec(tmp_path, (
        "sampler: tpe\nseed: 3\nobjective: {collision: 500}\nparams:\n"
        "  inputs.front.terms.near: [0.0, 1.5]\n  inputs.front.terms.medium[1]: [0.6, 1.4]\n"
        "  rules[4].weight: null\n  inputs.goal_range.range[1]: [3.0, 5.0]\n")), doc)
    by_path = {g.path: g for g in spec.groups}
    near = by_path[("inputs", "front", "terms", "near", "trapezoid")]
    assert [k.index for k in near.knobs] == [0, 1, 2, 3] and near.start == (0, 0, 0.45, 0.8)
    medium = by_path[("inputs", "front", "terms", "medium", "triangle")]
    assert [(k.index, k.low, k.high) for k in medium.knobs] == [(1, 0.6, 1.4)]
    weight = by_path[("rules", 4)]
    assert (weight.kind, weight.start, weight.knobs[0].low) == ("weight", (1.0,), 0.05)
    rng = by_path[("inputs", "goal_range", "range")]
    assert rng.strict and rng.start == (0.0, 4.0) and [k.index for k in rng.knobs] == [1]
    assert (spec.sampler, spec.seed, spec.weights.collision, spec.weights.time_out) == (
        "tpe", 3, 500.0, 100.0)


def test_bad_spec_paths_are_located_with_did_you_mean_all_at_once(tmp_path: Path) -> None:
    doc = read_rulebase(NAVIGATOR)[1]
    path = _spec(tmp_path, (
        "params:\n"
        "  inputs.frnt.terms.near: [0, 1]\n"          # line 2
        "  inputs.front.terms.naer: [0, 1]\n"         # line 3
        "  inputs.front.terms.near[7]: [0, 1]\n"      # line 4
        "  rules[99].weight: [0.1, 1]\n"              # line 5
        "  inputs.front.terms.medium: [0.5, 2.0]\n"   # line 6: leaves out 0.45
        "  outputs.speed.colour: [0, 1]\n"))          # line 7
    with pytest.raises(InputFileError) as err:
        load_tune_spec(path, doc)
    found = {p.line: p.message for p in err.value.problems}
    assert sorted(found) == [2, 3, 4, 5, 6, 7]
    assert "did you mean 'front'" in found[2]
    assert "did you mean 'near'" in found[3]
    assert "has 4 values (0..3), not [7]" in found[4]
    assert "rule 99 does not exist: the rule base has 33 rules" in found[5]
    assert "leave out the current value 0.45 (item 0)" in found[6]
    assert "expected a path like inputs.NAME.terms.TERM" in found[7]
    # a name at its key (column 3), bounds at their value
    assert all(p.file == str(path) and p.col == (30 if p.line == 6 else 3)
               for p in err.value.problems)


def test_default_groups_keep_shoulders_and_move_every_weight() -> None:
    doc = read_rulebase(NAVIGATOR)[1]
    groups = default_groups(doc)
    far = next(g for g in groups if g.path == ("inputs", "front", "terms", "far", "trapezoid"))
    assert [k.index for k in far.knobs] == [0, 1]         # 4.0, 4.0 sit on the range's edge
    assert sum(g.kind == "weight" for g in groups) == len(doc.data["rules"]) == 33


def _leaves(data: Any, path: str = "") -> dict[str, Any]:
    if isinstance(data, dict):
        return {k: v for key, sub in data.items() for k, v in _leaves(sub, f"{path}.{key}"
                                                                       .lstrip(".")).items()}
    if isinstance(data, list):
        return {k: v for i, sub in enumerate(data) for k, v in _leaves(sub, f"{path}[{i}]")
                .items()}
    return {path: data}


def test_a_candidate_changes_only_the_spec_paths_keeps_comments_and_loads(tmp_path: Path
                                                                           ) -> None:
    text = NAVIGATOR.read_text()
    doc = read_rulebase(NAVIGATOR)[1]
    spec = load_tune_spec(_spec(tmp_path, (
        "params:\n  inputs.front.terms.near: [0.0, 1.5]\n  inputs.right.terms.ok[2]: null\n"
        "  rules[4].weight: [0.3, 1.0]\n  outputs.speed.terms.cruise: null\n")), doc)
    rng = random.Random(5)
    for _ in range(20):
        units = {k.name: rng.random() for g in spec.groups for k in g.knobs}
        out = candidate_text(text, spec.groups, units)
        before, after = _leaves(yaml.safe_load(text)), _leaves(yaml.safe_load(out))
        assert before.keys() == after.keys()
        changed = {k for k in before if before[k] != after[k]}
        allowed = re.compile(r"^(inputs\.front\.terms\.near\.trapezoid\[\d\]|"
                             r"inputs\.right\.terms\.ok\.trapezoid\[2\]|rules\[4\]|"
                             r"outputs\.speed\.terms\.cruise\.triangle\[\d\])$")
        assert changed and all(allowed.match(k) for k in changed), changed
        comments = [line.split("#", 1)[1] for line in text.splitlines() if "#" in line]
        assert all(c in out for c in comments)
        rb, problems = rulebase_problems(out, "candidate.yaml")
        assert problems == [] and rb is not None
        assert 0.3 <= rb.rules[4].weight <= 1.0
