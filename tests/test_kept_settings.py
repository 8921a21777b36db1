"""Settings kept in the data folder (classroom, landmarks-only): set once, the commands use them, a flag
overrides them for one run."""

from __future__ import annotations

from pathlib import Path

import pytest

from gesture_gym import kept_settings
from gesture_gym.cli import main
from gesture_gym.ui import theme

ASSETS = Path(__file__).resolve().parents[1] / "assets"


@pytest.fixture(autouse=True)
def own_data(tmp_path, monkeypatch):
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    yield
    theme.set_type_scale(1.0)


def _play(demo_clip, model_path, tmp_path, *flags: str) -> float:
    """A one-second headless play; the type scale its window used."""
    theme.set_type_scale(1.0)
    argv = ["play", "--headless", "--video", str(demo_clip), "--env", "pendulum", "--mode", "solo",
            "--rounds", "1", "--round-seconds", "1", "--seconds", "1.5", "--model", str(model_path),
            "--scoreboard", str(tmp_path / "s.sqlite3"), *flags]
    assert main(argv) == 0
    return theme.TYPE_SCALE


def test_a_teacher_sets_classroom_once_and_play_uses_it(demo_clip, model_path, tmp_path, capsys):
    assert _play(demo_clip, model_path, tmp_path) == 1.0  # nothing kept: off
    assert main(["settings", "classroom", "on"]) == 0
    assert "classroom       on" in capsys.readouterr().out
    assert kept_settings.path().is_file() and kept_settings.get("classroom") is True
    assert _play(demo_clip, model_path, tmp_path) == theme.CLASSROOM_SCALE  # kept: on by default
    assert _play(demo_clip, model_path, tmp_path, "--no-classroom") == 1.0  # the flag: off this run
    assert kept_settings.get("classroom") is True  # and the kept setting stays
    assert main(["settings", "classroom", "off"]) == 0
    assert _play(demo_clip, model_path, tmp_path) == 1.0
    assert _play(demo_clip, model_path, tmp_path, "--classroom") == theme.CLASSROOM_SCALE
    assert main(["settings"]) == 0
    assert "classroom       off" in capsys.readouterr().out


