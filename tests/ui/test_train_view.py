"""The --watch window and the learning-curve picture, headless (SDL_VIDEODRIVER=dummy)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pygame
import pytest

from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.train import Trainer
from gesture_gym.cli import main
from gesture_gym.ui.train_view import AVG, TrainView, curve_surface, save_curve


def test_curve_picture_draws_the_moving_average(tmp_path: Path) -> None:
    returns = list(np.linspace(-1500, -150, 40))
    surf = curve_surface(returns, returns, "test")
    colours = pygame.surfarray.array3d(surf).reshape(-1, 3)
    assert (np.abs(colours - np.array(AVG)).sum(1) < 10).sum() > 500  # a thick orange line
    save_curve(tmp_path / "c.png", returns, returns, "test")
    assert pygame.image.load(str(tmp_path / "c.png")).get_size() == surf.get_size()
    assert not list(tmp_path.glob(".c.png*"))  # no temporary left behind


def test_window_shows_frames_stats_and_closes_on_quit() -> None:
    view = TrainView("pendulum", 20, render_every=5, speed=1000.0)
    assert view.shows(1) and view.shows(5) and not view.shows(3) and view.shows(20)
    frame = np.zeros((50, 80, 3), np.uint8)
    frame[:, :, 0] = 200
    view.step(frame, 1, 1)
    assert view.frame is not None and view.frame.get_size() == (80, 50)
    view.episode_done(1, -1200.0, -1200.0, 1500.0, 200)
    assert "return -1200" in view.line
    pygame.event.post(pygame.event.Event(pygame.QUIT))
    view.step(None, 2, 201)
    view._last_pump = 0.0
    view.step(None, 2, 202)
    assert view.closed
    view.close()


def test_watch_trains_the_same_as_without(tmp_path: Path) -> None:
    args = ["train", "--env", "pendulum", "--episodes", "2", "--hidden", "16", "--eval-episodes",
            "2", "--render-every", "2", "--watch-speed", "1000"]
    assert main([*args, "--out", str(tmp_path / "a"), "--watch"]) == 0
    assert main([*args, "--out", str(tmp_path / "b")]) == 0
    a = Trainer.from_checkpoint(tmp_path / "a" / "pendulum.ckpt")
    b = Trainer.from_checkpoint(tmp_path / "b" / "pendulum.ckpt")
    assert [s.ret for s in a.history] == [s.ret for s in b.history]
    np.testing.assert_array_equal(a.agent.actor.flat, b.agent.actor.flat)
    assert isinstance(a.config, DDPGConfig)


# Hardening: #10's faults in `train`, `eval` and `cameras`: each
# refused with one line and exit 2, before work.


def _need_root_tool(tool: str) -> None:
    if os.geteuid() != 0 or shutil.which(tool) is None:
        pytest.skip(f"needs root and {tool} to cause the fault (CI runs as root)")




@pytest.mark.hardening
def test_a_picture_cut_short_by_a_full_disk_is_not_kept(tmp_path: Path) -> None:
    """Class 2: SDL writes a PNG on a full disk without a word; the curve (and every PNG the app
    saves) is checked whole before it gets its name."""
    _need_root_tool("unshare")
    disk = tmp_path / "disk"
    disk.mkdir()
    code = ("import numpy as np; from gesture_gym.ui.train_view import save_curve; "
            "r = list(np.random.default_rng(0).normal(-500, 300, 400)); "
            "save_curve('disk/curve.png', r, r, 'noise to fill the picture')")
    script = (f"mount -t tmpfs -o size=16k tmpfs {disk} && cd {tmp_path} && "
              f"SDL_VIDEODRIVER=dummy {sys.executable} -c \"{code}\"; echo rc=$?; ls -A disk")
    r = subprocess.run(["unshare", "-m", "sh", "-c", script], text=True, capture_output=True,
                       timeout=120)
    if "rc=" not in r.stdout:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    assert "could not be written completely" in r.stderr
    assert r.stdout.split("rc=", 1)[1].split()[1:] == []  # no curve.png, no temp file


def test_the_watch_window_keeps_the_type_floor(monkeypatch) -> None:
    """`train --watch` is a view a class watches: every line it draws at 1280x720 is FLOOR_PX or taller."""
    from gesture_gym.ui import theme

    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    view = TrainView("pendulum", episodes=3, size=(1280, 720))
    try:
        with theme.recording() as drawn:
            view.step(np.zeros((500, 500, 3), np.uint8), episode=1, step=7)
            for ep in (1, 2):
                view.episode_done(ep, -1200.0 + 100 * ep, -1150.0, 2400.0, 200 * ep)
    finally:
        view.close()
    texts = [d.text for d in drawn]
    assert any("DDPG learning pendulum" in t for t in texts) and any("episode 2/3" in t for t in texts)
    small = [(d.text, d.px) for d in drawn if d.role == "text" and d.px < theme.FLOOR_PX]
    assert not small, f"under the {theme.FLOOR_PX} px floor in the --watch window: {small}"
