"""The orthogonal-wheel platform (L1, numpy only): kinematics, drives, contacts, odometry.

`Platform` simulates one platform per control cycle on plain floats; `PlatformBatch` steps N
platforms together with numpy. The kinematic kernels (`shaft_speeds`, `body_velocity`, ...)
are pure functions on arrays. Hand a controller ``platform.estimate`` only: the truth stays
with the simulator.
"""

from __future__ import annotations

from fuzzynav.robot.contacts import (
    contact_sector,
    contact_state,
    contact_tables,
    detected_state,
    lever_arms,
)
from fuzzynav.robot.kinematics import (
    body_velocity,
    cartesian_from_polar,
    inverse_kinematic_matrix,
    kinematic_matrix,
    polar_from_cartesian,
    saturate,
    saturation_scale,
    shaft_speeds,
    shaft_speeds_polar,
)
from fuzzynav.robot.odometry import Estimate
from fuzzynav.robot.params import (
    AssemblyKind,
    DriveParams,
    OdometryScheme,
    PlatformGeometry,
    PlatformParams,
    SensorParams,
    Wheel,
)
from fuzzynav.robot.platform import Platform, TrueState
from fuzzynav.robot.platform_batch import BatchEstimate, BatchTruth, PlatformBatch
from fuzzynav.robot.trace import TRACE_COLUMNS, PlatformTrace

__all__ = [
    "TRACE_COLUMNS",
    "AssemblyKind",
    "BatchEstimate",
    "BatchTruth",
    "DriveParams",
    "Estimate",
    "OdometryScheme",
    "Platform",
    "PlatformBatch",
    "PlatformGeometry",
    "PlatformParams",
    "PlatformTrace",
    "SensorParams",
    "TrueState",
    "Wheel",
    "body_velocity",
    "cartesian_from_polar",
    "contact_sector",
    "contact_state",
    "contact_tables",
    "detected_state",
    "inverse_kinematic_matrix",
    "kinematic_matrix",
    "lever_arms",
    "polar_from_cartesian",
    "saturate",
    "saturation_scale",
    "shaft_speeds",
    "shaft_speeds_polar",
]
