"""Custom Gymnasium envs, registered on import, and the short env names the CLI accepts."""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from gesture_gym.errors import UserError, install_hint

CARTPOLE_CONTINUOUS_ID = "GestureGym/CartPoleContinuous-v1"

if CARTPOLE_CONTINUOUS_ID not in gym.registry:
    gym.register(
        id=CARTPOLE_CONTINUOUS_ID,
        entry_point="gesture_gym.envs.cartpole_continuous:ContinuousCartPoleEnv",
        max_episode_steps=500,
        reward_threshold=475.0,
    )

CSTR_ID = "GestureGym/CSTR-v0"

if CSTR_ID not in gym.registry:
    gym.register(id=CSTR_ID, entry_point="gesture_gym.envs.cstr:CSTREnv", max_episode_steps=800)

ACROBOT_CONTINUOUS_ID = "GestureGym/AcrobotContinuous-v1"

if ACROBOT_CONTINUOUS_ID not in gym.registry:
    gym.register(id=ACROBOT_CONTINUOUS_ID, entry_point="gesture_gym.envs.acrobot:AcrobotContinuousEnv",
                 max_episode_steps=500, reward_threshold=-100.0)

HVAC_ID = "GestureGym/HVAC-v0"

if HVAC_ID not in gym.registry:
    gym.register(id=HVAC_ID, entry_point="gesture_gym.envs.hvac:HVACEnv")  # it truncates itself after its days



@dataclass(frozen=True)
class Competence:
    """When an agent trained in class is good enough to challenge: its validation returns, on
    `episodes` starts from `seed` on (apart from the evaluation's 1000-1099), meet `target`.

    rule "mean": the mean return is at least `target`; rule "share": at least `share` of the
    episodes return `target` or more (CartPole: 500 steps on 8 of 10 starts).
    """

    target: float
    rule: str = "mean"
    share: float = 1.0
    episodes: int = 20
    seed: int = 100_000
    check_every: int = 5  # training episodes between validations
    basis: str = ""  # where the target comes from, for the README and the screen
    # the in-class DDPG settings that reach the target within a lesson (bench/competence.py); the
    # rest are DDPGConfig's defaults
    settings: dict[str, Any] = field(default_factory=dict, hash=False)

    @classmethod
    def of_shipped(cls, fraction: float, shipped: float, **kw: Any) -> Competence:
        """A `fraction` of the shipped policy's mean: `fraction * shipped` for a positive score, and
        `shipped / fraction` for a cost (a negative score, e.g. Acrobot's steps)."""
        target = shipped * fraction if shipped > 0 else shipped / fraction
        basis = f"{fraction:.0%} of the shipped policy's {shipped:.1f}"
        return cls(round(target, 1), basis=kw.pop("basis", basis), **kw)

    def met(self, returns: Sequence[float]) -> bool:
        """Whether validation `returns` meet the target."""
        if not len(returns):
            return False
        if self.rule == "share":
            return sum(r >= self.target for r in returns) >= self.share * len(returns) - 1e-9
        return float(np.mean(returns)) >= self.target

    def score(self, returns: Sequence[float]) -> float:
        """What the rule compares with its target: the mean, or the share of successes."""
        if self.rule == "share":
            return sum(r >= self.target for r in returns) / max(len(returns), 1)
        return float(np.mean(returns))

    def short(self) -> tuple[tuple[str, str], tuple[str, str]]:
        """The target and what it is checked on as two score-panel rows: ('Target', '>= -200'),
        ('Over', '20 starts'); ('Target', 'return 500'), ('Over', '8 of 10 starts')."""
        if self.rule == "share":
            need = int(np.ceil(self.share * self.episodes - 1e-9))
            return ("Target", f"return {self.target:g}"), ("Over", f"{need} of {self.episodes} starts")
        return ("Target", f">= {self.target:g}"), ("Over", f"{self.episodes} starts")

    def describe(self) -> str:
        """The target as a person reads it: 'validation mean >= -200 on 20 starts'."""
        if self.rule == "share":
            need = int(np.ceil(self.share * self.episodes - 1e-9))
            return f"return {self.target:g} on {need} of {self.episodes} validation starts"
        return f"validation mean >= {self.target:g} on {self.episodes} starts"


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
    # a two-value action driven by a two-axis mapping: the value (0 steering, 1 lifting) behind
    # each action component, and each component's name on a gauge
    axis_order: tuple[int, int] = (0, 1)
    axis_labels: tuple[str, ...] = ()
    competence: Competence | None = None  # when an agent trained in class may be challenged
    family: str = ""  # the env family, for score rules and the fallback policy ("" : the name's stem)
    title: str = ""  # how the top bar names it ("": its name)
    note: str = ""  # what a preset changes, for the info line

    def __post_init__(self) -> None:
        if not self.family:  # 'cartpole-gentle' -> 'cartpole', 'acrobot-discrete' -> 'acrobot'
            object.__setattr__(self, "family", self.name.split("-")[0])

    def describe(self, action: Any) -> str:
        """An action as a person reads it: '+1.23 N·m', 'Tc 325.0 K', or 'push right'."""
        if self.discrete:
            return self.choices[int(action)]
        if self.axis_labels:
            parts = zip(self.axis_labels, np.ravel(action), strict=False)
            return "  ".join(f"{label} {float(a):+.2f}" for label, a in parts)
        value = self.unit_offset + float(np.ravel(action)[0]) * self.unit_scale
        text = f"{value:.1f} {self.unit}" if self.unit_offset else f"{value:+.2f} {self.unit}"
        return f"{self.unit_label} {text}".strip()


