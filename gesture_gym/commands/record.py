"""`gesture-gym record`: record a clip from a camera (after a countdown) for later replay or play.

The clip is written at the camera's frame rate on the wall clock (the newest picture at each tick),
unmirrored like the shared clips (replay and play mirror it), and atomically: a file under its
name is always a whole recording.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import numpy as np

from gesture_gym import atomic
from gesture_gym.commands.checks import SECONDS, camera, integer, number
from gesture_gym.errors import UserError

SUFFIXES = {".mp4": "mp4v", ".avi": "MJPG"}


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("record", help="record a clip from a camera, for replay or play --video",
                       description="Record a clip from a camera after a countdown. Stop with Ctrl-C "
                       "or --seconds; the file appears only when the recording is complete.")
    p.add_argument("--camera", type=camera, default="0", metavar="N|URL",
                   help="camera index, or a phone's stream URL (http://PHONE-IP:8080/video) (default 0)")
    p.add_argument("--out", required=True, metavar="FILE.mp4",
                   help="where to save the clip (.mp4 or .avi; with --landmarks-only, .npz)")
    p.add_argument("--seconds", type=SECONDS, default=None, help="stop after this long (default: Ctrl-C)")
    p.add_argument("--countdown", type=integer(0, 60), default=3, help="seconds of countdown first (default 3)")
    p.add_argument("--fps", type=number(0, 240, lo_open=True), default=None,
                   help="frame rate to write (default: the camera's)")
    p.add_argument("--landmarks-only", action=argparse.BooleanOptionalAction, default=None,
                   help="keep the tracked hand landmarks and their times (FILE.npz, kilobytes), never the "
                        "picture: no face is kept; `replay FILE.npz` replays it with no MediaPipe run "
                        "(default: the kept setting, `gesture-gym settings landmarks-only on|off`; "
                        "--no-landmarks-only: keep the video this once)")
    p.add_argument("--no-mirror", dest="mirror", action="store_false",
                   help="with --landmarks-only: track the picture as the camera gives it (default: mirrored, "
                        "as replay and play see it)")
    p.add_argument("--model", default=None, help="with --landmarks-only: hand_landmarker.task to use")
    p.set_defaults(run=run)


def check_out(path: str | Path, landmarks: bool = False) -> Path:
    """The output path, if its suffix is a video we write (or .npz, for landmarks) and its folder
    exists; else a UserError."""
    out = Path(path).expanduser()
    if landmarks and out.suffix.lower() != ".npz":
        raise UserError(f"--out {out}: name a landmarks file .npz, e.g. --out class.npz")
    if not landmarks and out.suffix.lower() not in SUFFIXES:
        raise UserError(f"--out {out}: name the clip .mp4 or .avi, e.g. --out class.mp4"
                        + (" (or .npz with --landmarks-only)" if out.suffix.lower() == ".npz" else ""))
    if not out.parent.is_dir():
        raise UserError(f"--out {out}: the folder {out.parent} does not exist: create it or pick another")
    if out.is_dir():
        raise UserError(f"--out {out} is a folder: give a file name such as {out / 'clip.mp4'}")
    from gesture_gym.outputs import check_output

    return check_output(out, "--out")


def landmarks_out(args: argparse.Namespace) -> tuple[bool, Path]:
    """Whether to keep landmarks only (the flag, else the kept setting) and the checked output: under the
    setting, a video's name becomes FILE.npz, said in one line."""
    from gesture_gym import kept_settings

    if args.landmarks_only is not None or not kept_settings.get("landmarks-only"):
        return bool(args.landmarks_only), check_out(args.out, landmarks=bool(args.landmarks_only))
    out = Path(args.out).expanduser()
    if out.suffix.lower() in SUFFIXES:
        out = out.with_suffix(".npz")
    sys.stderr.write(f"landmarks-only is on: keeping the hand's landmarks in {out}, no video "
                     "(--no-landmarks-only for a video this once)\n")
    return True, check_out(out, landmarks=True)


def write_clip(frames: Iterable[np.ndarray], out: Path, fps: float,
               on_frame: Callable[[int], None] | None = None,
               keep_on: tuple[type[BaseException], ...] = (KeyboardInterrupt,)) -> tuple[int, str]:
    """Encode BGR frames to `out` atomically; returns (frames written, why it ended early or '').

    An exception in `keep_on` (Ctrl-C) ends the clip and keeps it; any other leaves no file."""
    import cv2

    from gesture_gym.quiet import quiet_native

    count, why = 0, ""
    with atomic.atomic_path(out) as tmp:
        writer = None
        try:
            try:
                for bgr in frames:
                    if writer is None:
                        h, w = bgr.shape[:2]
                        fourcc = cv2.VideoWriter_fourcc(*SUFFIXES[out.suffix.lower()])
                        writer = cv2.VideoWriter(str(tmp), fourcc, fps, (w, h))
                        if not writer.isOpened():
                            raise UserError(f"cannot encode {out.suffix} video: check the OpenCV install")
                    with quiet_native():  # a failed write warns per frame; check_video finds it
                        writer.write(bgr)
                    count += 1
                    if on_frame is not None:
                        on_frame(count)
            except keep_on as exc:  # the user stopped, or the camera did: keep what was recorded
                why = str(exc) or type(exc).__name__
            if count == 0:
                raise UserError("no picture was recorded: check the camera, or record for longer")
        finally:
            if writer is not None:
                with quiet_native():
                    writer.release()
        atomic.check_video(tmp, count, out)  # the writer never says the disk was full
    return count, why


