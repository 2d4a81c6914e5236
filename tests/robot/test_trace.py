"""PlatformTrace: one row per record, columns named."""

from __future__ import annotations

import numpy as np

from fuzzynav.robot.params import PlatformParams, SensorParams
from fuzzynav.robot.platform import Platform
from fuzzynav.robot.trace import TRACE_COLUMNS, PlatformTrace


def test_trace_records_truth_estimate_command_and_contacts() -> None:
    p = Platform(PlatformParams(sensors=SensorParams.ideal()), None, pose=(1.0, 2.0, 0.5))
    trace = PlatformTrace(p)
    trace.record()
    for _ in range(25):
        p.step(0.1, 0.0, 0.3)
        trace.record()
    rec = trace.to_arrays()
    assert len(trace) == 26
    assert list(rec) == list(TRACE_COLUMNS)
    assert all(v.shape == (26,) for v in rec.values())
    np.testing.assert_allclose(rec["t_s"], np.arange(26) * 0.01, atol=1e-12)
    assert (rec["x_m"][0], rec["y_m"][0], rec["psi_rad"][0]) == (1.0, 2.0, 0.5)
    assert (rec["x_m"][-1], rec["y_m"][-1], rec["psi_rad"][-1]) == p.true_pose
    assert (rec["est_x_m"][-1], rec["est_y_m"][-1], rec["est_psi_rad"][-1]) == p.estimate.pose
    assert tuple(rec[f"cmd_w{i}_rad_s"][-1] for i in (1, 2, 3)) == p.command
    assert rec["true_contact_state"][-1] == p.truth.state
    assert rec["detected_contact_state"][-1] == p.estimate.contact_state


def test_empty_trace_gives_empty_columns() -> None:
    rec = PlatformTrace(Platform(PlatformParams(sensors=SensorParams.ideal()), None)).to_arrays()
    assert all(v.shape == (0,) for v in rec.values())
