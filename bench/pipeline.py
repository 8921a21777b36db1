"""Per-stage milliseconds of the replay pipeline, and end-to-end replay frames per second.

    .venv/bin/python bench/pipeline.py [--clips a.mp4 b.mp4] [--repeat 1]

Stages: decode (VideoSource), track (HandTracker, VIDEO mode, 1 hand), map (gesture mapper),
step (env.step), render (env rgb_array), draw (solo layout), encode (mp4v). Prints medians and p95.
Uses ../shared/media and ../shared/models/hand_landmarker.task (or the cached model).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
MEDIA = REPO.parent / "shared" / "media"
SHARED_MODEL = REPO.parent / "shared" / "models" / "hand_landmarker.task"
CLIPS = ["one_hand_sweep.mp4", "one_hand_roll.mp4", "one_hand_steady.mp4", "two_hands.mp4",
         "no_hand_qrcode.mp4"]


def pct(xs: list[float], q: float) -> float:
    return float(np.percentile(xs, q)) if xs else float("nan")


def stages(clip: Path, model: bytes, env_name: str) -> dict[str, list[float]]:
    """Time each stage of one pass over `clip`, the way run_replay strings them together."""
    from gesture_gym.envs import get_spec
    from gesture_gym.game.arena import Arena
    from gesture_gym.game.controllers import HandController
    from gesture_gym.replay.recorder import VideoRecorder, solo_frame
    from gesture_gym.vision.frames import VideoSource
    from gesture_gym.vision.tracker import HandTracker

    spec = get_spec(env_name)
    arena = Arena(env_name, seed=0)
    ctrl = HandController(spec, arena.env.action_space)
    times: dict[str, list[float]] = {k: [] for k in
                                     ("decode", "track", "map", "step", "render", "draw", "encode")}
    src = VideoSource(clip)
    with tempfile.TemporaryDirectory() as tmp, HandTracker(model, num_hands=1) as tracker:
        rec = VideoRecorder(Path(tmp) / "bench.mp4", src.fps)
        it = iter(src)
        while True:
            t0 = time.perf_counter()
            frame = next(it, None)
            t1 = time.perf_counter()
            if frame is None:
                break
            hf = tracker.track(frame)
            t2 = time.perf_counter()
            d = ctrl.decide(hf.t, hf.hands[0].landmarks if hf.hands else None)
            t3 = time.perf_counter()
            arena.step(d.action)
            t4 = time.perf_counter()
            env_rgb = arena.render()
            t5 = time.perf_counter()
            rec._draw(rec.surface, solo_frame(spec, frame.rgb, hf, d, arena, env_rgb))
            t6 = time.perf_counter()
            import pygame

            rgb = np.frombuffer(pygame.image.tobytes(rec.surface, "RGB"), np.uint8)
            rec.writer.write(rgb.reshape(rec.size[1], rec.size[0], 3)[:, :, ::-1].copy())
            t7 = time.perf_counter()
            for k, a, b in (("decode", t0, t1), ("track", t1, t2), ("map", t2, t3),
                            ("step", t3, t4), ("render", t4, t5), ("draw", t5, t6),
                            ("encode", t6, t7)):
                times[k].append((b - a) * 1000)
        rec.finish(ok=False)
    src.close()
    return times


def end_to_end(clip: Path, env_name: str, video: bool) -> float:
    """Frames per second of a whole `run_replay` on `clip`."""
    from gesture_gym.replay.run import ReplayOptions, run_replay

    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        r = run_replay(ReplayOptions(video=str(clip), env=env_name, out=tmp, write_video=video,
                                     model=str(SHARED_MODEL) if SHARED_MODEL.is_file() else None,
                                     progress=False))
        return r["frames"] / (time.perf_counter() - t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clips", nargs="*", default=CLIPS)
    ap.add_argument("--env", default="pendulum")
    args = ap.parse_args()
    from gesture_gym.vision.model import load_model

    model = load_model(str(SHARED_MODEL) if SHARED_MODEL.is_file() else None)
    print(f"env {args.env}; cpu count {os.cpu_count()}; one hand, VIDEO mode; ms median / p95")
    print(f"{'clip':26s}" + "".join(f"{k:>14s}" for k in
                                     ("decode", "track", "map", "step", "render", "draw", "encode")))
    for name in args.clips:
        times = stages(MEDIA / name, model, args.env)
        print(f"{name:26s}" + "".join(f"{statistics.median(v):7.2f}/{pct(v, 95):<6.2f}"
                                      for v in times.values()))
    print("\nend to end (run_replay, frames per second)")
    for name in args.clips:
        fps_video = end_to_end(MEDIA / name, args.env, video=True)
        fps_json = end_to_end(MEDIA / name, args.env, video=False)
        print(f"{name:26s} with video {fps_video:6.1f} fps   results only {fps_json:6.1f} fps")


if __name__ == "__main__":
    main()
