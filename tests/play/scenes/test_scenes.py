"""The scenes without a window: commands and times in, transitions and who holds the sim clock out."""

from __future__ import annotations

import pytest

from gesture_gym.play import events
from gesture_gym.play.inputs import Command, Text
from gesture_gym.play.scenes import SCENES, Scene, register
from gesture_gym.play.scenes.base import Go
from gesture_gym.play.ticks import SourceState, Tracked
from gesture_gym.vision.tracker import HandFrame
from tests.game_kit import make_game


def run(app, t0: float, t1: float, fps: float = 20.0) -> float:
    """Tick `app` from t0 to t1 (exclusive) at `fps`; returns t1."""
    for k in range(round((t1 - t0) * fps)):
        app.tick(round(t0 + k / fps, 6))
    return t1


def test_every_screen_and_overlay_is_registered():
    assert {"countdown", "playing", "turn_over", "results", "scoreboard", "training", "paused",
            "stalled", "help", "calibrating", "debug", "toast"} <= set(SCENES)


def test_the_countdown_hands_over_to_playing_unless_help_holds_it(tmp_path):
    app = make_game(tmp_path, camera=False, mode="solo", rounds=1, round_seconds=5.0, countdown=1.0)
    app.start(0.0)
    assert app.phase == "countdown" and not app.session.sim.running
    app.command(Command.HELP, 0.5)
    run(app, 0.5, 2.0)
    assert app.phase == "countdown"  # help holds the countdown
    app.command(Command.HELP, 2.0)
    run(app, 2.0, 2.2)
    assert app.phase == "playing" and app.session.sim.running


@pytest.mark.parametrize(("name", "holds"), [("paused", True), ("help", True), ("debug", False)])
def test_what_holds_the_sim_clock_while_playing(tmp_path, name, holds):
    app = make_game(tmp_path, camera=False, mode="solo", rounds=1, round_seconds=10.0)
    app.start(0.0)
    run(app, 0.0, 1.0)
    cmd = {"paused": Command.PAUSE, "help": Command.HELP, "debug": Command.DEBUG}[name]
    app.command(cmd, 1.0)
    assert app.has(name)
    app.tick(1.0)  # the step due at 1.0 s is the last one taken
    k = app.session.turn.clock.k
    run(app, 1.05, 2.0)
    assert app.session.sim.running is not holds
    assert (app.session.turn.clock.k == k) is holds  # held: not one step more


def test_a_quiet_camera_stalls_the_round_and_frames_bring_it_back(tmp_path):
    app = make_game(tmp_path, mode="solo", rounds=1, round_seconds=10.0)
    app.start(0.0)
    for k in range(10):
        app.tick(k / 10, frame=Tracked(None, HandFrame(k / 10, ()), k / 10))
    run(app, 1.0, 2.0)  # no pictures for a second
    assert app.has("stalled") and not app.session.sim.running
    app.tick(2.0, frame=Tracked(None, HandFrame(2.0, ()), 2.0))
    assert not app.has("stalled") and app.session.sim.running
    assert [e for _, e in app.session.log if e in ("stalled", "camera back")] == ["stalled", "camera back"]


def test_the_source_saying_it_stalled_stalls_the_round_though_a_frame_just_came(tmp_path):
    app = make_game(tmp_path, mode="solo", rounds=1, round_seconds=10.0)
    app.start(0.0)
    app.tick(0.1, frame=Tracked(None, HandFrame(0.1, ()), 0.1))
    assert not app.has("stalled")
    app.tick(0.2, source=SourceState(stalled=True))
    assert app.has("stalled") and not app.session.sim.running


def test_calibrating_holds_the_clock_until_it_is_done(tmp_path):
    app = make_game(tmp_path, mode="solo", rounds=1, round_seconds=20.0)
    app.start(0.0)
    app.command(Command.CALIBRATE, 0.0)
    assert app.has("calibrating")
    run(app, 0.0, 1.0)
    assert not app.session.sim.running
    run(app, 1.0, 9.0)  # no hand came: it gives up after its timeout and says so
    assert not app.has("calibrating") and app.session.sim.running
    assert "no hand seen" in app.toast[0]


def test_a_match_runs_through_its_screens_and_emits_events(tmp_path):
    app = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=0.5, countdown=1.0,
                    banner_seconds=5.0)
    seen = []
    app.session.listeners.append(seen.append)
    app.start(0.0)
    t = run(app, 0.0, 1.6)
    assert app.phase == "turn_over"
    app.command(Command.CONFIRM, t)  # Enter skips the banner
    app.tick(t)
    assert app.phase == "results" and app.base.naming == ["p1"]
    app.command(Command.RESTART, t)  # typing a name: R is a letter, not a restart
    for cmd in (Text("Ada"), Command.CONFIRM):
        app.command(cmd, t)
    assert app.phase == "scoreboard" and app.session.match.names["p1"] == "Ada"
    assert app.session.scoreboard.count() == 1
    kinds = [e.kind for e in seen]
    assert kinds[:4] == [events.TURN_STARTED, events.COUNTDOWN_TICK, events.PLAY_STARTED, events.TURN_OVER]
    assert [e.data["left"] for e in seen if e.kind == events.COUNTDOWN_TICK] == [1]
    assert kinds[-1] == events.MATCH_OVER
    assert any(k in kinds for k in (events.ROUND_WON, events.ROUND_LOST, events.ROUND_DRAWN))
    app.command(Command.CONFIRM, t)  # Enter on the scoreboard: a new match
    assert app.phase == "countdown" and app.session.match.results == []


def test_a_new_scene_slots_in_by_name(tmp_path):
    @register
    class Picker(Scene):
        name = "test-picker"

        def command(self, app, cmd, now):
            return app.begin_turn(now) if cmd is Command.CONFIRM else False

    try:
        app = make_game(tmp_path, camera=False, mode="solo", rounds=1)
        app.start(0.0)
        app.apply(Go(SCENES["test-picker"]()), 0.5)
        app.sync_clock(0.5)
        assert app.phase == "test-picker" and app.session.log[-1] == (0.5, "test-picker")
        assert not app.session.sim.running  # only a scene that steps the sim lets the clock run
        app.command(Command.CONFIRM, 0.6)
        assert app.phase == "playing"
    finally:
        SCENES.pop("test-picker")


def test_while_t_trains_the_driver_is_told_to_pause_tracking_and_redraw_slowly(tmp_path):
    app = make_game(tmp_path, mode="versus", rounds=1, round_seconds=10.0)
    app.start(0.0)
    playing = app.tick(0.1)
    assert playing.track and playing.draw_fps is None  # the env's own render rate
    app.command(Command.TRAIN, 0.2)
    try:
        assert app.phase == "training"
        training = app.tick(0.3)
        assert not training.track and training.draw_fps == 2.0
        assert not training.stalled  # no frames while training is no stopped camera
        assert app.trainings == [app.trainer]  # kept for the results' machine record
    finally:
        app.command(Command.RESTART, 0.4)  # R: stop training, play the round
    back = app.tick(0.5)
    assert app.phase == "playing" and back.track and back.draw_fps is None
    (record,) = [run.record() for run in app.trainings]
    assert record["env"] == "pendulum" and record["budget_s"] == 60.0 and record["competent"] is False
