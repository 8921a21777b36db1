"""`gesture-gym play`: the live window. A hand on the webcam (or a clip, or the arrow keys) drives an env."""

from __future__ import annotations

import argparse

from app.envs import ENVS


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "play", help="open the live window (webcam, or a clip, or arrow keys/mouse without a camera)",
        description="Open the live window. With no camera it falls back to the arrow keys and mouse. "
        "Keys: arrows steer, Space pause, R restart, F11 fullscreen, Esc quit.",
    )
    p.add_argument("--env", default="pendulum", help=f"one of {', '.join(ENVS)} (default pendulum)")
    p.add_argument("--mapping", choices=("roll", "position"), default=None,
                   help="how the hand drives the env (default: the env's own)")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--camera", type=int, default=0, metavar="N", help="camera index (default 0)")
    src.add_argument("--video", default=None, metavar="FILE", help="play a recorded clip instead")
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    p.add_argument("--no-mirror", dest="mirror", action="store_false",
                   help="do not mirror the picture (default: mirrored selfie view)")
    p.add_argument("--model", default=None, help="hand_landmarker.task to use")
    p.add_argument("--fullscreen", action="store_true", help="start in desktop fullscreen (F11)")
    p.add_argument("--seconds", type=float, default=None, help="quit after this many seconds")
    p.add_argument("--screenshot", default=None, metavar="PNG", help="save the last frame on quit")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from app.live import LiveOptions, run_live

    return run_live(LiveOptions(
        env=args.env, mapping=args.mapping, camera=args.camera, video=args.video, seed=args.seed,
        mirror=args.mirror, model=args.model, fullscreen=args.fullscreen, seconds=args.seconds,
        screenshot=args.screenshot,
    ))
