"""--classroom as a setting kept in the data folder: set once, `play` uses it, the flag overrides it."""

from __future__ import annotations

import pytest

from gesture_gym import kept_settings
from gesture_gym.cli import main
from gesture_gym.ui import theme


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
    assert "classroom   on" in capsys.readouterr().out
    assert kept_settings.path().is_file() and kept_settings.get("classroom") is True
    assert _play(demo_clip, model_path, tmp_path) == theme.CLASSROOM_SCALE  # kept: on by default
    assert _play(demo_clip, model_path, tmp_path, "--no-classroom") == 1.0  # the flag: off this run
    assert kept_settings.get("classroom") is True  # and the kept setting stays
    assert main(["settings", "classroom", "off"]) == 0
    assert _play(demo_clip, model_path, tmp_path) == 1.0
    assert _play(demo_clip, model_path, tmp_path, "--classroom") == theme.CLASSROOM_SCALE
    assert main(["settings"]) == 0
    assert "classroom   off" in capsys.readouterr().out


@pytest.mark.parametrize(("argv", "said"), [
    (["settings", "classroom", "maybe"], "classroom is 'on' or 'off', not 'maybe'"),
    (["settings", "colour", "on"], "no setting 'colour': the settings are classroom"),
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
    assert kept_settings.kept() == {"classroom": True}
