"""Sound in the game: cues from the session's events, M mutes, --mute, and `--video demo`."""

from __future__ import annotations

import numpy as np
import pygame

from gesture_gym.game.plans import AGENT
from gesture_gym.game.scoreboard import Scoreboard
from gesture_gym.game.scoring import Score
from gesture_gym.play import events
from gesture_gym.play.driver import LiveOptions, run_live
from gesture_gym.play.events import Event
from gesture_gym.play.game import GameApp
from gesture_gym.play.sounds import cue
from gesture_gym.resources import demo_clip
from gesture_gym.ui.sound import Sounds
from tests.game_kit import key, options, screen, ticks


def game_with_sound(tmp_path, **opts) -> GameApp:
    screen()
    opts.setdefault("banner_seconds", 0.2)
    return GameApp(options(**opts), has_camera=False, scoreboard=Scoreboard(tmp_path / "s.sqlite3"),
                   render=False, sounds=Sounds())


def test_each_event_has_its_cue_and_the_agents_moves_are_silent() -> None:
    assert cue(Event(events.COUNTDOWN_TICK, 0, {"left": 3})) == "countdown"
    assert cue(Event(events.PLAY_STARTED, 0)) == "go"
    assert cue(Event(events.TURN_STARTED, 0, {"round": 1, "turn": 1})) is None  # before the countdown
    for kind, name in ((events.SWUNG_UP, "swing_up"), (events.DROPPED, "fall"), (events.FELL, "fall")):
        assert cue(Event(kind, 0, {"owner": "p1"})) == name
        assert cue(Event(kind, 0, {"owner": AGENT})) is None
    assert cue(Event(events.MATCH_OVER, 0, {"winner": "p2"})) == "win"
    assert cue(Event(events.MATCH_OVER, 0, {"winner": AGENT})) == "lose"
    assert cue(Event(events.MATCH_OVER, 0, {"winner": None})) is None


def test_score_counts_swing_ups_and_drops_of_the_pendulum() -> None:
    score = Score.for_env("pendulum", 0.05)
    up, down = np.array([1.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0])  # cos, sin, speed
    for obs in (down, up, up, down, up):
        score.add(obs, -1.0, False)
    assert (score.swing_ups, score.knockdowns) == (2, 1)


def test_a_match_beeps_the_countdown_then_go_and_ends_with_the_sting(tmp_path) -> None:
    game = game_with_sound(tmp_path, env="pendulum", mode="versus", rounds=1, round_seconds=2.0,
                           countdown=3.0)
    ticks(game, 7.0)
    assert game.phase == "results"
    played = game.sounds.played
    assert played[:4] == ["countdown", "countdown", "countdown", "go"]
    assert played[-1] == "lose"  # nobody steered: the agent won
    assert set(played) <= {"countdown", "go", "fall", "swing_up", "lose"}


def test_the_players_pole_falling_is_heard_the_agents_is_not(tmp_path) -> None:
    game = game_with_sound(tmp_path, env="cartpole", mode="versus", rounds=1, round_seconds=3.0,
                           countdown=0.0)
    ticks(game, 3.5, script={0.1: [key(pygame.K_RIGHT)]})  # Right held: the player's pole falls
    falls = [lane["owner"] for turn in game.session.turns_played for lane in turn["lanes"]
             if lane["score"]["falls"]]
    assert falls == ["p1"]
    assert game.sounds.played.count("fall") >= 1


def test_m_mutes_and_unmutes_with_a_word_on_screen(tmp_path) -> None:
    game = game_with_sound(tmp_path, env="pendulum", mode="solo", rounds=1, round_seconds=1.0,
                           countdown=3.0)
    ticks(game, 3.5, script={0.5: [key(pygame.K_m)], 1.5: [key(pygame.K_m)]})
    assert game.sounds.played == ["countdown", "countdown", "go"]  # 3 beeped, 2 muted, then 1 and go
    said = [what for _, what in game.session.log if what.startswith("say:")]
    assert said == ["say: sound off (M)", "say: sound on"]


def test_m_while_typing_a_name_types_it(tmp_path) -> None:
    game = game_with_sound(tmp_path, env="pendulum", mode="solo", rounds=1, round_seconds=0.5,
                           countdown=0.0)
    ticks(game, 1.5, script={1.2: [key(pygame.K_m), pygame.event.Event(pygame.TEXTINPUT, text="m")]})
    assert game.phase == "results" and game.base.typed == "m"
    assert not game.sounds.muted


def test_mute_flag_and_the_demo_clip(tmp_path, model_path) -> None:
    """`play --video demo --mute`: the shipped clip plays (here headless on its clock), silently."""
    seen = {}
    opts = LiveOptions(game=options(env="pendulum", mode="solo", rounds=1, round_seconds=2.0),
                       video=str(demo_clip()), headless=True, seconds=2.5, model=str(model_path),
                       scoreboard=str(tmp_path / "s.sqlite3"), mute=True)
    report = run_live(opts, hook=lambda app, now: seen.setdefault("app", app))
    assert report["source"].endswith("demo_open_close.mp4") and report["clock"] == "video"
    sounds = seen["app"].sounds
    assert sounds.muted and sounds.available and sounds.played == []
    steps = report["turns"][0]["lanes"][0]["steps"] if report["turns"] else []
    assert steps and any(s["hand"] for s in steps)  # the clip's hand drove the pendulum
