"""Checked argparse types: every numeric flag is refused at parse time when out of range or not finite.

`integer(lo, hi)` and `number(lo, hi, ...)` make `type=` callables whose errors argparse prints as
one line (exit 2); SEED, COUNT and friends are the ranges the commands share.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

from gesture_gym.agents.settings import range_text

SEED_MAX = 2**31 - 1  # seed + episode index stays a valid seed for numpy, torch and Gymnasium


def integer(lo: int | None = None, hi: int | None = None) -> Callable[[str], int]:
    """An argparse type: a whole number in [lo, hi]."""
    want = range_text(lo, hi, False, False)

    def parse(text: str) -> int:
        try:
            value = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number (give one {want})") \
                from None
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"{text} is out of range: give a whole number {want}")
        return value

    parse.__name__ = "integer"
    return parse


def number(lo: float | None = None, hi: float | None = None, lo_open: bool = False,
           hi_open: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite float in [lo, hi] (an end excluded when `lo_open`/`hi_open`)."""
    want = range_text(lo, hi, lo_open, hi_open)

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number (give one {want})") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text} is not finite: give a number {want}")
        low_bad = lo is not None and (value <= lo if lo_open else value < lo)
        high_bad = hi is not None and (value >= hi if hi_open else value > hi)
        if low_bad or high_bad:
            raise argparse.ArgumentTypeError(f"{text} is out of range: give a number {want}")
        return value

    parse.__name__ = "number"
    return parse


SEED = integer(0, SEED_MAX)
COUNT = integer(1, 10_000_000)  # episodes, rounds, every-N settings: at least one
CAMERA = integer(0, 99)
POSITIVE = number(0, None, lo_open=True)
NON_NEGATIVE = number(0, None)
SECONDS = number(0, 86_400, lo_open=True)  # a duration: above 0, at most a day
FRACTION = number(0, 1)


def numbers(lo: float | None = None, hi: float | None = None, lo_open: bool = False,
            hi_open: bool = False, most: int = 2) -> Callable[[str], tuple[float, ...]]:
    """An argparse type: 'A' or 'A,B' (up to `most` values), each checked as by `number`."""
    one = number(lo, hi, lo_open, hi_open)

    def parse(text: str) -> tuple[float, ...]:
        parts = text.split(",")
        if len(parts) > most:
            raise argparse.ArgumentTypeError(f"{text!r}: one number, or up to {most} as A,B")
        return tuple(one(part) for part in parts)

    parse.__name__ = "numbers"
    return parse


def check_output_file(path: str | None, flag: str, inputs=()) -> None:
    """Before long work: `path` (a file the command writes at its end) can be written, is not special
    and is none of `inputs`, or UserError (the rule of gesture_gym/outputs.py)."""
    from gesture_gym.outputs import check_output

    check_output(path, flag, inputs)


def camera(text: str) -> str:
    """An argparse type: a camera index 0-99 (as text, as the sources take it) or a stream URL."""
    if "://" in text:
        return text
    CAMERA(text)  # a whole number in range, or the one-line refusal
    return str(int(text))
