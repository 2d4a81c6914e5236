"""Sweep files: the cross product they describe, and every problem at once with positions."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from fuzzynav.batch import expand, load_sweep
from fuzzynav.errors import InputFileError, SweepFileError
from fuzzynav.fuzzy.model import Mode

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "tests" / "data" / "sweeps" / "small.yaml"


def _write(tmp_path: Path, text: str, name: str = "sweep.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _problems(path: Path) -> list[str]:
    with pytest.raises(SweepFileError) as info:
        load_sweep(path)
    return [str(p) for p in info.value.problems]


def test_small_sweep_is_the_cross_product() -> None:
    sweep = load_sweep(SMALL)
    assert sweep.name == "small"
    assert [w.path.name for w in sweep.worlds] == ["office.yaml", "empty.yaml"]
    assert [w.label for w in sweep.worlds] == ["../../../worlds/office.yaml",
                                               "../../../worlds/empty.yaml"]
    assert sweep.modes == (Mode.BOARD, Mode.FLOAT)
    assert sweep.seeds == (0, 1)
    assert sweep.duration_s == 3.0
    assert sweep.overrides == (("sonar.noise", (0.0, 0.02)),)
    specs = expand(sweep)
    assert sweep.n_runs == len(specs) == 2 * 1 * 2 * 2 * 2
    combos = {(s.world.path.name, s.mode, s.seed, s.overrides) for s in specs}
    assert len(combos) == len(specs)  # no run twice
    assert len({s.run_id for s in specs}) == len(specs)
    assert [s.seed for s in specs[:4]] == [0, 1, 0, 1]  # seeds vary fastest


def test_paths_are_relative_to_the_sweep_file(tmp_path: Path) -> None:
    (tmp_path / "w").mkdir()
    (tmp_path / "w" / "office.yaml").write_bytes((ROOT / "worlds" / "office.yaml").read_bytes())
    path = _write(tmp_path, f"worlds: w/office.yaml\nrulebases: {ROOT}/rulebases/avoid.yaml\n"
                            "seeds: 4\n")
    sweep = load_sweep(path)
    assert sweep.worlds[0].path == tmp_path / "w" / "office.yaml"
    assert sweep.seeds == (4,)
    assert sweep.modes == (None,)          # the rule base's own arithmetic
    assert sweep.duration_s is None and sweep.overrides == ()
    assert sweep.name == "sweep"           # the file's stem without a name


@pytest.mark.parametrize(("seeds", "expected"), [
    ("{start: 5, count: 3}", (5, 6, 7)), ("{count: 2}", (0, 1)), ("[9, 2, 4]", (9, 2, 4)),
    ("0", (0,)),
])
def test_seed_forms(tmp_path: Path, seeds: str, expected: tuple[int, ...]) -> None:
    path = _write(tmp_path, f"worlds: [{ROOT}/worlds/empty.yaml]\n"
                            f"rulebases: [{ROOT}/rulebases/avoid.yaml]\nseeds: {seeds}\n")
    assert load_sweep(path).seeds == expected


def test_every_problem_at_once_with_positions(tmp_path: Path) -> None:
    path = _write(tmp_path, f"""name: bad
worlds: [{ROOT}/worlds/office.yaml, nowhere.yaml]
rulebases: {ROOT}/rulebases/avoid.yaml
modes: [board, flaot]
seeds: [0, 1, 1]
duraton: 10
overrides:
  sonar.nosie: [0.0]
  goal_radius_m: [0.3, fast]
  platform.kind: [lateral, longitudnal]
  duration_s: 3
""")
    got = _problems(path)
    name = str(path)
    expected_starts = [
        f"{name}:2:{len(str(ROOT)) + 31}: worlds[1]: no such file: 'nowhere.yaml'",
        f"{name}:4:16: modes[1]: expected one of: board, float, but got text 'flaot'; "
        "did you mean 'float'?",
        f"{name}:5:15: seeds[2]: seed 1 is listed twice (first as item 1)",
        f"{name}:6:1: duraton: unknown key 'duraton'",
        f"{name}:8:3: overrides.sonar.nosie: unknown run parameter 'sonar.nosie'; "
        "did you mean 'sonar.noise'?",
        f"{name}:9:24: overrides.goal_radius_m[1]: run parameter 'goal_radius_m': expected "
        "a number, but got 'fast'",
        f"{name}:10:28: overrides.platform.kind[1]: platform.kind: expected one of lateral, "
        "longitudinal, but got 'longitudnal'; did you mean 'longitudinal'?",
        f"{name}:11:3: overrides.duration_s: 'duration_s' is set by the sweep's own "
        "'duration' key",
    ]
    assert len(got) == len(expected_starts), "\n".join(got)
    for line, start in zip(got, expected_starts, strict=True):
        assert line.startswith(start), f"{line!r} does not start with {start!r}"
    assert "did you mean 'duration'?" in got[3]


def test_structure_problems(tmp_path: Path) -> None:
    path = _write(tmp_path, f"""worlds: 3
