"""HVAC's and CSTR's own pictures (gesture_gym.envs.panel_render) fill a game lane and their text keeps
the type floor once scaled into it (issue 26: they were letterboxed, 40 % empty, with 7 px labels)."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pygame
import pytest

from gesture_gym import envs
from gesture_gym.ui import theme
from gesture_gym.ui.layout import layout
from gesture_gym.ui.panels import fit


class Recording(pygame.font.Font):
    heights: ClassVar[list[tuple[str, int]]] = []

    def render(self, text, *args):
        Recording.heights.append((str(text), self.get_height()))
        return super().render(text, *args)


@pytest.mark.parametrize("name", ["hvac", "cstr"])
@pytest.mark.parametrize("size", [(1280, 720), (1920, 1080)])
def test_the_picture_fills_a_versus_lane_and_reads_at_the_floor(monkeypatch, name, size) -> None:
    monkeypatch.setattr(pygame.font, "Font", Recording)
    Recording.heights = []
    env = envs.make(name, render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(30):
        env.step(np.array([0.3], np.float32))
    picture = env.render()
    env.close()
    lane = layout(size, 2, 2).lanes[0][1]  # versus: the player's lane and the agent's
    shown = fit((picture.shape[1], picture.shape[0]), lane)
    assert shown.w * shown.h >= 0.9 * lane.w * lane.h  # no letterbox worth the name
    scale = shown.h / picture.shape[0]
    assert Recording.heights
    floor = theme.FLOOR_PX * size[1] / 720
    small = [(t, round(h * scale, 1)) for t, h in Recording.heights if h * scale < floor]
    assert small == []
