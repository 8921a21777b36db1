"""The tracker on the clips the repository ships (no ../shared needed).

The demo clip is byte for byte ../shared/media/one_hand_open_close.mp4, whose figures
../shared/media/PROVENANCE.md records (mediapipe 1.2.3, num_hands=2, unmirrored): 443 frames at
29.56 fps, a hand in every frame, wrist x mean 0.676 [0.543, 0.853], roll mean -22.2 degrees.
They are written here so the test runs on a fresh clone; the tolerances are PROVENANCE's advice.
"""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest

from gesture_gym.control import geometry
from tests.tracks import clip_path, track_clip

DEMO = "one_hand_open_close.mp4"
DEMO_SHA256 = "c89a583ca1674c8cb877e266f944bddf426e6143ae0045f7d62c70b43739642e"


def test_the_shipped_demo_clip_is_the_licensed_one() -> None:
    assert hashlib.sha256(clip_path(DEMO).read_bytes()).hexdigest() == DEMO_SHA256


def test_the_tracker_on_the_demo_clip_gives_its_recorded_figures() -> None:
    track = track_clip(DEMO, 2, False)
    assert len(track) == 443
    assert [hf.index for hf in track] == list(range(443))
    assert all(hf.t == pytest.approx(hf.index / 29.56, abs=2e-3) for hf in track)
    assert np.mean([len(hf.hands) == 1 for hf in track]) >= 0.95
    wrist_x = np.array([hf.hands[0].landmarks[0, 0] for hf in track if hf.hands])
    assert wrist_x.mean() == pytest.approx(0.676, abs=0.05)
    assert wrist_x.min() == pytest.approx(0.543, abs=0.05) and wrist_x.max() == pytest.approx(0.853, abs=0.05)
    # PROVENANCE's roll: atan2(dx, -dy) of wrist -> middle MCP, unmirrored, clockwise positive
    aspect = 544 / 960
    roll = [-math.degrees(geometry.roll(hf.hands[0].landmarks, aspect)) for hf in track if hf.hands]
    assert np.mean(roll) == pytest.approx(-22.2, abs=10)


def test_mirroring_flips_x_and_handedness_on_the_demo_clip() -> None:
    plain, mirrored = track_clip(DEMO, 1, False), track_clip(DEMO, 1, True)
    pairs = [(a.hands[0], b.hands[0]) for a, b in zip(plain, mirrored, strict=True)
             if len(a.hands) == len(b.hands) == 1]
    assert len(pairs) >= 0.9 * len(plain)
    dx = [np.median(np.abs(m.landmarks[:, 0] - (1 - p.landmarks[:, 0]))) for p, m in pairs]
    assert np.median(dx) < 0.015
    assert np.mean([p.handedness != m.handedness for p, m in pairs]) >= 0.9
