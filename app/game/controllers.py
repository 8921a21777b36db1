"""Controllers turn what the arena's player does (a hand, keys, a policy) into the env's action."""

from __future__ import annotations

from dataclasses import dataclass, replace

import gymnasium as gym
import numpy as np

from app.control.discrete import Hysteresis
from app.control.mapper import MAPPINGS, GestureMapper, MapperConfig, MapperOutput
from app.envs import EnvSpec
from app.errors import UserError


@dataclass(frozen=True)
class Decision:
    """What a controller chose this frame: the env action, its value in [-1, 1], and the hand state."""

    action: np.ndarray | int
    value: float
    state: str
    hand: bool


class HandController:
    """A hand drives the env: the gesture mapper, then hysteresis for a Discrete(2) env."""

    def __init__(self, spec: EnvSpec, action_space: gym.Space, mapping: str | None = None,
                 config: MapperConfig | None = None) -> None:
        mapping = mapping or spec.default_mapping
        if mapping not in MAPPINGS:
            raise UserError(f"unknown mapping {mapping!r}: choose one of {', '.join(MAPPINGS)}")
        self.mapping = mapping
        config = replace(config or MapperConfig(), mapping=mapping)
        self.discrete = isinstance(action_space, gym.spaces.Discrete)
        if self.discrete:
            self.mapper = GestureMapper(-1.0, 1.0, config)
            self.hysteresis: Hysteresis | None = Hysteresis()
        else:
            self.mapper = GestureMapper(action_space.low, action_space.high, config)
            self.hysteresis = None
        self.last: Decision | None = None

    def decide(self, t: float, landmarks: np.ndarray | None) -> Decision:
        """Map one hand frame (landmarks of the driving hand, or None) to a decision."""
        out: MapperOutput = self.mapper.update(t, landmarks)
        action: np.ndarray | int = out.action
        if self.hysteresis is not None:
            action = self.hysteresis(out.value)
        self.last = Decision(action, out.value, out.state, landmarks is not None)
        return self.last


def action_as_list(action: np.ndarray | int) -> list[float]:
    """An action as a JSON-friendly list of floats (a Discrete action becomes [0.0] or [1.0])."""
    return [round(float(a), 6) for a in np.atleast_1d(np.asarray(action, dtype=np.float64))]
