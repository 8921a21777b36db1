"""`gesture-gym doctor`: a one-minute pre-flight before class: the camera's frame rate, the tracking time
per frame, the game screen's drawing rate, a short training probe per env, and a verdict for each,
printed and kept as a small report (the day's session folder, or --out FILE)."""

from __future__ import annotations

import argparse
import sys
import time

from gesture_gym.commands.checks import SECONDS, camera, check_output_file

GAME_ENVS = ("pendulum", "cartpole")


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "doctor", help="a one-minute check of this machine before class",
        description="Measure what the game needs of this machine, a few seconds each: the camera's "
                    "frames a second, the hand tracking's time per frame, the game screen's drawing "
                    "rate at the window size, and DDPG's training rate on each env; then say for each "
                    "env whether T (train, then challenge) fits its budget here or which command "
                    "pre-trains an agent. The report is kept in the day's session folder (or --out).")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--camera", type=camera, default=None, metavar="N|URL",
                     help="the camera index or stream URL to measure (default: camera 0)")
    src.add_argument("--video", default=None, metavar="FILE",
                     help="measure the tracking on this clip instead of a camera")
    p.add_argument("--seconds", type=SECONDS, default=5.0,
                   help="how long to read the camera (default 5)")
    p.add_argument("--train-seconds", type=SECONDS, default=6.0,
                   help="how long to train each env for its probe (default 6)")
    p.add_argument("--size", default="1280x720", help="the window size to draw at, WxH (default 1280x720)")
    p.add_argument("--envs", nargs="+", choices=GAME_ENVS, default=list(GAME_ENVS), metavar="ENV",
                   help=f"the envs to give a verdict for (default: {' '.join(GAME_ENVS)})")
    p.add_argument("--train-budget", type=SECONDS, default=60.0, metavar="SECONDS",
                   help="T's budget in the game (play --train-budget; default 60)")
    p.add_argument("--model", default=None, help="hand_landmarker.task to use")
    p.add_argument("--out", default=None, metavar="FILE", help="also write the report to this JSON file")
    p.set_defaults(run=run)


def _say(line: str) -> None:
    sys.stdout.write(line + "\n")
    sys.stdout.flush()


def run(args: argparse.Namespace) -> int:
    import os

    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    os.environ.setdefault("SDL_AUDIODRIVER", "dummy")  # the doctor plays no sound
    from gesture_gym import atomic
    from gesture_gym.commands.play import _size
    from gesture_gym.doctor import probes, verdict
    from gesture_gym.errors import UserError
    from gesture_gym.game import journal
    from gesture_gym.play.driver import has_display
    from gesture_gym.resources import demo_clip
    from gesture_gym.vision.stream import camera_spec

    size = _size(args.size)
    check_output_file(args.out, "--out")
    if not has_display():
        os.environ["SDL_VIDEODRIVER"] = "dummy"  # no display: the screen is drawn off-screen
    started = time.monotonic()
    said: list[verdict.Verdict] = []
    spec = args.video if args.video is not None else camera_spec(args.camera or "0")
    _say(f"doctor: reading {'the clip' if args.video else 'the camera'} for {args.seconds:g} s ...")
    try:
        cam, pictures = probes.camera_probe(spec, args.seconds)
    except UserError as exc:
        if args.video is not None or args.camera is not None:
            raise
        _say(f"  no camera: {str(exc).split(':')[0]}; tracking is measured on the demo clip instead")
        cam, pictures = probes.camera_probe(str(demo_clip()), args.seconds)
    said.append(verdict.camera_verdict(cam.fps, cam.live, cam.name))
    _say(f"  {said[-1].line}")
    _say(f"doctor: tracking {len(pictures)} of its pictures with MediaPipe ...")
    track = probes.tracking_probe(pictures, args.model)
    said.append(verdict.tracking_verdict(track.ms_median, track.ms_p95))
    _say(f"  {said[-1].line}")
    _say(f"doctor: drawing the game screen at {size[0]}x{size[1]} for 3 s ...")
    draw = probes.drawing_probe(size, 3.0, pictures[0].rgb if pictures else None)
    said.append(verdict.drawing_verdict(draw.fps, size))
    _say(f"  {said[-1].line}")
    trained = []
    for env in args.envs:
        _say(f"doctor: training {env} for {args.train_seconds:g} s ...")
        trained.append(probes.training_probe(env, args.train_seconds))
        said.append(verdict.training_verdict(env, trained[-1].steps_per_s, args.train_budget))
        _say(f"  {trained[-1].steps_per_s:.0f} env steps a second while learning: {said[-1].line}")
    report = {"camera": cam.to_dict(), "tracking": track.to_dict(), "drawing": draw.to_dict(),
              "training": [t.to_dict() for t in trained], "train_budget_s": args.train_budget,
              "verdicts": [{"about": v.about, "ok": v.ok, "line": v.line} for v in said],
              "load": _load(), "seconds": round(time.monotonic() - started, 1)}
    kept = journal.record("doctor", report)
    if args.out:
        atomic.write_json(args.out, report)
    bad = [v for v in said if not v.ok]
    _say("")
    _say("verdict: " + ("ready for class" if not bad else f"{len(bad)} thing(s) to see to before class:"))
    for v in bad:
        _say(f"  - {v.line}")
    _say(f"kept: {kept}" + (f" and {args.out}" if args.out else ""))
    return 0


def _load() -> list[float] | None:
    """The machine's load averages (1, 5, 15 min), where the OS says them."""
    try:
        import os

        return [round(x, 2) for x in os.getloadavg()]
    except (AttributeError, OSError):
        return None
