"""RunConfig: dotted overrides, coercion, errors with did-you-mean, the flat dict."""

from __future__ import annotations

import math

import pytest

from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.model import Mode
from fuzzynav.robot.params import AssemblyKind, PlatformGeometry
from fuzzynav.sensors.sonar import Blanking
from fuzzynav.sim.navigation import RunConfig


def test_defaults() -> None:
    cfg = RunConfig()
    assert (cfg.duration_s, cfg.goal_radius_m, cfg.footprint_radius_m, cfg.mode) == (
        120.0, 0.25, 0.45, None)
    assert cfg.sonar.n_transducers == 24 and cfg.sonar.noise == 0.01
    assert cfg.platform.kind is AssemblyKind.LONGITUDINAL


def test_dotted_overrides_replace_leaves_and_leave_the_original_alone() -> None:
    cfg = RunConfig()
    new = cfg.with_overrides({
        "sonar.noise": 0, "duration_s": 60, "platform.kind": "lateral",
        "platform.sensors.tach_noise_std_rad_s": 0.02, "mode": "float",
        "sonar.blanking": "lost", "platform.nominal.wheel_radius_m": [0.1, 0.1, 0.101],
        "start": [1, 2, 90],
    })
    assert new.sonar.noise == 0.0 and isinstance(new.sonar.noise, float)
    assert new.duration_s == 60.0 and new.mode is Mode.FLOAT
    assert new.platform.kind is AssemblyKind.LATERAL
    assert new.platform.sensors.tach_noise_std_rad_s == 0.02
    assert new.sonar.blanking is Blanking.LOST
    assert new.platform.nominal.wheel_radius_m == (0.1, 0.1, 0.101)
    assert new.start == (1.0, 2.0, math.pi / 2)  # degrees at the edge, radians inside
    # derived parts are rebuilt: the schedule follows the ring
    assert new.with_overrides({"sonar.max_range_m": 5.0}).sonar.schedule.period_s == \
        pytest.approx(2 * 5.0 / 343.0)
    assert cfg.sonar.noise == 0.01 and cfg.platform.kind is AssemblyKind.LONGITUDINAL
    # a whole group may be replaced by an object of its type
    geometry = PlatformGeometry(wheel_radius_m=(0.2, 0.2, 0.2))
    assert cfg.with_overrides({"platform.true": geometry}).platform.true is geometry


def test_to_dict_lists_every_leaf_and_round_trips() -> None:
    cfg = RunConfig().with_overrides({"sonar.noise": 0.0, "platform.kind": "lateral"})
    flat = cfg.to_dict()
    assert flat["sonar.noise"] == 0.0 and flat["platform.kind"] == "lateral"
    assert flat["platform.sensors.tach_scale_bias"] == [0.005, 0.005, 0.005]
    assert flat["mode"] is None and "sonar.fan" not in flat
    leaves = {k: v for k, v in flat.items() if v is not None}
    assert RunConfig().with_overrides(leaves).to_dict() == flat


@pytest.mark.parametrize(("overrides", "message"), [
    ({"sonar.nosie": 0.0}, r"unknown run parameter 'sonar.nosie'; did you mean 'sonar.noise'"
                           r"\? \(valid here: sonar.n_transducers, sonar.ring_radius_m"),
    ({"duraton_s": 5}, r"unknown run parameter 'duraton_s'; did you mean 'duration_s'"),
    ({"platform.kind": "diagonal"}, r"platform.kind: expected one of lateral, longitudinal, "
                                    r"but got 'diagonal'"),
    ({"mode": "flaot"}, r"mode: expected one of board, float, but got 'flaot'; did you mean "
                        r"'float'"),
    ({"sonar.noise": 2.0}, r"run parameter 'sonar.noise' = 2: expected 0 <= value <= 1$"),
    ({"sonar.min_range_m": 20.0}, r"run parameter 'sonar.min_range_m' = 20.0: SonarRing: "
                                  r"min_range_m, max_range_m: expected 0 <= min < max"),
    ({"sonar.noise": "low"}, r"run parameter 'sonar.noise': expected a number, but got 'low'"),
    ({"sonar.n_transducers": 2.5}, r"expected a whole number, but got 2.5"),
    ({"sonar.specular": 1}, r"run parameter 'sonar.specular': expected true or false"),
    ({"duration_s": -1}, r"'duration_s' = -1: expected 0 < value <= 86400 s"),
    ({"duration_s": 86_401}, r"'duration_s' = 86401: expected 0 < value <= 86400 s"),
    ({"duration_s.x": 1}, r"'duration_s' is a value, not a group"),
    ({"platform.true.wheel_radius_m": [0.1, 0.1]}, r"wheel_radius_m: expected 3 values"),
    ({"platform.true.wheel_radiu_m": 0.1}, r"did you mean 'platform.true.wheel_radius_m'"),
    ({"sonar": 3}, r"expected a SonarRing or one of its fields \('sonar.<field>'\)"),
    ({"goal": [1, 2, 3]}, r"goal: expected 2 finite numbers"),
])
def test_bad_overrides_are_refused_clearly(overrides: dict[str, object], message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        RunConfig().with_overrides(overrides)


def test_a_point_can_be_given_as_text_from_the_command_line() -> None:
    from fuzzynav.sim.runconfig import RunConfig

    assert RunConfig().with_overrides({"goal": "6, 4.5"}).goal == (6.0, 4.5)
    with pytest.raises(ParameterError, match=r"run parameter 'goal': expected numbers "
                                             r"separated by commas, but got '6,x'"):
        RunConfig().with_overrides({"goal": "6,x"})


def test_true_geometry_keys_are_set_one_by_one_the_rest_stays_nominal() -> None:
    from fuzzynav.sim.runconfig import RunConfig

    config = RunConfig().with_overrides({
        "platform.nominal.wheel_spacing_m": 0.2,
        "platform.true.wheel_radius_m": "0.1002,0.0998,0.1001",
        "platform.true.direction_error_rad": [0.0, 0.002, 0.0],
        "platform.sensors.tach_scale_bias": "0.001,-0.002,0.003",
    })
    true = config.platform.true
    assert true is not None
    assert true.wheel_radius_m == (0.1002, 0.0998, 0.1001)
    assert true.direction_error_rad == (0.0, 0.002, 0.0)
    assert true.centre_distance_m == (0.35, 0.35, 0.35)  # not set: nominal
    assert true.wheel_spacing_m == (0.2, 0.2, 0.2)  # the nominal set before it
    assert config.platform.nominal.wheel_radius_m == (0.1, 0.1, 0.1)
    assert config.platform.sensors.tach_scale_bias == (0.001, -0.002, 0.003)
    lone = RunConfig().with_overrides({"platform.true.centre_distance_m": 0.351}).platform
    assert lone.true is not None and lone.true.centre_distance_m == (0.351,) * 3
    assert lone.true.wheel_radius_m == lone.nominal.wheel_radius_m
