"""`Platform.state_row`: the flat per-step tuple agrees with the public properties."""

from __future__ import annotations

import numpy as np

from fuzzynav.robot.params import PlatformParams
from fuzzynav.robot.platform import Platform


def _from_properties(robot: Platform) -> tuple[float, ...]:
    est = robot.estimate
    return (*robot.truth.pose, *est.pose, *robot.command, *robot.truth.w_rad_s,
            *est.shaft_speeds_rad_s, est.contact_state)


def test_state_row_matches_the_properties_step_by_step() -> None:
    robot = Platform(PlatformParams(), np.random.default_rng(3), pose=(1.0, 2.0, 0.3),
                     shaft_angles_rad=(0.1, 1.7, 2.9))
    commands = np.random.default_rng(4).uniform((-0.4, -np.pi, -1.0), (0.4, np.pi, 1.0),
                                                (300, 3))
    assert robot.state_row() == _from_properties(robot)
    states = set()
    for speed, theta, psidot in commands:
        robot.step_polar(float(speed), float(theta), float(psidot))
        row = robot.state_row()
        assert row == _from_properties(robot)
        assert isinstance(row[15], int)
        states.add(row[15])
    assert len(states) > 1   # contacts switched along the way: the state column moved
