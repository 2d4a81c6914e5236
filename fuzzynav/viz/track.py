"""Plots of a tracking run: the paths, the errors against time, an animation.

Figures are built on `matplotlib.figure.Figure` with an Agg canvas, never through pyplot,
so nothing global (backend, current figure) is touched.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from fuzzynav._types import FloatArray
from fuzzynav.sim.trace import TraceRecorder
from fuzzynav.sim.track import error_series

__all__ = ["animate_tracking", "plot_errors", "plot_paths"]

_FLAG_SHARE = 0.06  # length of the heading flag, as a share of the drawing's extent


def _figure(width_in: float, height_in: float, *, constrained: bool = True) -> Figure:
    fig = Figure(figsize=(width_in, height_in), layout="constrained" if constrained else None)
    FigureCanvasAgg(fig)
    return fig


def _draw_paths(ax: Axes, trace: TraceRecorder, via_points: FloatArray) -> None:
    ax.plot(via_points[:, 0], via_points[:, 1], ".-", color="0.6", lw=0.8, ms=2.5,
            label="via points")
    ax.plot(trace.column("x_m"), trace.column("y_m"), color="C0", lw=1.2, label="true path")
    ax.plot(trace.column("est_x_m"), trace.column("est_y_m"), "--", color="C1", lw=1.0,
            label="dead reckoning")
    ax.plot(*via_points[0, :2], "o", color="C2", label="start")
    ax.plot(*via_points[-1, :2], "x", color="C3", ms=8, label="last via point")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, lw=0.3)


def plot_paths(trace: TraceRecorder, via_points: FloatArray, file: str | Path,
               title: str = "") -> None:
    """Reference (via points), true and dead-reckoned paths, to a PNG file."""
    fig = _figure(7.0, 6.0)
    ax = fig.add_subplot()
    _draw_paths(ax, trace, via_points)
    psi = trace.column("psi_rad")
    if np.ptp(psi) > 0.1:  # the platform turns: show its true heading along the way
        rows = np.linspace(0, len(psi) - 1, 60).astype(int)
        ax.quiver(trace.column("x_m")[rows], trace.column("y_m")[rows], np.cos(psi[rows]),
                  np.sin(psi[rows]), color="C3", width=0.003, scale=40, label="true heading")
    ax.legend(loc="best", fontsize="small")
    ax.set_title(title)
    fig.savefig(file, dpi=150)


def plot_errors(trace: TraceRecorder, via_points: FloatArray, file: str | Path,
                title: str = "") -> None:
    """Tracking, odometry and heading errors against time, to a PNG file."""
    t = trace.column("time_s")
    errors = error_series(trace, via_points)
    fig = _figure(8.0, 6.0)
    top, mid, bottom = fig.subplots(3, 1, sharex=True)
    top.plot(t, 1000.0 * errors["tracking_m"], color="C0")
    top.set_ylabel("tracking [mm]")
    mid.plot(t, 1000.0 * errors["odometry_m"], color="C1")
    mid.set_ylabel("odometry [mm]")
    bottom.plot(t, np.degrees(errors["heading_rad"]), color="C2")
    bottom.set_ylabel("heading est-true [deg]")
    bottom.set_xlabel("time [s]")
    for ax in (top, mid, bottom):
        ax.grid(True, lw=0.3)
    top.set_title(title or "errors against time")
    fig.savefig(file, dpi=150)


def animate_tracking(trace: TraceRecorder, via_points: FloatArray, file: str | Path,
                     *, fps: int = 15, every_s: float | None = None) -> None:
    """An animated GIF of the run: via points, start, last via point, the path so far (never
    the future), the platform with its heading flag, time and speed, a legend (frames as
    `fuzzynav.viz.animation` takes them)."""
    from fuzzynav.viz.animation import frame_rows, write_film

    x, y, psi = trace.column("x_m"), trace.column("y_m"), trace.column("psi_rad")
    time_s = trace.column("time_s")
    rows = frame_rows(time_s, every_s)
    speed = np.r_[0.0, np.hypot(np.diff(x), np.diff(y)) / np.diff(time_s)] if len(x) > 1 \
        else np.zeros(len(x))
    fig = _figure(5.0, 4.5, constrained=False)
    fig.set_dpi(100)
    ax = fig.add_subplot()
    ax.plot(via_points[:, 0], via_points[:, 1], ".-", color="0.6", lw=0.8, ms=2.5,
            label="via points")
    ax.plot(*via_points[0, :2], "o", color="C2", label="start")
    ax.plot(*via_points[-1, :2], "x", color="C3", ms=8, label="last via point")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)
    fig.subplots_adjust(left=0.16, right=0.97, bottom=0.11, top=0.97)
    xy = np.vstack([via_points[:, :2], np.column_stack([x, y])])
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    flag_m = _FLAG_SHARE * max(float(np.max(hi - lo)), 0.1)
    ax.set_xlim(lo[0] - 2 * flag_m, hi[0] + 2 * flag_m)
    ax.set_ylim(lo[1] - 2 * flag_m, hi[1] + 2 * flag_m)
    (path,) = ax.plot([], [], color="C0", lw=1.2, animated=True, label="true path so far")
    (body,) = ax.plot([], [], "o", color="k", ms=6, animated=True, label="platform, heading")
    (flag,) = ax.plot([], [], "-", color="C3", lw=2, animated=True)
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize="small",
                    animated=True)
    ax.legend(loc="lower right", fontsize="x-small")

    def update(i: int) -> None:
        path.set_data(x[:i + 1], y[:i + 1])
        body.set_data([x[i]], [y[i]])
        flag.set_data([x[i], x[i] + flag_m * math.cos(psi[i])],
                      [y[i], y[i] + flag_m * math.sin(psi[i])])
        label.set_text(f"t = {time_s[i]:.1f} s   speed {speed[i]:.3f} m/s")

    write_film(fig, [path, body, flag, label], rows, update, file, fps=fps)