def write_landmarks(frames: Iterable[np.ndarray], out: Path, fps: float, mirror: bool, tracker, name: str,
                    keep_on: tuple[type[BaseException], ...] = (KeyboardInterrupt,)) -> tuple[int, str]:
    """Track BGR frames (frame k at k / fps, as a clip's) and keep only their landmarks in `out`,
    atomically; returns (frames kept, why it ended early or ''). Ctrl-C keeps what was tracked."""
    import cv2

    from gesture_gym.vision.frames import Frame
    from gesture_gym.vision.landmarks import LandmarksLog

    log: LandmarksLog | None = None
    why = ""
    try:
        for k, bgr in enumerate(frames):
            rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
            if mirror:
                rgb = np.ascontiguousarray(rgb[:, ::-1])
            if log is None:
                log = LandmarksLog(fps, rgb.shape[1], rgb.shape[0], mirror, name, extra={"num_hands": 1})
            log.add(tracker.track(Frame(rgb, k / fps, k)))
    except keep_on as exc:
        why = str(exc) or type(exc).__name__
    if log is None or not log.frames:
        raise UserError("no picture was recorded: check the camera, or record for longer")
    log.frame_count = len(log.frames)
    log.save(out)
    return len(log.frames), why


def paced(camera, fps: float, seconds: float | None, stall_after: float = 2.0) -> Iterator[np.ndarray]:
    """The camera's newest picture (BGR) at each 1 / fps tick of the wall clock, for `seconds`."""
    import cv2

    from gesture_gym.vision.frames import CameraStalled

    t0 = time.monotonic()
    k = 0
    last_new, last_index = t0, -1
    while seconds is None or k < round(seconds * fps):
        wait = t0 + k / fps - time.monotonic()
        if wait > 0:
            time.sleep(wait)
        frame = camera.latest()
        now = time.monotonic()
        if frame is not None and frame.index != last_index:
            last_new, last_index = now, frame.index
        if frame is None or now - last_new > stall_after:
            raise CameraStalled(f"camera sent no picture for {stall_after:g} s")
        yield cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2BGR)
        k += 1


def run(args: argparse.Namespace) -> int:
    from gesture_gym.vision.camera import CameraSource
    from gesture_gym.vision.frames import CameraStalled
    from gesture_gym.vision.stream import camera_spec

    args.landmarks_only, out = landmarks_out(args)
    if args.seconds is not None and not args.seconds > 0:
        raise UserError(f"--seconds {args.seconds}: record for more than 0 seconds")
    if args.landmarks_only:
        from gesture_gym.vision.model import load_model
        from gesture_gym.vision.tracker import HandTracker

        model = load_model(args.model)  # a missing or bad model: one line before the camera opens
    camera = CameraSource(camera_spec(args.camera), mirror=False)  # a missing camera: one line, nothing written
    fps = float(args.fps or camera.fps)
    say = sys.stderr.write
    try:
        for n in range(max(0, args.countdown), 0, -1):
            say(f"\rrecording {camera.name} in {n}...  ")
            sys.stderr.flush()
            time.sleep(1.0)
        say(f"\rREC  {camera.name} -> {out}  ({fps:g} fps; Ctrl-C to stop)\n")
        started = time.monotonic()
        if args.landmarks_only:
            with HandTracker(model, num_hands=1) as tracker:
                count, why = write_landmarks(paced(camera, fps, args.seconds), out, fps, args.mirror, tracker,
                                             camera.name, keep_on=(KeyboardInterrupt, CameraStalled))
        else:
            count, why = write_clip(paced(camera, fps, args.seconds), out, fps,
                                    on_frame=lambda k: k % int(fps) == 0 and say(f"\r{k / fps:6.1f} s"),
                                    keep_on=(KeyboardInterrupt, CameraStalled))
    finally:
        camera.close()
    if why and why != "KeyboardInterrupt":
        say(f"\r{camera.name} stopped ({why}): kept what was recorded\n")
    took = time.monotonic() - started
    say(f"\rsaved {out}: {count} frames, {count / fps:.1f} s (recorded in {took:.1f} s)\n")
    return 0
