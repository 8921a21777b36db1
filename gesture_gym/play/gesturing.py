"""Hands-free commands in the window (--gestures): a held gesture gives the command its key gives,
and while it is held a ring fills over the camera picture."""

from __future__ import annotations

from gesture_gym.control.gestures import COMMANDS, DOES, LABELS, HandsFree
from gesture_gym.play.inputs import Command
from gesture_gym.ui.hands_free import RingView
from gesture_gym.vision.tracker import HandFrame


class GestureCommands:
    """The held gestures of one window: `feed` a frame's hands, get the command a finished hold gives."""

    def __init__(self) -> None:
        self.hands_free = HandsFree()
        self.ring: RingView | None = None  # a gesture being held, drawn over the camera picture

    def feed(self, now: float, hf: HandFrame, playing: bool, aspect: float,
             steers: int) -> tuple[str, Command] | None:
        """(the gesture, its command) when a hold finished this frame; while a round plays only a
        hand that does not steer counts (`steers`: hands steering now)."""
        state = self.hands_free.update(now, [h.landmarks for h in hf.hands], playing, aspect, steers)
        hold = state.hold
        self.ring = None
        if hold.gesture is not None and state.palm is not None and hold.progress >= 0.1:
            label = f"{LABELS[hold.gesture]}: {DOES[COMMANDS[hold.gesture]]}"
            self.ring = RingView(*state.palm, hold.progress, label, hold.progress >= 1.0)
        return (hold.fired, Command(hold.command)) if hold.fired else None
