"""`gesture-gym replay VIDEO`: headless replay of a recorded clip; writes results.json and replay.mp4."""

from __future__ import annotations

import argparse
import os
import sys

from gesture_gym.commands.checks import SEED
from gesture_gym.commands.mapper_args import add_mapper_args, hand_options
from gesture_gym.envs import ENVS, get_spec


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "replay", help="drive an env from a recorded hand clip, headless; write results and video",
        description="Replay a recorded clip through the hand pipeline, with no window. Writes "
        "DIR/results.json (per-step actions and rewards) and DIR/replay.mp4 (annotated).",
    )
    p.add_argument("video", help="a video file (mp4, avi, webm) or a still image")
    p.add_argument("--env", default="pendulum", help=f"one of {', '.join(ENVS)} (default pendulum)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the first episode (default 0)")
    p.add_argument("--out", default="out/replay", help="output folder (default out/replay)")
    p.add_argument("--no-mirror", dest="mirror", action="store_false",
                   help="use frames as recorded (default: mirrored, the selfie view a webcam user sees)")
    p.add_argument("--model", default=None, help="hand_landmarker.task to use (default: see `model`)")
    p.add_argument("--no-video", dest="write_video", action="store_false",
                   help="write results.json only (faster)")
    p.add_argument("--allow-partial", action="store_true",
                   help="accept a damaged or cut clip: replay what decodes and exit 0 (results.json "
                        "says partial); default: the same results, exit 2")
    add_mapper_args(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    os.environ["SDL_VIDEODRIVER"] = "dummy"  # headless even where a display exists
    from gesture_gym.replay.run import ReplayOptions, run_replay

    spec = get_spec(args.env)
    opts = ReplayOptions(video=args.video, env=spec.name, hand=hand_options(args, spec.name), seed=args.seed,
                         out=args.out, mirror=args.mirror, model=args.model,
                         write_video=args.write_video, allow_partial=args.allow_partial)
    r = run_replay(opts)
    video = " and replay.mp4" if opts.write_video else ""
    sys.stdout.write(
        f"{r['frames']} frames ({r['frames_with_hand']} with a hand), {len(r['steps'])} steps of "
        f"{r['env']}: episode return {r['episode_return']:.1f}; wrote {opts.out}/results.json{video}\n"
    )
    return 0
