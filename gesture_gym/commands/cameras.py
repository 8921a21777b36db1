"""`gesture-gym cameras`: list the cameras that open and deliver a picture."""

from __future__ import annotations

import argparse

from gesture_gym.commands.checks import integer
from gesture_gym.vision.camera import probe_camera


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("cameras", help="list the cameras that work",
                       description="Try camera indices 0..N-1 and list those that deliver a frame.")
    p.add_argument("--max-index", type=integer(1, 100), default=8, metavar="N",
                   help="try indices 0..N-1 (default 8)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    found = [(i, size) for i in range(args.max_index)
             if (size := probe_camera(i)) is not None]
    if not found:
        print(f"no camera delivered a picture (tried indices 0-{args.max_index - 1}): "
              "plug one in, close apps using it, or play from a file with --video FILE")
        return 0
    for index, (width, height) in found:
        print(f"camera {index}: {width}x{height}  (use --camera {index})")
    return 0
