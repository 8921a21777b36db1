"""Options shared by the two front ends (play and replay): how a hand drives."""

from __future__ import annotations

from dataclasses import dataclass

from gesture_gym.control.mapper import MapperConfig
from gesture_gym.control.two_axis import TwoAxisConfig


@dataclass(frozen=True)
class HandOptions:
    """The mapping (None: the env's default), the mapper's settings, and seconds to calibrate from."""

    mapping: str | None = None
    mapper: MapperConfig | TwoAxisConfig | None = None  # dead zone, gain, neutral and span, filter
    calibrate: float | None = None  # seconds of hand frames to calibrate from when play starts
