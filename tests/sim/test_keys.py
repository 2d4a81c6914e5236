"""Every --set key: listed once, its default accepted, out-of-range values refused clearly."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import pytest

import fuzzynav
from fuzzynav.errors import ParameterError
from fuzzynav.robot.params import AssemblyKind, PlatformParams
from fuzzynav.sim.keys import SettableKey, keys_markdown, settable_keys
from fuzzynav.sim.keyspec import FIELD_SPECS, Bound
from fuzzynav.sim.runconfig import RunConfig

KEYS = settable_keys()
ROOT = Path(__file__).resolve().parents[2]


def _beyond(k: SettableKey) -> Any:
    """A value just outside the key's valid range (or of a kind it does not take)."""
    if k.kind == "choice":
        return "bogus"
    if k.kind == "true/false":
        return 2
    if k.key == "start":
        return [1.0, 2.0, 3601.0]
    if k.key == "goal":
        return [1.0, math.inf]
    spec = FIELD_SPECS[next((o, n) for (o, n) in FIELD_SPECS if k.key.endswith("." + n)
                            or k.key == n)]
    bound = spec.bound
    assert isinstance(bound, Bound)
    if bound.hi != math.inf:
        return bound.hi if bound.hi_open else bound.hi * 2 + 1
    return 60.0  # v_max, psidot_max: the drives' limit bounds them


def test_the_list_is_every_leaf_of_a_run_config_once() -> None:
    names = [k.key for k in KEYS]
    assert len(names) == len(set(names)) == 43
    flat = RunConfig().to_dict()
    assert set(names) - {n for n in names if n.startswith("platform.true.")} == \
        set(flat) - {"platform.true"}
    assert {"platform.true.wheel_radius_m", "start", "platform.psidot_max_rad_s"} <= set(names)
    assert fuzzynav.settable_keys() == KEYS


def test_every_spec_belongs_to_a_key() -> None:
    used = {name for _, name in FIELD_SPECS}
    assert used == {k.key.rsplit(".", 1)[-1] for k in KEYS}


@pytest.mark.parametrize("key", KEYS, ids=[k.key for k in KEYS])
def test_default_is_accepted_and_out_of_range_refused_naming_key_value_range(
        key: SettableKey) -> None:
    if key.default != "nominal":
        assert RunConfig().with_overrides({key.key: key.default}).to_dict().get(
            key.key, key.default) == key.default
    bad = _beyond(key)
    with pytest.raises(ParameterError) as caught:
        RunConfig().with_overrides({key.key: bad})
    message = str(caught.value)
    assert key.key in message
    last = bad[-1] if isinstance(bad, list) else bad
    assert (f"{last:g}" if isinstance(last, float) else str(last)) in message
    if key.kind in ("number", "integer", "3 numbers (or one for all)") \
            and "drives give" not in key.valid:
        assert key.valid.split(";")[0] in message
    assert re.search(r"expected", message)


@pytest.mark.parametrize(("key", "value", "expected"), [
    ("platform.psidot_max_rad_s", 60, r"'platform.psidot_max_rad_s' = 60: psidot_max_rad_s: "
                                      r"expected at most 4.167 rad/s"),
    ("platform.v_max_m_s", 5, r"'platform.v_max_m_s' = 5: v_max_m_s: expected at most "
                              r"1.155 m/s"),
    ("platform.drives.w_max_rad_s", 2.0, r"v_max_m_s: expected at most 0.2309 m/s"),
    ("start", "2,2,5000", r"'start' = 2,2,5000: expected x_m finite, y_m finite, "
                          r"-3600 <= psi_deg <= 3600"),
    ("sonar.ring_radius_m", -0.1, r"'sonar.ring_radius_m' = -0.1: expected 0 <= value <= 2 m"),
    ("start", [1, 2, "x"], r"'start' = \[1, 2, 'x'\]: start: expected 3 numbers"),
    ("start", [1, 2, 3, 4], r"start: expected 3 finite numbers, but got \[1, 2, 3, 4\]"),
    ("sonar.noise", math.nan, r"'sonar.noise' = nan: expected 0 <= value <= 1"),
])
def test_named_refusals(key: str, value: object, expected: str) -> None:
    with pytest.raises(ParameterError, match=expected):
        RunConfig().with_overrides({key: value})


def test_drive_limits_are_what_the_kinematics_allow() -> None:
    """Independent: shaft speeds of the best pure translation and pure spin at the bound."""
    from fuzzynav.robot.kinematics import shaft_speeds

    speed, spin = PlatformParams().drive_limits()
    theta = 0.0  # 30 deg off the driven directions 30 and 150 deg, square to 270 deg
    w = shaft_speeds(speed * math.cos(theta), speed * math.sin(theta), 0.0, 0.1, [0.35] * 3)
    assert max(abs(w)) == pytest.approx(10.0)
    inner = 0.35 - 0.11
    assert spin == pytest.approx(0.1 * 10.0 / inner)
    assert PlatformParams(kind=AssemblyKind.LATERAL).drive_limits()[1] == \
        pytest.approx(0.1 * 10.0 / 0.35)
    # the key list's words agree with these figures
    notes = {k.key: k.valid for k in KEYS}
    assert f"{speed:.4g} m/s" in notes["platform.v_max_m_s"]
    assert f"{spin:.4g} rad/s" in notes["platform.psidot_max_rad_s"]


def test_start_is_in_degrees_at_the_edge_and_radians_inside() -> None:
    cfg = RunConfig().with_overrides({"start": "2,2,90"})
    assert cfg.start == (2.0, 2.0, math.pi / 2)
    assert cfg.to_dict()["start"] == [2.0, 2.0, 90.0]


def test_readme_table_is_the_code_list() -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("| key | default | unit |")
    end = text.index("\n\n", start)
    assert text[start:end + 1] == keys_markdown()
