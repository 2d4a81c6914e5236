"""The rays of a sonar ring in the world frame, for the anchors that cast them plainly."""

from __future__ import annotations

import numpy as np

from fuzzynav.sensors.sonar import SonarRing

__all__ = ["ring_rays"]


def ring_rays(ring: SonarRing, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Origins (R, 2) [m] and headings (R,) [rad] of every ray of ``ring`` at ``pose``,
    transducer after transducer (the order of `SonarRing.ray_ranges`)."""
    axis = np.repeat(pose[2] + ring.angles_rad, ring.rays_per_beam)
    heading = (pose[2] + ring.angles_rad[:, None] + ring.ray_offsets_rad).reshape(-1)
    origins = pose[:2] + ring.ring_radius_m * np.stack([np.cos(axis), np.sin(axis)], axis=1)
    return origins, heading