rulebases: [{ROOT}/rulebases/avoid.yaml, 5]
seeds: {{start: -1, cnt: 4}}
modes: borad
overrides: [1]
""")
    got = [p.split(": ", 1)[1] for p in _problems(path)]
    assert got == [
        "worlds[0]: expected text, but got 3",
        "rulebases[1]: expected text, but got 5",
        "seeds: missing required key 'count'",
        "seeds.start: expected a number >= 0, but got -1",
        "seeds.cnt: unknown key 'cnt'; expected one of: count, start; did you mean 'count'?",
        "modes[0]: expected one of: board, float, but got text 'borad'; did you mean 'board'?",
        "overrides: expected a mapping, but got a list of 1",
    ]


def test_missing_required_keys(tmp_path: Path) -> None:
    got = _problems(_write(tmp_path, "name: nothing\n"))
    assert [p.split(": ", 1)[1] for p in got] == [
        "missing required key 'worlds'", "missing required key 'seeds'",
        "missing required key 'rulebases' or 'controllers' (at least one)"]


def test_problems_of_the_referenced_files_come_along(tmp_path: Path) -> None:
    world = _write(tmp_path, "name: w\nbounds: [0, 0, 4]\n", "broken_world.yaml")
    path = _write(tmp_path, f"worlds: [broken_world.yaml]\n"
                            f"rulebases: [{ROOT}/tests/data/rulebases/many_errors.yaml]\n"
                            "seeds: 1\n")
    got = _problems(path)
    assert any(line.startswith(f"{world}:2:") and "bounds" in line for line in got), got
    assert sum("many_errors.yaml" in line for line in got) >= 2, got


def test_no_such_sweep_file(tmp_path: Path) -> None:
    with pytest.raises(SweepFileError, match=r"nope\.yaml: no such file"):
        load_sweep(tmp_path / "nope.yaml")


def test_sweep_file_errors_are_input_file_errors_caught_by_type(tmp_path: Path) -> None:
    path = _write(tmp_path, "worlds: [a.yaml]\nrulebases: [b.yaml]\nseeds: [0]\nmodse: [board]\n")
    with pytest.raises(SweepFileError, match=r"sweep\.yaml:4:1: modse: unknown key 'modse'; "
                                             r"expected one of: .*; did you mean 'modes'\?"
                       ) as info:
        load_sweep(path)
    assert isinstance(info.value, InputFileError)
    assert type(info.value) is SweepFileError
    assert [p.key_path for p in info.value.problems] == ["worlds[0]", "rulebases[0]", "modse"]


def test_a_named_file_that_is_not_yaml_is_a_sweep_file_error(tmp_path: Path) -> None:
    rb = _write(tmp_path, "name: x\ninputs: [1, 2\n", "rb.yaml")     # unclosed flow list
    path = _write(tmp_path, f"worlds: [{ROOT}/worlds/empty.yaml]\nrulebases: [rb.yaml]\n"
                            "seeds: [0]\n")
    with pytest.raises(SweepFileError, match=rf"{rb}:3:1: ") as info:
        load_sweep(path)
    assert {p.file for p in info.value.problems} == {str(rb)}


def test_run_config_of_a_spec() -> None:
    specs = expand(load_sweep(SMALL))
    spec = specs[-1]
    config = spec.config()
    assert config.duration_s == 3.0
    assert config.mode is Mode.FLOAT
    assert math.isclose(config.sonar.noise, 0.02)
    assert spec.identity() == {"world": "../../../worlds/empty.yaml",
                               "rulebase": "../../../rulebases/avoid.yaml", "mode": "float",
                               "seed": 1, "sonar.noise": 0.02}


def test_run_id_follows_the_contents(tmp_path: Path) -> None:
    rb = tmp_path / "rb.yaml"
    rb.write_bytes((ROOT / "rulebases" / "avoid.yaml").read_bytes())
    path = _write(tmp_path, f"worlds: [{ROOT}/worlds/empty.yaml]\nrulebases: [rb.yaml]\n"
                            "seeds: {count: 2}\n")
    before = [s.run_id for s in expand(load_sweep(path))]
    assert before == [s.run_id for s in expand(load_sweep(path))]  # stable
    rb.write_text(rb.read_text(encoding="utf-8") + "\n# edited\n", encoding="utf-8")
    after = [s.run_id for s in expand(load_sweep(path))]
    assert not set(before) & set(after)  # an edited rule base gives new runs


def test_the_example_sweep_of_the_issue() -> None:
    sweep = load_sweep(ROOT / "tests" / "data" / "sweeps" / "navigator-vs-avoid.yaml")
    assert sweep.n_runs == 2 * 2 * 2 * 20 * 2 == len(expand(sweep))
    assert sweep.duration_s == 120.0
    assert [r.path.name for r in sweep.rulebases] == ["navigator.yaml", "avoid.yaml"]


def test_a_duration_beyond_a_day_is_refused(tmp_path: Path) -> None:
    path = _write(tmp_path, f"worlds: [{ROOT}/worlds/empty.yaml]\n"
                            f"rulebases: [{ROOT}/rulebases/avoid.yaml]\nseeds: 1\n"
                            "duration: 1e12\n")
    got = [p.split(": ", 1)[1] for p in _problems(path)]
    assert got == ["duration: expected a number <= 86400.0, but got 1000000000000.0"]


def test_controllers_take_a_rule_base_s_place(tmp_path: Path) -> None:
    path = _write(tmp_path, f"worlds: [{ROOT}/worlds/empty.yaml, {ROOT}/worlds/office.yaml]\n"
                            f"rulebases: [{ROOT}/rulebases/avoid.yaml]\nmodes: [board, float]\n"
                            "controllers: [fuzzynav.control.vfh:make_vfh]\nseeds: {count: 2}\n")
    sweep = load_sweep(path)
    assert sweep.controllers == ("fuzzynav.control.vfh:make_vfh",)
    specs = expand(sweep)
    assert sweep.n_runs == 2 * (1 * 2 + 1) * 2 == len(specs) == 12
    ids = [s.identity() for s in specs[:6]]
    assert [(i["rulebase"].rsplit("/", 1)[-1], i["mode"], i["seed"]) for i in ids] == [
        ("avoid.yaml", "board", 0), ("avoid.yaml", "board", 1), ("avoid.yaml", "float", 0),
        ("avoid.yaml", "float", 1), ("fuzzynav.control.vfh:make_vfh", None, 0),
        ("fuzzynav.control.vfh:make_vfh", None, 1)]
    assert specs[4].rulebase is None and specs[4].controller == "fuzzynav.control.vfh:make_vfh"
    assert len({s.run_id for s in specs}) == 12
    alone = _write(tmp_path, f"worlds: [{ROOT}/worlds/empty.yaml]\n"
                             "controllers: fuzzynav.control.vfh:make_vfh\nseeds: [3]\n", "b.yaml")
    assert [s.driver for s in expand(load_sweep(alone))] == ["fuzzynav.control.vfh:make_vfh"]


def test_rule_base_run_ids_are_what_they_were() -> None:
    """A sweep without controllers keeps its run ids (stores made before still resume)."""
    import hashlib
    import json

    spec = expand(load_sweep(SMALL))[0]
    ident = {"world": [spec.world.label, spec.world.sha256],
             "rulebase": [spec.rulebase.label, spec.rulebase.sha256],  # type: ignore[union-attr]
             "mode": "board", "seed": 0, "duration_s": 3.0, "overrides": [["sonar.noise", 0.0]]}
    text = json.dumps(ident, sort_keys=True, separators=(",", ":"))
    assert spec.run_id == hashlib.sha256(text.encode()).hexdigest()[:20]


def test_controllers_that_do_not_load_are_located(tmp_path: Path) -> None:
    path = _write(tmp_path, f"worlds: [{ROOT}/worlds/empty.yaml]\nseeds: [1]\ncontrollers:\n"
                            "  - fuzzynav.control.vfh:make_vhf\n  - no_such_module_x:make\n"
                            "  - fuzzynav.control.vfh:make_vhf\n  - nocolon\n")
    got = _problems(path)
    text = "\n".join(got)
    assert f"{path}:4:5: controllers[0]: controller 'fuzzynav.control.vfh:make_vhf': " \
           "'fuzzynav.control.vfh' has no attribute 'make_vhf'; did you mean 'make_vfh'?" in text
    assert f"{path}:5:5: controllers[1]: controller 'no_such_module_x:make': module " \
           "'no_such_module_x' does not load: ModuleNotFoundError" in text
    assert f"{path}:6:5: controllers[2]: 'fuzzynav.control.vfh:make_vhf' is listed twice " \
           "(first as item 0)" in text
    assert f"{path}:7:5: controllers[3]: controller 'nocolon': expected MODULE:FACTORY" in text
    assert len(got) == 4
