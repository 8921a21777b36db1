"""The reaction check (#27): cue, response, false starts, misses; the median kept per player."""

from __future__ import annotations

import json
from pathlib import Path

import pygame
import pytest

from gesture_gym.cli import main
from gesture_gym.control.reaction import EARLY_S, TIMEOUT_S, WAIT_S, ReactionCheck
from gesture_gym.errors import UserError
from gesture_gym.game import reactions
from gesture_gym.play.inputs import Command
from tests.game_kit import key, make_game

FPS = 30.0


def play(check: ReactionCheck, respond_after: float | None, seconds: float = 60.0,
         early_move: bool = False) -> ReactionCheck:
    """Feed frames at FPS: the hand turns `respond_after` s after each cue (None: never)."""
    cue = None
    for k in range(int(seconds * FPS)):
        t = k / FPS
        state = check.state
        if state == "cue" and cue is None:
            cue = check.cue_at
        if state != "cue":
            cue = None
        guessing = early_move and state == "wait" and check.cue_at - t < 0.5
        turning = cue is not None and respond_after is not None and t >= cue + respond_after
        value = 0.9 if guessing or turning else 0.0
        check.update(t, value)
        if check.done:
            break
    return check


def test_each_reaction_is_timed_to_within_a_frame() -> None:
    check = play(ReactionCheck(trials=5, seed=1), 0.25)
    assert check.done and len(check.times_ms) == 5 and check.false_starts == check.missed == 0
    assert all(250 <= t < 250 + 1000 / FPS + 1e-6 for t in check.times_ms)
    assert check.median_ms == sorted(check.times_ms)[2]


def test_the_cues_come_at_random_waits() -> None:
    waits = []
    check = ReactionCheck(trials=4, seed=2)
    for k in range(int(60 * FPS)):
        t = k / FPS
        before = check.state
        check.update(t, 0.9 if before == "cue" and t - check.cue_at > 0.3 else 0.0)
        if before == "rest" and check.state == "wait":
            waits.append(check.cue_at - t)
        if check.done:
            break
    assert check.done and len(waits) == 4
    assert all(WAIT_S[0] <= w <= WAIT_S[1] for w in waits) and len({round(w, 3) for w in waits}) == 4


def test_moving_before_the_cue_or_too_soon_after_it_is_a_false_start() -> None:
    early = play(ReactionCheck(trials=2, seed=3), None, seconds=10.0, early_move=True)
    assert early.false_starts >= 1 and early.times_ms == []
    guess = play(ReactionCheck(trials=2, seed=3), EARLY_S / 3, seconds=30.0)
    assert guess.times_ms == [] and guess.false_starts >= 2


def test_no_response_is_missed_and_the_check_ends() -> None:
    check = play(ReactionCheck(trials=2, seed=4), None, seconds=30.0)
    assert check.done and check.missed == 2 and check.times_ms == [] and check.median_ms is None
    assert TIMEOUT_S < 30.0


def test_the_median_is_kept_per_name(tmp_path: Path) -> None:
    path = tmp_path / "reactions.json"
    reactions.keep("Ann", [300.0, 200.0, 250.0], path=path)
    reactions.keep("Ben", [400.0], false_starts=1, path=path)
    reactions.keep("Ann", [210.0, 230.0, 220.0], path=path)  # measured again: the new one stands
    assert reactions.median_ms("Ann", path) == 220.0 and reactions.median_ms("Ben", path) == 400.0
    assert json.loads(path.read_text())["Ben"]["false_starts"] == 1
    with pytest.raises(UserError, match=r"no reaction kept for 'Cy'.*Ann, Ben.*--reaction"):
        reactions.median_ms("Cy", path)


def test_a_damaged_file_is_refused_in_one_line_and_moved_aside_when_kept(tmp_path: Path) -> None:
    path = tmp_path / "reactions.json"
    path.write_text("{not json")
    with pytest.raises(UserError, match="not a readable reactions file") as err:
        reactions.median_ms("Ann", path)
    assert "\n" not in str(err.value)
    reactions.keep("Ann", [200.0], path=path)
    assert reactions.median_ms("Ann", path) == 200.0
    (aside,) = tmp_path.glob("reactions.json.damaged-*")
    assert aside.read_text() == "{not json"


def _respond_with_keys(game, seconds: float, after: float, fps: float = 30.0) -> None:
    """Tick the window; `after` s after each cue hold Right, let go once the trial is over."""
    held = False
    for k in range(int(seconds * fps)):
        t = k / fps
        scene, events = game.base, []
        cueing = scene.name == "reaction" and scene.check.state == "cue"
        cue = scene.check.cue_at if cueing else None
        if cue is not None and not held and t >= cue + after:
            events, held = [key(pygame.K_RIGHT)], True
        elif cue is None and held:
            events, held = [key(pygame.K_RIGHT, down=False)], False
        game.tick(t, events)
        if game.phase != "reaction" or scene.check.done:
            return


