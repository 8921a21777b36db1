"""The people at the table and what the window measures while they play."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field, replace

from gesture_gym.control import mappings
from gesture_gym.control.calibration import Calibration
from gesture_gym.control.two_axis import is_two_axis
from gesture_gym.envs import EnvSpec
from gesture_gym.game.controllers import Decision, HandController, KeyController, config_for
from gesture_gym.play.options import GameOptions


@dataclass
class Human:
    """A person at the table: their hand controller, their keys, and what drives now."""

    id: str
    hand: HandController | None
    keys: KeyController
    source: str = "KEYS"  # HAND | KEYS | MOUSE
    decision: Decision | None = None
    calibrating: bool = False  # their hand controller measures their range now

    @classmethod
    def of(cls, hid: str, spec: EnvSpec, space, opts: GameOptions, aspect: float, players: int,
           has_camera: bool, switched: bool) -> Human:
        """Player `hid` of `players` on `spec`: a hand controller on the mapping asked (the env's own
        where the env was `switched` from a two-axis one) if there is a camera, and keys always."""
        hand = None
        if has_camera:
            mapping = opts.hand.mapping or spec.default_mapping
            if is_two_axis(mapping) and switched:
                mapping = spec.default_mapping  # Tab from the lander: this env takes one value
            config = config_for(mapping, opts.hand.mapper, aspect)  # the rate limit is the Turn's
            one = mappings.MAPPINGS.get(mapping)
            if players == 2 and one is not None and one.halves:
                centre = 0.25 if hid == "p1" else 0.75  # each player's own half of the picture
                config = replace(config, calibration=Calibration(centre, 0.125))
            hand = HandController(spec, space, mapping, config, aspect=aspect)
        return cls(hid, hand, KeyController(spec, space), "HAND" if hand else "KEYS")


@dataclass
class Metrics:
    """Measured while running, shown by F3: draw fps, tracking fps, capture-to-action latency."""

    draws: deque = field(default_factory=lambda: deque(maxlen=120))
    frames: deque = field(default_factory=lambda: deque(maxlen=120))
    latency_ms: deque = field(default_factory=lambda: deque(maxlen=300))
    all_latency_ms: list = field(default_factory=list)
    all_captured: list = field(default_factory=list)  # each frame's capture time (loop clock)
    steps: deque = field(default_factory=lambda: deque(maxlen=400))
    frames_total: int = 0
    draws_total: int = 0

    @staticmethod
    def rate(times: deque) -> float:
        if len(times) < 2 or times[-1] <= times[0]:
            return 0.0
        return (len(times) - 1) / (times[-1] - times[0])

    def latency(self, captured: float, ms: float) -> None:
        """One frame's capture-to-action latency (measured by the driver on the wall clock)."""
        self.latency_ms.append(ms)
        self.all_latency_ms.append(ms)
        self.all_captured.append(captured)
