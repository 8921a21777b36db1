"""The game's sounds: made by scripts/make_sounds.py, played through the mixer, silent without one."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import time
import wave
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.ui.sound import NAMES, Sounds, sounds_dir

REPO = Path(__file__).resolve().parents[2]


def script():
    spec = importlib.util.spec_from_file_location("make_sounds", REPO / "scripts" / "make_sounds.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_script_makes_the_shipped_sounds_byte_for_byte(tmp_path: Path) -> None:
    made = script().make(tmp_path)
    assert sorted(p.stem for p in made) == sorted(NAMES)
    for path in made:
        assert path.read_bytes() == (sounds_dir() / path.name).read_bytes(), path.name


@pytest.mark.parametrize(("name", "seconds"), [("countdown", 0.12), ("go", 0.35), ("swing_up", 0.45),
                                               ("fall", 0.6), ("win", 0.78), ("lose", 1.35)])
def test_each_sound_is_short_mono_and_audible(name: str, seconds: float) -> None:
    with wave.open(str(sounds_dir() / f"{name}.wav")) as w:
        assert (w.getnchannels(), w.getsampwidth(), w.getframerate()) == (1, 2, 22050)
        pcm = np.frombuffer(w.readframes(w.getnframes()), "<i2")
    assert len(pcm) / 22050 == pytest.approx(seconds, abs=0.01)
    assert 0.3 * 32767 < np.abs(pcm).max() <= 0.5 * 32767  # loud enough, never clipped
    assert abs(int(pcm[0])) < 1000 and abs(int(pcm[-1])) < 1000  # soft edges: no click


def test_sounds_play_and_mute_on_the_dummy_driver() -> None:
    sounds = Sounds()  # conftest sets SDL_AUDIODRIVER=dummy: a mixer that plays to nowhere
    assert sounds.available
    assert sounds.play("countdown") and sounds.play("win")
    assert sounds.toggle_mute() is True
    assert not sounds.play("lose")
    assert sounds.toggle_mute() is False
    assert sounds.play("fall")
    assert not sounds.play("no-such-sound")
    assert sounds.played == ["countdown", "win", "fall"]
    assert not Sounds(muted=True).play("go")


@pytest.mark.parametrize("driver", ["nosuchdriver", "alsa"])
def test_no_audio_device_is_silent_and_harmless(driver: str, tmp_path: Path) -> None:
    """A driver that is not there (or ALSA with no sound card) gives silence, no error, no noise."""
    code = ("from gesture_gym.ui.sound import Sounds; s = Sounds(); "
            "print(s.available, s.play('go'), s.toggle_mute(), s.play('go'), bool(s.reason))")
    env = {"SDL_AUDIODRIVER": driver, "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          timeout=60, check=False)
    assert done.returncode == 0, done.stderr
    if driver == "alsa" and done.stdout.split()[0] == "True":
        pytest.skip("this machine has a sound card")
    assert done.stdout.split() == ["False", "False", "True", "False", "True"]
    assert done.stderr == ""


def test_missing_files_are_silent(tmp_path: Path) -> None:
    sounds = Sounds(folder=tmp_path)
    assert not sounds.available and "no sound files" in sounds.reason
    assert not sounds.play("go")


def test_resting_closes_the_mixer_and_the_next_sound_opens_it() -> None:
    """While T trains the mixer is closed (its audio thread would wake every 23 ms); rest(False), or
    the next sound, opens it again with every sound loaded."""
    import pygame

    sounds = Sounds()
    assert sounds.available and pygame.mixer.get_init()
    sounds.rest(True)
    assert sounds.resting and not pygame.mixer.get_init()
    sounds.rest(False)
    assert not sounds.resting and pygame.mixer.get_init() and sounds.play("lose")
    sounds.rest(True)
    assert not sounds.resting and pygame.mixer.get_busy()  # not while a sound plays: it would be cut
    deadline = time.monotonic() + 5.0
    while pygame.mixer.get_busy() and time.monotonic() < deadline:
        time.sleep(0.05)
    sounds.rest(True)
    assert sounds.resting and not pygame.mixer.get_init()  # once it has finished
    assert sounds.play("win")  # a sound while resting wakes the mixer first
    assert not sounds.resting and pygame.mixer.get_init()
    assert sounds.played == ["lose", "win"]


def test_a_game_gives_the_sound_a_rest_while_t_trains(tmp_path) -> None:
    """The driver rests the sounds whenever nobody is tracked (the training scene), and not
    otherwise."""
    import pygame

    from gesture_gym.play.driver import LiveOptions, run_live
    from tests.game_kit import options

    seen: list[tuple[str, bool]] = []
    run_live(LiveOptions(game=options(env="pendulum", mode="versus", rounds=1, round_seconds=30.0,
                                      countdown=0.0),
                         camera=None, video=str(REPO / "assets" / "demo_open_close.mp4"), headless=True,
                         clock="wall", seconds=4.0, press=("t@1", "r@2.5"),
                         scoreboard=str(tmp_path / "s.sqlite3")),
             hook=lambda app, now: seen.append((app.phase, pygame.mixer.get_init() is not None)))
    training = [mixer for phase, mixer in seen if phase == "training"]
    playing = [mixer for phase, mixer in seen if phase == "playing"]
    assert training and not any(training[1:])  # closed from the first tick after T began
    assert playing and playing[-1]  # open again once the round goes on
