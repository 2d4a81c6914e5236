"""README's GeoJSON world loads as written, and a GeoJSON world without ``bbox`` says why."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from fuzzynav.errors import WorldError
from fuzzynav.world import load_world

ROOT = Path(__file__).resolve().parents[1]


def test_readme_geojson_world_loads(tmp_path: Path) -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    worlds = text.split("## Worlds", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"```json\n(.*?)```", worlds, flags=re.S)
    path = tmp_path / "doorway.geojson"
    path.write_text(block, encoding="utf-8")
    world = load_world(path)
    assert world.bounds == (0.0, 0.0, 10.0, 6.0) and world.start == (1.5, 1.5, 0.0)
    data = json.loads(block)
    del data["bbox"]
    path.write_text(json.dumps(data), encoding="utf-8")
    with pytest.raises(WorldError, match="bbox"):
        load_world(path)
