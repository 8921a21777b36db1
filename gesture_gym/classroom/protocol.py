"""What a browser may send the class server, checked before anything uses it (pure, no web stack).

A student's page sends JSON text: first a join, then hand frames of landmarks only (never a picture).
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass

import numpy as np

MAX_BYTES = 8192  # a hand frame of two hands is about 2.7 kB of JSON
MAX_HANDS = 2
POINTS = 21  # MediaPipe's hand landmarks
RATE_PER_S = 60.0  # hand frames a second a page may send on average (a camera gives 30)
BURST = 90  # and at most this many at once
_NUMBERS = {int, float}
NAME_RE = re.compile(r"^[\w .'-]{1,24}$")


class Refused(ValueError):
    """A message the server will not take; its text is what the page is told."""


@dataclass(frozen=True)
class Join:
    code: str
    name: str
    token: str | None  # the lane's secret from an earlier join (a rejoin), or None
    aspect: float  # the camera picture's width / height


@dataclass(frozen=True)
class HandMsg:
    t: float  # the page's capture time, seconds
    landmarks: np.ndarray | None  # the first hand's (21, 3) points, None without a hand


def _load(text: str | bytes) -> dict:
    if len(text) > MAX_BYTES:
        raise Refused(f"message too long ({len(text)} bytes, at most {MAX_BYTES})")
    try:
        msg = json.loads(text)
    except (ValueError, UnicodeDecodeError):
        raise Refused("message is not JSON") from None
    if not isinstance(msg, dict):
        raise Refused("message must be a JSON object")
    return msg


def _number(value: object, what: str, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise Refused(f"{what} must be a number")
    if not low <= value <= high:
        raise Refused(f"{what} must be between {low} and {high}")
    return float(value)


def parse_join(text: str | bytes) -> Join:
    """The first message of a student's socket, or Refused."""
    msg = _load(text)
    if msg.get("type") != "join":
        raise Refused("the first message must be a join")
    code, name, token = msg.get("code"), msg.get("name"), msg.get("token")
    if not isinstance(code, str) or not isinstance(name, str):
        raise Refused("a join needs a code and a name")
    name = name.strip()
    if not NAME_RE.match(name):
        raise Refused("a name is 1 to 24 letters, digits, spaces or .'-")
    if token is not None and not (isinstance(token, str) and len(token) <= 64):
        raise Refused("bad rejoin token")
    return Join(code.strip().upper(), name, token, _number(msg.get("aspect", 4 / 3), "aspect", 0.2, 5.0))


def parse_hand(text: str | bytes) -> HandMsg:
    """A hand frame: {"type": "hand", "t": s, "hands": [[[x, y, z] x 21], ...]} (0 to 2 hands)."""
    msg = _load(text)
    if msg.get("type") != "hand":
        raise Refused("expected a hand frame")
    t = _number(msg.get("t"), "t", 0.0, 1e7)
    hands = msg.get("hands")
    if not isinstance(hands, list) or len(hands) > MAX_HANDS:
        raise Refused(f"hands must be a list of at most {MAX_HANDS}")
    if not hands:
        return HandMsg(t, None)
    first = hands[0]
    if not (isinstance(first, list) and len(first) == POINTS
            and all(isinstance(p, list) and len(p) == 3 for p in first)):
        raise Refused(f"a hand is {POINTS} points of 3 numbers")
    flat = [v for p in first for v in p]
    if not {type(v) for v in flat} <= _NUMBERS:  # no strings, lists, None or booleans
        raise Refused("a landmark must be a number")
    try:
        out = np.array(first, dtype=np.float64)  # checked as a whole: one by one cost a lot
    except OverflowError:  # an integer of hundreds of digits
        out = np.full((POINTS, 3), np.inf)
    if not (np.all(np.isfinite(out)) and np.all(np.abs(out) <= 10.0)):
        raise Refused("a landmark must be a number between -10.0 and 10.0")
    out = out.astype(np.float32)
    out.flags.writeable = False
    return HandMsg(t, out)


class RateLimit:
    """A token bucket: `allow(now)` is False once a sender goes past RATE_PER_S on average or BURST."""

    def __init__(self, rate: float = RATE_PER_S, burst: int = BURST) -> None:
        self.rate, self.burst = rate, float(burst)
        self.tokens = float(burst)
        self.last: float | None = None

    def allow(self, now: float) -> bool:
        if self.last is not None:
            self.tokens = min(self.burst, self.tokens + (now - self.last) * self.rate)
        self.last = now
        if self.tokens < 1.0:
            return False
        self.tokens -= 1.0
        return True
