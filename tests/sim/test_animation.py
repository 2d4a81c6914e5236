"""The run GIF: frames every --every seconds at --fps, the path so far only, a bounded size."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from click.testing import CliRunner
from PIL import Image

from fuzzynav.cli import main
from fuzzynav.viz.animation import MAX_FRAMES, frame_rows

ROOT = Path(__file__).resolve().parents[2]


def test_frame_rows_step_by_the_given_seconds_and_end_on_the_last_row() -> None:
    t = np.arange(0, 1001) * 0.01          # 10 s at 100 Hz
    assert frame_rows(t, 0.5).tolist() == list(range(0, 1001, 50))
    assert frame_rows(t, None).tolist() == list(range(0, 1001, 20))   # default 0.2 s
    long = np.arange(0, 360_001) * 0.01    # an hour: at most MAX_FRAMES (+ the last row)
    assert len(frame_rows(long, None)) <= MAX_FRAMES + 1
    assert frame_rows(np.array([0.0, 0.01, 0.02]), 5.0).tolist() == [0, 2]


def _blue_pixels(frame: Image.Image) -> int:
    rgb = np.asarray(frame.convert("RGB")).astype(int)
    near = np.abs(rgb - np.array([31, 119, 180])).sum(axis=2) < 40   # tab:blue
    return int(near.sum())


def test_the_gif_shows_the_past_only_at_the_requested_rate(tmp_path: Path) -> None:
    out = tmp_path / "run"
    r = CliRunner().invoke(main, ["run", str(ROOT / "worlds" / "empty.yaml"), "--duration",
                                  "12", "--out", str(out), "--quiet", "--gif", "--fps", "10",
                                  "--every", "0.5"])
    assert r.exit_code == 0, r.output
    gif = Image.open(out / "run.gif")
    assert gif.n_frames == 25 and gif.info["duration"] == 100
    blue = []
    for k in (0, 12, 24):
        gif.seek(k)
        blue.append(_blue_pixels(gif))
    # the path grows (at the first frame only the start marker and the legend are blue)
    assert blue[0] + 50 < blue[1] < blue[2] - 50
    assert (out / "run.gif").stat().st_size < 1_500_000
