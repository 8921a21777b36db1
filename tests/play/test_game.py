"""The game headless: every mode from the shared clips (real MediaPipe tracks), the keyboard and
mouse fallback from posted pygame events, and the video clock reproducing `gesture-gym replay`."""

from __future__ import annotations

import dataclasses
import json
import time

import numpy as np
import pygame
import pytest

from gesture_gym.cli import main
from gesture_gym.game.plans import AGENT
from gesture_gym.play.inputs import Command
from gesture_gym.replay.run import ReplayOptions, run_replay
from gesture_gym.ui import theme
from gesture_gym.ui.text import outcome_headline
from gesture_gym.vision.tracker import HandFrame
from tests.game_kit import drive, key, make_game, screen, ticks
from tests.tracks import track_clip

ROLL = "one_hand_roll.mp4"  # 5.3 s, a hand rolling: Pendulum's knob


@pytest.fixture(autouse=True)
def display():
    screen()
    yield
    if pygame.display.get_init():
        pygame.event.clear()


@pytest.fixture(scope="module")
def roll(media, model_path):
    return track_clip(ROLL, num_hands=1, mirror=True)


@pytest.mark.parametrize(("clip", "env", "draw"), [("one_hand_sweep.mp4", "pendulum", True),
                                                   ("one_hand_appear_disappear.mp4", "cartpole", False)])
def test_headless_video_clock_gives_the_same_steps_as_replay(media, model_path, tmp_path, clip, env, draw):
    replay = run_replay(ReplayOptions(video=str(media / clip), env=env, seed=5, out=str(tmp_path / "r"),
                                      model=str(model_path), write_video=False, progress=False))
    out = tmp_path / "play.json"
    argv = ["play", "--headless", "--video", str(media / clip), "--env", env, "--mode", "solo",
            "--seed", "5", "--rounds", "1", "--round-seconds", "60", "--allow-partial", "--results", str(out),
            "--scoreboard", str(tmp_path / "s.sqlite3"), "--model", str(model_path)]
    if draw:
        argv += ["--screenshot", str(tmp_path / "last.png")]
    assert main(argv) == 0
    report = json.loads(out.read_text())
    assert report["clock"] == "video"
    lane = report["turns"][0]["lanes"][0]
    assert lane["steps"] == replay["steps"]  # t, hand, action, reward, state, episode: all of them
    assert lane["score"]["return"] == pytest.approx(sum(s["reward"] for s in replay["steps"]), abs=1e-3)
    assert lane["episode_seeds"] == [e["seed"] for e in replay["episodes"]]
    if env == "cartpole":
        assert lane["score"]["falls"] == sum(e["terminated"] for e in replay["episodes"]) >= 2
    if draw:
        assert (tmp_path / "last.png").stat().st_size > 10_000


def test_turns_alternate_from_the_same_seed_and_the_results_reach_the_scoreboard(tmp_path, roll):
    game = drive(make_game(tmp_path, mode="turns", rounds=2, round_seconds=0.8, seed=4), roll)
    owners = [t["lanes"][0]["owner"] for t in game.session.turns_played]
    assert owners == ["p1", AGENT, "p1", AGENT]
    assert [t["lanes"][0]["episode_seeds"][0] for t in game.session.turns_played] == [4, 4, 104, 104]
    assert [(t["round"], t["turn"]) for t in game.session.turns_played] == [(1, 1), (1, 2), (2, 1), (2, 2)]
    human = game.session.turns_played[0]["lanes"][0]["steps"]
    assert len(human) == 16 and sum(s["hand"] for s in human) == 16  # 0.8 s of 0.05 s steps, hand seen
    assert len({s["action"][0] for s in human}) > 5  # the rolling hand moves the torque
    assert game.phase == "results" and game.base.naming == ["p1"]
    game.finish(game.session.now)
    rows = game.session.scoreboard.top("pendulum")
    assert len(rows) == 1 and rows[0].name == "Player 1" and rows[0].mode == "turns"
    # who won, from the turns' own returns: each round to the higher return, then the most rounds
    # (a tie in rounds goes to the higher total)
    ret = {(t["round"], t["lanes"][0]["owner"]): t["lanes"][0]["score"]["return"]
           for t in game.session.turns_played}
    wins = {"p1": 0, AGENT: 0}
    for r in (1, 2):
        wins[max(("p1", AGENT), key=lambda o, r=r: ret[(r, o)])] += 1
    total = {o: ret[(1, o)] + ret[(2, o)] for o in wins}
    expected = max(wins, key=lambda o: (wins[o], total[o]))
    out = game.session.match.outcome()
    assert out.winner == expected
    assert rows[0].rounds == 2 and rows[0].result == ("won" if expected == "p1" else "lost")
    who = "Player 1" if expected == "p1" else "Agent"
    assert outcome_headline(out, game.session.match.names).startswith(f"{who} wins")


