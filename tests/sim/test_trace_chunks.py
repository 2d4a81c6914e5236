"""Recording in chunks: the trace recorder and the event log across chunk and buffer edges."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzynav.sim.loop import Simulation
from fuzzynav.sim.navtrace import _EVENT_CHUNK, EventLog
from fuzzynav.sim.trace import _CHUNK_ROWS, TraceRecorder


class _Counter:
    """A plant whose row is (step count, its square as an int, a third of it)."""

    dt_s = 0.01
    trace_columns = ("n", "n2", "third")
    trace_int_columns = frozenset({"n2"})

    def __init__(self) -> None:
        self.n = 0

    def estimate(self) -> tuple[float, float, float]:
        return (0.0, 0.0, 0.0)

    def step(self, speed_mps: float, theta_rad: float, psidot_radps: float) -> None:
        self.n += 1

    def trace_row(self) -> tuple[float, ...]:
        return (float(self.n), self.n * self.n, self.n / 3.0)


class _Idle:
    outcome = None

    def reset(self) -> None: ...

    def act(self, t_s: float, x_m: float, y_m: float, psi_rad: float
            ) -> tuple[float, float, float]:
        return (0.5, t_s, -t_s)


def test_rows_across_chunks_and_growth_are_exactly_what_was_recorded() -> None:
    plant = _Counter()
    sim = Simulation(plant, _Idle())
    recorder = TraceRecorder([plant], capacity=3)        # grows many times
    recorder.start(sim)
    n_steps = 2 * _CHUNK_ROWS + 17
    for k in range(n_steps):
        sim.step()
        recorder.after_step(sim)
        if k == _CHUNK_ROWS // 2:                        # reading mid-run, then going on
            assert recorder.rows == k + 2
            assert recorder.data[-1, 4] == k + 1
    recorder.finish(sim, None)  # type: ignore[arg-type]
    n = np.arange(n_steps + 1)
    assert recorder.rows == n_steps + 1
    np.testing.assert_array_equal(recorder.column("time_s"), n * 0.01)
    np.testing.assert_array_equal(recorder.column("n"), n)
    np.testing.assert_array_equal(recorder.column("n2"), n * n)
    np.testing.assert_array_equal(recorder.column("third"), n / 3.0)
    np.testing.assert_array_equal(recorder.column("cmd_theta_rad")[1:], (n[1:] - 1) * 0.01)
    assert recorder.frame()["n2"].dtype == np.int64


def test_a_restarted_recorder_starts_empty() -> None:
    plant = _Counter()
    sim = Simulation(plant, _Idle())
    recorder = TraceRecorder([plant])
    recorder.start(sim)
    for _ in range(5):
        sim.step()
        recorder.after_step(sim)
    recorder.start(sim)
    assert recorder.rows == 1 and recorder.data[0, 4] == 5.0


def test_event_log_keeps_every_row_across_chunks() -> None:
    log = EventLog(("a", "b"), capacity=2)
    rows = [(float(k), k * 0.5) for k in range(3 * _EVENT_CHUNK + 5)]
    for k, row in enumerate(rows):
        log.append(row)
        assert log.rows == k + 1
    np.testing.assert_array_equal(log.data, np.array(rows))
    np.testing.assert_array_equal(log.column("b"), [r[1] for r in rows])
    assert not log.data.flags.writeable


def test_event_log_refuses_rows_of_the_wrong_width() -> None:
    log = EventLog(("a", "b"))
    with pytest.raises(ValueError, match=r"expected 2 values \(a, b\), but got 3"):
        log.append((1.0, 2.0, 3.0))
