"""Small pure helpers on angles and poses (L0: numpy only)."""

from __future__ import annotations

import math

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray, Pose
from fuzzynav.errors import ParameterError

__all__ = ["check_pose", "pose_fields", "wrap_angle", "wrap_angle_scalar"]


def wrap_angle(angle_rad: ArrayLike) -> FloatArray:
    """Wrap angles to [-pi, pi)."""
    a = np.asarray(angle_rad, dtype=np.float64)
    return np.asarray((a + np.pi) % (2.0 * np.pi) - np.pi, dtype=np.float64)


def wrap_angle_scalar(angle_rad: float) -> float:
    """Scalar `wrap_angle` without numpy overhead, for per-step code."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def check_pose(pose: ArrayLike, name: str = "pose") -> Pose:
    """Coerce ``pose`` to a finite float64 array (x [m], y [m], psi [rad]) of shape (3,)."""
    p = np.asarray(pose, dtype=np.float64)
    if p.shape != (3,):
        raise ParameterError(f"{name}: expected (x, y, psi) of shape (3,), but got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ParameterError(f"{name}: expected finite numbers, but got {p.tolist()}")
    return p


def pose_fields(x_m: float, y_m: float, psi_rad: float | None = None) -> dict[str, float]:
    """A pose (or a point, without ``psi_rad``) for a JSON file: named, units in the names,
    the heading in degrees as everywhere at the file edges."""
    out = {"x_m": float(x_m), "y_m": float(y_m)}
    if psi_rad is not None:
        out["psi_deg"] = math.degrees(float(psi_rad))
    return out
