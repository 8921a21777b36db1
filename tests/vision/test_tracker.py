"""HandTracker on the real clips and stills, against the figures in ../shared/media/manifest.json."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.errors import UserError
from gesture_gym.vision.frames import Frame, ImageSource
from gesture_gym.vision.tracker import HandFrame, HandTracker
from tests.bundles import zip_bytes
from tests.tracks import trace, track_clip

VIDEOS = ["one_hand_sweep.mp4", "one_hand_roll.mp4", "one_hand_appear_disappear.mp4",
          "two_hands.mp4", "one_hand_open_close.mp4", "one_hand_steady.mp4", "no_hand_qrcode.mp4"]
STILLS = ["still_thumb_up.jpg", "still_one_hand.jpg", "still_two_hands.jpg", "still_no_hand.jpg"]


@pytest.mark.parametrize("name", VIDEOS)
def test_detected_fraction_matches_manifest(media: Path, manifest: dict, model_path: Path,
                                            name: str) -> None:
    info = manifest[name]
    track = track_clip(name, 2, False)
    assert len(track) == info["frames"]
    detected = np.mean([len(hf.hands) > 0 for hf in track])
    assert detected == pytest.approx(info["detected_fraction"], abs=0.05)
    assert max(len(hf.hands) for hf in track) <= 2
    fps = info["fps"]
    assert [hf.index for hf in track] == list(range(len(track)))
    assert all(hf.t == pytest.approx(hf.index / fps, abs=1e-3) for hf in track)


@pytest.mark.parametrize("name", VIDEOS)
def test_per_frame_hands_agree_with_trace(media: Path, model_path: Path, name: str) -> None:
    """Hand count and the sorted wrist x agree frame by frame with the recorded MediaPipe run."""
    track, ref = track_clip(name, 2, False), trace(name)
    assert len(track) == len(ref)
    same_count = np.mean([len(hf.hands) == r["k"] for hf, r in zip(track, ref, strict=True)])
    assert same_count >= 0.95
    close = []
    for hf, r in zip(track, ref, strict=True):
        if hf.hands and len(hf.hands) == r["k"]:
            mine = [float(h.landmarks[0, 0]) for h in hf.hands]
            theirs = sorted(h["x"] for h in r["hands"])
            close.append(np.allclose(mine, theirs, atol=0.005))
    if close:
        assert np.mean(close) >= 0.95


@pytest.mark.parametrize("name", STILLS)
def test_still_hand_count(media: Path, manifest: dict, model_path: Path, name: str) -> None:
    (hf,) = track_clip(name, 2, False)
    assert len(hf.hands) == manifest[name]["num_hands"]


def test_two_hands_are_tracked_and_ordered_left_to_right(media: Path, model_path: Path) -> None:
    track = track_clip("two_hands.mp4", 2, False)
    assert np.mean([len(hf.hands) == 2 for hf in track]) >= 0.9
    for hf in track:
        xs = [float(h.landmarks[0, 0]) for h in hf.hands]
        assert xs == sorted(xs)
    # the same physical hand stays in the same slot: slot 0 is on the left all clip long
    left = [hf.hands[0].landmarks[0, 0] for hf in track if len(hf.hands) == 2]
    right = [hf.hands[1].landmarks[0, 0] for hf in track if len(hf.hands) == 2]
    assert max(left) < min(right)


def test_hand_arrays(media: Path, model_path: Path) -> None:
    hands = [h for hf in track_clip("one_hand_sweep.mp4", 2, False) for h in hf.hands]
    assert len(hands) > 150
    for h in hands:
        assert h.landmarks.shape == h.world.shape == (21, 3)
        assert h.landmarks.dtype == h.world.dtype == np.float32
        assert not h.landmarks.flags.writeable  # frozen like the dataclass
        assert h.handedness in ("Left", "Right") and 0.5 <= h.score <= 1.0
    xy = np.stack([h.landmarks[:, :2] for h in hands])
    assert xy.min() > -0.2 and xy.max() < 1.2
    # world landmarks are metres about the hand's centre: a hand spans well under 30 cm
    span = np.stack([np.ptp(h.world, axis=0).max() for h in hands])
    assert 0.05 < np.median(span) < 0.3


def test_mirror_flips_x_and_handedness(media: Path, model_path: Path) -> None:
    plain = track_clip("one_hand_roll.mp4", 2, False)
    mirrored = track_clip("one_hand_roll.mp4", 2, True)
    pairs = [(a.hands[0], b.hands[0]) for a, b in zip(plain, mirrored, strict=True)
             if len(a.hands) == len(b.hands) == 1]
    assert len(pairs) >= 0.9 * len(plain)
    dx = [np.median(np.abs(m.landmarks[:, 0] - (1 - p.landmarks[:, 0]))) for p, m in pairs]
    dy = [np.median(np.abs(m.landmarks[:, 1] - p.landmarks[:, 1])) for p, m in pairs]
    assert np.median(dx) < 0.015 and np.median(dy) < 0.015
    flipped = np.mean([p.handedness != m.handedness for p, m in pairs])
    assert flipped >= 0.9


def test_timestamps_strictly_increase(model_bytes: bytes, media: Path) -> None:
    with HandTracker(model_bytes) as tracker:
        stamps = [tracker.timestamp_ms(t) for t in (0.0, 0.0, 0.0004, 0.0333, 0.0334, 0.01, 1.0)]
    assert stamps == [0, 1, 2, 33, 34, 35, 1000]
    (still,) = list(ImageSource(media / "still_thumb_up.jpg"))
    with HandTracker(model_bytes) as tracker:
        # the same time twice, then back in time (a replay restarting): MediaPipe never complains
        results = [tracker.track(Frame(still.rgb, t, i)) for i, t in enumerate((0.5, 0.5, 0.0))]
    assert [len(hf.hands) for hf in results] == [1, 1, 1]
    assert [hf.t for hf in results] == [0.5, 0.5, 0.0]
    assert [hf.index for hf in results] == [0, 1, 2]


def test_track_accepts_a_non_contiguous_view(model_bytes: bytes, media: Path) -> None:
    (still,) = list(ImageSource(media / "still_thumb_up.jpg", mirror=False))
    view = still.rgb[:, ::-1]  # a mirrored view, not a copy
    with HandTracker(model_bytes) as tracker:
        hf = tracker.track(Frame(view, 0.0, 0))
    assert isinstance(hf, HandFrame) and len(hf.hands) == 1


@pytest.mark.parametrize("data", [
    os.urandom(4096),
    b"",
    zip_bytes({"readme.txt": b"hello"}),
    zip_bytes({"hand_detector.tflite": b"x" * 64, "hand_landmarks_detector.tflite": b"y" * 64}),
], ids=["random", "empty", "zip-wrong-member", "zip-junk-members"])
def test_not_a_model_is_a_one_line_user_error(data: bytes) -> None:
    with pytest.raises(UserError, match=r"run `gesture-gym model` to fetch one, or pass --model "
                                        r"PATH$") as err:
        HandTracker(data)
    message = str(err.value)
    assert "\n" not in message
    assert "is not a MediaPipe hand model bundle" in message or "is empty" in message


def test_closed_tracker_refuses_to_track(model_bytes: bytes, media: Path) -> None:
    (still,) = list(ImageSource(media / "still_thumb_up.jpg"))
    tracker = HandTracker(model_bytes)
    tracker.close()
    tracker.close()  # twice is fine
    with pytest.raises(RuntimeError, match="closed"):
        tracker.track(still)
