"""#15 in the game and in replay: LunarLander flown by two values from recorded clips, hands-free
gestures from recorded hands, and a phone-style MJPEG stream on loopback as the camera."""

from __future__ import annotations

import time

import numpy as np
import pytest

from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.game.options import HandOptions
from gesture_gym.play.driver import LiveOptions, run_live
from gesture_gym.replay import ReplayOptions, run_replay
from gesture_gym.vision.stream import camera_spec
from tests.game_kit import options
from tests.mjpeg import MjpegServer
from tests.tracks import clip_path

pytest.importorskip("Box2D", reason="LunarLander needs the box2d extra")


def lander_replay(tmp_path, clip: str, mapping: str | None = None, video: bool = False) -> dict:
    return run_replay(ReplayOptions(video=str(clip_path(clip)), env="lunarlander", hand=HandOptions(mapping),
                                    out=str(tmp_path), write_video=video, progress=False))


def hand_actions(steps: list[dict]) -> np.ndarray:
    return np.array([s["action"] for s in steps if s["state"] == "tracking"])


def test_replay_flies_the_lander_by_roll_and_height(media, model_path, tmp_path) -> None:
    r = lander_replay(tmp_path, "one_hand_roll.mp4", video=True)
    assert r["mapping"] == "roll+height"  # the lander's default
    assert [set(c) for c in r["calibration"]] == [{"neutral", "span"}] * 2
    act = hand_actions(r["steps"])
    assert act.shape[1] == 2 and len(act) > 200
    side = act[:, 1]
    # the hand leans from upright to ~80 degrees (rightwards in the mirrored picture), so the side
    # engines sweep from off to full thrust to the right, and back
    assert side.max() > 0.9 and side.min() < 0.2
    assert (tmp_path / "replay.mp4").stat().st_size > 10_000


def test_replay_position_and_height_move_both_engines(media, model_path, tmp_path) -> None:
    r = lander_replay(tmp_path, "one_hand_sweep.mp4", mapping="position+height")
    act = hand_actions(r["steps"])
    assert np.ptp(act[:, 0]) > 1.5  # main engine: the palm rises and falls across the picture
    assert np.ptp(act[:, 1]) > 0.9  # side engines: the palm sweeps left and right


def test_a_two_axis_mapping_on_a_one_value_env_is_one_line(media, model_path, tmp_path, capsys) -> None:
    code = main(["replay", str(clip_path("one_hand_roll.mp4")), "--env", "pendulum", "--mapping",
                 "roll+height", "--out", str(tmp_path), "--no-video"])
    err = capsys.readouterr().err
    assert code == 2 and "two-value action" in err and "Traceback" not in err


@pytest.mark.parametrize("mode", ["solo", "versus", "turns", "disturb", "assist"])
def test_the_game_flies_the_lander_by_hand_in_every_mode(media, model_path, tmp_path, mode) -> None:
    report = run_live(LiveOptions(
        game=options(env="lunarlander", mode=mode, rounds=1, round_seconds=2.0, countdown=0.0),
        video=str(clip_path("one_hand_roll.mp4")), headless=True, clock="video", seconds=2.6,
        model=str(model_path), scoreboard=str(tmp_path / "s.sqlite3"), draw=False))
    lanes = [lane for turn in report["turns"] for lane in turn["lanes"] if "p1" in lane["drivers"]]
    assert lanes
    mine = np.array([d["p1"] for lane in lanes for d in lane["driver_actions"]] or
                    [step["action"] for lane in lanes for step in lane["steps"]])  # p1 alone
    assert mine.shape[1] == 2 and np.ptp(mine[:, 1]) > 0.3  # both engines, the side ones moving
    if mode != "solo":
        assert report["agent"] is not None


def run_gestures(tmp_path, model_path, clip: str, seconds: float, **opts) -> list[tuple[float, str]]:
    report = run_live(LiveOptions(
        game=options(gestures=True, banner_seconds=3.0, **opts), video=str(clip_path(clip)),
        headless=True, clock="video", seconds=seconds, model=str(model_path),
        scoreboard=str(tmp_path / "s.sqlite3"), draw=False))
    return [(t, e) for t, e in report["log"]]


def test_gestures_between_rounds_skip_the_banner_but_never_pause_a_round(media, model_path, tmp_path) -> None:
    log = run_gestures(tmp_path, model_path, "one_hand_roll.mp4", 5.3, env="pendulum", mode="solo",
                       rounds=3, round_seconds=1.0, countdown=0.0)
    events = [e for _, e in log]
    assert "paused" not in events  # the open palm of the steering hand in round 1 is no command
    gestures = [(t, e) for t, e in log if e.startswith("gesture: ")]
    assert [e for _, e in gestures] == ["gesture: open_palm", "gesture: thumbs_up"]
    assert all(log[i + 1][1] == "playing" for i, (_, e) in enumerate(log) if e.startswith("gesture"))
    assert gestures[0][0] < 1.0 + 3.0  # the next round started before its 3 s banner ran out


