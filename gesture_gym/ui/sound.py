"""The game's sounds (assets/sounds/*.wav): silent and harmless where there is no audio device.

`Sounds.play(name)` does nothing when muted, when the mixer cannot start (no device, SDL's dummy
driver refusing, a broken driver) or when the file is missing; it never raises.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import pygame

from gesture_gym.quiet import quiet_native

NAMES = ("countdown", "go", "swing_up", "fall", "win", "lose")
FREQUENCY = 22050  # the files' rate: no resampling
BUFFER = 512  # samples: about 23 ms, so a beep lands on its moment


def sounds_dir() -> Path:
    from gesture_gym.resources import SOUNDS, assets_dir

    return assets_dir() / SOUNDS


class Sounds:
    """Loads the game's sounds once; `play` them by name; `muted` silences them (M in the game)."""

    def __init__(self, muted: bool = False, folder: Path | None = None) -> None:
        self.muted = muted
        self.played: list[str] = []  # names actually sent to the mixer, in order
        self._sounds: dict[str, pygame.mixer.Sound] = {}
        self.reason = ""  # why there is no sound, when there is none
        self.resting = False  # the mixer closed while nothing can sound (T trains): see rest()
        self._folder = folder or sounds_dir()
        if self._start_mixer():
            self._load()

    def _load(self) -> None:
        folder = self._folder
        for name in NAMES:
            try:
                self._sounds[name] = pygame.mixer.Sound(str(folder / f"{name}.wav"))
            except (pygame.error, FileNotFoundError, OSError):
                continue
        if not self._sounds:
            self.reason = f"no sound files in {folder}"

    def _start_mixer(self) -> bool:
        if pygame.mixer.get_init():
            return True
        try:
            with quiet_native():  # ALSA prints its complaints on stderr when there is no card
                pygame.mixer.pre_init(FREQUENCY, -16, 1, BUFFER)
                pygame.mixer.init()
        except (pygame.error, OSError) as exc:
            self.reason = f"no audio device ({exc})"
            return False
        return True

    def rest(self, on: bool) -> None:
        """Close the mixer while the game needs no sound (T trains), once nothing is playing: its audio
        thread wakes every 23 ms, and on a busy machine each wake costs the training its CPU. Opened
        again when off, or by the next sound."""
        if on == self.resting or not self._sounds:
            return
        if on:
            with contextlib.suppress(pygame.error):
                if pygame.mixer.get_busy():
                    return  # a sound is still playing (a round's end): closed once it has finished
                pygame.mixer.quit()
            self.resting = True
            return
        self.resting = False
        self._sounds = {}
        if self._start_mixer():
            self._load()

    @property
    def available(self) -> bool:
        """A mixer is running and at least one sound loaded."""
        return bool(self._sounds)

    def toggle_mute(self) -> bool:
        """Mute or unmute; returns the new `muted`."""
        self.muted = not self.muted
        if self.muted and self.available:
            with contextlib.suppress(pygame.error):
                pygame.mixer.stop()
        return self.muted

    def play(self, name: str) -> bool:
        """Start sound `name`; True when it was sent to the mixer."""
        if self.resting:
            self.rest(False)
        if self.muted or name not in self._sounds:
            return False
        try:
            self._sounds[name].play()
        except pygame.error:
            return False
        self.played.append(name)
        return True
