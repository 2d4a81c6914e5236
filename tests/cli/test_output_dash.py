"""``-`` is stdout for every file output (--output, --out FILE); directories refuse it."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from fuzzynav.cli import main

ROOT = Path(__file__).resolve().parents[2]
TIPPING = str(ROOT / "rulebases" / "tipping.yaml")


def _cli(*args: str) -> Result:
    return CliRunner().invoke(main, list(args))


def test_infer_output_dash_is_the_file_on_stdout(tmp_path: Path) -> None:
    rows = tmp_path / "in.csv"
    rows.write_text("service,food\n3,4\n9,9\n")
    to_file = _cli("infer", TIPPING, "--input", str(rows), "--output", str(tmp_path / "o.csv"))
    to_stdout = _cli("infer", TIPPING, "--input", str(rows), "--output", "-")
    assert to_file.exit_code == to_stdout.exit_code == 0
    assert to_stdout.stdout == (tmp_path / "o.csv").read_text()
    assert to_stdout.stdout.startswith("service,food,tip,")


def test_world_random_out_dash(tmp_path: Path) -> None:
    to_stdout = _cli("world", "random", "--seed", "3", "--obstacles", "2", "--out", "-")
    to_file = _cli("world", "random", "--seed", "3", "--obstacles", "2", "--out",
                   str(tmp_path / "random.yaml"))
    assert to_stdout.exit_code == to_file.exit_code == 0
    assert to_stdout.stdout == (tmp_path / "random.yaml").read_text()
    assert "wrote" not in to_stdout.stdout


def test_plot_out_dash_is_a_png_on_stdout() -> None:
    r = CliRunner().invoke(main, ["plot", TIPPING, "--out", "-"])
    assert r.exit_code == 0
    assert r.stdout_bytes.startswith(b"\x89PNG\r\n\x1a\n")


@pytest.mark.parametrize("args", [("analyze", TIPPING), ("sweep", TIPPING)])
def test_directory_outputs_refuse_dash(args: tuple[str, ...]) -> None:
    r = _cli(*args, "--out", "-")
    assert r.exit_code == 2 and "this is an output directory" in r.stderr
