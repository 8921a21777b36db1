"""`gesture-gym replay VIDEO`: headless replay of a recorded clip; writes results.json and replay.mp4."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from gesture_gym.commands.checks import SECONDS, SEED
from gesture_gym.commands.mapper_args import add_mapper_args, hand_options
from gesture_gym.envs import ENVS, get_spec
from gesture_gym.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "replay", help="drive an env from a recorded hand clip, headless; write results and video",
        description="Replay a recorded clip through the hand pipeline, with no window. Writes "
        "DIR/results.json (per-step actions and rewards) and DIR/replay.mp4 (annotated).",
    )
    p.add_argument("video", help="a video file (mp4, avi, webm), a still image, or a landmarks file (.npz, "
                   "from `record --landmarks-only`: replayed with no MediaPipe run)")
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
    p.add_argument("--keep-landmarks", default=None, metavar="FILE.npz",
                   help="also keep the tracked landmarks (no picture) in FILE.npz, to replay later")
    p.add_argument("--dataset", default=None, metavar="NAME",
                   help="append the hand's episodes to the Minari dataset NAME in the data folder "
                        "(made if new; see `gesture-gym dataset`)")
    p.add_argument("--player", default="", metavar="NAME",
                   help="the player's name in the dataset (default: the clip's name)")
    p.add_argument("--takeover", type=SECONDS, default=None, metavar="S",
                   help="'what would it do?': at S seconds an agent takes over from the hand's exact state; "
                        "results.json and DIR/takeover.png show both futures")
    p.add_argument("--agent", default=None, metavar="POLICY",
                   help="with --takeover: the agent (a policy file, a kept agent's name such as a class "
                        "clone; default: the env's shipped agent)")
    p.add_argument("--landmarks-only", action=argparse.BooleanOptionalAction, default=None,
                   help="keep no picture of the student: replay.mp4 draws the hand's skeleton on black and "
                        "a video's landmarks are kept in DIR/landmarks.npz (default: the kept setting, "
                        "`gesture-gym settings landmarks-only on|off`; --no-landmarks-only: off this run)")
    add_mapper_args(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    os.environ["SDL_VIDEODRIVER"] = "dummy"  # headless even where a display exists
    from gesture_gym.replay.run import ReplayOptions, run_replay

    spec = get_spec(args.env)
    private, keep = _landmarks_only(args)
    opts = ReplayOptions(video=args.video, env=spec.name, hand=hand_options(args, spec.name), seed=args.seed,
                         out=args.out, mirror=args.mirror, model=args.model,
                         write_video=args.write_video, allow_partial=args.allow_partial,
                         keep_landmarks=keep, landmarks_only=private,
                         dataset=args.dataset, player=args.player, takeover=args.takeover,
                         takeover_policy=args.agent)
    if args.agent is not None and args.takeover is None:
        raise UserError("--agent is the agent of --takeover S: give --takeover too")
    r = run_replay(opts)
    video = " and replay.mp4" if opts.write_video else ""
    sys.stdout.write(
        f"{r['frames']} frames ({r['frames_with_hand']} with a hand), {len(r['steps'])} steps of "
        f"{r['env']}: episode return {r['episode_return']:.1f}; wrote {opts.out}/results.json{video}\n"
    )
    return 0


def _landmarks_only(args: argparse.Namespace) -> tuple[bool, str | None]:
    """--landmarks-only (else the kept setting) and where the landmarks are kept: --keep-landmarks, or
    under landmarks-only DIR/landmarks.npz for a video (said in one line)."""
    from gesture_gym import kept_settings
    from gesture_gym.vision.landmarks import SUFFIX

    keep = args.keep_landmarks and str(check_landmarks_out(args.keep_landmarks))
    private = kept_settings.landmarks_only(args.landmarks_only)
    if private and keep is None and Path(args.video).suffix.lower() != SUFFIX:
        keep = str(Path(args.out) / "landmarks.npz")
    if private:
        said = [*(["replay.mp4 draws the skeleton on black"] if args.write_video else []),
                *([f"the landmarks kept in {keep}"] if keep else [])]
        sys.stderr.write(f"landmarks-only: no picture of the student kept{': ' if said else ''}"
                         f"{'; '.join(said)} (--no-landmarks-only: off this run)\n")
    return private, keep


def check_landmarks_out(path: str) -> Path:
    """A landmarks file's name: .npz, or a UserError."""
    from gesture_gym.vision.landmarks import SUFFIX

    out = Path(path).expanduser()
    if out.suffix.lower() != SUFFIX:
        raise UserError(f"{path}: name a landmarks file {SUFFIX}, e.g. class.npz")
    return out  # the rest (folder, special files, inputs) is run_replay's check_output
