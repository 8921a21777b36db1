"""Hands-free gestures on the recorded media: what each still reads as, which commands each clip
fires, and the false-trigger rate on the steering clips.

Each clip is tracked by HandTracker (VIDEO mode, two hands, mirrored as the game sees it). Per clip:
the frames read as each gesture, the commands GestureHold fires when every hand may gesture (as
between rounds), and those it fires under the game's rule during a round (only a hand that is not
the steering one may gesture). Steering clips (the hand steers the whole clip): one_hand_sweep.mp4
(position), one_hand_roll.mp4 (roll), one_hand_steady.mp4 (a still hand).
Run: .venv/bin/python bench/gestures.py  (about a minute on 2 cores)
"""

from __future__ import annotations

import math
import sys
from collections import Counter
from pathlib import Path

from gesture_gym.control.geometry import palm_centre
from gesture_gym.control.gestures import GestureHold, classify, gesture_hand
from gesture_gym.vision.camera import open_source
from gesture_gym.vision.tracker import HandTracker

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
MEDIA = SHARED / "media"
MODEL = SHARED / "models" / "hand_landmarker.task"
STILLS = ("still_thumb_up.jpg", "still_one_hand.jpg", "still_two_hands.jpg", "still_no_hand.jpg")
STEERING = ("one_hand_sweep.mp4", "one_hand_roll.mp4", "one_hand_steady.mp4")
OTHERS = ("one_hand_open_close.mp4", "two_hands.mp4", "one_hand_appear_disappear.mp4", "no_hand_qrcode.mp4")


def track(name: str) -> tuple[list, float, float]:
    """The HandFrames, the picture's width / height, and the duration (s)."""
    with open_source(MEDIA / name, mirror=True) as src, HandTracker(MODEL.read_bytes(), 2) as tracker:
        frames = [tracker.track(f) for f in src]
        return frames, src.width / src.height, len(frames) / src.fps


def fires(frames: list, aspect: float, playing: bool) -> list[tuple[float, str]]:
    hold, steering, out = GestureHold(), None, []
    for hf in frames:
        palms = [palm_centre(h.landmarks) for h in hf.hands]
        who = gesture_hand(palms, steering, playing)
        state = hold.update(hf.t, None if who is None else hf.hands[who].landmarks, aspect)
        if state.fired:
            out.append((round(hf.t, 2), state.command))
        if palms:
            steering = palms[0] if steering is None else min(palms, key=lambda p: math.dist(p, steering))
    return out


def main() -> int:
    if not (MEDIA.is_dir() and MODEL.is_file()):
        print("../shared/media and ../shared/models are needed", file=sys.stderr)
        return 1
    print("stills:")
    for name in STILLS:
        (hf,), aspect, _ = track(name)
        print(f"  {name:24} {[classify(h.landmarks, aspect) for h in hf.hands]}")
    steering_s = steering_fires = 0.0
    print("\nclips: frames read as each gesture; commands fired (t s, command)")
    for name in STEERING + OTHERS:
        frames, aspect, seconds = track(name)
        counts = Counter(classify(h.landmarks, aspect) or "none" for hf in frames for h in hf.hands)
        between, during = fires(frames, aspect, playing=False), fires(frames, aspect, playing=True)
        print(f"  {name} ({seconds:.1f} s): {dict(counts)}")
        print(f"    between rounds: {between}")
        print(f"    during a round: {during}")
        if name in STEERING:
            steering_s += seconds
            steering_fires += len(during)
    print(f"\nfalse triggers during rounds on the steering clips: {steering_fires:.0f} in {steering_s:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