def test_versus_steps_both_lanes_together_from_one_start(tmp_path, roll):
    game = drive(make_game(tmp_path, mode="versus", rounds=1, round_seconds=3.0, seed=2), roll)
    (turn,) = game.session.turns_played
    human, agent = turn["lanes"]
    assert (human["owner"], agent["owner"]) == ("p1", AGENT)
    assert len(human["steps"]) == len(agent["steps"]) == 60
    assert [s["t"] for s in human["steps"]] == [s["t"] for s in agent["steps"]]
    assert human["episode_seeds"] == agent["episode_seeds"] == [2]
    assert all(s["state"] == AGENT and not s["hand"] for s in agent["steps"])
    assert human["steps"] != agent["steps"]


def test_disturb_adds_the_hands_torque_to_the_agents(tmp_path, roll):
    game = drive(make_game(tmp_path, mode="disturb", rounds=1, round_seconds=4.0), roll)
    lane = game.session.turns_played[0]["lanes"][0]
    applied = np.array([s["action"][0] for s in lane["steps"]])
    own = np.array([d[AGENT][0] for d in lane["driver_actions"]])
    hand = np.array([d["p1"][0] for d in lane["driver_actions"]])
    np.testing.assert_allclose(applied, np.clip(own + hand, -2, 2), atol=1e-5)
    assert np.ptp(hand) > 1.0  # the hand really pushed
    assert lane["owner"] == AGENT


def test_assist_blends_the_hand_and_the_agent(tmp_path, roll):
    game = drive(make_game(tmp_path, mode="assist", rounds=1, round_seconds=4.0, assist_share=0.3), roll)
    lane = game.session.turns_played[0]["lanes"][0]
    applied = np.array([s["action"][0] for s in lane["steps"]])
    own = np.array([d[AGENT][0] for d in lane["driver_actions"]])
    hand = np.array([d["p1"][0] for d in lane["driver_actions"]])
    np.testing.assert_allclose(applied, 0.3 * hand + 0.7 * own, atol=1e-5)
    assert lane["owner"] == "team"


def test_solo_and_watch(tmp_path, roll):
    solo = drive(make_game(tmp_path, mode="solo", rounds=1, round_seconds=2.0), roll)
    assert [lane["owner"] for lane in solo.session.turns_played[0]["lanes"]] == ["p1"]
    watch = drive(make_game(tmp_path / "w", mode="watch", rounds=2, round_seconds=1.0), roll)
    assert [t["lanes"][0]["owner"] for t in watch.session.turns_played] == [AGENT, AGENT]
    assert watch.base.naming == []  # nobody to name
    watch.finish(watch.session.now)
    assert watch.session.scoreboard.count() == 0


