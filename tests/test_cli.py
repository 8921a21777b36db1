"""What a command loads before it starts: `play` opens its window (the loading screen) before torch
and MediaPipe load, so the parser (every command's flags) must not import them (#25)."""

from __future__ import annotations

import subprocess
import sys

HEAVY = ("torch", "mediapipe", "matplotlib")


def test_building_the_parser_loads_neither_torch_nor_mediapipe():
    code = ("import sys; from gesture_gym.cli import build_parser; build_parser(); "
            f"print(' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"loaded before the window opens: {out.stdout.strip()}"
