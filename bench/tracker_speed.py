"""Per-frame cost of HandTracker.track against raw MediaPipe on the same decoded frames.

    .venv/bin/python bench/tracker_speed.py [CLIP] [--hands N] [--passes P] [--one-core]

Frames are decoded and converted once up front; each pass runs a fresh landmarker over all of them,
alternating raw MediaPipe (mp.Image + detect_for_video) and HandTracker.track. Prints medians in ms.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import mediapipe as mp
from mediapipe.tasks.python import BaseOptions, vision

from gesture_gym.quiet import quiet_native
from gesture_gym.vision.frames import VideoSource
from gesture_gym.vision.tracker import HandTracker

SHARED = Path(__file__).resolve().parents[1].parent / "shared"


def raw_pass(model: bytes, frames: list, fps: float, hands: int) -> list[float]:
    options = vision.HandLandmarkerOptions(
        base_options=BaseOptions(model_asset_buffer=model),
        running_mode=vision.RunningMode.VIDEO, num_hands=hands)
    with quiet_native():
        landmarker = vision.HandLandmarker.create_from_options(options)
    times = []
    for f in frames:
        t0 = time.perf_counter()
        image = mp.Image(image_format=mp.ImageFormat.SRGB, data=f.rgb)
        landmarker.detect_for_video(image, round(f.index * 1000 / fps))
        times.append(time.perf_counter() - t0)
    with quiet_native():
        landmarker.close()
    return times


def tracker_pass(model: bytes, frames: list, hands: int) -> list[float]:
    times = []
    with HandTracker(model, num_hands=hands) as tracker:
        for f in frames:
            t0 = time.perf_counter()
            tracker.track(f)
            times.append(time.perf_counter() - t0)
    return times


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clip", nargs="?", default=str(SHARED / "media" / "one_hand_sweep.mp4"))
    ap.add_argument("--model", default=str(SHARED / "models" / "hand_landmarker.task"))
    ap.add_argument("--hands", type=int, default=1)
    ap.add_argument("--passes", type=int, default=3)
    ap.add_argument("--one-core", action="store_true", help="pin this process to one CPU core")
    args = ap.parse_args()
    if args.one_core:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    model = Path(args.model).read_bytes()
    with VideoSource(args.clip, mirror=True) as src:
        frames, fps = list(src), src.fps
    print(f"{Path(args.clip).name}: {len(frames)} frames {frames[0].rgb.shape[1]}x"
          f"{frames[0].rgb.shape[0]}, num_hands={args.hands}, cores={len(os.sched_getaffinity(0))}")
    raw_all, ours_all, raw_best, ours_best = [], [], [], []
    for p in range(args.passes):
        raw = raw_pass(model, frames, fps, args.hands)
        ours = tracker_pass(model, frames, args.hands)
        raw_all += raw
        ours_all += ours
        raw_best.append(statistics.median(raw))
        ours_best.append(statistics.median(ours))
        print(f"pass {p}: raw MediaPipe median {1000 * statistics.median(raw):.2f} ms, "
              f"HandTracker.track median {1000 * statistics.median(ours):.2f} ms")
    r, o = statistics.median(raw_all), statistics.median(ours_all)
    print(f"all passes: raw {1000 * r:.2f} ms, HandTracker {1000 * o:.2f} ms, "
          f"ratio {o / r:.3f}")
    # Other work on the machine slows whole passes: the quietest pass of each is the fairer figure.
    r, o = min(raw_best), min(ours_best)
    print(f"quietest pass: raw {1000 * r:.2f} ms, HandTracker {1000 * o:.2f} ms, ratio {o / r:.3f}")


if __name__ == "__main__":
    main()
