"""The type floor (issue 26): every line a class must read is at least theme.FLOOR_PX tall at 1280x720
(scaled with the window), on every scene and overlay of the real game in every env family, walked by
the real driver on a scripted clock; text below it must be declared decorative by role, with reason."""

from __future__ import annotations

import dataclasses

import pygame
import pytest

from gesture_gym import envs
from gesture_gym.envs import Competence
from gesture_gym.play.driver import LiveOptions, run
from gesture_gym.play.loading import Loading
from gesture_gym.play.scenes.base import SCENES
from gesture_gym.ui import loading as loading_view
from gesture_gym.ui import theme
from gesture_gym.ui.layout import unit
from gesture_gym.vision.tracker import HandFrame
from tests.game_kit import ScriptedClock, key, make_game, screen

FAMILIES = ("pendulum", "cartpole", "mountaincar", "acrobot", "hvac", "cstr", "lunarlander", "bipedalwalker")
# scenes a scripted keyboard cannot reach, walked by their own tests below: a camera that stops
# (test_a_camera_game_calibrates_and_stalls_above_the_floor), a tracker that falls behind
# (test_the_tracking_slow_chip_keeps_the_floor)
FAULTS = {"stalled", "tracking_slow"}


class Posting:
    """Key presses at loop times (the kit's Posting, with letters typed as TEXTINPUT too)."""

    def __init__(self, script: dict[float, list]) -> None:
        self.pending = sorted(script.items(), key=lambda item: item[0])

    def post_due(self, now: float) -> None:
        while self.pending and self.pending[0][0] <= now:
            for event in self.pending.pop(0)[1]:
                pygame.event.post(event)


def typed(letters: str) -> list[pygame.event.Event]:
    return [pygame.event.Event(pygame.TEXTINPUT, text=c) for c in letters]


def press(code: int) -> list[pygame.event.Event]:
    return [key(code), key(code, False)]


class CameraStops(ScriptedClock):
    """Camera frames (no picture) until `stop`, then none: the camera-stopped banner."""

    def __init__(self, seconds: float, stop: float) -> None:
        super().__init__([HandFrame(k / 30, ()) for k in range(int(seconds * 30) + 1)], draw=True)
        self.stop = stop

    def __iter__(self):
        for t, pair in super().__iter__():
            yield t, (pair if t < self.stop else None)


def walk(game, seconds: float, script: dict[float, list], size=(1280, 720),
         wait_training: bool = False, clock: ScriptedClock | None = None) -> dict[str, list[theme.Drawn]]:
    """Drive `game` with `script` for `seconds`, drawing every loop; each drawn line under the names of
    the scenes on the stack when it was drawn."""
    surf = screen(size)
    seen: dict[str, list[theme.Drawn]] = {}
    draw = game.draw

    def recorded_draw(s, now):
        with theme.recording() as drawn:
            draw(s, now)
        for scene in game.stack.layers():
            seen.setdefault(scene.name, []).extend(drawn)

    def hook(app, now):
        if wait_training and app.phase == "training":  # the budget is wall-clock seconds
            import time
            deadline = time.monotonic() + 60
            while not app.presenter.trainer.out_of_budget and time.monotonic() < deadline:
                time.sleep(0.05)

    game.draw = recorded_draw
    frames = (HandFrame(k / 30, ()) for k in range(int(seconds * 30) + 1))
    pygame.event.clear()
    run(game, clock or ScriptedClock(frames, frames=False, draw=True), Posting(script), LiveOptions(), hook)
    assert surf is pygame.display.get_surface()
    return seen


def under_floor(seen: dict[str, list[theme.Drawn]], size=(1280, 720)) -> list[str]:
    floor = theme.FLOOR_PX * unit(size)
    bad = {(name, d.text, d.px) for name, lines in seen.items() for d in lines
           if d.role == "text" and d.px < floor - 1e-9}
    return sorted(f"{name}: {text!r} is {px} px" for name, text, px in bad)


