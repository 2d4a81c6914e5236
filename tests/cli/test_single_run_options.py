"""run, teleop and track take the same options; --set keys in --help; `fuzzynav keys`."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from fuzzynav.cli import main
from fuzzynav.sim.keys import keys_markdown, settable_keys

ROOT = Path(__file__).resolve().parents[2]
EMPTY = str(ROOT / "worlds" / "empty.yaml")
SQUARE = str(ROOT / "worlds" / "trajectories" / "square.yaml")
SPIN_FAST = str(ROOT / "worlds" / "trajectories" / "spin-fast.yaml")


def _cli(*args: str) -> Result:
    return CliRunner().invoke(main, list(args))


@pytest.mark.parametrize("command", ["run", "teleop", "track"])
def test_the_single_run_commands_share_options_and_list_the_keys(command: str) -> None:
    r = _cli(command, "--help")
    assert r.exit_code == 0
    for option in ("--set KEY=VALUE", "--seed INTEGER", "--duration FLOAT", "--quiet",
                   "--out DIRECTORY", "--plot", "--gif"):
        assert option in r.stdout, option
    assert "--time-limit" not in r.stdout            # track's old name is hidden
    assert "Keys for --set" in r.stdout
    assert "platform.psidot_max_rad_s" in r.stdout and "platform.true.wheel_radius_m" in r.stdout
    assert ("sonar.noise" in r.stdout) == (command != "track")


@pytest.mark.parametrize("command", ["run", "teleop", "track"])
def test_a_directory_out_refuses_stdout(command: str, tmp_path: Path) -> None:
    r = _cli(command, EMPTY, "--out", "-")
    assert r.exit_code == 2 and "this is an output directory" in r.stderr


def test_run_set_start_is_in_degrees(tmp_path: Path) -> None:
    """Regression: --set start=2,2,90 took radians (summary said psi_deg 5156.6)."""
    out = tmp_path / "o"
    r = _cli("run", EMPTY, "--set", "start=2,2,90", "--duration", "0.3", "--quiet",
             "--out", str(out))
    assert r.exit_code == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["start"] == {"x_m": 2.0, "y_m": 2.0, "psi_deg": 90.0}
    assert s["final_true_pose"]["psi_deg"] == 90.0   # held still until the ring has fired


@pytest.mark.parametrize(("setting", "message"), [
    ("platform.psidot_max_rad_s=60", "run parameter 'platform.psidot_max_rad_s' = 60: "
                                     "psidot_max_rad_s: expected at most 4.167 rad/s"),
    ("sonar.noise=3", "run parameter 'sonar.noise' = 3: expected 0 <= value <= 1"),
    ("start=2,2,1e5", "run parameter 'start' = 2,2,100000: expected x_m finite, y_m finite, "
                      "-3600 <= psi_deg <= 3600"),
])
def test_run_refuses_out_of_range_keys_naming_them(setting: str, message: str,
                                                   tmp_path: Path) -> None:
    r = _cli("run", EMPTY, "--set", setting, "--out", str(tmp_path))
    assert r.exit_code == 1 and message in r.stderr and "Traceback" not in r.stderr


def test_track_takes_duration_with_the_old_name_hidden(tmp_path: Path) -> None:
    new = _cli("track", SQUARE, "--duration", "2", "--out", str(tmp_path / "a"), "--quiet")
    old = _cli("track", SQUARE, "--time-limit", "2", "--out", str(tmp_path / "b"))
    assert new.exit_code == old.exit_code == 0
    assert new.stdout == new.stderr == ""
    assert "note: --time-limit is deprecated; use --duration" in old.stderr
    for name in "ab":
        assert json.loads((tmp_path / name / "summary.json").read_text())["duration_s"] == 2.0
    both = _cli("track", SQUARE, "--time-limit", "2", "--duration", "2", "--out", str(tmp_path))
    assert both.exit_code == 2 and "old name of --duration" in both.stderr
    r = _cli("track", SQUARE, "--duration", "1e6", "--out", str(tmp_path))
    assert r.exit_code == 1 and "at most 86400 s" in r.stderr


def test_track_set_changes_the_platform_and_refuses_navigation_keys(tmp_path: Path) -> None:
    r = _cli("track", SQUARE, "--set", "platform.kind=longitudinal", "--set",
             "duration_s=1.5", "--quiet", "--out", str(tmp_path))
    assert r.exit_code == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["assembly"] == "longitudinal" and s["duration_s"] == 1.5
    r = _cli("track", SQUARE, "--set", "sonar.noise=0", "--out", str(tmp_path))
    assert r.exit_code == 2
    assert "track takes duration_s and the platform.* keys; 'sonar.noise' is a key of run " \
           "and teleop" in r.stderr


def test_track_clips_to_the_file_limits_unless_set(tmp_path: Path) -> None:
    # spin-fast asks 150 deg/s (its file's limit): the follower stays within it, no clipping
    r = _cli("track", SPIN_FAST, "--duration", "6", "--out", str(tmp_path / "a"))
    s = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert r.exit_code == 0 and s["clipped_commands"] == 0 and "clipped" not in r.stderr
    assert s["command_limits"]["psidot_max_rad_s"] == pytest.approx(2.6179938779914944)
    # a lower preset spin rate clips it, counted and noted once
    r = _cli("track", SPIN_FAST, "--duration", "6", "--set", "platform.psidot_max_rad_s=1",
             "--out", str(tmp_path / "b"))
    s = json.loads((tmp_path / "b" / "summary.json").read_text())
    assert r.exit_code == 0 and s["clipped_commands"] > 300
    assert s["command_limits"] == {"v_max_m_s": 0.2, "psidot_max_rad_s": 1.0}
    assert r.stderr.count("were clipped to them") == 1


def test_keys_lists_every_key_in_three_forms() -> None:
    keys = settable_keys()
    r = _cli("keys")
    assert r.exit_code == 0 and len(r.stdout.splitlines()) == len(keys)
    assert r.stdout.startswith("duration_s ")
    listed = json.loads(_cli("keys", "--json").stdout)
    assert [k["key"] for k in listed] == [k.key for k in keys]
    assert listed[-2] == {"key": "start", "kind": "x_m,y_m,psi_deg", "unit": "m, m, deg",
                          "default": None, "valid": keys[-2].valid, "help": keys[-2].help,
                          "commands": ["run", "teleop"]}
    assert _cli("keys", "--markdown").stdout == keys_markdown()
    assert _cli("keys", "--json", "--markdown").exit_code == 2
