"""Static hand gestures from the 21 landmarks, held for a moment before they count: hands-free game
commands (open palm: start / pause, thumbs up: next round / confirm, fist: cancel, pointing up:
recalibrate). Plain arrays in, names out.

Thresholds are from real MediaPipe output on ../shared/media (bench/gestures.py prints them): a
finger's tip-to-wrist over its PIP-to-wrist distance is 1.22-1.39 stretched and 0.50-0.97 curled;
a thumbs-up's tip is 0.87-1.2 palm lengths above every other landmark (a fist's: 0.1-1.3 below).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gesture_gym.control import geometry

GESTURES = ("open_palm", "fist", "thumbs_up", "pointing_up")
COMMANDS = {"open_palm": "pause", "thumbs_up": "confirm", "fist": "cancel", "pointing_up": "calibrate"}
LABELS = {"open_palm": "open palm", "fist": "fist", "thumbs_up": "thumbs up", "pointing_up": "pointing up"}
DOES = {"pause": "start / pause", "confirm": "next / OK", "cancel": "cancel", "calibrate": "calibrate"}

TIPS, PIPS = (8, 12, 16, 20), (6, 10, 14, 18)
THUMB_TIP, THUMB_MCP, INDEX_TIP = 4, 2, 8
STRETCHED, CURLED = 1.1, 1.0  # finger tip/PIP distance ratio from the wrist
THUMB_OUT = 0.5  # an open palm's thumb tip is this many palm lengths from the index knuckle
ABOVE = 0.4  # thumbs-up / pointing: the tip stands this many palm lengths above the rest
UPRIGHT = math.radians(40.0)  # an open palm or a pointing hand counts only this near upright


def _fingers(xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Per finger (index .. pinky) tip/PIP distance ratio from the wrist, and the palm length."""
    wrist = xy[geometry.WRIST]
    palm = float(np.linalg.norm(xy[list(geometry.MCPS)] - wrist, axis=1).mean())
    tips = np.linalg.norm(xy[list(TIPS)] - wrist, axis=1)
    pips = np.linalg.norm(xy[list(PIPS)] - wrist, axis=1)
    return tips / np.maximum(pips, 1e-9), palm


def _above(xy: np.ndarray, point: int, skip: tuple[int, ...], palm: float) -> float:
    """How far (palm lengths) landmark `point` stands above every landmark but `skip` (y down)."""
    rest = [i for i in range(21) if i not in skip]
    return float((xy[rest, 1].min() - xy[point, 1]) / palm)


def classify(landmarks: np.ndarray, aspect: float = 1.0) -> str | None:
    """The gesture a hand makes (one of GESTURES), or None when it makes none of them clearly."""
    xy = geometry._xy(landmarks, aspect)
    if not np.all(np.isfinite(xy)):
        return None
    ratio, palm = _fingers(xy)
    if palm <= 1e-6:
        return None
    stretched, curled = ratio > STRETCHED, ratio < CURLED
    upright = abs(geometry.roll(landmarks, aspect)) <= UPRIGHT
    if stretched.all():
        thumb_out = np.linalg.norm(xy[THUMB_TIP] - xy[geometry.INDEX_MCP]) / palm
        return "open_palm" if thumb_out > THUMB_OUT and upright else None
    if curled.all():
        thumb = xy[THUMB_TIP] - xy[THUMB_MCP]
        pointing_up = thumb[1] < -abs(thumb[0]) * math.tan(math.radians(30.0))  # within 60 deg of up
        if _above(xy, THUMB_TIP, (1, 2, 3, 4), palm) >= ABOVE and pointing_up:
            return "thumbs_up"
        return "fist" if _above(xy, THUMB_TIP, (1, 2, 3, 4), palm) < 0.0 else None
    if stretched[0] and curled[1:].all() and upright:
        return "pointing_up" if _above(xy, INDEX_TIP, (6, 7, 8), palm) >= ABOVE else None
    return None


@dataclass(frozen=True)
class HoldState:
    """This frame's gesture being held, how far through the hold (0..1), and what fired, if any."""

    gesture: str | None
    progress: float
    fired: str | None = None

    @property
    def command(self) -> str | None:
        """The game command of the gesture that fired this frame (COMMANDS), or None."""
        return COMMANDS.get(self.fired) if self.fired else None


