"""Custom Gymnasium envs, registered on import, and the short env names the CLI accepts."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from app.errors import UserError

CARTPOLE_CONTINUOUS_ID = "GestureGym/CartPoleContinuous-v1"

if CARTPOLE_CONTINUOUS_ID not in gym.registry:
    gym.register(
        id=CARTPOLE_CONTINUOUS_ID,
        entry_point="app.envs.cartpole_continuous:ContinuousCartPoleEnv",
        max_episode_steps=500,
        reward_threshold=475.0,
    )

CSTR_ID = "GestureGym/CSTR-v0"

if CSTR_ID not in gym.registry:
    gym.register(id=CSTR_ID, entry_point="app.envs.cstr:CSTREnv", max_episode_steps=800)

ACROBOT_CONTINUOUS_ID = "GestureGym/AcrobotContinuous-v1"

if ACROBOT_CONTINUOUS_ID not in gym.registry:
    gym.register(id=ACROBOT_CONTINUOUS_ID, entry_point="app.envs.acrobot:AcrobotContinuousEnv",
                 max_episode_steps=500, reward_threshold=-100.0)

HVAC_ID = "GestureGym/HVAC-v0"

if HVAC_ID not in gym.registry:
    gym.register(id=HVAC_ID, entry_point="app.envs.hvac:HVACEnv", max_episode_steps=288)

BOX2D_INSTALL = "pip install -e \".[box2d]\""  # the optional extra with Box2D


@dataclass(frozen=True)
class EnvSpec:
    """A playable env: its Gymnasium id and kwargs, the default mapping, and how a hand drives it."""

    name: str
    env_id: str
    kwargs: dict[str, Any] = field(default_factory=dict)
    default_mapping: str = "roll"
    discrete: bool = False  # a Discrete(2) or (3) env driven by thresholding the mapped value
    unit: str = ""  # what the action is, for gauges: "N·m", "N", "K"
    unit_scale: float = 1.0  # unit_offset + action * unit_scale is the physical value shown
    unit_offset: float = 0.0
    unit_label: str = ""  # what the value is called on a gauge, e.g. "Tc"
    choices: tuple[str, ...] = ()  # a discrete env's actions as a person reads them

    def describe(self, action: Any) -> str:
        """An action as a person reads it: '+1.23 N·m', 'Tc 325.0 K', or 'push right'."""
        if self.discrete:
            return self.choices[int(action)]
        value = self.unit_offset + float(np.ravel(action)[0]) * self.unit_scale
        text = f"{value:.1f} {self.unit}" if self.unit_offset else f"{value:+.2f} {self.unit}"
        return f"{self.unit_label} {text}".strip()


ENVS: dict[str, EnvSpec] = {
    "pendulum": EnvSpec("pendulum", "Pendulum-v1", {"g": 9.81}, "roll", unit="N·m"),
    "cartpole": EnvSpec("cartpole", CARTPOLE_CONTINUOUS_ID, {}, "position", unit="N", unit_scale=10.0),
    # gentler presets for the game (a longer pole, lower gravity, wider limits): median untouched
    # fall 2.14 s instead of 0.76 s (bench/presets.py, 200 seeds); Pendulum with g = 4 (about Mars' 3.7)
    "cartpole-gentle": EnvSpec(
        "cartpole-gentle", CARTPOLE_CONTINUOUS_ID,
        {"length": 1.5, "gravity": 4.9, "x_threshold": 3.6, "theta_threshold_deg": 24.0},
        "position", unit="N", unit_scale=10.0,
    ),
    "pendulum-gentle": EnvSpec("pendulum-gentle", "Pendulum-v1", {"g": 4.0}, "roll", unit="N·m"),
    "cartpole-discrete": EnvSpec(
        "cartpole-discrete", "CartPole-v1", {}, "position", discrete=True, unit="N", unit_scale=10.0,
        choices=("push left", "push right"),
    ),
    # roll: the coolant is a dial; every setpoint's steady Tc is within 3.5 K of an upright hand
    "cstr": EnvSpec(
        "cstr", CSTR_ID, {}, "roll", unit="K", unit_scale=50.0, unit_offset=300.0, unit_label="Tc"
    ),
    # roll: the thermostat knob, full cooling to full heating; the gauge shows the heat pump's kW
    "hvac": EnvSpec("hvac", HVAC_ID, {}, "roll", unit="kW", unit_scale=1.5, unit_label="heat pump"),
    "mountaincar": EnvSpec("mountaincar", "MountainCarContinuous-v0", {}, "position"),
    # Acrobot-v1 through a three-way chooser with hysteresis: hand and agent share one Box action
    "acrobot": EnvSpec("acrobot", ACROBOT_CONTINUOUS_ID, {}, "roll"),
    "acrobot-discrete": EnvSpec(
        "acrobot-discrete", "Acrobot-v1", {}, "roll", discrete=True, unit="N·m",
        choices=("torque -1 N·m", "no torque", "torque +1 N·m"),
    ),
    # Box2D (optional extra): lander's main and side engines; the walker's four hip/knee torques
    "lunarlander": EnvSpec("lunarlander", "LunarLanderContinuous-v3", {}, "position"),
    "bipedalwalker": EnvSpec("bipedalwalker", "BipedalWalker-v3", {}, "position"),
}


def get_spec(name: str) -> EnvSpec:
    """The env called `name` (a short name or a Gymnasium id), or a UserError listing the choices."""
    if name in ENVS:
        return ENVS[name]
    for spec in ENVS.values():
        if spec.env_id == name:
            return spec
    raise UserError(f"unknown env {name!r}: choose one of {', '.join(ENVS)}")


def make(name: str, render_mode: str | None = None, **overrides: Any) -> gym.Env:
    """Make the env called `name` with its kwargs (e.g. g=9.81 for Pendulum) plus `overrides`."""
    spec = get_spec(name)
    try:
        return gym.make(spec.env_id, render_mode=render_mode, **{**spec.kwargs, **overrides})
    except gym.error.DependencyNotInstalled as exc:
        if "box2d" in str(exc).lower():
            raise UserError(f"{spec.name} needs Box2D, an optional extra: {BOX2D_INSTALL}") from None
        raise UserError(f"{spec.name} needs a package that is not installed: {exc}") from None
