"""Calibrating the players' hands in the game (C, --calibrate): each hand controller measures its
player's neutral and range, as replay's --calibrate does; the session says what was measured."""

from __future__ import annotations

from collections.abc import Callable

from gesture_gym.control import mappings
from gesture_gym.control.calibration import Calibration
from gesture_gym.play.options import CALIBRATE_SECONDS, CALIBRATE_TIMEOUT
from gesture_gym.play.players import Human


def _calibrated(feature: str, cal: Calibration) -> str:
    """What a calibration measured, as a person reads it."""
    return mappings.get(feature).describe(cal.neutral, cal.span)


class Calibrations:
    """The calibration of one match's players (the session holds one, made afresh with its humans)."""

    def __init__(self, humans: list[Human], note: Callable[[float, str], None]) -> None:
        self.humans, self.note = humans, note
        self.start = self.timeout = 0.0

    @property
    def active(self) -> bool:
        return any(h.calibrating for h in self.humans)

    def begin(self, now: float, seconds: float = CALIBRATE_SECONDS) -> None:
        """Each player's hand controller measures their neutral and range (as replay's --calibrate)."""
        for h in self.humans:
            h.hand.start_calibration(seconds)
            h.calibrating = True
        self.start = now
        self.timeout = CALIBRATE_TIMEOUT - CALIBRATE_SECONDS + seconds  # the hand may come late
        self.note(now, "calibrating")

    def cancel(self) -> None:
        for h in self.humans:
            h.calibrating = False
            h.hand.calibrator = None

    def due(self, now: float) -> bool:
        return (all(not h.calibrating or h.hand.calibrator is None for h in self.humans)
                or now - self.start > self.timeout)

    def progress(self) -> float:
        cal = [h.hand.calibrator for h in self.humans if h.calibrating and h.hand.calibrator is not None]
        return min(c.progress for c in cal) if cal else 1.0

    def finish(self, now: float) -> list[str]:
        """Apply each player's measured neutral and span; returns what to tell them."""
        msgs = []
        for h in self.humans:
            if not h.calibrating:
                continue
            h.calibrating = False
            result = h.hand.finish_calibration() if h.hand.calibrator is not None else h.hand.calibrated
            if result is None:
                msgs.append(f"{h.id.upper()}: no hand seen, kept the old setting")
                continue
            if isinstance(result, tuple):  # a two-axis mapping: each axis its own
                parts = zip(mappings.PAIRS[h.hand.mapping].axes, result, strict=True)
                msgs.append(f"{h.id.upper()}: " + "; ".join(_calibrated(f, c) for f, c in parts))
            else:
                msgs.append(f"{h.id.upper()}: {_calibrated(h.hand.mapping, result)}")
        self.note(now, "calibrated")
        return msgs
