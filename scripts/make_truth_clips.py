"""Make the ground-truth clips in assets/truth/ from the Apache-2.0 demo clip.

Each output frame is one frame of the demo clip, scaled by 0.5 and moved by a known affine warp onto
a 640x480 canvas with a plain grey border (never a reflected one: a mirrored copy of the hand at the
edge would be a second hand). The warp is chosen from the hand's landmarks in the source frame
(MediaPipe, VIDEO mode) so that, in the selfie view the app uses by default:

- roll_sweep.mp4: the frame is rotated about the wrist (the wrist held at one canvas point) so the
  hand's roll is ROLL_AMPLITUDE * sin(2 pi t / PERIOD), counter-clockwise on screen positive;
- position_sweep.mp4: the frame is translated (not rotated) so the palm centre's x is
  0.5 + X_AMPLITUDE * sin(2 pi t / PERIOD) of the width, its y held at PALM_Y.

truth.json holds, per frame, the schedule's value (the ground truth) and the warp applied. Run from
the repository: `.venv/bin/python scripts/make_truth_clips.py` (about 15 s). Same source, model,
mediapipe and OpenCV: same files.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import sys
from pathlib import Path

import cv2
import numpy as np

from gesture_gym.control import geometry
from gesture_gym.resources import assets_dir, demo_clip
from gesture_gym.vision.frames import VideoSource
from gesture_gym.vision.model import find_model
from gesture_gym.vision.tracker import HandTracker

CANVAS = (640, 480)  # width, height
SCALE = 0.5
BORDER_BGR = (150, 150, 150)
FIRST_FRAME = 40  # the hand is open with fingers up from here on
SECONDS = 6.0
PERIOD = 6.0
ROLL_AMPLITUDE = 40.0  # degrees
WRIST_AT = (0.5, 0.75)  # roll clip: where the wrist stays, as fractions of the canvas
X_AMPLITUDE = 0.2  # position clip: palm centre x swings 0.3 .. 0.7 of the width
PALM_Y = 0.6


def schedule(t: float) -> tuple[float, float]:
    """(roll in degrees, palm-centre x in [0, 1]) at time `t`, in the selfie view."""
    s = math.sin(2.0 * math.pi * t / PERIOD)
    return ROLL_AMPLITUDE * s, 0.5 + X_AMPLITUDE * s


def source_hands(path: Path, model: bytes, count: int) -> tuple[list[np.ndarray], list[np.ndarray], float]:
    """BGR frames FIRST_FRAME.. of the clip (as recorded), their hand's landmarks in pixels, fps."""
    frames, hands = [], []
    with VideoSource(path, mirror=False) as src, HandTracker(model, num_hands=1) as tracker:
        fps, size = src.fps, np.array([src.width, src.height], np.float64)
        for frame in src:
            hf = tracker.track(frame)
            if frame.index < FIRST_FRAME:
                continue
            if not hf.hands:
                sys.exit(f"no hand in source frame {frame.index}: choose other frames")
            frames.append(cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2BGR))
            hands.append(hf.hands[0].landmarks[:, :2].astype(np.float64) * size)
            if len(frames) == count:
                break
    if len(frames) < count:
        sys.exit(f"{path} has fewer than {FIRST_FRAME + count} frames")
    return frames, hands, fps


def selfie(points_px: np.ndarray) -> np.ndarray:
    """Canvas pixel landmarks as the app sees them: normalised, mirrored, with a z column."""
    norm = points_px / np.array(CANVAS, np.float64)
    return geometry.mirror(np.column_stack([norm, np.zeros(len(norm))]))


