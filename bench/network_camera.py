"""What a phone as the camera adds: an MJPEG-over-HTTP stream on loopback (tests/mjpeg.py, as phone
camera apps serve it) read by CameraSource, against the same clip read from its file by VideoSource.

Stream latency = time.monotonic() when the server starts writing a frame -> the time CameraSource's
capture thread has it decoded (its Frame.t); the frame is known by the index stamped into its
pixels. File latency = the time VideoSource takes to hand over the next frame (decode + convert).
Loopback has no Wi-Fi in it: a real phone adds its own encoding and the network on top.
Run: .venv/bin/python bench/network_camera.py [--frames 150]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from mjpeg import MjpegServer, read_stamp

from gesture_gym.vision.camera import CameraSource
from gesture_gym.vision.frames import VideoSource

MEDIA = Path(__file__).resolve().parents[1].parent / "shared" / "media"
CLIPS = ("one_hand_sweep.mp4", "one_hand_steady.mp4")


def stream_ms(clip: Path, frames: int) -> np.ndarray:
    with MjpegServer(clip, stamped=True) as server, CameraSource(server.url, mirror=True) as src:
        out = []
        for frame in src:
            index = read_stamp(frame.rgb, mirrored=True)
            if index in server.sent and index > 5:  # past the connection's start
                out.append((src.t0 + frame.t - server.sent[index]) * 1000)
            if len(out) >= frames:
                break
    return np.array(out)


def file_ms(clip: Path, frames: int) -> np.ndarray:
    out = []
    with VideoSource(clip, mirror=True) as src:
        it = iter(src)
        for _ in range(frames):
            t = time.perf_counter()
            if next(it, None) is None:
                break
            out.append((time.perf_counter() - t) * 1000)
    return np.array(out)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--frames", type=int, default=150)
    args = p.parse_args()
    if not MEDIA.is_dir():
        print("../shared/media is absent: it holds the clips", file=sys.stderr)
        return 1
    print("ms p50 / p95 / max; stream = loopback MJPEG (JPEG quality 85) through CameraSource")
    print(f"{'clip':24} {'file':>22} {'stream':>22} {'added p50':>10}")
    for name in CLIPS:
        f, s = file_ms(MEDIA / name, args.frames), stream_ms(MEDIA / name, args.frames)
        fmt = "{:6.2f} / {:6.2f} / {:6.2f}"
        print(f"{name:24} {fmt.format(*np.percentile(f, [50, 95, 100]))} "
              f"{fmt.format(*np.percentile(s, [50, 95, 100]))} {np.median(s) - np.median(f):10.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