# Competence targets (#17): Pendulum's -200 is near the page's agents (-150 is about the best);
# CartPole must balance the whole 500 steps; the others a stated share of their shipped policy.
PENDULUM_TARGET = Competence(-200.0, basis="about 50 worse than the best possible -150",
                             settings={"warmup_steps": 2000})
# bench/competence.py: 5 of 5 seeds competent, median 22 s, worst 30 s of CPU
CARTPOLE_TARGET = Competence(500.0, rule="share", share=0.8, episodes=10, basis="balances the whole episode",
                             settings={"warmup_steps": 1000, "hidden": (64, 64), "noise": 0.3,
                                       "updates_per_step": 2})

ENVS: dict[str, EnvSpec] = {
    "pendulum": EnvSpec("pendulum", "Pendulum-v1", {"g": 9.81}, "roll", unit="N·m",
                        competence=PENDULUM_TARGET, title="Pendulum  g 9.81"),
    "cartpole": EnvSpec("cartpole", CARTPOLE_CONTINUOUS_ID, {}, "position", unit="N", unit_scale=10.0,
                        competence=CARTPOLE_TARGET, title="CartPole"),
    # gentler presets for the game (a longer pole, lower gravity, wider limits): median untouched
    # fall 2.14 s instead of 0.76 s (bench/presets.py, 200 seeds); Pendulum with g = 4 (about Mars' 3.7)
    "cartpole-gentle": EnvSpec(
        "cartpole-gentle", CARTPOLE_CONTINUOUS_ID,
        {"length": 1.5, "gravity": 4.9, "x_threshold": 3.6, "theta_threshold_deg": 24.0},
        "position", unit="N", unit_scale=10.0, competence=CARTPOLE_TARGET, title="CartPole  (gentle)",
        note="gentle physics: pole 3 m, g 4.9, track 7.2 m, falls at 24 deg",
    ),
    "pendulum-gentle": EnvSpec("pendulum-gentle", "Pendulum-v1", {"g": 4.0}, "roll", unit="N·m",
                               competence=PENDULUM_TARGET, title="Pendulum  g 4  (gentle)",
                               note="gentle physics: g 4.0 instead of 9.81"),
    "cartpole-discrete": EnvSpec(
        "cartpole-discrete", "CartPole-v1", {}, "position", discrete=True, unit="N", unit_scale=10.0,
        choices=("push left", "push right"),
    ),
    # roll: the coolant is a dial; every setpoint's steady Tc is within 3.5 K of an upright hand
    "cstr": EnvSpec(
        "cstr", CSTR_ID, {}, "roll", unit="K", unit_scale=50.0, unit_offset=300.0, unit_label="Tc",
        competence=Competence.of_shipped(0.9, 788.3, episodes=10),
    ),
    # roll: the thermostat knob, full cooling to full heating; the gauge shows the heat pump's kW
    "hvac": EnvSpec("hvac", HVAC_ID, {}, "roll", unit="kW", unit_scale=1.5, competence=Competence(
        -1.3, episodes=10, basis="better than the on/off thermostat's -1.32 a day (bench/hvac.py)")),
    "mountaincar": EnvSpec("mountaincar", "MountainCarContinuous-v0", {}, "position",
                           competence=Competence.of_shipped(0.9, 93.5, episodes=10, settings={"noise": 3.0})),
    # Acrobot-v1 through a three-way chooser with hysteresis: hand and agent share one Box action
    "acrobot": EnvSpec("acrobot", ACROBOT_CONTINUOUS_ID, {}, "roll",
                       competence=Competence.of_shipped(0.8, -87.8, episodes=10)),
    "acrobot-discrete": EnvSpec(
        "acrobot-discrete", "Acrobot-v1", {}, "roll", discrete=True, unit="N·m",
        choices=("torque -1 N·m", "no torque", "torque +1 N·m"),
    ),
    # Box2D (optional extra): lander's main and side engines (a two-axis mapping: main from the
    # lifting axis, side engines from the steering one); the walker's four hip/knee torques
    "lunarlander": EnvSpec("lunarlander", "LunarLanderContinuous-v3", {}, "roll+height",
                           axis_order=(1, 0), axis_labels=("main", "side")),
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
            raise UserError(f"{spec.name} needs Box2D, an optional extra: {install_hint('box2d')}") from None
        raise UserError(f"{spec.name} needs a package that is not installed: {exc}") from None


def step_period(env: gym.Env) -> float:
    """Seconds of simulated time per env step: Pendulum's dt, CartPole's tau, else 1 / render_fps."""
    inner = env.unwrapped
    for name in ("dt", "tau"):
        value = getattr(inner, name, None)
        if isinstance(value, (int, float)) and value > 0:
            return float(value)
    return 1.0 / float(env.metadata.get("render_fps", 30))


@dataclass(frozen=True)
class Spaces:
    """What a probe of an env reads: its observation and action spaces and its step period (s)."""

    observation: gym.Space
    action: gym.Space
    dt: float


def spaces(name: str) -> Spaces:
    """The spaces and step period of the env called `name` (made once per env, then cached)."""
    return _spaces(get_spec(name).name)


@functools.cache
def _spaces(name: str) -> Spaces:
    probe = make(name)
    try:
        return Spaces(probe.observation_space, probe.action_space, step_period(probe))
    finally:
        probe.close()


def close_under_window(env: gym.Env) -> None:
    """Close an env under a live pygame window: Gymnasium's classic envs call pygame.display.quit()
    and pygame.quit() on close once they have rendered, which would end the game's window."""
    inner = env.unwrapped
    if getattr(inner, "screen", None) is not None:
        inner.screen = None
    env.close()