class GestureHold:
    """A gesture counts once it is held `hold` s with the palm kept within `still` palm lengths of
    where it started (a steering hand moves, so it never counts); a frame or two of another reading
    (`grace` s) is forgiven. After it fires it must be let go before it fires again."""

    def __init__(self, hold: float = 1.0, still: float = 0.5, grace: float = 0.15) -> None:
        if not (hold > 0 and still > 0 and grace >= 0):
            raise ValueError("GestureHold needs hold > 0, still > 0 and grace >= 0")
        self.hold, self.still, self.grace = hold, still, grace
        self.reset()

    def reset(self) -> None:
        self._gesture: str | None = None
        self._since = 0.0
        self._seen = 0.0
        self._anchor: np.ndarray | None = None
        self._fired = False

    def update(self, t: float, landmarks: np.ndarray | None, aspect: float = 1.0) -> HoldState:
        """Feed one frame's hand (None without one) at time `t`; the hold's state after it."""
        gesture = classify(landmarks, aspect) if landmarks is not None else None
        if gesture is not None and gesture == self._gesture:
            xy = geometry._xy(landmarks, aspect)
            _, palm = _fingers(xy)
            centre = xy[list(geometry.PALM)].mean(axis=0)
            if np.linalg.norm(centre - self._anchor) / palm > self.still:
                self._start(t, gesture, centre, self._fired)  # moved: start over from here
            self._seen = t
        elif gesture is not None:
            xy = geometry._xy(landmarks, aspect)
            self._start(t, gesture, xy[list(geometry.PALM)].mean(axis=0))
        elif self._gesture is not None and t - self._seen > self.grace:
            self.reset()
        if self._gesture is None:
            return HoldState(None, 0.0)
        progress = min(1.0, (self._seen - self._since) / self.hold)
        if progress >= 1.0 and not self._fired:
            self._fired = True
            return HoldState(self._gesture, 1.0, self._gesture)
        return HoldState(self._gesture, progress)

    def _start(self, t: float, gesture: str, centre: np.ndarray, fired: bool = False) -> None:
        self._gesture, self._since, self._seen, self._anchor = gesture, t, t, centre
        self._fired = fired


def gesture_hand(palms: list[tuple[float, float]], steering: tuple[float, float] | None,
                 playing: bool) -> int | None:
    """Which of the hands seen (their palm centres) may make gestures: between rounds the first
    one; while a round plays only one that is not the steering hand (the hand nearest `steering`,
    its palm centre last frame), so steering never sends a command."""
    if not palms:
        return None
    if not playing:
        return 0
    if steering is None or len(palms) < 2:
        return None
    steer = min(range(len(palms)), key=lambda i: math.dist(palms[i], steering))
    return next(i for i in range(len(palms)) if i != steer)


@dataclass(frozen=True)
class HandsFreeState:
    """A frame's gesture hold (HoldState) and where its hand is (palm centre, normalised picture)."""

    hold: HoldState
    palm: tuple[float, float] | None


class HandsFree:
    """Gestures from a frame's hands under the game's rule: between rounds any hand (the first);
    while a round plays only a hand that is not steering. `steers` = how many hands steer now."""

    def __init__(self, hold: GestureHold | None = None) -> None:
        self.hold = hold or GestureHold()
        self._steering: tuple[float, float] | None = None

    def update(self, t: float, hands: list[np.ndarray], playing: bool, aspect: float = 1.0,
               steers: int = 1) -> HandsFreeState:
        """`hands`: each hand's (21, 3) landmarks this frame."""
        palms = [geometry.palm_centre(h) for h in hands]
        if palms:
            last = self._steering
            self._steering = palms[0] if last is None else min(palms, key=lambda p: math.dist(p, last))
        who = gesture_hand(palms, self._steering, playing) if steers < 2 or not playing else None
        state = self.hold.update(t, None if who is None else hands[who], aspect)
        return HandsFreeState(state, None if who is None else palms[who])

    def reset(self) -> None:
        self.hold.reset()
        self._steering = None
