"""Tests of gesture_gym/play/fit.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

from pathlib import Path

import pytest

from gesture_gym.game.match import MatchConfig
from gesture_gym.play.fit import fit_to_clip, match_seconds, rounds_filled
from gesture_gym.play.options import GameOptions

# Hardening: #30 class 2: a match the clip cuts short is said before
# it starts, marked partial in the results JSON and the lesson report, and exits 2 unless --allow-partial;
# with no --rounds a clip plays the rounds it fills. Real MediaPipe on the shipped demo clip (cut short here).


def _opts(rounds: int = 3, fit: bool = False, mode: str = "versus", **kw) -> GameOptions:
    return GameOptions(match=MatchConfig(rounds=rounds, mode=mode, **kw), countdown=0.0, fit_rounds=fit)


@pytest.fixture
def _model(model_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GESTURE_GYM_MODEL", str(model_path))


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_match_seconds_counts_turns_banners_and_slow_motion() -> None:
    assert match_seconds(_opts(), 1) == 10.0
    assert match_seconds(_opts(), 2) == 23.0  # a 3 s banner between rounds
    assert match_seconds(_opts(mode="turns"), 1) == 23.0  # two turns a round
    assert match_seconds(_opts(slowmo=0.5), 1) == 20.0
    assert rounds_filled(_opts(), 15.0) == 1 and rounds_filled(_opts(), 36.0) == 3


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_default_rounds_become_the_rounds_the_clip_fills() -> None:
    opts, said = fit_to_clip(_opts(fit=True), 15.0)
    assert opts.match.rounds == 1 and "fills 1 of the default 3 rounds" in said


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_rounds_asked_stay_and_the_cut_is_said_first() -> None:
    opts, said = fit_to_clip(_opts(rounds=2), 15.0)
    assert opts.match.rounds == 2 and "round 2 will be cut short" in said
    opts, said = fit_to_clip(_opts(fit=True), 4.0)  # shorter than one round: the one round is cut
    assert opts.match.rounds == 1 and "round 1 will be cut short" in said
    assert fit_to_clip(_opts(rounds=2), 23.0) == (_opts(rounds=2), "")
    assert fit_to_clip(_opts(), None)[1] == ""  # a container that does not say its length
