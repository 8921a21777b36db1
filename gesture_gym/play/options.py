"""The game's options, written once: the match (frozen MatchConfig), the hand, and the window's extras."""

from __future__ import annotations

from dataclasses import dataclass, field

from gesture_gym.game.match import MatchConfig
from gesture_gym.game.options import HandOptions

SLOWMO_STEPS = (1.0, 0.75, 0.5, 0.25)
STALL_AFTER = 0.6  # seconds without a new camera picture before the round pauses
SLOW_TRACKING_FPS = 10.0  # tracked frames a second below which the screen says tracking is slow
CALIBRATE_SECONDS = 3.0
CALIBRATE_TIMEOUT = 8.0  # with the default seconds: how long to wait for a hand to calibrate from


@dataclass(frozen=True)
class GameOptions:
    """What the game needs from the command line (the driver handles sources and windows)."""

    match: MatchConfig = field(default_factory=MatchConfig)
    hand: HandOptions = field(default_factory=HandOptions)
    policy: str | None = None
    league: tuple[str, ...] = ()  # --mode league: the agents' files, in lane order
    countdown: float = 3.0
    names: tuple[str, ...] = ()
    train_budget: float = 60.0  # seconds T may train for before it says it ran out
    banner_seconds: float = 3.0  # how long a round's result shows before the next countdown
    agent_level: int | None = None  # the agent ladder's level (None: the shipped agent)
    agent_delay_ms: float = 0.0  # the agent acts on what it saw this long ago
    results: str | None = None  # the results JSON: each round's pictures are saved beside it
    dataset: str | None = None  # the human lanes' episodes go to this dataset on quitting (datasets/)
    keep_landmarks: str | None = None  # a teacher's setting: keep the hands' landmarks (no picture) here
    mirror: bool = True  # whether the camera picture is mirrored (what a landmarks file records)
    gestures: bool = False  # hands-free commands from held gestures (gesture_gym/control/gestures.py)
    reaction: bool = False  # --reaction: the window opens on the reaction check
    classroom: bool = False  # --classroom: larger type, no info line, the raw return tucked away
    fit_rounds: bool = False  # the rounds were not asked for: on a clip's clock, play those it fills