MATCH = {  # one match through every scene a key reaches, on a 2 s round
    0.3: press(pygame.K_h), 0.6: press(pygame.K_h),
    0.8: press(pygame.K_SPACE), 1.0: press(pygame.K_SPACE),
    1.1: press(pygame.K_F3), 1.3: press(pygame.K_F3),
    1.4: press(pygame.K_v), 1.6: press(pygame.K_v),
    1.7: press(pygame.K_l),
    4.5: typed("Ada"), 4.8: press(pygame.K_p), 5.0: press(pygame.K_p),
    5.2: press(pygame.K_RETURN), 5.4: press(pygame.K_RETURN), 5.6: press(pygame.K_k),
}


@pytest.fixture(autouse=True)
def _type_scale():
    yield
    theme.set_type_scale(1.0)


@pytest.mark.parametrize("env", FAMILIES)
def test_every_scene_of_a_match_keeps_the_floor(tmp_path, env) -> None:
    game = make_game(tmp_path, camera=False, env=env, mode="versus", rounds=1, round_seconds=2.0,
                     countdown=0.3, names=("Ada Lovelace-Byron",))
    seen = walk(game, 7.5, MATCH)
    plotted = {"pictures"} if env in ("pendulum", "cartpole", "cstr") else set()  # round plots
    valued = {"value"} if env == "pendulum" else set()  # V: Pendulum's value map
    assert {"countdown", "playing", "help", "paused", "debug", "toast", "results", "scoreboard",
            "reaction", *plotted, *valued} <= set(seen), sorted(seen)
    assert under_floor(seen) == []


@pytest.mark.parametrize("size", [(1920, 1080), (1024, 576)])
def test_the_floor_scales_with_the_window(tmp_path, size) -> None:
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=2.0, countdown=0.3)
    seen = walk(game, 7.5, MATCH, size)
    assert {"playing", "results", "pictures", "scoreboard"} <= set(seen)
    assert under_floor(seen, size) == []


def test_classroom_type_keeps_the_floor_and_hides_the_decorative(tmp_path) -> None:
    theme.set_type_scale(theme.CLASSROOM_SCALE)
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=2.0, countdown=0.3,
                     classroom=True)
    seen = walk(game, 7.5, MATCH)
    assert under_floor(seen) == []
    assert not [d for lines in seen.values() for d in lines if d.role == "info"]  # hidden


@pytest.mark.parametrize("env", FAMILIES)
def test_training_and_out_of_time_keep_the_floor(tmp_path, monkeypatch, env) -> None:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    spec = dataclasses.replace(envs.ENVS[env], competence=Competence(1e9, episodes=1, check_every=1))
    monkeypatch.setitem(envs.ENVS, env, spec)  # never met: the budget runs out
    game = make_game(tmp_path, camera=False, env=env, mode="solo", rounds=1, train_budget=1.0, render=True)
    seen = walk(game, 1.5, {0.2: press(pygame.K_t), 1.0: press(pygame.K_h), 1.2: press(pygame.K_h)},
                wait_training=True)
    assert "training" in seen and game.presenter.trainer.out_of_budget
    assert any(d.text == "OUT OF TIME" for d in seen["training"])
    assert under_floor(seen) == []
    game.presenter.trainer.stop()


def test_a_camera_game_calibrates_and_stalls_above_the_floor(tmp_path) -> None:
    game = make_game(tmp_path, camera=True, mode="versus", rounds=1, round_seconds=6.0)
    seen = walk(game, 4.0, {0.2: press(pygame.K_c)}, clock=CameraStops(4.0, 2.5))
    assert {"calibrating", "stalled"} <= set(seen), sorted(seen)
    assert under_floor(seen) == []