def test_two_players_each_drive_with_the_hand_in_their_half(tmp_path, media, model_path):
    (still,) = track_clip("still_two_hands.jpg", num_hands=2, mirror=True)
    assert len(still.hands) == 2
    frames = [HandFrame(k / 30, still.hands, k) for k in range(60)]
    game = drive(make_game(tmp_path, mode="versus", players=2, rounds=1, round_seconds=1.5,
                           env="cartpole", aspect=16 / 9), frames)
    lanes = game.session.turns_played[0]["lanes"]
    assert [lane["owner"] for lane in lanes] == ["p1", "p2", AGENT]
    assert all(s["hand"] for lane in lanes[:2] for s in lane["steps"])
    p1, p2 = (game.session.humans[i].hand for i in (0, 1))
    assert (p1.mapper.calibration.neutral, p2.mapper.calibration.neutral) == (0.25, 0.75)
    # each hand sits left of its own half's centre or right of it: the two players differ
    a1, a2 = (lanes[i]["steps"][-1]["action"][0] for i in (0, 1))
    assert a1 != a2


def test_keys_drive_without_a_camera_and_the_screen_says_keys(tmp_path):
    game = make_game(tmp_path, camera=False, mode="solo", rounds=1, round_seconds=3.0)
    ticks(game, 2.9, script={0.5: [key(pygame.K_RIGHT)], 1.5: [key(pygame.K_RIGHT, False)],
                             2.0: [key(pygame.K_LEFT)]})
    steps = game.session.turn.lanes[0].records
    by_t = {s.t: s.action[0] for s in steps}
    assert by_t[0.25] == 0.0
    assert by_t[1.2] == pytest.approx(2.0)  # held for 0.7 s: the ramp (4 a second) is full
    assert by_t[2.8] == pytest.approx(-2.0)
    assert all(not s.hand for s in steps)
    assert game.session.humans[0].source == "KEYS"
    assert game.presenter.frame().inputs == [("P1", "KEYS", theme.WARN)]  # the chip: keys, in amber


def test_the_mouse_drives_while_its_button_is_held(tmp_path):
    game = make_game(tmp_path, camera=False, mode="solo", rounds=1, round_seconds=3.0)
    down = pygame.event.Event(pygame.MOUSEBUTTONDOWN, button=1, pos=(960, 300))
    up = pygame.event.Event(pygame.MOUSEBUTTONUP, button=1, pos=(960, 300))
    seen = {}
    ticks(game, 2.0, script={0.5: [down], 1.5: [up]},
          hook=lambda g, t: seen.setdefault(round(t, 2), g.session.humans[0].source))
    by_t = {s.t: s.action[0] for s in game.session.turn.lanes[0].records}
    assert by_t[1.0] == pytest.approx((960 / 1280 * 2 - 1) * 2.0, abs=1e-5)
    assert seen[1.0] == "MOUSE" and seen[1.9] == "KEYS"


def test_space_pauses_and_the_simulation_waits(tmp_path):
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=10.0)
    counts = {}
    ticks(game, 4.0, script={1.0: [key(pygame.K_SPACE)], 3.0: [key(pygame.K_SPACE)]},
          hook=lambda g, t: counts.setdefault(round(t, 2), g.session.turn.clock.k))
    assert counts[1.5] == counts[2.9] == 21  # paused at 1.0 s: steps 0..20 taken, none after
    assert game.session.turn.clock.k == 41  # 2 s played: 0-1 s and 3-4 s (the sim goes on from 1.0 s)
    assert [e for _, e in game.session.log if e in ("paused", "resumed")] == ["paused", "resumed"]


def test_r_restarts_the_round_from_its_seed(tmp_path):
    game = make_game(tmp_path, camera=False, mode="versus", rounds=2, round_seconds=10.0, seed=9)
    turns = {}
    ticks(game, 3.0, script={2.0: [key(pygame.K_r)]},
          hook=lambda g, t: turns.setdefault(id(g.session.turn), g.session.turn))
    first, second = turns.values()
    assert second is game.session.turn and game.session.match.plan.round == 1
    assert len(first.lanes[0].records) == 40 and second.clock.k == 21  # 1 s since the restart at 2.0 s
    # the same start and the same (zero) input: the same rewards, step for step
    assert [r.reward for r in second.lanes[0].records] == [r.reward for r in first.lanes[0].records[:21]]
    assert second.lanes[0].arena.episodes[0].seed == 9


