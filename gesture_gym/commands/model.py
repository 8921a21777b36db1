"""`gesture-gym model`: fetch or check the MediaPipe hand model and say where it is."""

from __future__ import annotations

import argparse
import os

from gesture_gym.vision.model import ENV_VAR, MEMBERS, fetch_model, find_model, member_status


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "model", help="fetch or check the hand model",
        description="Find the hand model (--model, $GESTURE_GYM_MODEL, the cache), or fetch it "
                    "(official download, else built from the mediapipe==0.10.21 wheel on PyPI), "
                    "and check its two member files.",
    )
    p.add_argument("--model", metavar="PATH", help="check this hand_landmarker.task instead")
    p.add_argument("--rebuild", action="store_true",
                   help="ignore the cached model: fetch it again and replace the cache")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.rebuild and args.model:
        print("note: --rebuild refreshes the cache; --model PATH is only checked")
    if args.rebuild and not args.model:
        choice = fetch_model(progress=True)
        if os.environ.get(ENV_VAR):
            print(f"note: {ENV_VAR} is set, so the app uses that file rather than this one")
    else:
        choice = find_model(args.model, progress=True)
    print(f"hand model: {choice.path}")
    print(f"  from: {choice.source}, {len(choice.data) / 1e6:.1f} MB")
    status = member_status(choice.data)
    for member in MEMBERS:
        word = {"ok": "ok (sha256 matches)", "differs": "differs from the reference sha256",
                "missing": "missing"}[status[member]]
        print(f"  {member}: {word}")
    return 0
