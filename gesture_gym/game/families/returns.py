"""Families scored by their return alone, each with the line that says what to do."""

from __future__ import annotations

from gesture_gym.game.families.base import Family

MOUNTAINCAR = Family("mountaincar", goal="Rock the car up to the flag")
ACROBOT = Family("acrobot", goal="Swing the tip above the line")
LUNARLANDER = Family("lunarlander", goal="Land softly between the flags")
BIPEDALWALKER = Family("bipedalwalker", goal="Walk as far as you can")