def test_slow_motion_slows_the_simulation_for_everyone(tmp_path):
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=10.0, slowmo=0.5)
    ticks(game, 2.0)
    assert [len(lane.records) for lane in game.session.turn.lanes] == [21, 21]  # 1 simulated second
    assert "slow motion 0.5x" in game.presenter.frame().info
    game2 = make_game(tmp_path / "b", camera=False, mode="versus", rounds=1, round_seconds=10.0)
    ticks(game2, 2.0, script={1.0: [key(pygame.K_s)]})  # S: 1x -> 0.75x
    assert game2.session.sim.rate == 0.75
    assert game2.session.turn.clock.k == 21 + 15


def test_tab_switches_env_and_gentle_presets_are_shown(tmp_path):
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1)
    ticks(game, 0.5, script={0.1: [key(pygame.K_TAB)]})
    assert game.session.spec.name == "cartpole" and game.session.turn.lanes[0].arena.env_name == "cartpole"
    game.change_env("cartpole-gentle", game.session.now)
    assert "gentle physics" in game.presenter.frame().info and "(gentle)" in game.presenter.frame().env_title
    assert game.session.turn.lanes[0].arena.env.unwrapped.length == 1.5


def test_help_pauses_f3_shows_debug_esc_quits(tmp_path):
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=10.0)
    ticks(game, 3.0, script={1.0: [key(pygame.K_h)], 2.0: [key(pygame.K_h), key(pygame.K_F3)],
                             2.5: [key(pygame.K_ESCAPE)]})
    assert game.session.now == 2.5  # Esc ended the loop
    assert game.has("debug") and not game.has("help")
    assert game.session.turn.clock.k == 21 + 10  # 1 s before help, 0.5 s after
    assert any("capture->action" in line for line in game.presenter.debug_lines())


def test_names_are_typed_on_the_results_screen(tmp_path):
    game = make_game(tmp_path, camera=False, mode="solo", rounds=1, round_seconds=1.0)
    typed = [pygame.event.Event(pygame.TEXTINPUT, text=c) for c in "Adx"]
    ticks(game, 3.0, script={1.6: typed, 1.7: [key(pygame.K_BACKSPACE)],
                             1.8: [pygame.event.Event(pygame.TEXTINPUT, text="a")],
                             1.9: [key(pygame.K_RETURN)]})
    assert game.phase == "scoreboard"
    (row,) = game.session.scoreboard.top("pendulum")
    assert row.name == "Ada" and row.mode == "solo"
    assert game.session.board_highlight == {0}
    ticks_before = len(game.session.turns_played)
    game.command(Command.RESTART, game.session.now)  # R on the scoreboard: a new match
    assert game.phase == "playing" and game.session.match.results == [] and ticks_before == 1


def test_calibration_from_the_hand(tmp_path, roll):
    game = make_game(tmp_path, mode="solo", rounds=1, round_seconds=20.0)
    drive(game, roll, script={0.5: [key(pygame.K_c)]})
    events = [e for _, e in game.session.log]
    assert "calibrating" in events and "calibrated" in events
    cal = game.session.humans[0].hand.mapper.calibration
    assert np.degrees(cal.span) >= 20  # the clip rolls the hand over tens of degrees
    assert game.session.turn.clock.k < 5.3 / 0.05 - 3.0 / 0.05 + 2  # the round waited while calibrating


def test_c_without_a_camera_says_so(tmp_path):
    game = make_game(tmp_path, camera=False, mode="solo")
    ticks(game, 0.5, script={0.1: [key(pygame.K_c)]})
    assert game.toast is not None and "no camera" in game.toast[0]


def test_a_discrete_env_has_no_agent(tmp_path):
    from gesture_gym.errors import UserError

    with pytest.raises(UserError, match="no agent"):
        make_game(tmp_path, camera=False, mode="versus", env="cartpole-discrete")
    game = make_game(tmp_path, camera=False, mode="solo", env="cartpole-discrete", round_seconds=1.0)
    ticks(game, 0.5, script={0.1: [key(pygame.K_RIGHT)]})
    assert {s.action[0] for s in game.session.turn.lanes[0].records} <= {0.0, 1.0}


