"""Real MediaPipe landmarks on ../shared/media through gesture_gym/control: openness, roll, the mapper.

Prints openness percentiles for the open/close clip and the still images (to check the fist/open
calibration in gesture_gym/control/geometry.py); how roll() on the mirrored landmarks compares with the
trace's roll (degrees, unmirrored, clockwise positive) with and without the aspect correction; and
the default GestureMapper's output on the sweep (position) and roll (roll) clips.
Run: .venv/bin/python bench/landmark_check.py  (about 20 s on 2 cores)
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import cv2
import mediapipe as mp
import numpy as np
from mediapipe.tasks.python import BaseOptions, vision

from gesture_gym.control import geometry
from gesture_gym.control.mapper import GestureMapper, MapperConfig

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
MEDIA = SHARED / "media"
MODEL = SHARED / "models" / "hand_landmarker.task"


def landmarker(video: bool) -> vision.HandLandmarker:
    mode = vision.RunningMode.VIDEO if video else vision.RunningMode.IMAGE
    options = vision.HandLandmarkerOptions(
        base_options=BaseOptions(model_asset_buffer=MODEL.read_bytes()), running_mode=mode,
        num_hands=1,
    )
    return vision.HandLandmarker.create_from_options(options)


def as_array(hand) -> np.ndarray:
    return np.array([(p.x, p.y, p.z) for p in hand])


def clip_landmarks(name: str) -> tuple[list[np.ndarray | None], float, float]:
    """Per-frame (21, 3) landmarks of hand 0 (unmirrored), the fps and the width/height."""
    cap = cv2.VideoCapture(str(MEDIA / name))
    fps = cap.get(cv2.CAP_PROP_FPS)
    out: list[np.ndarray | None] = []
    aspect = 1.0
    with landmarker(video=True) as lm:
        i = 0
        while True:
            ok, bgr = cap.read()
            if not ok:
                break
            aspect = bgr.shape[1] / bgr.shape[0]
            image = mp.Image(image_format=mp.ImageFormat.SRGB, data=cv2.cvtColor(bgr, 4))
            res = lm.detect_for_video(image, round(i * 1000 / fps))
            out.append(as_array(res.hand_landmarks[0]) if res.hand_landmarks else None)
            i += 1
    return out, fps, aspect


def pct(values: list[float]) -> str:
    p = np.percentile(values, [5, 25, 50, 75, 95])
    return " ".join(f"p{q}={v:.2f}" for q, v in zip((5, 25, 50, 75, 95), p, strict=True))


def main() -> int:
    if not MODEL.is_file():
        print("../shared/models/hand_landmarker.task is absent", file=sys.stderr)
        return 1
    frames, _, aspect = clip_landmarks("one_hand_open_close.mp4")
    ratios = [geometry.openness(geometry.mirror(f), aspect) for f in frames if f is not None]
    print(f"one_hand_open_close.mp4 openness (aspect {aspect:.3f}): {pct(ratios)}")
    with landmarker(video=False) as lm:
        for still in ("still_thumb_up.jpg", "still_one_hand.jpg", "still_two_hands.jpg"):
            bgr = cv2.imread(str(MEDIA / still))
            res = lm.detect(mp.Image(image_format=mp.ImageFormat.SRGB, data=cv2.cvtColor(bgr, 4)))
            a = bgr.shape[1] / bgr.shape[0]
            for hand in res.hand_landmarks:
                value = geometry.openness(geometry.mirror(as_array(hand)), a)
                print(f"{still}: openness {value:.2f}")
    for name in ("one_hand_roll.mp4", "one_hand_steady.mp4"):
        frames, _, aspect = clip_landmarks(name)
        trace = json.loads((MEDIA / "traces" / f"{name}.json").read_text())
        pairs = [
            (math.radians(tr["roll"]), geometry.roll(geometry.mirror(f)),
             geometry.roll(geometry.mirror(f), aspect))
            for f, tr in zip(frames, trace, strict=True) if f is not None and tr["k"]
        ]
        ref, plain, true = (np.degrees(np.array(c)) for c in zip(*pairs, strict=True))
        print(f"{name}: roll(mirrored) - trace roll: max |diff| {np.abs(plain - ref).max():.2f};"
              f" with aspect {aspect:.3f}: mean |diff| {np.abs(true - ref).mean():.1f} deg,"
              f" range {true.min():.0f}..{true.max():.0f} vs {ref.min():.0f}..{ref.max():.0f}")
        opened = [geometry.openness(geometry.mirror(f), aspect) for f in frames if f is not None]
        print(f"{name} openness: {pct(opened)}")
    for name, mapping in (("one_hand_sweep.mp4", "position"), ("one_hand_roll.mp4", "roll")):
        frames, fps, aspect = clip_landmarks(name)
        trace = json.loads((MEDIA / "traces" / f"{name}.json").read_text())
        for a in (1.0, aspect) if mapping == "roll" else (1.0,):
            mapper = GestureMapper(-2.0, 2.0, MapperConfig(mapping, aspect=a))
            values, ref = [], []
            for i, (f, tr) in enumerate(zip(frames, trace, strict=True)):
                out = mapper.update(i / fps, None if f is None else geometry.mirror(f))
                if f is not None and tr["k"]:
                    values.append(out.value)
                    ref.append(1.0 - tr["x"] if mapping == "position" else tr["roll"])
            corr = np.corrcoef(values, ref)[0, 1]
            lo, hi = min(values), max(values)
            print(f"{name} under {mapping} (aspect {a:.3f}): value {lo:.2f}..{hi:.2f}"
                  f" (span {hi - lo:.2f}), correlation with the trace {corr:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
