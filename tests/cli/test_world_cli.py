"""``fuzzynav world random``, and worlds through ``check`` and ``plot``."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from fuzzynav.cli import main
from fuzzynav.world.io import load_world

WORLDS = Path(__file__).resolve().parents[2] / "worlds"


def test_random_world_same_seed_same_bytes(tmp_path: Path) -> None:
    runner = CliRunner()
    outs = []
    for name in ("a.yaml", "b.yaml"):
        out = tmp_path / name
        result = runner.invoke(main, ["world", "random", "--seed", "7", "--obstacles", "9",
                                      "--out", str(out), "--size", "14,9"])
        assert result.exit_code == 0, result.output
        outs.append(out.read_bytes().replace(b"name: a", b"name: b"))
    assert outs[0] == outs[1]
    world = load_world(tmp_path / "a.yaml")
    assert world.bounds == (0.0, 0.0, 14.0, 9.0)


def test_random_world_bad_size_is_a_usage_error(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["world", "random", "--seed", "1", "--obstacles", "2",
                                       "--out", str(tmp_path / "x.yaml"), "--size", "ten"])
    assert result.exit_code == 2
    assert "expected W,H as two numbers, but got 'ten'" in result.stderr


def test_check_accepts_worlds_and_reports_their_problems(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("bounds: [0, 0, 10, 8]\nobstacles: []\nstart: {x: 0.2, y: 4}\n")
    result = CliRunner().invoke(main, ["check", str(WORLDS / "office.yaml"),
                                       str(WORLDS / "doorway.geojson"), str(bad)])
    assert result.exit_code == 1
    assert f"{WORLDS / 'office.yaml'}: ok" in result.stdout
    assert f"{WORLDS / 'doorway.geojson'}: ok" in result.stdout
    assert (f"{bad}:3:8: start: start (0.2, 4) is 0.2 m from the outer walls; the robot "
            "footprint (radius 0.45 m) needs 0.25 m more") in result.stderr


def test_plot_draws_a_world(tmp_path: Path) -> None:
    out = tmp_path / "office.png"
    result = CliRunner().invoke(main, ["plot", str(WORLDS / "office.yaml"), "--pose",
                                       "3,5,30", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    bad = CliRunner().invoke(main, ["plot", str(WORLDS / "office.yaml"), "--pose", "3,5",
                                    "--out", str(out)])
    assert bad.exit_code == 2
    assert "expected X,Y,PSI_DEG as three numbers" in bad.stderr


def test_generate_same_seed_same_bytes_and_options(tmp_path: Path) -> None:
    runner = CliRunner()
    outs = []
    for name in ("a.yaml", "b.yaml"):
        result = runner.invoke(main, ["world", "generate", "maze", "--seed", "3", "--out",
                                      str(tmp_path / name), "--set", "loops=0.3",
                                      "--size", "9,6"])
        assert result.exit_code == 0, result.output
        outs.append((tmp_path / name).read_bytes().replace(b"name: a", b"name: b"))
    assert outs[0] == outs[1]
    assert b"Made by: fuzzynav world generate maze --seed 3 --size 9,6 --set loops=0.3" \
        in outs[0]
    world = load_world(tmp_path / "a.yaml")
    assert world.bounds == (0.0, 0.0, 9.0, 6.0)


def test_generate_errors(tmp_path: Path) -> None:
    out = str(tmp_path / "x.yaml")
    typo = CliRunner().invoke(main, ["world", "generate", "mazе", "--seed", "1", "--out", out])
    assert typo.exit_code == 2 and "unknown world family" in typo.stderr
    near = CliRunner().invoke(main, ["world", "generate", "feild", "--seed", "1", "--out", out])
    assert near.exit_code == 2 and "did you mean 'field'?" in near.stderr
    bad = CliRunner().invoke(main, ["world", "generate", "maze", "--seed", "1", "--out", out,
                                    "--set", "cel=2", "--set", "loops=3"])
    assert bad.exit_code == 1
    assert ("unknown option 'cel'; did you mean 'cell'?" in bad.stderr
            and "option 'loops': expected a number in [0, 1], but got 3" in bad.stderr)
    shape = CliRunner().invoke(main, ["world", "generate", "maze", "--seed", "1", "--out", out,
                                      "--set", "cell"])
    assert shape.exit_code == 2 and "expected OPTION=VALUE, but got 'cell'" in shape.stderr


def test_generate_help_lists_every_family_and_option() -> None:
    from fuzzynav.world.families import FAMILIES

    text = CliRunner().invoke(main, ["world", "generate", "--help"]).output
    for fam in FAMILIES.values():
        assert f"  {fam.name} (default --size" in text
        for option in fam.options:
            assert option.describe() in text
