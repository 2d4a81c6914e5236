"""Via-point files (YAML, CSV), their error messages, and the framed handwriting path."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.control.follower import FollowerParams
from fuzzynav.control.paths import ViaPointPath, framed_path, load_via_points, path_length
from fuzzynav.errors import ParameterError, PathFileError

TRAJECTORIES = Path(__file__).resolve().parents[2] / "worlds" / "trajectories"


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_yaml_file_to_si_units(tmp_path: Path) -> None:
    path = _write(tmp_path, "sq.yaml", """\
name: sq
assembly: longitudinal
limits: {speed: 0.2, turn_rate: 90, accel: 0.4}
follower: {r_slow: 0.05, psi_new: 3, heading_lead: 0.02}
via_points:
  - [0, 0, 0]
  - [1, 0.5, 360]
""")
    vp = load_via_points(path)
    assert vp.name == "sq" and vp.assembly == "longitudinal"
    np.testing.assert_allclose(vp.points, [[0, 0, 0], [1, 0.5, 2 * math.pi]], atol=1e-15)
    default = FollowerParams()
    assert vp.params == FollowerParams(
        speed_max_mps=0.2, turn_rate_max_radps=math.pi / 2, accel_mps2=0.4,
        turn_accel_radps2=default.turn_accel_radps2, r_slow_m=0.05,
        psi_slow_rad=default.psi_slow_rad, r_new_m=default.r_new_m,
        psi_new_rad=math.radians(3), heading_lead_s=0.02)
    assert vp.length_m == pytest.approx(math.hypot(1, 0.5), abs=1e-15)


@pytest.mark.parametrize("path", sorted(TRAJECTORIES.glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_trajectory_loads(path: Path) -> None:
    vp = load_via_points(path)
    assert len(vp.points) >= 2
    assert vp.assembly in ("lateral", "longitudinal")


def test_yaml_reports_every_problem_at_once_with_positions(tmp_path: Path) -> None:
    path = _write(tmp_path, "bad.yaml", """\
name: bad
asembly: lateral
limits: {speed: -1, turn_rat: 4}
via_points:
  - [0, 0, 0]
  - [1, 0]
  - [1, x, 0]