@pytest.mark.parametrize(("argv", "said"), [
    (["settings", "classroom", "maybe"], "classroom is 'on' or 'off', not 'maybe'"),
    (["settings", "colour", "on"], "no setting 'colour': the settings are classroom, landmarks-only"),
    (["settings", "classroom"], "say on or off"),
])
def test_a_wrong_setting_is_one_line(argv, said, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert said in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not kept_settings.path().exists()  # nothing written


def test_a_damaged_settings_file_stops_play_in_one_line_before_the_window(demo_clip, model_path, tmp_path,
                                                                          capsys):
    kept_settings.path().parent.mkdir(parents=True)
    kept_settings.path().write_text('{"classroom": "yes"')
    argv = ["play", "--headless", "--video", str(demo_clip), "--seconds", "1", "--model", str(model_path)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "settings.json is not a settings file" in err and "gesture-gym settings" in err
    assert len(err.strip().splitlines()) == 1
    kept_settings.path().write_text('{"classroom": "yes"}')  # JSON, but not a setting's value
    assert main(["settings"]) == 2
    assert main(["settings", "classroom", "on"]) == 0  # as the line says: setting it again mends the file
    assert kept_settings.kept() == {"classroom": True, "landmarks-only": False}


# ---- landmarks-only (#28): every path that would keep a picture of a student keeps landmarks instead ----

def _black_with_skeleton(bgr) -> bool:
    """Whether a camera panel's pixels are mostly black (no picture) with the green skeleton drawn on."""
    return (bgr.max(axis=2) < 30).mean() > 0.6 and (bgr[..., 1] > 120).sum() > 100


def test_landmarks_only_record_keeps_landmarks_not_the_video(tmp_path, capsys):
    from gesture_gym.vision import landmarks
    from tests.mjpeg import MjpegServer

    assert main(["settings", "landmarks-only", "on"]) == 0
    capsys.readouterr()
    argv = ["record", "--out", str(tmp_path / "class.mp4"), "--seconds", "1", "--countdown", "0"]
    with MjpegServer(ASSETS / "demo_open_close.mp4") as server:
        assert main(["record", "--camera", server.url, *argv[1:]]) == 0
        said = capsys.readouterr().err
        assert sorted(p.name for p in tmp_path.iterdir() if p.is_file()) == ["class.npz"]  # no video
        assert "landmarks-only is on" in said and "class.npz" in said and "no video" in said
        log = landmarks.load(tmp_path / "class.npz")
        assert len(log.frames) == round(log.fps) and any(hf.hands for hf in log.frames)
        assert main(["record", "--camera", server.url, *argv[1:], "--no-landmarks-only"]) == 0
    assert (tmp_path / "class.mp4").is_file()  # the flag: a video this once


def test_landmarks_only_replay_draws_no_picture_and_keeps_the_landmarks(demo_clip, tmp_path, capsys):
    import cv2

    from gesture_gym.vision import landmarks

    def panel(out) -> object:
        cap = cv2.VideoCapture(str(out / "replay.mp4"))
        cap.set(cv2.CAP_PROP_POS_FRAMES, 200)
        ok, bgr = cap.read()
        cap.release()
        assert ok
        return bgr[60:480, 120:360]  # inside the solo layout's camera panel

    assert main(["settings", "landmarks-only", "on"]) == 0
    assert main(["replay", str(demo_clip), "--out", str(tmp_path / "r")]) == 0
    assert "landmarks-only: no picture of the student kept" in capsys.readouterr().err
    assert _black_with_skeleton(panel(tmp_path / "r"))
    assert len(landmarks.load(tmp_path / "r" / "landmarks.npz").frames) > 400
    assert main(["replay", str(demo_clip), "--out", str(tmp_path / "v"), "--no-landmarks-only"]) == 0
    assert not _black_with_skeleton(panel(tmp_path / "v"))  # the flag: the picture this once
    assert not (tmp_path / "v" / "landmarks.npz").exists()


def test_landmarks_only_play_screenshot_shows_no_camera_picture(demo_clip, model_path, tmp_path, capsys):
    import cv2

    assert main(["settings", "landmarks-only", "on"]) == 0
    for name, flags in (("kept.png", ()), ("shown.png", ("--no-landmarks-only",))):
        _play(demo_clip, model_path, tmp_path, "--seconds", "3", "--screenshot", str(tmp_path / name), *flags)
    assert "kept.png will show no camera picture" in capsys.readouterr().err
    kept, shown = (cv2.imread(str(tmp_path / n))[110:390, 125:280] for n in ("kept.png", "shown.png"))
    assert _black_with_skeleton(kept)
    assert not _black_with_skeleton(shown)


@pytest.mark.parametrize("argv", [
    ["record", "--camera", "http://127.0.0.1:9/video", "--out", "c.mp4", "--countdown", "0"],
    ["replay", str(ASSETS / "demo_open_close.mp4"), "--no-video"],
])
def test_a_damaged_settings_file_stops_record_and_replay_in_one_line(argv, tmp_path, capsys):
    kept_settings.path().parent.mkdir(parents=True)
    kept_settings.path().write_text('{"landmarks-only": "yes"}')
    argv = [a if a != "c.mp4" else str(tmp_path / "c.mp4") for a in argv]
    assert main([*argv, *(["--out", str(tmp_path / "r")] if argv[0] == "replay" else [])]) == 2
    err = capsys.readouterr().err
    assert "settings.json is not a settings file" in err and len(err.strip().splitlines()) == 1
    assert [p.name for p in tmp_path.iterdir()] == ["data"]  # nothing written, the camera never opened
