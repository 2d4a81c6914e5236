"""The scripted joystick: CSV reading with located errors, and driving a platform."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.control.joystick import JoystickScript, drive_platform, read_joystick_csv
from fuzzynav.errors import ParameterError, PathFileError
from fuzzynav.robot.params import AssemblyKind, DriveParams, PlatformParams, SensorParams
from fuzzynav.robot.platform import Platform
from fuzzynav.robot.trace import PlatformTrace


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "stick.csv"
    path.write_text(text, encoding="utf-8")
    return path


def test_reads_a_script_in_any_column_order(tmp_path: Path) -> None:
    path = _write(tmp_path, "# teleop\nvx, t, psidot_rad_s, vy\n0.1, 0, 0.5, 0\n\n"
                            "0.0, 1.5, -0.5, 0.2\n")
    script = read_joystick_csv(path)
    np.testing.assert_array_equal(script.times_s, [0.0, 1.5])
    np.testing.assert_array_equal(script.commands, [[0.1, 0.0, 0.5], [0.0, 0.2, -0.5]])


@pytest.mark.parametrize(("column", "value", "rad_s"), [
    ("psidot_rad_s", 0.5, 0.5), ("psidot_deg_s", 90.0, math.pi / 2)])
def test_rate_columns_carry_their_unit(tmp_path: Path, column: str, value: float,
                                       rad_s: float) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the current names warn of nothing
        script = read_joystick_csv(_write(tmp_path, f"t,vx,vy,{column}\n0,0,0,{value}\n"))
    assert script.commands[0, 2] == pytest.approx(rad_s, rel=1e-15)


@pytest.mark.parametrize(("column", "value", "rad_s", "new"), [
    ("psidot", 0.5, 0.5, "psidot_rad_s"), ("psidot_deg", 90.0, math.pi / 2, "psidot_deg_s")])
def test_old_rate_columns_still_read_with_a_deprecation(tmp_path: Path, column: str,
                                                         value: float, rad_s: float,
                                                         new: str) -> None:
    path = _write(tmp_path, f"t,vx,vy,{column}\n0,0,0,{value}\n")
    with pytest.warns(FutureWarning, match=rf"column '{column}' is deprecated: name it '{new}'"):
        script = read_joystick_csv(path)
    assert script.commands[0, 2] == pytest.approx(rad_s, rel=1e-15)


def test_every_problem_is_reported_with_file_line_and_column(tmp_path: Path) -> None:
    path = _write(tmp_path, "t,vx,vy,psidot_rad_s\n0,0.1,0,0\n0.5,abc,0,0\n0.4,0,0,0\n1.0,0,0\n")
    with pytest.raises(PathFileError) as info:
        read_joystick_csv(path)
    lines = str(info.value).splitlines()
    assert lines == [
        f"{path}:3:5: vx: expected a number, but got 'abc'",
        f"{path}:4:1: t: expected times that increase strictly, but got 0.4 after 0.5",
        f"{path}:5:8: expected 4 cells, but got 3",
    ]


def test_unknown_column_suggests_the_nearest_name(tmp_path: Path) -> None:
    path = _write(tmp_path, "t,vx,vy,psi_dot\n0,0,0,0\n")
    with pytest.raises(PathFileError, match=r"stick.csv:1:9: psi_dot: unknown column 'psi_dot'; "
                       r"expected t, vx, vy, psidot_rad_s, psidot_deg_s, psidot, psidot_deg; "
                       r"did you mean 'psidot'\?"):
        read_joystick_csv(path)


def test_missing_and_doubled_rate_columns(tmp_path: Path) -> None:
    with pytest.raises(PathFileError, match=r"1:1: missing column 'vy'"):
        read_joystick_csv(_write(tmp_path, "t,vx,psidot\n0,0,0\n"))
    with pytest.raises(PathFileError, match=r"stick\.csv:1:16: psidot_deg: expected exactly one "
                       r"of the columns 'psidot_rad_s' or 'psidot_deg_s' or 'psidot' or "
                       r"'psidot_deg', but got 'psidot' and 'psidot_deg'$"):
        read_joystick_csv(_write(tmp_path, "t,vx,vy,psidot,psidot_deg\n0,0,0,0,0\n"))
    with pytest.raises(PathFileError, match=r"stick\.csv:1:1: expected exactly one of the "
                       r"columns 'psidot_rad_s' or 'psidot_deg_s' or 'psidot' or 'psidot_deg', "
                       r"but got neither"):
        read_joystick_csv(_write(tmp_path, "t,vx,vy\n0,0,0\n"))


def test_empty_missing_and_negative_time(tmp_path: Path) -> None:
    with pytest.raises(PathFileError, match="but the file is empty"):
        read_joystick_csv(_write(tmp_path, "# nothing\n"))
    with pytest.raises(PathFileError, match="no such file"):
        read_joystick_csv(tmp_path / "absent.csv")
    with pytest.raises(PathFileError, match=r"2:1: t: expected a time >= 0 s, but got -1"):
        read_joystick_csv(_write(tmp_path, "t,vx,vy,psidot_rad_s\n-1,0,0,0\n"))
    with pytest.raises(PathFileError, match="expected at least one joystick reading"):
        read_joystick_csv(_write(tmp_path, "t,vx,vy,psidot_rad_s\n"))


def test_zero_order_hold() -> None:
    script = JoystickScript(np.array([0.5, 1.0]), np.array([[0.1, 0, 0], [0.2, 0, 0]]))
    assert script.command_at(0.2) == (0.0, 0.0, 0.0)
    assert script.command_at(0.5) == (0.1, 0.0, 0.0)
    assert script.command_at(7.0) == (0.2, 0.0, 0.0)
    with pytest.raises(ParameterError, match="increase strictly"):
        JoystickScript(np.array([1.0, 1.0]), np.zeros((2, 3)))


def test_drive_platform_sends_the_held_reading_each_cycle() -> None:
    params = PlatformParams(kind=AssemblyKind.LATERAL, sensors=SensorParams.ideal(),
                            drives=DriveParams(tau_s=0.0))
    script = JoystickScript(np.array([0.0, 0.3]), np.array([[0.2, 0.0, 0.0], [0.0, 0.0, 1.0]]))
    p = Platform(params, None)
    trace = PlatformTrace(p)
    cycles = drive_platform(p, script, 0.5, trace=trace)
    assert cycles == 50 and len(trace) == 50
    # 0.3 s straight at 0.2 m/s, then 0.2 s spinning at 1 rad/s on the spot
    np.testing.assert_allclose(p.true_pose, (0.06, 0.0, 0.2), atol=1e-12)
    with pytest.raises(ParameterError, match="duration_s: expected a finite time >= 0"):
        drive_platform(p, script, -1.0)


def test_drive_platform_clips_readings_to_the_preset_limits() -> None:
    params = PlatformParams(kind=AssemblyKind.LATERAL, sensors=SensorParams.ideal(),
                            drives=DriveParams(tau_s=0.0))
    script = JoystickScript(np.array([0.0, 1.0]), np.array([[3.0, 4.0, 0.0], [0.0, 0.0, -5.0]]))
    p = Platform(params, None)
    drive_platform(p, script, 2.0)
    # 1 s at 0.5 m/s along (3, 4)/5, then 1 s spinning at -1 rad/s (psidot_max)
    np.testing.assert_allclose(p.true_pose, (0.3, 0.4, -1.0), atol=1e-12)
