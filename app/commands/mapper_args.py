"""Command-line flags for the gesture mapper, shared by `play` and `replay`."""

from __future__ import annotations

import argparse
import math

from app.control.calibration import Calibration
from app.control.mapper import MAPPINGS, MapperConfig
from app.errors import UserError


def add_mapper_args(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("hand mapping (defaults: see README, 'How a hand becomes an action')")
    g.add_argument("--mapping", choices=MAPPINGS, default=None,
                   help="roll (turn the hand like a knob) or position (palm left/right); "
                   "default: roll for pendulum, position for cartpole")
    g.add_argument("--neutral", type=float, default=None,
                   help="feature value that gives zero action (roll: degrees, default 0; "
                   "position: 0..1 of the width, default 0.5)")
    g.add_argument("--span", type=float, default=None,
                   help="distance from neutral that gives full action (roll: degrees, default 45; "
                   "position: default 0.25)")
    g.add_argument("--calibrate", type=float, default=None, metavar="SECONDS",
                   help="calibrate neutral and span from the first SECONDS of hand frames")
    g.add_argument("--dead-zone", type=float, default=0.05, help="zero band, 0..1 (default 0.05)")
    g.add_argument("--gain", type=float, default=1.0, help="multiplies the value (default 1)")
    g.add_argument("--min-cutoff", type=float, default=None,
                   help="One Euro min cutoff, Hz (default 1.0)")
    g.add_argument("--beta", type=float, default=None,
                   help="One Euro beta (default 2.0 roll, 3.0 position)")


def mapper_config(args: argparse.Namespace, default_mapping: str) -> MapperConfig:
    """The MapperConfig the flags ask for (UserError on a bad value)."""
    mapping = args.mapping or default_mapping
    calibration = None
    if args.neutral is not None or args.span is not None:
        base = MapperConfig(mapping=mapping).resolved_calibration
        to_unit = math.radians if mapping == "roll" else float
        neutral = base.neutral if args.neutral is None else to_unit(args.neutral)
        span = base.span if args.span is None else to_unit(args.span)
        try:
            calibration = Calibration(neutral=neutral, span=span)
        except ValueError:
            raise UserError("--span must be a positive number (and --neutral finite)") from None
    return MapperConfig(mapping=mapping, calibration=calibration, dead_zone=args.dead_zone,
                        gain=args.gain, min_cutoff=args.min_cutoff, beta=args.beta)
