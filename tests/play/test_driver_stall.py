"""A camera that stops mid-round: the round pauses and says so, and goes on when frames return; a
tracker that cannot keep up while the frames keep coming: the round goes on and says tracking is slow.

The fakes in these tests (tests/faults.py): a camera-like source replaying real frames of a shared
clip at 30 fps on the wall clock, that goes quiet for a while; and a real MediaPipe tracker made slow
by a sleep before each frame (a slow machine on demand).
"""

from __future__ import annotations

import pygame
import pytest

from gesture_gym.play.driver import LiveOptions, run_live
from gesture_gym.vision.frames import VideoSource
from gesture_gym.vision.model import load_model
from gesture_gym.vision.tracker import HandTracker
from tests.faults import SlowTracker, StallingCamera
from tests.game_kit import options
from tests.mjpeg import MjpegServer
from tests.tracks import clip_path


def test_a_stalled_camera_pauses_the_round_and_it_resumes(media, model_path, tmp_path):
    with VideoSource(clip_path("one_hand_roll.mp4")) as clip:
        frames = [f.rgb for _, f in zip(range(30), clip, strict=False)]
    source = StallingCamera(frames)
    seen: list[tuple[float, bool, int, str]] = []
    report = run_live(
        LiveOptions(game=options(mode="versus", rounds=1, round_seconds=30.0, countdown=0.0),
                    headless=True, seconds=5.0, model=str(model_path),
                    scoreboard=str(tmp_path / "s.sqlite3"), screenshot=str(tmp_path / "stall.png")),
        source=source,
        hook=lambda g, now: seen.append((source.since_start(), g.has("stalled"), g.session.turn.clock.k,
                                         g.phase)),
    )
    events = [e for _, e in report["log"]]
    assert "stalled" in events and "camera back" in events
    during = [k for t, stalled, k, _ in seen if 1.9 <= t <= 2.4]
    assert during and all(stalled for t, stalled, _, _ in seen if 1.9 <= t <= 2.4)
    assert max(during) - min(during) <= 1  # the simulation stood still
    after = [k for t, stalled, k, _ in seen if t >= 3.0]
    assert after and not seen[-1][1] and after[-1] - after[0] >= 10  # and went on
    before = [k for t, _, k, _ in seen if 0.2 <= t <= 0.9]
    assert before[-1] > before[0]
    assert all(phase == "playing" for *_, phase in seen)  # paused inside the round, never ended it
    assert (tmp_path / "stall.png").is_file()
    stalls = [s for s in report["machine"]["stalls"] if s["reason"] == "no frames"]
    assert len(stalls) == 1  # (a busy machine may also have tracked slowly: that is said apart)
    assert 0.8 <= stalls[0]["seconds"] <= 2.0  # the quiet spell was 1.5 s, seen after 0.4-0.6 s


def test_slow_tracking_while_frames_come_says_so_and_the_round_goes_on(media, model_path, tmp_path):
    with VideoSource(clip_path("one_hand_roll.mp4")) as clip:
        frames = [f.rgb for _, f in zip(range(30), clip, strict=False)]
    source = StallingCamera(frames, quiet=(99.0, 99.0))  # the frames never stop
    tracker = SlowTracker(HandTracker(load_model(str(model_path))), delay=0.8)  # about 1 fps
    seen: list[tuple[float, bool, bool, int]] = []
    report = run_live(
        LiveOptions(game=options(mode="versus", rounds=1, round_seconds=30.0, countdown=0.0),
                    headless=True, seconds=5.0, scoreboard=str(tmp_path / "s.sqlite3"),
                    screenshot=str(tmp_path / "slow.png")),
        source=source, tracker=tracker,
        hook=lambda g, now: seen.append((now, g.has("stalled"), g.has("tracking_slow"),
                                         g.session.turn.clock.k)),
    )
    events = [e for _, e in report["log"]]
    assert "tracking slow" in events and "stalled" not in events  # never "camera stopped"
    assert not any(stalled for _, stalled, _, _ in seen)
    late = [(slow, k) for now, _, slow, k in seen if now >= 2.5]
    assert late and all(slow for slow, _ in late)
    assert late[-1][1] - late[0][1] >= 40  # the round went on: 2.5 s of 0.05 s steps
    machine = report["machine"]
    assert [s["reason"] for s in machine["stalls"]] == ["tracking slow"]
    assert machine["tracking_fps"]["median"] < 2.0 and machine["first_frame_s"] is not None
    assert machine["first_frame_s"] >= machine["loop_started_s"] > 0
    shot = pygame.image.load(str(tmp_path / "slow.png"))
    assert shot.get_size() == (1280, 720)


@pytest.fixture(autouse=True)
def _quit():
    yield
    pygame.quit()


def test_while_t_trains_a_phone_stream_is_not_read_and_the_round_after_is_live(
        media, model_path, tmp_path) -> None:
    """T on a phone's stream: once the agent learns the camera reads nothing (the server writes no
    frames to it), nothing is taken for a stalled camera, and after T the frames flow again."""
    server = MjpegServer(clip_path("one_hand_roll.mp4")).start()
    marks: dict[str, float] = {}
    served: dict[str, int] = {}

    def hook(app, now: float) -> None:
        runs = app.trainings
        if runs and "t" not in marks and now > 1.5:
            marks["t"] = now
        if "t" in marks and "during" not in served and now >= marks["t"] + 1.0 and not runs[0].run.ended:
            served["during"], marks["during"] = server.served, now
        if runs and runs[0].run.ended and "ended" not in marks:
            marks["ended"] = now
            served["ended"] = server.served
        if "ended" in marks and now >= marks["ended"] + 3.0 and "quit" not in marks:
            marks["quit"] = now
            served["after"] = server.served
            pygame.event.post(pygame.event.Event(pygame.QUIT))

    try:
        report = run_live(LiveOptions(
            game=options(env="pendulum", mode="versus", rounds=1, round_seconds=30.0, countdown=0.0),
            camera=server.url, headless=True, seconds=240.0, model=str(model_path), press=("t@1",),
            scoreboard=str(tmp_path / "s.sqlite3")), hook=hook)
    finally:
        server.stop()
    assert "quit" in marks, marks  # T ended and the game went on for 3 s
    (t,) = report["machine"]["training"]
    assert t["competent"], t
    assert 0 < t["cpu_s"] <= t["wall_s"] * 1.05 and t["window_cpu_s"] >= 0  # one thread, a CPU at most
    if "during" in served:  # T took over a second: the stream was closed meanwhile
        assert served["ended"] - served["during"] <= 3  # a frame or two in flight, then none
    assert served["after"] - served["ended"] >= 20  # the stream opened afresh: 30 a second again
    assert not [s for s in report["machine"]["stalls"] if s["reason"] == "no frames"]
    assert "stalled" not in [e for _, e in report["log"]]
