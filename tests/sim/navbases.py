"""Small rule bases and worlds for the navigation tests (plain data, built in memory)."""

from __future__ import annotations

from typing import Any

import shapely

from fuzzynav.fuzzy.model import RuleBase
from fuzzynav.rulebase import rulebase_from_dict
from fuzzynav.world.model import World


def cruise_dict(speed_mps: float = 0.3, heading_deg: float = 0.0,
                turn_degps: float = 0.0) -> dict[str, Any]:
    """One rule that always fires: travel at ``speed_mps`` towards ``heading_deg`` (platform
    frame, absolute), turning at ``turn_degps``; symmetric triangles, so the float-mode
    centroids are the peaks."""
    def peak(c: float, w: float) -> dict[str, Any]:
        return {"range": [c - 2 * w, c + 2 * w], "default": c - 2 * w,
                "terms": {"set": {"triangle": [c - w, c, c + w]}}}
    return {
        "name": "cruise",
        "engine": {"mode": "float", "resolution": 201},
        "inputs": {"goal_distance": {"range": [0.0, 50.0], "source": "goal_distance",
                                     "terms": {"any": {"trapezoid": [0, 0, 50, 50]}}}},
        "outputs": {"speed": peak(speed_mps, 0.1), "heading": peak(heading_deg, 10.0),
                    "turn_rate": peak(turn_degps, 5.0)},
        "rules": ["if goal_distance is any then speed is set and heading is set",
                  "if goal_distance is any then turn_rate is set"],
    }


def cruise(speed_mps: float = 0.3, heading_deg: float = 0.0,
           turn_degps: float = 0.0) -> RuleBase:
    return rulebase_from_dict(cruise_dict(speed_mps, heading_deg, turn_degps))


def room(*, obstacles: shapely.geometry.base.BaseGeometry | None = None,
         start: tuple[float, float, float] = (1.0, 1.0, 0.0),
         goal: tuple[float, float] | None = (6.0, 1.0)) -> World:
    """An empty 8 m x 4 m room (or with ``obstacles``)."""
    return World("room", (0.0, 0.0, 8.0, 4.0),
                 obstacles=obstacles if obstacles is not None else shapely.Polygon(),
                 start=start, goal=goal)
