"""Types of the compiled loop-platform cycle (fuzzynav/robot/_cplatform.c)."""

from typing import Any

KCONST: int

def step_polar(platform: Any, speed: float, theta: float, psidot: float, /) -> bool: ...
def step_polar_many(platforms: list[Any], commands: list[Any], /) -> list[int]: ...