def test_bad_play_arguments_give_one_line(capsys, tmp_path):
    assert main(["play", "--headless", "--video", str(tmp_path / "missing.mp4")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not found" in err[0]
    assert main(["play", "--headless", "--size", "12x7"]) == 2
    assert main(["play", "--headless", "--slowmo", "3", "--seconds", "0.1",
                 "--scoreboard", str(tmp_path / "s.sqlite3")]) == 2
    assert "slow motion" in capsys.readouterr().err


def test_gauges_show_human_and_agent_on_one_scale(tmp_path, roll):
    game = make_game(tmp_path, mode="disturb", rounds=1, round_seconds=3.0)
    drive(game, roll[:40])
    labels = [g.label for g in game.presenter.gauges.views()]
    assert labels[0].startswith("PLAYER 1") and labels[1] == "AGENT" and labels[2].startswith("APPLIED")
    lane = game.session.turn.lanes[0]
    values = [g.value for g in game.presenter.gauges.views()]
    assert values[1] == pytest.approx(lane.limits.value(lane.last[AGENT]))
    assert values[2] == pytest.approx(lane.limits.value(lane.applied))
    assert lane.limits.value(lane.applied) == pytest.approx(
        np.clip(lane.limits.value(lane.last["p1"]) + lane.limits.value(lane.last[AGENT]), -1, 1), abs=1e-5)


@pytest.fixture
def class_env(tmp_path, monkeypatch):
    """Pendulum with a chosen competence target, and a data folder of the test's own."""
    from gesture_gym import envs

    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))

    def set_target(target):
        spec = dataclasses.replace(envs.ENVS["pendulum"], competence=target)
        monkeypatch.setitem(envs.ENVS, "pendulum", spec)
    return set_target


def _train_until(game, surf, t, done, limit=120.0):
    end = time.monotonic() + limit
    while not done(game) and time.monotonic() < end:
        game.draw(surf, t)
        time.sleep(0.05)
        t += 0.05
        game.tick(t)
    return t


def test_train_until_competent_then_challenge_from_the_window(tmp_path, class_env):
    from gesture_gym.agents.kept import list_agents
    from gesture_gym.envs import Competence

    class_env(Competence(-5000.0, episodes=1, check_every=1))  # met at the first check
    game = make_game(tmp_path, camera=False, render=True, mode="solo", rounds=1)
    game.start(0.0)
    game.handle(key(pygame.K_t), 0.1)
    assert game.phase == "training"
    surf = pygame.Surface((1280, 720))
    game.draw(surf, 0.1)
    frame = game.presenter.frame()
    assert [lane.title for lane in frame.lanes] == ["AGENT LEARNING", "LEARNING CURVE"]
    assert frame.time_text.startswith("budget ") and "validation mean >= -5000" in frame.info
    assert frame.round_text == "Training" and frame.inputs == []  # no round's clock, no HAND chip lit
    assert not any("nan" in value for _, value in frame.lanes[0].lines)  # before an episode: a dash
    t = _train_until(game, surf, 0.1, lambda g: g.phase != "training")
    opponent = game.session.opponent
    assert opponent.name == "fresh DDPG agent" and "competent after 1 episodes in" in opponent.note
    assert game.session.config.mode == "versus" and game.phase == "playing"  # countdown 0: straight in
    assert [lane.plan.owner for lane in game.session.turn.lanes] == ["p1", AGENT]
    (kept,) = list_agents()
    assert kept.competence == "competent" and kept.name in opponent.note
    game.new_match(t)
    assert game.session.opponent.name == "fresh DDPG agent"  # kept for the next match on this env


