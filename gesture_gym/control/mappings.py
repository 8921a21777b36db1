"""The gesture mappings, by name: the feature a hand gives, its default calibration and span floor,
its filter, the on-screen tip (an angle is shown in degrees). A two-axis mapping names two of them.

A new mapping is one `Mapping(...)` (its feature a function of the landmarks) and one
`register(...)` of it, here or in a module of its own.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from gesture_gym.control import geometry


@dataclass(frozen=True)
class Mapping:
    """A one-value mapping: value = (feature - neutral) / span, then a One Euro filter."""

    name: str
    feature: Callable[[np.ndarray, float], float]  # (landmarks, the image's width / height) -> raw
    neutral: float  # the default calibration: the feature that gives zero action...
    span: float  # ... and how far from it gives full action
    min_span: float  # the smallest span a calibration gives (a still hand must not give a huge gain)
    min_cutoff: float  # One Euro, Hz
    beta: float  # One Euro
    tip: str  # how a hand drives, on screen
    angle: bool = False  # an angle: followed continuously past +/-pi, given in degrees on the CLI
    neutral_name: str = "centre"  # what the neutral is called when a calibration is reported
    how: str = "move your hand fully left and right"  # the calibration prompt
    steer_sign: float | None = None  # as a two-axis mapping's steering axis: its sign (None: cannot)
    halves: bool = False  # a left-right position: with two players, each calibrated to their half

    def describe(self, neutral: float, span: float) -> str:
        """A calibration as a person reads it: 'upright at +3 deg, full at +/-45 deg'."""
        if self.angle:
            return f"upright at {math.degrees(neutral):+.0f} deg, full at +/-{math.degrees(span):.0f} deg"
        return f"{self.neutral_name} at {neutral:.2f}, full at +/-{span:.2f}"


@dataclass(frozen=True)
class Pair:
    """A two-value mapping: the steering axis' mapping, then the lifting one's."""

    name: str
    axes: tuple[str, str]
    tip: str


MAPPINGS: dict[str, Mapping] = {}
PAIRS: dict[str, Pair] = {}


def register(mapping: Mapping | Pair) -> Mapping | Pair:
    """Add (or replace) a one- or two-value mapping under its name; returns it."""
    (PAIRS if isinstance(mapping, Pair) else MAPPINGS)[mapping.name] = mapping
    return mapping


def get(name: str) -> Mapping:
    """The one-value mapping called `name` (ValueError listing the choices)."""
    if name not in MAPPINGS:
        raise ValueError(f"unknown mapping {name!r}: choose one of {', '.join(MAPPINGS)}")
    return MAPPINGS[name]


def tip(name: str) -> str:
    """How a hand drives with the one- or two-value mapping called `name`."""
    return PAIRS[name].tip if name in PAIRS else get(name).tip


# Default calibrations, from the recorded traces in ../shared/media (manifest.json, traces/*.json):
# - roll: upright is neutral; full torque at 45 degrees. one_hand_roll.mp4 rolls from its rest pose
#   (-5..-10 degrees) to -75..-85 degrees, so a deliberate roll is ~70 degrees and 45 leaves room;
#   a "still" hand wanders by about +/-6 degrees (one_hand_steady.mp4, 15..28 degrees outside its
#   tilt), which stays under 0.15 of the range.
# - position: the image's centre is neutral; full action at a quarter of the width either side.
#   one_hand_sweep.mp4 sweeps 0.42 of the width (wrist x p05..p95), so +/-0.25 is the whole of a
#   comfortable sweep without reaching the frame's edges, where the tracker loses the hand.
# - height (1 - palm centre y): the picture's middle is neutral, full action a quarter of the
#   height above or below it, as for position; the sweep clip's wrist rises and falls over 0.38-0.94.
# - openness (0 fist .. 1 open palm, geometry.openness): half-open is neutral, full action at 0.1
#   (closed) and 0.9 (open): on the clips a fist reads 0-0.2 (p05 0.2 on one_hand_open_close.mp4,
#   0 on one_hand_roll.mp4 and two_hands.mp4) and an open palm 0.9-1.
# Span floors: above the half-range of a still hand over 3 s (one_hand_steady.mp4: roll ~6 degrees,
# x ~0.02).
# Filters, for the normalised value with the default spans, measured on the recorded traces by
# bench/filter_tune.py and tuned as the paper says. With beta 0, min_cutoff 1 Hz cuts the still
# hand's frame-to-frame jitter (one_hand_steady.mp4) from 0.014 to 0.005, a tenth of the default
# dead zone, but lags fast moves by 114 ms (roll) / 145 ms (position). Raising beta until the lag
# is about half a frame: roll beta 2 -> jitter 0.0065, lag 16 ms on one_hand_roll.mp4; position
# beta 3 -> jitter 0.0088, lag 20 ms on one_hand_sweep.mp4.
for _m in (
    Mapping("roll", geometry.roll, 0.0, math.radians(45.0), math.radians(20.0), 1.0, 2.0,
            "Turn your hand like a knob", angle=True, how="roll your hand fully left and right",
            steer_sign=-1.0),  # roll is counter-clockwise positive on its own
    # palm centre x (mirrored image: right is +)
    Mapping("position", lambda lm, aspect: float(geometry.palm_centre(lm)[0]), 0.5, 0.25, 0.08, 1.0, 3.0,
            "Move your hand left and right", steer_sign=1.0, halves=True),
    # 1 - palm centre y (up is +)
    Mapping("height", lambda lm, aspect: geometry.height(lm), 0.5, 0.25, 0.08, 1.0, 3.0,
            "Raise and lower your hand"),
    # 0 fist .. 1 open palm
    Mapping("openness", geometry.openness, 0.5, 0.4, 0.2, 1.0, 2.0, "Open and close your hand",
            neutral_name="half-open"),
    Pair("roll+height", ("roll", "height"), "Lean your hand to steer; raise it to lift"),
    Pair("roll+openness", ("roll", "openness"), "Lean your hand to steer; open it to lift"),
    Pair("position+height", ("position", "height"), "Move your hand: left / right steers, up lifts"),
):
    register(_m)
