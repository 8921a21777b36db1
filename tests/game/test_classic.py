"""Tests of gesture_gym/game/classic.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from gesture_gym.game.classic import pendulum_controller

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/opponents.py and controllers.py: the classic controllers against hand-computed torques and
# the LQR gain of the env's own linearisation, what the screen says about a policy and where it was trained,
# which policies are refused, the fallbacks; the hand's and the keys' controllers.


def torque(act, c: float, s: float, w: float) -> float:
    a = act(np.array([c, s, w], dtype=np.float64))
    assert gym.spaces.Box(-2.0, 2.0, (1,), np.float32).contains(a)  # Pendulum's own action space
    return float(a[0])


@pytest.mark.mutant
def test_pendulum_controller_torques_by_hand():
    act = pendulum_controller(g=9.81)  # top energy 1.5 g = 14.715
    th = 0.05  # near the top: PD, -10 theta - 2 w
    assert torque(act, math.cos(th), math.sin(th), 0.1) == pytest.approx(-10 * 0.05 - 2 * 0.1, abs=1e-6)
    # energy pumping: 2 (14.715 - 0.5 w^2 - 1.5 g c) in the direction of w
    e = 0.5 * 3.7 ** 2 + 1.5 * 9.81 * 0.5
    assert torque(act, 0.5, math.sqrt(0.75), 3.7) == pytest.approx(2 * (14.715 - e), abs=1e-5)
    assert torque(act, 0.5, math.sqrt(0.75), -3.7) == pytest.approx(-2 * (14.715 - e), abs=1e-5)
    assert torque(act, 0.84, math.sqrt(1 - 0.84 ** 2), 0.5) == 2.0  # slow, short of the top: full push
    assert torque(act, 0.84, math.sqrt(1 - 0.84 ** 2), -0.5) == -2.0
    assert torque(act, 0.8, 0.6, 0.0) == 2.0  # at rest below the top it pushes (positive) to start
    # the PD takes over strictly above cos 0.85 (31.8 degrees): at 0.85 it still pumps
    assert torque(act, 0.85, math.sqrt(1 - 0.85 ** 2), 0.0) == 2.0