def test_the_tracking_slow_chip_keeps_the_floor(media, model_path, tmp_path) -> None:
    """A real MediaPipe tracker slowed to about 1 fps while a camera's frames keep coming (the kit of
    tests/play/test_driver_stall.py): the "tracking slow" chip is drawn, at or above the floor."""
    from gesture_gym.play.driver import run_live
    from gesture_gym.vision.frames import VideoSource
    from gesture_gym.vision.model import load_model
    from gesture_gym.vision.tracker import HandTracker
    from tests.faults import SlowTracker, StallingCamera
    from tests.game_kit import options
    from tests.tracks import clip_path

    with VideoSource(clip_path("one_hand_roll.mp4")) as clip:
        frames = [f.rgb for _, f in zip(range(30), clip, strict=False)]
    slow: list[bool] = []
    with theme.recording() as drawn:
        report = run_live(
            LiveOptions(game=options(mode="versus", rounds=1, round_seconds=30.0, countdown=0.0),
                        headless=True, seconds=3.5, scoreboard=str(tmp_path / "s.sqlite3")),
            source=StallingCamera(frames, quiet=(99.0, 99.0)),
            tracker=SlowTracker(HandTracker(load_model(str(model_path))), delay=0.8),
            hook=lambda g, now: slow.append(g.has("tracking_slow")))
    assert "tracking slow" in [e for _, e in report["log"]] and any(slow)
    chips = [d for d in drawn if d.text.startswith("tracking slow")]
    assert chips, sorted({d.text for d in drawn})
    assert under_floor({"tracking_slow": drawn}) == []


def test_a_league_of_the_ladder_keeps_the_floor(tmp_path) -> None:
    """`play --mode league` with no --policy: the env's ladder and the hand, through its results."""
    from gesture_gym.cli import main

    with theme.recording() as drawn:
        assert main(["play", "--headless", "--mode", "league", "--rounds", "1", "--round-seconds", "2",
                     "--countdown", "0", "--press", "h@0.5", "--press", "h@0.8", "--seconds", "6.5",
                     "--scoreboard", str(tmp_path / "board.sqlite3")]) == 0
    assert any(d.text == "STANDINGS NOW" for d in drawn) and any(d.text == "KEYS" for d in drawn)
    assert any(d.text == "RESULTS" for d in drawn)
    assert under_floor({"league": drawn}) == []


def test_the_loading_screen_keeps_the_floor() -> None:
    surf = screen()
    steps = Loading(["the camera", "the hand model", "the envs", "the agent"], note="a slow machine")
    steps.took[:2] = [0.4, 1.2]
    steps.current = 2
    with theme.recording() as drawn:
        loading_view.draw_loading(surf, steps.view())
    assert drawn and under_floor({"loading": drawn}) == []


def test_the_next_student_screen_keeps_the_floor(tmp_path) -> None:
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=3.0)
    seen = walk(game, 2.0, {0.3: press(pygame.K_n), 0.6: typed("Bo"), 1.0: press(pygame.K_RETURN)})
    assert {"next_student", "playing"} <= set(seen), sorted(seen)
    assert under_floor(seen) == []


def test_every_scene_is_walked() -> None:
    """A new scene must join a walk above (or FAULTS): the floor holds on what exists."""
    walked = {"countdown", "playing", "turn_over", "help", "paused", "debug", "toast", "results", "pictures",
              "scoreboard", "reaction", "value", "training", "calibrating", "next_student"}
    assert set(SCENES) <= walked | FAULTS, set(SCENES) - walked - FAULTS


def test_the_recorder_sees_a_line_below_the_floor() -> None:
    """The measure itself: a 12-px line is reported, a declared decorative one is not."""
    surf = screen()
    from gesture_gym.ui.panels import text
    with theme.recording() as drawn:
        text(surf, "tiny", 18, theme.TEXT, (0, 0))
        text(surf, "settings", 18, theme.TEXT, (0, 40), role="info")
    assert under_floor({"x": drawn}) == ["x: 'tiny' is 12 px"]
    with pytest.raises(ValueError):
        theme.font(30, role="tiny")
