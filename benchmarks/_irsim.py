"""IR-SIM (``pip install ir-sim``) stepped headless on our office, for the navigation anchors.

The scene is built from a fuzzynav World so both simulators see the same geometry: every
polygon of ``World.obstacles`` becomes a static IR-SIM polygon obstacle (world coordinates,
state at the origin; the round table arrives as shapely's 32-gon), and the bounds become one
closed linestring. One ``omni_angular`` robot (IR-SIM's holonomic model with a yaw rate, the
nearest to our platform) with a 0.45 m circular footprint starts at the world's start pose and
drives a 0.6 m circle in the left room (0.3 m/s, -0.5 rad/s), clear of everything, at
IR-SIM's ``step_time`` 0.01 s (our 100 Hz loop); the circle is chosen for the office's
start, and a run whose robot collides raises rather than time a stopped robot. With
``lidar`` it carries a ``lidar2d`` of 24 beams, 15 deg apart over the full circle, range
0..10.7 m, no noise (IR-SIM's default).

The YAML IR-SIM reads is written as JSON (JSON is YAML) into a temporary directory, so no
YAML writer is needed and nothing IR-SIM-specific lives in worlds/. ``headless=True`` makes
IR-SIM build no figure, window or input device; matplotlib is put on Agg first all the same.
Timed per step: ``env.step(action)`` and ``env.done()``, as IR-SIM's examples loop; never
``env.render()``.
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import json
import math
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from fuzzynav.world import load_world
from fuzzynav.world.model import DEFAULT_FOOTPRINT_RADIUS_M, World

__all__ = ["LIDAR_BEAMS", "LIDAR_RANGE_M", "STEP_TIME_S", "irsim_available", "irsim_steps_per_s"]

LIDAR_BEAMS = 24
LIDAR_RANGE_M = 10.7
STEP_TIME_S = 0.01          # [s] our 100 Hz control loop
_ACTION = [0.3, 0.0, -0.5]  # [m/s, m/s, rad/s] forward, lateral, yaw rate: a 0.6 m circle
_OFFICE = Path(__file__).resolve().parents[1] / "worlds" / "office.yaml"


def irsim_available() -> bool:
    """Whether the ``irsim`` package can be imported."""
    return importlib.util.find_spec("irsim") is not None


def _obstacles(world: World) -> list[dict[str, Any]]:
    """IR-SIM obstacle entries: the world's polygons and its bounds as a closed linestring."""
    parts = getattr(world.obstacles, "geoms", [world.obstacles])
    entries: list[dict[str, Any]] = [
        {"shape": {"name": "polygon", "vertices": [list(c) for c in poly.exterior.coords[:-1]]},
         "state": [0.0, 0.0, 0.0]}
        for poly in parts if not poly.is_empty
    ]
    x0, y0, x1, y1 = world.bounds
    ring = [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
    entries.append({"shape": {"name": "linestring", "vertices": ring}, "state": [0.0, 0.0, 0.0]})
    return entries


def _scene(world: World, lidar: bool) -> dict[str, Any]:
    """The IR-SIM world description (what its YAML file holds) as plain data."""
    assert world.start is not None and world.goal is not None
    x0, y0, x1, y1 = world.bounds
    robot: dict[str, Any] = {
        "kinematics": {"name": "omni_angular"},
        "shape": {"name": "circle", "radius": DEFAULT_FOOTPRINT_RADIUS_M},
        "state": list(world.start),
        "goal": [*world.goal, 0.0],
        "vel_min": [-1.0, -1.0, -1.0],
        "vel_max": [1.0, 1.0, 1.0],
    }
    if lidar:
        robot["sensors"] = [{
            "name": "lidar2d", "range_min": 0.0, "range_max": LIDAR_RANGE_M,
            "number": LIDAR_BEAMS,
            # IR-SIM spaces beams from -range/2 to +range/2 inclusive: 23/24 of a turn gives
            # 24 beams 15 deg apart with none doubled at the back.
            "angle_range": 2 * math.pi * (LIDAR_BEAMS - 1) / LIDAR_BEAMS,
        }]
    return {
        "world": {"width": x1 - x0, "height": y1 - y0, "offset": [x0, y0],
                  "step_time": STEP_TIME_S, "collision_mode": "stop", "control_mode": "auto"},
        "robot": [robot],
        "obstacle": _obstacles(world),
    }


def _import_irsim() -> Any:
    """Import irsim, muting the backend probing it prints, and keep matplotlib on Agg."""
    import matplotlib

    matplotlib.use("Agg")
    with contextlib.redirect_stdout(io.StringIO()):
        import irsim  # type: ignore[import-untyped]
    matplotlib.use("Agg")  # irsim's import picks TkAgg or Qt where it can
    return irsim


def _timed_run(yaml_path: Path, steps: int) -> float:
    """Steps/s of one fresh headless environment (building it is not timed)."""
    env = _import_irsim().make(str(yaml_path), headless=True, log_level="WARNING", seed=0)
    try:
        done = 0
        t0 = time.perf_counter()
        while done < steps:
            env.step(_ACTION)
            done += 1
            if env.done():
                break
        rate = done / (time.perf_counter() - t0)
        if env.robot.collision_flag:
            raise RuntimeError("IR-SIM robot collided: the benchmark path is not clear")
        return rate
    finally:
        env.end(0.0)


def irsim_steps_per_s(lidar: bool, steps: int, repeats: int,
                      world_path: Path = _OFFICE) -> float | None:
    """Median steps/s of IR-SIM on ``world_path`` with or without the lidar; None if absent."""
    if not irsim_available():
        return None
    world = load_world(world_path)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"irsim_{world.name}.yaml"
        path.write_text(json.dumps(_scene(world, lidar), indent=1), encoding="utf-8")
        return statistics.median(_timed_run(path, steps) for _ in range(repeats))