""")
    with pytest.raises(PathFileError) as info:
        load_via_points(path)
    text = str(info.value)
    lines = text.splitlines()
    assert f"{path}:2:1: asembly: unknown key 'asembly'" in lines[0]
    assert "did you mean 'assembly'?" in lines[0]
    assert any(f"{path}:3:21: limits.turn_rat: unknown key 'turn_rat'" in ln
               and "did you mean 'turn_rate'?" in ln for ln in lines)
    assert any(f"{path}:3:17: limits.speed: expected a number > 0, but got -1" in ln
               for ln in lines)
    assert any(f"{path}:6:5: via_points[1]: expected at least 3 items, but got 2" in ln
               for ln in lines)
    assert any(f"{path}:7:9: via_points[2][1]: expected a number, but got text 'x'" in ln
               for ln in lines)
    assert len(info.value.problems) == 5


def test_yaml_enum_and_missing_key(tmp_path: Path) -> None:
    path = _write(tmp_path, "a.yaml", "assembly: laterl\n")
    with pytest.raises(PathFileError) as info:
        load_via_points(path)
    text = str(info.value)
    assert "missing required key 'via_points'" in text
    assert re.search(r"a\.yaml:1:11: assembly: expected one of: lateral, longitudinal, but got "
                     r"text 'laterl'; did you mean 'lateral'\?", text)


def test_yaml_non_finite_and_syntax(tmp_path: Path) -> None:
    path = _write(tmp_path, "n.yaml", "via_points:\n  - [0, .nan, 0]\n")
    with pytest.raises(PathFileError, match=r"n\.yaml:2:9: via_points\[0\]\[1\]: expected a "
                                            r"finite number, but got nan"):
        load_via_points(path)
    path = _write(tmp_path, "s.yaml", "via_points: [[0, 0, 0]\n")
    with pytest.raises(PathFileError, match=r"s\.yaml:\d+:\d+: invalid YAML"):
        load_via_points(path)
    with pytest.raises(PathFileError, match=r"missing\.yaml: no such file"):
        load_via_points(tmp_path / "missing.yaml")
    path = _write(tmp_path, "l.yaml", "- [0, 0, 0]\n")
    with pytest.raises(PathFileError, match=r"l\.yaml:1:1: expected a mapping with "
                                            r"'via_points', but got a list of 1"):
        load_via_points(path)
    # a refused tag inside does not hide that the file is not a mapping (nor the reverse)
    path = _write(tmp_path, "t.yaml", "- !!python/object x\n- 3\n")
    with pytest.raises(PathFileError) as caught:
        load_via_points(path)
    assert [str(p) for p in caught.value.problems] == [
        f"{path}:1:1: expected a mapping with 'via_points', but got a list of 2",
        f"{path}:1:3: [0]: tag '!!python/object' is not allowed: these files hold plain data "
        "only",
    ]


def test_csv_file(tmp_path: Path) -> None:
    path = _write(tmp_path, "p.csv", "# a comment\npsi_deg, x, y\n0, 0, 0\n\n90, 1, 2\n")
    vp = load_via_points(path)
    np.testing.assert_allclose(vp.points, [[0, 0, 0], [1, 2, math.pi / 2]], atol=1e-15)
    assert vp.name == "p" and vp.assembly is None and vp.params == FollowerParams()


def test_csv_reports_every_problem_with_columns(tmp_path: Path) -> None:
    path = _write(tmp_path, "p.csv", "x,y,psi_deg\n0,0,0\n1, abc,0\n1,2\n3,4,inf\n")
    with pytest.raises(PathFileError) as info:
        load_via_points(path)
    got = [str(p) for p in info.value.problems]
    assert got == [
        f"{path}:3:4: y: expected a number, but got 'abc'",
        f"{path}:4:4: expected 3 cells, but got 2",
        f"{path}:5:5: psi_deg: expected a finite number, but got 'inf'",
    ]


def test_csv_header_problems(tmp_path: Path) -> None:
    path = _write(tmp_path, "h.csv", "x,yy,psi\n0,0,0\n")
    with pytest.raises(PathFileError) as info:
        load_via_points(path)
    got = [str(p) for p in info.value.problems]
    assert f"{path}:1:3: yy: unknown column 'yy'; expected x, y, psi_deg; did you mean 'y'?" in got
    assert any("unknown column 'psi'" in g and "did you mean 'psi_deg'?" in g for g in got)
    assert f"{path}:1:1: missing column 'y'; expected x, y, psi_deg; did you mean 'yy'?" in got
    with pytest.raises(PathFileError, match=r"e\.csv:1:1: expected a header 'x,y,psi_deg', "
                                            r"but the file is empty"):
        load_via_points(_write(tmp_path, "e.csv", "# nothing\n"))
    with pytest.raises(PathFileError, match=r"o\.csv:1:1: expected at least one via point"):
        load_via_points(_write(tmp_path, "o.csv", "x,y,psi_deg\n"))


def test_via_point_path_validates() -> None:
    with pytest.raises(ParameterError, match=r"shape \(3,\)"):
        ViaPointPath("a", np.zeros(3))
    with pytest.raises(ParameterError, match=r"did you mean 'lateral'"):
        ViaPointPath("a", np.zeros((1, 3)), assembly="latteral")


def test_framed_path_is_closed_scaled_and_evenly_sampled() -> None:
    # Two strokes: a unit square outline and a vertical bar to its right.
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], dtype=float)
    bar = np.array([[2, 0], [2, 1]], dtype=float)
    pts = framed_path([square, bar], length_m=6.0, spacing_m=0.03, margin=0.25)
    # Independent length at unit scale: square 4, move to the bar 2, bar 1, move to the frame
    # corner (2.25, -0.25) from (2, 1): hypot(0.25, 1.25), frame 2*(2.5 + 1.5), back to the
    # start from (2.25, -0.25): hypot(2.25, 0.25).
    unit = 4 + 2 + 1 + math.hypot(0.25, 1.25) + 2 * (2.5 + 1.5) + math.hypot(2.25, 0.25)
    scale = 6.0 / unit
    assert path_length(pts) == pytest.approx(6.0, abs=1e-9)  # straight pieces: no chord loss
    np.testing.assert_array_equal(pts[0], [0, 0, 0])
    np.testing.assert_allclose(pts[-1], [0, 0, 0], atol=1e-12)
    steps = np.hypot(*np.diff(pts[:, :2], axis=0).T)
    assert steps.max() <= 0.03 + 1e-12
    assert np.all(steps > 0)
    # The frame's corners are kept as via points.
    for corner in ([2.25, -0.25], [2.25, 1.25], [-0.25, 1.25], [-0.25, -0.25]):
        d = np.hypot(*(pts[:, :2] - np.array(corner) * scale).T)
        assert d.min() == pytest.approx(0.0, abs=1e-12)
    assert np.all(pts[:, 2] == 0.0)


def test_framed_path_refuses_nothing() -> None:
    with pytest.raises(ParameterError, match="at least one stroke"):
        framed_path([])


def test_text_outlines_are_closed_contours_in_writing_order() -> None:
    from fuzzynav.viz.handwriting import text_strokes

    strokes = text_strokes("oi")
    # 'o': outer and inner contour; 'i': stem and dot.
    assert len(strokes) == 4
    for stroke in strokes:
        assert stroke.shape[1] == 2 and len(stroke) > 4
        np.testing.assert_allclose(stroke[0], stroke[-1], atol=1e-12)
    assert strokes[0][:, 0].max() < strokes[2][:, 0].min()   # 'o' left of 'i'
    pts = framed_path(strokes)
    assert path_length(pts) == pytest.approx(6.0, rel=0.01)  # chords of curves: a bit short
    with pytest.raises(ParameterError, match="draws nothing"):
        text_strokes(" ")