def test_out_of_budget_says_so_and_offers_train_on_or_the_shipped_agent(tmp_path, class_env):
    from gesture_gym.agents.kept import list_agents
    from gesture_gym.envs import Competence

    class_env(Competence(1.0, episodes=1, check_every=1))  # Pendulum's return is never positive
    game = make_game(tmp_path, camera=False, render=True, mode="solo", rounds=1, train_budget=2.0)
    game.start(0.0)
    game.handle(key(pygame.K_t), 0.1)
    surf = pygame.Surface((1280, 720))
    t = _train_until(game, surf, 0.1, lambda g: g.presenter.trainer.out_of_budget)
    run = game.presenter.trainer
    frame = game.presenter.frame()
    assert game.phase == "training" and frame.time_text == "out of time"
    assert "not competent within" in frame.tips[0] and frame.tips[1] == "T: train 2 s more"
    assert frame.lanes[0].badge == "OUT OF TIME"
    title, why, keys, footer = run.out_of_time()  # why it did not fit, and the choices, in words
    assert title.startswith("NOT READY AFTER") and f"trained {run.episodes_done} episodes" in why[0]
    assert "an average of 1 or better over 1 test runs" in why[0] and "busy" in why[1]
    assert [k for k, _ in keys] == ["T", "Enter"] and "--until-competent --env pendulum" in footer
    game.draw(surf, t)
    from gesture_gym.ui import theme

    lanes = pygame.surfarray.pixels3d(surf)[420:, 100:680]  # right of the camera, below the top bar
    rows = np.nonzero(np.all(lanes == np.array(theme.TEXT, np.uint8), axis=-1).any(axis=0))[0]
    del lanes  # the surface stays locked while its pixel array lives
    runs = np.split(rows, np.nonzero(np.diff(rows) > 1)[0] + 1)
    tall = [len(r) for r in runs if len(r) >= 16]  # lines of 28 px type (the old label was about 7 px)
    assert len(tall) >= 5, [len(r) for r in runs]
    spent = run.run.run.elapsed
    game.handle(key(pygame.K_t), t)  # T again: trains on, with a fresh budget
    assert not run.out_of_budget and game.presenter.frame().time_text == "budget 2 of 2 s"
    t = _train_until(game, surf, t + 0.05, lambda g: g.presenter.trainer.out_of_budget)
    assert run.error is None, run.error
    assert run.run.run.elapsed >= spent + 2.0
    game.handle(key(pygame.K_RETURN), t)  # Enter: the shipped agent
    assert game.phase in ("countdown", "playing")
    assert game.session.opponent.name == "DDPG agent"  # the shipped policy, not a silent weak one
    (kept,) = list_agents()
    assert kept.competence == "budget"


@pytest.mark.parametrize("mode", ["solo", "watch", "turns", "versus", "disturb", "assist"])
def test_every_mode_plays_to_its_results_from_the_keyboard(tmp_path, mode):
    game = make_game(tmp_path, camera=False, mode=mode, rounds=2, round_seconds=1.0)
    ticks(game, 6.0, script={0.2: [key(pygame.K_RIGHT)], 0.7: [key(pygame.K_RIGHT, False)]})
    assert game.phase == "results" and game.session.match.finished
    first = game.session.turns_played[0]["lanes"][0]
    if mode != "watch":
        pushed = [s["action"][0] for s in first["steps"] if 0.4 <= s["t"] <= 0.7]
        if mode in ("disturb", "assist"):
            pushed = [d["p1"][0] for d, s in zip(first["driver_actions"], first["steps"], strict=True)
                      if 0.4 <= s["t"] <= 0.7]
        assert pushed and min(pushed) > 0.5  # Right held: a positive torque
        assert game.session.humans[0].source == "KEYS"
    game.finish(game.session.now)
    assert game.session.scoreboard.count() == (0 if mode == "watch" else 1)
    headline = outcome_headline(game.session.match.outcome(), game.session.match.names)
    assert headline and "\n" not in headline
    if mode in ("turns", "versus"):  # a contest: the headline names who won, or says it was a draw
        assert headline.startswith(("Player 1 wins", "Agent wins", "A draw")), headline
