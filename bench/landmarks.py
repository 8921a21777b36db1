"""Landmarks replay against video replay (#28): the same results, how much faster, how small the file.

    .venv/bin/python bench/landmarks.py [--video]

For each shipped clip (assets/: the demo clip, the two ground-truth clips) and, where ../shared/media
exists, its clips: replays the clip headless (`--no-video`, MediaPipe on every frame) keeping its
landmarks, then replays the landmarks file; prints both wall times (best of 3 for the landmarks
replay), the speed-up, the file's size (and per 20 s of clip) and whether results.json is the same bar
the `video` field. With `--video`, both replays also draw and encode replay.mp4 (the drawing is then
most of the time, so the speed-up is smaller).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym.replay.run import ReplayOptions, run_replay

REPO = Path(__file__).resolve().parents[1]
MEDIA = REPO.parent / "shared" / "media"


def clips() -> list[Path]:
    shipped = [REPO / "assets" / "demo_open_close.mp4", *sorted((REPO / "assets" / "truth").glob("*.mp4"))]
    return shipped + (sorted(MEDIA.glob("*.mp4")) if MEDIA.is_dir() else [])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--video", action="store_true", help="draw and encode replay.mp4 in both replays")
    args = ap.parse_args()
    print(f"{'clip':32} {'frames':>6} {'video s':>8} {'marks s':>8} {'speed-up':>8} {'file KB':>8} "
          f"{'KB/20 s':>8}  same")
    with tempfile.TemporaryDirectory() as tmp:
        for clip in clips():
            kept = Path(tmp) / f"{clip.stem}.npz"
            t0 = time.perf_counter()
            a = run_replay(ReplayOptions(video=str(clip), out=f"{tmp}/v", write_video=args.video,
                                         keep_landmarks=str(kept), progress=False))
            video_s = time.perf_counter() - t0
            marks_s = float("inf")
            for _ in range(3):
                t0 = time.perf_counter()
                b = run_replay(ReplayOptions(video=str(kept), out=f"{tmp}/l", write_video=args.video,
                                             progress=False))
                marks_s = min(marks_s, time.perf_counter() - t0)
            a.pop("video"), b.pop("video")
            kb = kept.stat().st_size / 1000
            per20 = kb * 20.0 / (a["frames"] / a["fps"])
            print(f"{clip.name:32} {a['frames']:6d} {video_s:8.2f} {marks_s:8.3f} {video_s / marks_s:7.1f}x "
                  f"{kb:8.1f} {per20:8.1f}  {'yes' if a == b else 'NO'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
