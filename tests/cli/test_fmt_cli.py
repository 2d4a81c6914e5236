"""``fuzzynav fmt`` (--check, --diff, rewriting) and ``fuzzynav check --watch``."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from fuzzynav.cli import _watch, main
from fuzzynav.cli._watch import poll_changes, watch

ROOT = Path(__file__).resolve().parents[2]
MESSY = """\
name: t   # the name
rules:
  - if   x is lo then y is lo
inputs:
  x: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}
outputs:
  y: {range: [0, 1], default: 0, terms: {lo: {triangle: [0, 0, 1]}}}
"""


def _run(*args: str | Path) -> Result:
    result = CliRunner().invoke(main, [*map(str, args)])
    assert "Traceback" not in result.output + result.stderr
    return result


def test_check_mode_changes_nothing_and_exits_1(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(MESSY)
    result = _run("fmt", "--check", "--diff", path)
    assert result.exit_code == 1
    assert f"{path}: would be reformatted" in result.stderr
    assert "-  - if   x is lo then y is lo\n" in result.stdout
    assert "+  - if x is lo then y is lo\n" in result.stdout
    assert path.read_text() == MESSY
    check = _run("fmt", "--check", path)
    assert (check.exit_code, check.stdout) == (1, f"{path}: would be reformatted\n")
    assert path.read_text() == MESSY


def test_diff_only_prints_the_diff_and_writes_nothing(tmp_path: Path) -> None:
    # issue 12 item 2: --diff used to rewrite the file
    path, done = tmp_path / "t.yaml", tmp_path / "done.yaml"
    path.write_text(MESSY)
    done.write_text(MESSY)
    assert _run("fmt", done).exit_code == 0
    before = path.stat().st_mtime_ns
    result = _run("fmt", "--diff", path, done)
    assert result.exit_code == 0                      # as black and ruff: --check decides
    assert path.read_text() == MESSY and path.stat().st_mtime_ns == before
    assert result.stderr == f"{path}: would be reformatted\n{done}: already formatted\n"
    # stdout is the diff alone: applied to the file it gives the formatted text
    diff = result.stdout.splitlines(keepends=True)
    assert diff[:2] == [f"--- {path}\n", f"+++ {path} (formatted)\n"]
    assert _patched(MESSY, diff[2:]) == done.read_text()


def _patched(text: str, hunks: list[str]) -> str:
    """Apply a unified diff's hunks (difflib's output) to ``text``."""
    old, out, at = text.splitlines(keepends=True), [], 0
    for line in hunks:
        if line.startswith("@@"):
            start = int(line.split()[1].lstrip("-").split(",")[0]) - 1
            out += old[at:start]
            at = start
        elif line.startswith((" ", "-")):
            if line.startswith(" "):
                out.append(line[1:])
            at += 1
        elif line.startswith("+"):
            out.append(line[1:])
    return "".join(out + old[at:])


def test_rewrite_then_already_formatted(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(MESSY)
    first = _run("fmt", path)
    assert first.exit_code == 0 and first.stdout == f"{path}: reformatted\n"
    text = path.read_text()
    assert text.startswith("name: t   # the name\ninputs:\n  x:\n    range: [0, 1]\n")
    assert _run("fmt", "--check", path).stdout == f"{path}: already formatted\n"
    assert _run("check", path).exit_code == 0


def test_shipped_rulebases_are_canonical() -> None:
    # issue 12 item 2; .ci/run runs the same command
    files = sorted((ROOT / "rulebases").glob("*.yaml"))
    assert len(files) == 6
    result = _run("fmt", "--check", *files)
    assert result.exit_code == 0, result.output
    assert result.stdout == "".join(f"{f}: already formatted\n" for f in files)


def test_shipped_rulebases_stay_loadable_after_fmt(tmp_path: Path) -> None:
    for src in sorted((ROOT / "rulebases").glob("*.yaml")):
        dst = tmp_path / src.name
        dst.write_text(src.read_text())
        assert _run("fmt", dst).exit_code == 0
        assert _run("check", dst).exit_code == 0


def test_a_broken_file_is_reported_and_left_alone(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    broken = MESSY.replace("x is lo then", "x is loo then")
    path.write_text(broken)
    result = _run("fmt", path)
    assert result.exit_code == 1
    assert f"{path}:3:15: rules[0]: unknown term 'loo' for input 'x'; did you mean 'lo'?" \
        in result.stderr
    assert path.read_text() == broken


def test_watch_reruns_on_each_change_and_ends() -> None:
    runs: list[int] = []

    def action() -> int:
        runs.append(len(runs))
        return len(runs) % 2

    def two_changes(paths: Sequence[Path]) -> Iterator[set[Path]]:
        yield {paths[0]}
        yield {paths[0]}

    assert watch(["a.yaml"], action, changes=two_changes) == 1
    assert runs == [0, 1, 2]
    runs.clear()
    assert watch(["a.yaml"], action, changes=two_changes, max_runs=2) == 0
    assert runs == [0, 1]


def test_poll_changes_sees_edits(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text("a")
    edits = ["b", "b", "cc"]            # the second save leaves the content as it was
    naps: list[float] = []

    def sleep(interval_s: float) -> None:
        naps.append(interval_s)
        path.write_text(edits[len(naps) - 1])

    changes = poll_changes([path], interval_s=0.25, sleep=sleep)
    assert next(changes) == {path}
    assert len(naps) == 1
    assert next(changes) == {path}      # "cc": the unchanged "b" was no change
    assert naps == [0.25, 0.25, 0.25]


def test_check_watch_reruns_check(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(MESSY)

    def one_edit(paths: Sequence[Path]) -> Iterator[set[Path]]:
        path.write_text(MESSY.replace("x is lo then", "x is loo then"))
        yield {paths[0]}

    monkeypatch.setattr(_watch, "poll_changes", one_edit)
    result = _run("check", "--watch", path)
    assert result.exit_code == 1
    assert result.stdout == f"{path}: ok\n"
    assert "unknown term 'loo' for input 'x'" in result.stderr
    assert result.stderr.count("--- watching") == 2
    assert f"--- changed: {path}" in result.stderr
