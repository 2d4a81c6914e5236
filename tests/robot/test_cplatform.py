"""The compiled loop-platform cycle (`_cplatform.c`) against the Python cycle it twins,
bit for bit, cycle after cycle; which platforms it runs; its guards."""

from __future__ import annotations

import re
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from fuzzynav.robot import _cplatform, cycle_kernel
from fuzzynav.robot.cycle_kernel import COMPILED, step_many
from fuzzynav.robot.params import AssemblyKind, OdometryScheme, PlatformParams, SensorParams
from fuzzynav.robot.platform import Platform
from fuzzynav.sim.runconfig import RunConfig
from fuzzynav.sim.track import realistic_platform

DEFAULT = RunConfig().platform  # the navigation's platform: what the kernel is for


def _state(p: Platform) -> tuple[Any, ...]:
    """Everything a cycle changes (the lists copied: they are updated in place)."""
    return (list(p._tv), list(p._ev), list(p._detected), p.truth.state, list(p.truth.sectors),
            p._bounds, p._noise_at, p.command, p.state_row())


def _commands(rng: np.random.Generator, cycles: int, every: int = 10) -> list[tuple[
        float, float, float]]:
    """Random commands held ``every`` cycles: |V| to 0.9 m/s, psidot to +-1.5 rad/s (past
    the limits: saturated cycles), now and then a stop (shafts reversing)."""
    out = []
    for k in range(0, cycles, every):
        if k % (7 * every) == 0:
            row = (0.0, 0.0, 0.0)
        else:
            row = (float(rng.uniform(0.0, 0.9)), float(rng.uniform(-4.0, 4.0)),
                   float(rng.uniform(-1.5, 1.5)))
        out += [row] * every
    return out[:cycles]


def _twins(params: PlatformParams, seed: int) -> tuple[Platform, Platform]:
    """Two equal platforms, the second with the compiled cycle off (Python's only)."""
    pose = (1.0 + 0.1 * seed, -2.0, 0.3 * seed)
    a, b = (Platform(params, np.random.default_rng(seed), pose=pose,
                     shaft_angles_rad=(0.1 * seed, 1.0, -0.7)) for _ in range(2))
    b._kconst = None
    return a, b


@pytest.mark.parametrize("params", [
    DEFAULT,
    replace(DEFAULT, odometry=OdometryScheme.ARC),
    replace(DEFAULT, sensors=SensorParams(tach_scale_bias=(0.01, -0.004, 0.002),
                                          tach_noise_std_rad_s=0.0)),
], ids=["navigation", "arc-odometry", "noiseless"])
def test_the_compiled_cycle_is_the_python_cycle_to_the_bit(params: PlatformParams) -> None:
    """8 platforms x 3,000 cycles: every state value equal with == after every cycle, the
    cycles split at contact switches (and shafts reversing) included; the kernel runs every
    cycle but those that draw the next noise block (Python draws it)."""
    assert COMPILED
    python = switched = 0
    for seed in range(8):
        a, b = _twins(params, seed)
        for command in _commands(np.random.default_rng(50 + seed), 3000):
            sectors = list(a.truth.sectors)
            if not _cplatform.step_polar(a, *command):
                python += 1
                a.step_python(*command)
            b.step_polar(*command)
            assert _state(a) == _state(b)
            switched += a.truth.sectors != sectors
    assert switched > 1000  # > 4 % of the cycles cut at a switch
    noisy = params.sensors.tach_noise_std_rad_s > 0.0
    assert python == (8 * 2 if noisy else 0)  # blocks of 2,048 cycles: at 0 and 2,048


def test_platform_step_polar_uses_the_kernel_and_step_many_equals_one_by_one() -> None:
    """`step_many` over a mixed list (the navigation platform, the realistic stamped one,
    a lateral one: the last two never compiled) equals each platform's own `step_polar`."""
    kinds = [DEFAULT, realistic_platform(AssemblyKind.LONGITUDINAL),
             replace(DEFAULT, kind=AssemblyKind.LATERAL)]
    assert [p is DEFAULT for p in kinds] == [True, False, False]
    many = [Platform(k, np.random.default_rng(i)) for i, k in enumerate(kinds * 3)]
    one = [Platform(k, np.random.default_rng(i)) for i, k in enumerate(kinds * 3)]
    assert [p._kconst is not None for p in many] == [True, False, False] * 3
    rng = np.random.default_rng(7)
    for command in _commands(rng, 600, every=25):
        rows = [(command[0], command[1] + 0.3 * i, command[2]) for i in range(len(many))]
        step_many(many, rows)
        for p, row in zip(one, rows, strict=True):
            p.step_polar(*row)
        assert [_state(p) for p in many] == [_state(p) for p in one]


def test_the_kernel_refuses_what_is_not_a_platform_cycle() -> None:
    p = Platform(DEFAULT, np.random.default_rng(0))
    with pytest.raises(TypeError, match="two lists of equal length"):
        _cplatform.step_polar_many([p], [])
    with pytest.raises(ValueError, match="expected 3 values"):
        _cplatform.step_polar_many([p], [(0.1, 0.2)])
    with pytest.raises(ValueError, match=re.escape("expected (|V|, theta, psidot)")):
        _cplatform.step_polar_many([p], [(0.1, 0.2, 0.3, 0.4)])
    with pytest.raises(TypeError, match="must be real number"):
        _cplatform.step_polar(p, "fast", 0.0, 0.0)  # type: ignore[arg-type]
    with pytest.raises(AttributeError):
        _cplatform.step_polar(object(), 0.1, 0.0, 0.0)
    before = _state(p)
    p._kconst = b"short"
    with pytest.raises(TypeError, match="packed cycle constants"):
        _cplatform.step_polar(p, 0.1, 0.0, 0.0)
    assert _state(p) == before  # nothing changed


def test_without_the_compiled_module_every_cycle_is_python_s(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Where no C compiler built `_cplatform`: no constants, `step_many` steps each
    platform in Python, with the same bits as the compiled cycle."""
    commands = _commands(np.random.default_rng(3), 300)
    compiled = [Platform(DEFAULT, np.random.default_rng(i)) for i in range(3)]
    expected = []
    for command in commands:
        step_many(compiled, [command] * 3)
        expected.append([_state(p) for p in compiled])
    monkeypatch.setattr(cycle_kernel, "_cplatform", None)
    plain = [Platform(DEFAULT, np.random.default_rng(i)) for i in range(3)]
    assert [p._kconst for p in plain] == [None] * 3
    for command, states in zip(commands, expected, strict=True):
        step_many(plain, [command] * 3)
        assert [_state(p) for p in plain] == states
