"""Command-line flags for the gesture mapper, shared by `play` and `replay`.

A two-axis mapping (roll+height, ...) takes every number flag once for both axes or as two
comma-separated values, first axis first: `--span 30,0.2 --dead-zone 0.05,0.1`.
"""

from __future__ import annotations

import argparse
import math

from gesture_gym.commands.checks import SECONDS, numbers
from gesture_gym.control.calibration import Calibration
from gesture_gym.control.mapper import MapperConfig
from gesture_gym.control.mappings import MAPPINGS, PAIRS
from gesture_gym.control.two_axis import TwoAxisConfig
from gesture_gym.envs import get_spec
from gesture_gym.errors import UserError
from gesture_gym.game.options import HandOptions


def add_mapper_args(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("hand mapping (the defaults are explained in docs/how-it-works/hand.md)")
    g.add_argument("--mapping", choices=(*MAPPINGS, *PAIRS), default=None,
                   help="roll (turn the hand like a knob), position (palm left/right), height (palm "
                   "up/down), openness (fist..open), or two values at once: roll+height, roll+openness, "
                   "position+height (numbers then take A,B per axis); default: roll for pendulum, "
                   "position for cartpole, roll+height for lunarlander")
    g.add_argument("--neutral", type=numbers(-360, 360), default=None, metavar="N[,N]",
                   help="feature value that gives zero action (roll: degrees, default 0; position, "
                   "height: 0..1 of the picture, default 0.5; openness 0..1, default 0.5)")
    g.add_argument("--span", type=numbers(0, 360, lo_open=True), default=None, metavar="S[,S]",
                   help="distance from neutral that gives full action (roll: degrees, default 45; "
                   "position, height: default 0.25; openness: default 0.4)")
    g.add_argument("--calibrate", type=SECONDS, default=None, metavar="SECONDS",
                   help="calibrate neutral and span from the first SECONDS of hand frames")
    g.add_argument("--dead-zone", type=numbers(0, 1, hi_open=True), default=(0.05,), metavar="D[,D]",
                   help="zero band, 0..1 (default 0.05)")
    g.add_argument("--gain", type=numbers(0, 100, lo_open=True), default=(1.0,), metavar="G[,G]",
                   help="multiplies the value (default 1)")
    g.add_argument("--min-cutoff", type=numbers(0, None, lo_open=True), default=None, metavar="HZ[,HZ]",
                   help="One Euro min cutoff, Hz (default 1.0)")
    g.add_argument("--beta", type=numbers(0, 1000), default=None, metavar="B[,B]",
                   help="One Euro beta (default 2.0 roll and openness, 3.0 position and height)")


def _axis(values: tuple[float, ...] | None, i: int, flag: str, axes: int) -> float | None:
    """Axis i's value of a flag given once (both axes) or per axis."""
    if values is None:
        return None
    if len(values) > axes:
        raise UserError(f"{flag} takes one number here (two, A,B, only for a two-axis mapping)")
    return values[min(i, len(values) - 1)]


def _one_axis(args: argparse.Namespace, feature: str, i: int, axes: int) -> MapperConfig:
    """The MapperConfig of one axis (`feature`), the i-th of `axes`."""
    neutral = _axis(args.neutral, i, "--neutral", axes)
    span = _axis(args.span, i, "--span", axes)
    calibration = None
    if neutral is not None or span is not None:
        base = MapperConfig(mapping=feature).resolved_calibration
        to_unit = math.radians if MAPPINGS[feature].angle else float
        neutral = base.neutral if neutral is None else to_unit(neutral)
        span = base.span if span is None else to_unit(span)
        try:
            calibration = Calibration(neutral=neutral, span=span)
        except ValueError:
            raise UserError("--span must be a positive number (and --neutral finite)") from None
    return MapperConfig(mapping=feature, calibration=calibration,
                        dead_zone=_axis(args.dead_zone, i, "--dead-zone", axes),
                        gain=_axis(args.gain, i, "--gain", axes),
                        min_cutoff=_axis(args.min_cutoff, i, "--min-cutoff", axes),
                        beta=_axis(args.beta, i, "--beta", axes))


def mapper_config(args: argparse.Namespace, default_mapping: str) -> MapperConfig | TwoAxisConfig:
    """The MapperConfig (or, for a two-axis mapping, TwoAxisConfig) the flags ask for (UserError
    on a bad value)."""
    mapping = args.mapping or default_mapping
    if mapping in PAIRS:
        first, second = (_one_axis(args, f, i, 2) for i, f in enumerate(PAIRS[mapping].axes))
        return TwoAxisConfig(mapping, (first, second))
    return _one_axis(args, mapping, 0, 1)



def hand_options(args: argparse.Namespace, env: str) -> HandOptions:
    """The hand's options (mapping, mapper, seconds to calibrate) for `env`, as play and replay take them."""
    return HandOptions(args.mapping, mapper_config(args, get_spec(env).default_mapping), args.calibrate)