def test_the_window_checks_keeps_and_plays_the_agent_that_late(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    game = make_game(tmp_path, camera=False, mode="versus", names=("Ann",), reaction=True)
    game.start(0.0)
    assert game.phase == "reaction" and game.session.turn is None
    _respond_with_keys(game, 60.0, after=0.2)
    check = game.base.check
    assert check.done and len(check.times_ms) == check.trials
    assert all(200 <= t <= 200 + 1000 / 30 + 1000 for t in check.times_ms)  # + the keys' ramp
    kept = reactions.median_ms("Ann", tmp_path / "data" / reactions.FILE_NAME)
    assert kept == round(check.median_ms, 1)
    view = game.base.view(game)
    assert view.title == f"{kept:.0f} ms" and "Enter: play the agent" in view.footer
    game.command(Command.CONFIRM, 61.0)
    s = game.session
    assert game.phase in ("countdown", "playing") and s.opts.agent_delay_ms == kept
    assert "ms late" in s.opponent.note
    game.command(Command.REACTION, 62.0)  # K: the check again, the turn put away
    assert game.phase == "reaction" and s.turn is None


def test_agent_delay_me_reads_the_kept_reaction_or_says_how(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    (tmp_path / "data").mkdir()
    argv = ["play", "--agent-delay", "me", "--name", "Zed", "--headless", "--seconds", "0.1",
            "--scoreboard", str(tmp_path / "b.sqlite3")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "no reaction kept for 'Zed'" in err and "--reaction" in err and "\n" not in err


def test_a_clip_with_a_known_onset_is_read_back(truth_dir: Path, model_bytes: bytes, tmp_path: Path) -> None:
    """Real frames of the roll truth clip: the hand held level, then from a stated frame turned 40
    degrees (its frame at the sweep's peak); the check, cued before, reads the onset back within a
    camera frame plus the pipeline's measured capture-to-action latency (video clock: the tracker's
    own time does not count, the mapper's smoothing does)."""
    import cv2

    from gesture_gym.control.mapper import GestureMapper, MapperConfig
    from gesture_gym.game.fair import CAPTURE_TO_ACTION_MS
    from gesture_gym.vision.frames import VideoSource
    from gesture_gym.vision.tracker import HandTracker

    info = json.loads((truth_dir / "truth.json").read_text())
    fps, rows = float(info["fps"]), info["frames"]
    peak = max(range(len(rows)), key=lambda k: rows[k]["roll_deg"])
    assert rows[0]["roll_deg"] == 0.0 and rows[peak]["roll_deg"] > 39
    cap = cv2.VideoCapture(str(truth_dir / "roll_sweep.mp4"))
    frames = []
    while len(frames) <= peak and (got := cap.read())[0]:
        frames.append(got[1])
    cap.release()
    onset = 45  # the stated frame: level before it, turned from it on
    clip = tmp_path / "onset.mp4"
    h, w = frames[0].shape[:2]
    out = cv2.VideoWriter(str(clip), cv2.VideoWriter_fourcc(*"mp4v"), fps, (w, h))
    for k in range(onset + 30):
        out.write(frames[0] if k < onset else frames[peak])
    out.release()

    check = ReactionCheck(trials=1, seed=0, wait=(0.5, 0.5))
    with VideoSource(clip) as src, HandTracker(model_bytes) as tracker:
        mapper = GestureMapper(-1.0, 1.0, MapperConfig(mapping="roll", aspect=src.width / src.height))
        for frame in src:
            hf = tracker.track(frame)
            value = mapper.update(frame.t, hf.hands[0].landmarks if hf.hands else None).value
            check.update(frame.t, float(value))
            if check.done:
                break
    assert check.done and check.false_starts == check.missed == 0 and check.cue_at < onset / fps
    truth_ms = 1000.0 * (onset / fps - check.cue_at)
    (read,) = check.times_ms
    print(f"onset read back: {read:.1f} ms, truth {truth_ms:.1f} ms")
    assert truth_ms - 1e-6 <= read <= truth_ms + 1000.0 / fps + CAPTURE_TO_ACTION_MS, (read, truth_ms)


def test_e_toggles_the_agent_seeing_as_late_as_the_kept_reaction(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    game = make_game(tmp_path, camera=False, mode="versus", names=("Ann",))
    game.start(0.0)
    game.command(Command.MY_DELAY, 1.0)  # nothing kept for Ann yet: says how to measure it
    assert game.session.opts.agent_delay_ms == 0.0 and "K measures it" in game.toast[0]
    reactions.keep("Ann", [95.0, 110.0, 104.0])
    game.command(Command.MY_DELAY, 2.0)
    s = game.session
    assert s.opts.agent_delay_ms == 104.0 and "sees 100 ms late" in s.opponent.note
    assert s.opponent.who.id.endswith("@100ms") and "100 ms late" in game.toast[0]
    game.command(Command.MY_DELAY, 3.0)  # E again: the agent sees at once
    assert game.session.opts.agent_delay_ms == 0.0 and "sees" not in game.session.opponent.note