def apply(m: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ m[:, :2].T + m[:, 2]


def roll_warp(hand: np.ndarray, target_deg: float) -> tuple[np.ndarray, float]:
    """The warp that puts the wrist at WRIST_AT and the hand's selfie roll at `target_deg`."""
    aspect = CANVAS[0] / CANVAS[1]
    plain = cv2.getRotationMatrix2D((0.0, 0.0), 0.0, SCALE)
    now = math.degrees(geometry.roll(selfie(apply(plain, hand)), aspect))
    angle = now - target_deg  # cv2's angle turns the recorded picture counter-clockwise
    m = cv2.getRotationMatrix2D((0.0, 0.0), angle, SCALE)
    anchor = np.array(WRIST_AT) * np.array(CANVAS)
    m[:, 2] = anchor - m[:, :2] @ hand[geometry.WRIST]
    return m, angle


def position_warp(hand: np.ndarray, target_x: float) -> np.ndarray:
    """The translation (and SCALE) that puts the palm centre's selfie x at `target_x`, y at PALM_Y."""
    m = cv2.getRotationMatrix2D((0.0, 0.0), 0.0, SCALE)
    palm = m[:, :2] @ hand[list(geometry.PALM)].mean(axis=0)
    m[:, 2] = np.array([(1.0 - target_x) * CANVAS[0], PALM_Y * CANVAS[1]]) - palm
    return m


def write_clip(path: Path, frames: list[np.ndarray], fps: float) -> None:
    tmp = path.with_name(f".{path.name}.tmp.mp4")
    writer = cv2.VideoWriter(str(tmp), cv2.VideoWriter_fourcc(*"mp4v"), fps, CANVAS)
    if not writer.isOpened():
        sys.exit(f"cannot encode {path} (mp4v)")
    for f in frames:
        writer.write(f)
    writer.release()
    os.replace(tmp, path)


def make(source: Path, out: Path, model: bytes, seconds: float = SECONDS) -> dict:
    """Write roll_sweep.mp4, position_sweep.mp4 and truth.json into `out`; return the truth."""
    probe = VideoSource(source, mirror=False)
    fps = probe.fps
    probe.close()
    count = round(seconds * fps)
    frames, hands, fps = source_hands(source, model, count)
    aspect = CANVAS[0] / CANVAS[1]
    roll_frames, pos_frames, rows = [], [], []
    for i, (bgr, hand) in enumerate(zip(frames, hands, strict=True)):
        t = i / fps
        roll_deg, x = schedule(t)
        m_roll, angle = roll_warp(hand, roll_deg)
        m_pos = position_warp(hand, x)
        # the warp is exact on the source's landmarks: check it before writing anything
        got_roll = math.degrees(geometry.roll(selfie(apply(m_roll, hand)), aspect))
        got_x = geometry.palm_centre(selfie(apply(m_pos, hand)))[0]
        assert abs(got_roll - roll_deg) < 1e-6 and abs(got_x - x) < 1e-9, (i, got_roll, got_x)
        for m, sink in ((m_roll, roll_frames), (m_pos, pos_frames)):
            sink.append(cv2.warpAffine(bgr, m, CANVAS, flags=cv2.INTER_LINEAR,
                                       borderMode=cv2.BORDER_CONSTANT, borderValue=BORDER_BGR))
        rows.append({"t": round(t, 6), "source_frame": FIRST_FRAME + i,
                     "roll_deg": round(roll_deg, 6), "palm_x": round(x, 6),
                     "roll_clip_rotation_deg": round(angle, 4),
                     "position_clip_offset_px": [round(v, 3) for v in m_pos[:, 2]]})
    out.mkdir(parents=True, exist_ok=True)
    write_clip(out / "roll_sweep.mp4", roll_frames, fps)
    write_clip(out / "position_sweep.mp4", pos_frames, fps)
    truth = {
        "source": source.name,
        "source_sha256": hashlib.sha256(source.read_bytes()).hexdigest(),
        "made_by": "scripts/make_truth_clips.py",
        "fps": round(fps, 6),
        "canvas": list(CANVAS),
        "scale": SCALE,
        "border_bgr": list(BORDER_BGR),
        "view": "selfie (mirrored, the app's default): roll counter-clockwise on screen positive, "
                "palm_x 0 = left edge of the mirrored picture",
        "roll_schedule": f"{ROLL_AMPLITUDE} * sin(2 pi t / {PERIOD}) degrees (roll_sweep.mp4; wrist held "
                         f"at {list(WRIST_AT)} of the canvas)",
        "position_schedule": f"0.5 + {X_AMPLITUDE} * sin(2 pi t / {PERIOD}) of the width "
                             f"(position_sweep.mp4; palm centre y held at {PALM_Y})",
        "versions": {"opencv": cv2.__version__, "mediapipe": _mediapipe_version()},
        "frames": rows,
    }
    (out / "truth.json").write_text(json.dumps(truth, indent=1) + "\n")
    return truth


def _mediapipe_version() -> str:
    import mediapipe

    return str(getattr(mediapipe, "__version__", "?"))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=Path, default=None, help="default: the shipped demo clip")
    parser.add_argument("--out", type=Path, default=None, help="default: assets/truth")
    args = parser.parse_args()
    source = args.source or demo_clip()
    out = args.out or assets_dir() / "truth"
    truth = make(source, out, find_model(download=False).data)
    print(f"wrote {len(truth['frames'])} frames a clip to {out}/roll_sweep.mp4, position_sweep.mp4, "
          f"truth.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