def test_a_second_hand_pauses_the_round(media, model_path, tmp_path) -> None:
    log = run_gestures(tmp_path, model_path, "two_hands.mp4", 7.5, env="pendulum", mode="solo",
                       rounds=1, round_seconds=20.0, countdown=0.0)
    assert ("gesture: open_palm" in [e for _, e in log]) and "paused" in [e for _, e in log]
    t_gesture = next(t for t, e in log if e == "gesture: open_palm")
    assert 6.0 < t_gesture < 7.5  # two_hands.mp4's held open palms, ~6.9 s


def test_camera_flag_takes_an_index_or_a_url() -> None:
    assert camera_spec("1") == 1 and camera_spec(" http://10.0.0.5:8080/video") == "http://10.0.0.5:8080/video"
    with pytest.raises(UserError, match=r"a camera index .* or a stream URL"):
        camera_spec("phone")


def test_a_phone_stream_drives_a_round_and_survives_a_restart(media, model_path, tmp_path) -> None:
    """A loopback MJPEG server plays a recorded clip; stopped mid-round the game shows the camera
    stopped and holds the round; started again, the round goes on from the same stream URL."""
    server = MjpegServer(clip_path("one_hand_roll.mp4")).start()
    seen: list[tuple[float, bool, int]] = []
    events: dict[str, float] = {}

    def hook(app, now: float) -> None:
        if "stop" not in events and now >= 2.0:
            events["stop"] = now
            server.stop()
        if "start" not in events and now >= 4.5:
            events["start"] = now
            server.start()
        turn = app.session.turn
        seen.append((now, app.has("stalled"), turn.clock.k if turn is not None else 0))

    try:
        report = run_live(LiveOptions(
            game=options(env="pendulum", mode="versus", rounds=1, round_seconds=30.0, countdown=0.0),
            camera=server.url, headless=True, seconds=7.5, model=str(model_path),
            scoreboard=str(tmp_path / "s.sqlite3"), screenshot=str(tmp_path / "stalled.png")),
            hook=hook)
    finally:
        server.stop()
    assert report["source"] == f"camera {server.url}"
    log = [e for _, e in report["log"]]
    assert "stalled" in log and "camera back" in log
    stalled_at = next(t for t, e in report["log"] if e == "stalled")
    back_at = next(t for t, e in report["log"] if e == "camera back")
    assert events["stop"] < stalled_at < events["start"] < back_at < events["start"] + 2.0
    held = [k for t, stalled, k in seen if stalled_at + 0.1 <= t <= events["start"]]
    assert held and max(held) - min(held) <= 1  # the round stood still while the phone was off
    after = [k for t, _, k in seen if t >= back_at + 0.2]
    assert after and after[-1] - after[0] >= 20 and not seen[-1][1]  # and went on
    before = [k for t, _, k in seen if t <= events["stop"]]
    assert before[-1] >= 20  # it was playing from the stream before
    assert time.monotonic() > 0


def test_tab_from_the_lander_to_a_one_value_env_falls_back_to_its_mapping() -> None:
    from gesture_gym.play.session import Session

    s = Session(options(env="lunarlander", mapping="roll+height", mode="solo"), has_camera=True, render=False)
    assert s.humans[0].hand.mapping == "roll+height"
    s.setup("pendulum")
    assert s.humans[0].hand.mapping == "roll"
    with pytest.raises(UserError, match="two-value action"):  # asked for outright: one line
        Session(options(env="pendulum", mapping="roll+height", mode="solo"), has_camera=True, render=False)


def test_a_fist_cancels_calibration_help_and_pause(tmp_path) -> None:
    from gesture_gym.play.inputs import Command
    from tests.game_kit import make_game

    game = make_game(tmp_path, gestures=True, mode="solo")
    game.start(0.0)
    assert game.hands_free is not None
    game.command(Command.CALIBRATE, 0.1)
    assert game.session.calibration.active
    game.command(Command.CANCEL, 0.2)
    assert not game.session.calibration.active
    game.command(Command.HELP, 0.3)
    game.command(Command.CANCEL, 0.4)
    assert not game.has("help")
    game.command(Command.PAUSE, 0.5)
    assert game.has("paused")
    game.command(Command.CANCEL, 0.6)
    assert not game.has("paused")
    assert make_game(tmp_path, gestures=True, camera=False).hands_free is None  # no camera, no gestures
