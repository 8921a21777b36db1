"""Tests of gesture_gym/play/script.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import pytest

from gesture_gym.errors import UserError
from gesture_gym.play.script import parse_press

# Hardening: #30 class 9: numbers refused in one line before any
# work: --press at nan, inf or 1e999 seconds, a held key let go before it is pressed, ladder --pick levels
# that do not rise, a --budget too short to train anything (and no 'best validation nan' when nothing was
# validated).


@pytest.mark.hardening
@pytest.mark.parametrize("item", ["h@nan", "h@inf", "h@1e999", "right@1-nan", "h@-1", "h@100000",
                                  "right@3-1", "type:Ada@inf"])
def test_a_press_at_a_time_that_is_no_time_is_refused(item: str) -> None:
    with pytest.raises(UserError, match="--press"):
        parse_press(item)


@pytest.mark.hardening
def test_good_presses_parse() -> None:
    assert parse_press("h@2.5") == ("h", 2.5, None)
    assert parse_press("right@1-3") == ("right", 1.0, 3.0)
    assert parse_press("type:Ada@9") == ("type:Ada", 9.0, None)
