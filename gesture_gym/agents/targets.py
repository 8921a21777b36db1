"""An env's competence target and the validation that checks it: below both the training service's
callbacks and the in-class runs (agents.competence), which read them."""

from __future__ import annotations

from typing import TYPE_CHECKING

from gesture_gym.agents.evaluate import EvalResult, evaluate
from gesture_gym.envs import ENVS, Competence, get_spec, make
from gesture_gym.errors import UserError

if TYPE_CHECKING:  # torch loads only when something trains
    from gesture_gym.agents.train import Trainer


def target_of(env_name: str) -> Competence:
    """The env's competence target, or a UserError naming the envs that have one."""
    spec = get_spec(env_name)
    if spec.competence is None:
        have = ", ".join(n for n, s in ENVS.items() if s.competence is not None)
        raise UserError(f"{spec.name} has no competence target: train it with --episodes, or "
                        f"choose one of {have}")
    return spec.competence


def validate(trainer: Trainer, target: Competence) -> EvalResult:
    """The current deterministic policy on the target's validation starts (numpy forward pass)."""
    return evaluate(trainer.agent.act, lambda: make(trainer.spec.name), target.episodes, target.seed)
