"""How well each axis of the two-axis mappings follows the hand, on the recorded clips.

Each clip is tracked by HandTracker (VIDEO mode, one hand, mirrored as the app sees it) and fed to
TwoAxisMapper with the default settings. Per axis: the correlation of its output with what the
hand did (the trace's wrist: roll for steering by roll, sign turned so leaning right is +; 1 - x
for position; 1 - y for height; openness has no trace, so the frame's raw geometry.openness), the
p05..p95 range it covers (of [-1, 1]), and how far the hand itself moved on that axis (p05..p95 of
the truth over the default span, as a share of the whole [-1, 1]): where the hand hardly moved
(< 0.3) the correlation is shown as "-" (it would measure noise).
Jitter: frame-to-frame std / sqrt(2) of each output on one_hand_steady.mp4 frames 0-199 (still).
Run: .venv/bin/python bench/two_axis.py  (about a minute on 2 cores)
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from gesture_gym.control import geometry, mappings
from gesture_gym.control.calibration import default_calibration
from gesture_gym.control.mapper import MapperConfig
from gesture_gym.control.two_axis import TwoAxisConfig, TwoAxisMapper
from gesture_gym.vision.camera import open_source
from gesture_gym.vision.tracker import HandTracker

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
MEDIA = SHARED / "media"
MODEL = SHARED / "models" / "hand_landmarker.task"
CLIPS = ("one_hand_roll.mp4", "one_hand_sweep.mp4", "one_hand_open_close.mp4", "one_hand_steady.mp4")


def tracked(name: str) -> tuple[list, float]:
    """Per frame (t, mirrored landmarks or None), and the picture's width / height."""
    with open_source(MEDIA / name, mirror=True) as src, HandTracker(MODEL.read_bytes()) as tracker:
        aspect = src.width / src.height
        out = []
        for frame in src:
            hf = tracker.track(frame)
            out.append((hf.t, hf.hands[0].landmarks if hf.hands else None))
    return out, aspect


def truth(feature: str, frame: dict, landmarks: np.ndarray, aspect: float) -> float:
    if feature == "roll":
        return -math.radians(frame["roll"])  # the trace's roll is clockwise-positive: lean right
    if feature == "position":
        return 1.0 - frame["x"]
    if feature == "height":
        return 1.0 - frame["y"]
    return geometry.openness(landmarks, aspect)


def corr(a: np.ndarray, b: np.ndarray) -> float:
    if np.std(a) < 1e-9 or np.std(b) < 1e-9:
        return float("nan")
    return float(np.corrcoef(a, b)[0, 1])


def run(mapping: str, frames: list, aspect: float, trace: list[dict]):
    m = TwoAxisMapper(np.array([-1.0, -1.0]), np.array([1.0, 1.0]),
                      TwoAxisConfig.like(mapping, MapperConfig(aspect=aspect)))
    outs, truths, seen = [], [], []
    for i, (t, lms) in enumerate(frames):
        out = m.update(t, lms)
        if lms is not None and trace[i]["k"]:
            outs.append(out.values)
            truths.append([truth(f, trace[i], lms, aspect) for f in mappings.PAIRS[mapping].axes])
            seen.append(i)
    return np.array(outs), np.array(truths), seen


def main() -> int:
    if not (MEDIA.is_dir() and MODEL.is_file()):
        print("../shared/media and ../shared/models are needed", file=sys.stderr)
        return 1
    tracks = {name: tracked(name) for name in CLIPS}
    traces = {name: json.loads((MEDIA / "traces" / f"{name}.json").read_text()) for name in CLIPS}
    print(f"{'mapping':16} {'clip':24} {'axis':9} {'moved':>6} {'corr':>6} {'output p05..p95':>16}")
    jitter_rows = []
    for mapping, features in ((m, p.axes) for m, p in mappings.PAIRS.items()):
        for name in CLIPS:
            frames, aspect = tracks[name]
            out, tru, seen = run(mapping, frames, aspect, traces[name])
            if name == "one_hand_steady.mp4":
                still = np.array([v for v, i in zip(out, seen, strict=True) if i < 200])
                jitter_rows.append((mapping, np.std(np.diff(still, axis=0), axis=0) / math.sqrt(2)))
                continue
            for k, feature in enumerate(features):
                lo, hi = np.percentile(out[:, k], [5, 95])
                t_lo, t_hi = np.percentile(tru[:, k], [5, 95])
                moved = (t_hi - t_lo) / default_calibration(feature).span / 2.0
                r = f"{corr(out[:, k], tru[:, k]):6.2f}" if moved >= 0.3 else f"{'-':>6}"
                print(f"{mapping:16} {name:24} {feature:9} {moved:6.2f} {r} {lo:+8.2f}..{hi:+5.2f}")
    print("\nstill hand (one_hand_steady.mp4 frames 0-199), output jitter per axis:")
    for mapping, j in jitter_rows:
        steer, lift = mappings.PAIRS[mapping].axes
        print(f"  {mapping:16} {steer} {j[0]:.4f}   {lift} {j[1]:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
