"""Regression tests for what fuzzing the file loaders found (tests/test_fuzz_inputs.py).

Each is the minimal reproducer of one defect: an exception that escaped a loader, a problem
without a line and column, a message outside our template, a value accepted silently, or a
hang. Each message is pinned.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from pathlib import Path

import pytest
from click.testing import CliRunner

from fuzzynav.batch import load_sweep
from fuzzynav.cli import main
from fuzzynav.control.paths import load_via_points
from fuzzynav.errors import (
    InputFileError,
    PathFileError,
    RuleBaseError,
    SweepFileError,
    WorldError,
)
from fuzzynav.rulebase.interchange import read_any
from fuzzynav.rulebase.loader import load_rulebase
from fuzzynav.world.io import load_world
from tests.test_fuzz_inputs import ROOT, time_limit, write_file


def test_control_character_in_yaml_is_located(tmp_path: Path) -> None:
    # libyaml's reader error has no mark, only a byte offset: it used to give no line
    file = write_file(tmp_path, "rb.yaml", "name: é\ninputs: {}\nrules: [\x00]\n".encode())
    with pytest.raises(RuleBaseError, match=r"rb\.yaml:3:9: invalid YAML: expected printable "
                                            r"text, but got character U\+0000"):
        load_rulebase(file)


def test_non_utf8_yaml_is_located(tmp_path: Path) -> None:
    file = write_file(tmp_path, "w.yaml", b"name: x\nbounds: [0, 0, \xff1, 1]\n")
    with pytest.raises(WorldError, match=r"w\.yaml:2:16: expected UTF-8 text, but got byte "
                                         r"0xff$"):
        load_world(file)


def test_empty_yaml_file_is_located(tmp_path: Path) -> None:
    file = write_file(tmp_path, "p.yaml", b"# nothing but a comment\n")
    # the problem had no line (a document without nodes had no positions), and via-point
    # files said "but got NoneType"
    with pytest.raises(PathFileError, match=r"p\.yaml:1:1: expected a mapping with "
                                            r"'via_points', but got nothing"):
        load_via_points(file)
    with pytest.raises(RuleBaseError, match=r"p\.yaml:1:1: expected a mapping, but got "
                                            r"nothing"):
        load_rulebase(file)


@pytest.mark.parametrize(("load", "text", "where"), [
    (load_rulebase, "inputs: {d: {range: [0, 1{z}], terms: {a: {triangle: [0, 0, 1]}}}}\n",
     r":1:25: inputs\.d\.range\[1\]"),
    (load_rulebase, "inputs: {d: {range: [0, 1], terms: {a: {triangle: [0, 0, 1{z}]}}}}\n",
     r":1:58: inputs\.d\.terms\.a\.triangle\[2\]"),
    (load_world, "bounds: [0, 0, 1{z}, 1]\nobstacles: []\n", r":1:16: bounds\[2\]"),
    (load_via_points, "via_points: [[0, 0, 0], [1{z}, 0, 0]]\n", r":1:26: via_points\[1\]\[0\]"),
], ids=["rulebase-range", "rulebase-term", "world-bounds", "via-points"])
def test_integer_too_big_for_a_float_is_located(tmp_path: Path, load: Callable[[Path], object],
                                                 text: str, where: str) -> None:
    # float(10**400) raised OverflowError from the loaders
    file = write_file(tmp_path, "f.yaml", text.replace("{z}", "0" * 400).encode())
    with pytest.raises(InputFileError, match=where + ": expected a number of at most "
                       r"1\.798e\+308 in size, but got an integer of 401 digits"):
        load(file)


@pytest.mark.parametrize("suffix", [".fll", ".fis", ".fcl"])
def test_non_utf8_interchange_file_is_located(tmp_path: Path, suffix: str) -> None:
    # read_any let UnicodeDecodeError out, and `fuzzynav convert` showed a traceback
    file = write_file(tmp_path, "in" + suffix, b"Engine: x\n\n  \x80\n")
    with pytest.raises(RuleBaseError, match=r"in\.f..:3:3: expected UTF-8 text, but got byte "
                                            r"0x80"):
        read_any(file)
    result = CliRunner().invoke(main, ["convert", str(file), str(tmp_path / "out.yaml")])
    assert result.exit_code == 1
    assert "in" + suffix + ":3:3: expected UTF-8 text" in result.stderr
    assert not (tmp_path / "out.yaml").exists()


@pytest.mark.parametrize(("geometry", "message"), [
    ('{"coordinates": [1, 1]}', r":4:16: features\[0\]\.geometry: missing required key 'type'"),
    ('{"type": 3, "coordinates": []}', r":4:25: features\[0\]\.geometry\.type: expected one "
                                       r"of: Point, LineString, Polygon, MultiPolygon, but got 3"),
    ('{"type": "point", "coordinates": [1, 1]}', r":4:25: features\[0\]\.geometry\.type: "
                                                 r".*but got text 'point'; did you mean 'Point'"),
], ids=["missing", "number", "lower-case"])
def test_geojson_geometry_without_a_known_type_is_located(tmp_path: Path, geometry: str,
                                                          message: str) -> None:
    # shapely.geometry.shape() raised AttributeError on a missing or non-text type
    file = write_file(tmp_path, "w.geojson", (
        '{"type": "FeatureCollection", "bbox": [0, 0, 10, 6],\n "features": [\n'
        '  {"type": "Feature", "properties": {"radius": 1},\n'
        f'   "geometry": {geometry}}}]}}\n').encode())
    with pytest.raises(WorldError, match=r"w\.geojson" + message):
        load_world(file)


@pytest.mark.parametrize(("text", "message"), [
    # a NaN or infinite coordinate dropped the obstacle or the start silently
    ("bounds: [0, 0, 10, 10]\nobstacles: [{circle: {center: [.nan, 1], radius: 1}}]\n",
     r"w\.yaml:2:32: obstacles\[0\]\.circle\.center\[0\]: expected a finite number of at "
     r"most 1e\+09 in size, but got NaN"),
    ("bounds: [0, 0, 10, 10]\nobstacles: []\nstart: {x: .inf, y: 1}\n",
     r"w\.yaml:3:12: start\.x: expected a finite number .*, but got Infinity"),
    # NaN in the bounds said only "w.yaml:1:1: not a world"
    ("bounds: [0, 0, .nan, 10]\nobstacles: []\n", r"w\.yaml:1:16: bounds\[2\]: expected a "
                                                 r"finite number .*, but got NaN$"),
    # a huge wall thickness let shapely's GEOSException (NaN/Inf numbers) out
    ("bounds: [0, 0, 10, 10]\nobstacles: [{wall: {from: [1, 1], to: [5, 5], thickness: 1e308}}]"
     "\n", r"w\.yaml:2:58: obstacles\[0\]\.wall\.thickness: expected a finite number of at most"
           r" 1e\+09 in size, but got 1e\+308$"),
], ids=["nan-circle", "inf-start", "nan-bounds", "huge-wall"])
def test_world_numbers_must_be_finite_and_sane(tmp_path: Path, text: str, message: str) -> None:
    file = write_file(tmp_path, "w.yaml", text.encode())
    with pytest.raises(WorldError, match=message):
        load_world(file)
    result = CliRunner().invoke(main, ["check", str(file)])
    assert result.exit_code == 1 and "Traceback" not in result.output + result.stderr


def test_geojson_numbers_must_be_finite_and_sane(tmp_path: Path) -> None:
    file = write_file(tmp_path, "w.geojson", (
        b'{"type": "FeatureCollection", "bbox": [0, 0, 10, 6], "features": [\n'
        b'  {"type": "Feature", "id": 12345678901, "properties": {"thickness": 1e300},\n'
        b'   "geometry": {"type": "LineString", "coordinates": [[5, 0], [5, 2]]}}]}\n'))
    with pytest.raises(WorldError, match=r"w\.geojson:2:70: features\[0\]\.properties\."
                                         r"thickness: expected a finite number .*1e\+300$"):
        load_world(file)


@pytest.mark.parametrize(("bounds", "message"), [
    # an infinite range said "term is 0 everywhere on the range [0, inf]"
    ("[0, .inf]", r"expected finite numbers \[lo, hi\], but got \[0, inf\]"),
    ("[.nan, 1]", r"expected finite numbers \[lo, hi\], but got \[nan, 1\]"),
    # a range wider than the largest float made every probe NaN (and printed 309 digits)
    ("[-1e308, 1e308]", r"expected \[lo, hi\] with a finite width hi - lo, but got "
                        r"\[-1e\+308, 1e\+308\]"),
], ids=["inf", "nan", "too-wide"])
def test_rulebase_range_must_be_finite(tmp_path: Path, bounds: str, message: str) -> None:
    file = write_file(tmp_path, "r.yaml", (
        f"inputs: {{d: {{range: {bounds}, terms: {{a: {{triangle: [-1, 0, 1]}}}}}}}}\n"
        "outputs: {o: {range: [0, 1], default: 0, terms: {b: {triangle: [0, 0.5, 1]}}}}\n"
        "rules: [if d is a then o is b]\n").encode())
    with pytest.raises(RuleBaseError, match=r"r\.yaml:1:21: inputs\.d\.range: " + message):
        load_rulebase(file)


@pytest.mark.parametrize(("change", "message"), [
    # an infinite or NaN duration was accepted: every run of the sweep would never end
    (("duration: 3", "duration: .inf"), r":7:11: duration: expected a number <= 86400.0, "
                                        r"but got Infinity"),
    (("duration: 3", "duration: .nan"), r":7:11: duration: expected a finite number > 0 "
                                        r"\[s\], but got NaN"),
    # a huge seed count built a tuple of every seed: minutes and gigabytes, or a MemoryError
    (("count: 2", "count: 1000000000000"), r":6:26: seeds\.count: expected a number <= "
                                           r"1000000, but got 1000000000000"),
], ids=["inf-duration", "nan-duration", "huge-count"])
def test_sweep_numbers_are_bounded(sweep_dir: Path, change: tuple[str, str],
                                   message: str) -> None:
    text = (ROOT / "tests/data/sweeps/small.yaml").read_text().replace(*change)
    file = write_file(sweep_dir, "sweep.yaml", text.encode())
    with time_limit(20), pytest.raises(SweepFileError, match=r"sweep\.yaml" + message):
        load_sweep(file)


@pytest.mark.parametrize(("name", "text"), [
    ("e.fll", "Engine: empty\n"), ("c.fll", "# only a comment\n"), ("n.fll", ""),
    ("n.fis", ""),
])
def test_interchange_file_without_variables_is_located(tmp_path: Path, name: str,
                                                        text: str) -> None:
    # the schema's problems had no position: the draft had none recorded
    file = write_file(tmp_path, name, text.encode())
    with pytest.raises(RuleBaseError) as info:
        read_any(file)
    assert all(p.line is not None and p.col is not None for p in info.value.problems)
    assert str(info.value).startswith(f"{file}:1:1: ")


def test_empty_table_of_names_says_what_it_expects(tmp_path: Path) -> None:
    # the message was "inputs: expected exactly one of: , but got 0 keys"
    file = write_file(tmp_path, "r.yaml", b"inputs: {}\noutputs: {o: {range: [0, 1], default: 0,"
                                      b" terms: {}}}\nrules: [if a is b then o is c]\n")
    with pytest.raises(RuleBaseError, match=r"r\.yaml:1:9: inputs: expected at least 1 entry, "
                                            r"but got 0\n.*r\.yaml:2:49: outputs\.o\.terms: "
                                            r"expected at least 1 entry, but got 0"):
        load_rulebase(file)


@pytest.mark.parametrize(("coordinates", "message"), [
    # a null or text coordinate gave Python's words ("float() argument must be a string or a
    # real number, not 'NoneType'"), NaN made shapely warn and build a line of NaNs
    ('[[5, 0], [5, null]]', r":3:53: features\[0\]\.geometry\.coordinates: expected a list of "
                            r"\[x, y\] points, but got \[\[5, 0\], \[5, null\]\]$"),
    ('[5, 0]', r":3:53: features\[0\]\.geometry\.coordinates: expected a list of \[x, y\] "
               r"points, but got \[5, 0\]$"),
    ('[[5, 0], [5, .nan]]', r":3:66: features\[0\]\.geometry\.coordinates\[1\]\[1\]: expected "
                            r"a finite number of at most 1e\+09 in size, but got NaN$"),
], ids=["null", "flat", "nan"])
def test_geojson_coordinates_are_checked(tmp_path: Path, coordinates: str,
                                         message: str) -> None:
    file = write_file(tmp_path, "w.geojson", (
        '{"type": "FeatureCollection", "bbox": [0, 0, 10, 6], "features": [\n'
        ' {"type": "Feature", "properties": {"thickness": 0.1},\n'
        f'  "geometry": {{"type": "LineString", "coordinates": {coordinates}}}}}]}}\n').encode())
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning from shapely either
        with pytest.raises(WorldError, match=r"w\.geojson" + message):
            load_world(file)


def test_csv_with_cr_line_ends_reads_its_lines(tmp_path: Path) -> None:
    # lines ending in CR alone were one line: "unknown column 'psi_deg\r0'"
    file = write_file(tmp_path, "p.csv", b"x,y,psi_deg\r0,0,0\r1,2,90\r")
    assert load_via_points(file).points.tolist() == [[0.0, 0.0, 0.0], [1.0, 2.0, math.pi / 2]]
    file = write_file(tmp_path, "q.csv", b"x,y,psi_deg\r0,0,0\r1,\x00,0\r")
    # ... and a NUL cell was printed raw, invisibly
    with pytest.raises(PathFileError, match=r"q\.csv:3:3: y: expected a number, but got "
                                            r"'\\x00'$"):
        load_via_points(file)


@pytest.mark.parametrize(("line", "message"), [
    # 10^8 elements: `fuzzynav check` ran for minutes; 10^12: a MemoryError escaped
    ("board: {elements: 1000000000000}", r":13:19: board\.elements: expected a number <= "
                                         r"4096, but got 1000000000000"),
    # a float-mode resolution of 10^9 loaded, and every inference then allocated 10^9 points
    ("engine: {mode: float, resolution: 1000000000}", r":12:35: engine\.resolution: expected "
                                                      r"a number <= 100000, but got 1000000000"),
], ids=["elements", "resolution"])
def test_rulebase_sizes_are_bounded(tmp_path: Path, line: str, message: str) -> None:
    text = (ROOT / "rulebases/avoid.yaml").read_text()
    start = text.index("engine:")
    end = text.index("inputs:")
    kept = "engine: {mode: board}\n" if line.startswith("board") else ""
    file = write_file(tmp_path, "r.yaml", (text[:start] + kept + line + "\n"
                                           + text[end:]).encode())
    with time_limit(20):
        with pytest.raises(RuleBaseError, match=r"r\.yaml" + message):
            load_rulebase(file)
        result = CliRunner().invoke(main, ["check", str(file)])
    assert result.exit_code == 1, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
