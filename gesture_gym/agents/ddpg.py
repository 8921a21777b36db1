"""DDPG (Lillicrap et al. 2015): actor, critic, their targets, and one gradient update.

The hyperparameters default to the source page's; the bootstrap masks only `terminated` (a time
limit is not a terminal state), with the page's behaviour behind `truncation_as_terminal`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from gesture_gym.agents.buffer import Batch
from gesture_gym.agents.ddpg_config import DDPGConfig
from gesture_gym.agents.mlp import F32, MLP, Adam


def terminal_flag(terminated: bool, truncated: bool, truncation_as_terminal: bool = False) -> bool:
    """Whether a transition's next state is worth nothing: only a real termination, unless the
    page's bug is asked for (then a time limit counts too)."""
    return bool(terminated or (truncation_as_terminal and truncated))


class DDPG:
    """The four networks, two Adam optimisers, acting and `update(batch)`."""

    def __init__(
        self, obs_dim: int, low: np.ndarray, high: np.ndarray, config: DDPGConfig,
        rng: np.random.Generator,
    ) -> None:
        low = np.asarray(low, F32).reshape(-1)
        high = np.asarray(high, F32).reshape(-1)
        if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high)) and np.all(high > low)):
            raise ValueError("DDPG needs a bounded continuous (Box) action space")
        self.config = config
        self.obs_dim, self.act_dim = int(obs_dim), low.size
        self.low, self.high = low, high
        self.scale = (high - low) / 2  # max_action for a symmetric space
        self.offset = (high + low) / 2
        self.noise_std = config.noise * self.scale
        hidden = list(config.hidden)
        self.actor = MLP([self.obs_dim, *hidden, self.act_dim], rng)
        self.critic = MLP([self.obs_dim + self.act_dim, *hidden, 1], rng)
        self.actor_target = MLP(self.actor.sizes)
        self.critic_target = MLP(self.critic.sizes)
        self.actor_target.copy_from(self.actor)
        self.critic_target.copy_from(self.critic)
        self.actor_opt = Adam(self.actor, config.actor_lr)
        self.critic_opt = Adam(self.critic, config.critic_lr)
        self.updates = 0
        self._work: dict[int, tuple[np.ndarray, ...]] = {}

    # Acting -------------------------------------------------------------------------------
    def act(self, obs: np.ndarray) -> np.ndarray:
        """The deterministic action(s) for one observation or a batch of rows."""
        return np.tanh(self.actor(obs)) * self.scale + self.offset

    def explore(self, obs: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """`act(obs)` plus Gaussian noise, clipped to the action space."""
        a = self.act(obs) + rng.normal(0.0, self.noise_std).astype(F32)
        return np.clip(a, self.low, self.high)

    # Learning -----------------------------------------------------------------------------
    def _buffers(self, b: int) -> tuple[np.ndarray, ...]:
        if b not in self._work:
            width = self.obs_dim + self.act_dim
            self._work[b] = (np.empty((b, width), F32), np.empty((b, 1), F32),
                             np.full((b, 1), -1.0 / b, F32))
        return self._work[b]

    def td_target(self, batch: Batch) -> np.ndarray:
        """r + gamma * (1 - terminal) * Q'(s', mu'(s')), shape (B, 1)."""
        x, _, _ = self._buffers(batch.obs.shape[0])
        o = self.obs_dim
        a2 = self.actor_target.forward(batch.next_obs)
        x[:, :o] = batch.next_obs
        x[:, o:] = np.tanh(a2) * self.scale + self.offset
        q2 = self.critic_target.forward(x)
        return batch.reward + F32(self.config.gamma) * (1.0 - batch.terminal) * q2

    def critic_gradient(self, batch: Batch, target: np.ndarray, critic: MLP | None = None) -> float:
        """Gradient of mean((Q(s, a) - target)^2) into the critic's `grad` (`critic`, default
        the critic); returns the loss."""
        critic = critic or self.critic
        x, gq, _ = self._buffers(batch.obs.shape[0])
        o = self.obs_dim
        x[:, :o] = batch.obs
        x[:, o:] = batch.action
        q = critic.forward(x)
        np.subtract(q, target, out=gq)
        loss = float(np.dot(gq[:, 0], gq[:, 0])) / gq.shape[0]
        gq *= F32(2.0 / gq.shape[0])
        critic.backward(x, gq, input_grad=False)
        return loss

    def actor_gradient(self, obs: np.ndarray) -> None:
        """Gradient of -mean(Q(s, mu(s))) into `actor.grad` (the critic's weights untouched)."""
        x, _, dq = self._buffers(obs.shape[0])
        o = self.obs_dim
        th = np.tanh(self.actor.forward(obs))
        x[:, :o] = obs
        x[:, o:] = th * self.scale + self.offset
        self.critic.forward(x)
        dx = self.critic.backward(x, dq, weights=False)
        assert dx is not None
        d_out = dx[:, o:] * self.scale * (1.0 - th * th)
        self.actor.backward(obs, d_out, input_grad=False)

    @property
    def actor_moves(self) -> bool:
        """False for the first `critic_warmup` updates: the critic learns, the actor holds still."""
        return self.updates >= self.config.critic_warmup

    def set_learning_rates(self, actor_lr: float, critic_lr: float) -> None:
        self.actor_opt.lr, self.critic_opt.lr = actor_lr, critic_lr

    def update(self, batch: Batch, rng: np.random.Generator | None = None) -> float:
        """One critic step, one actor step (against the updated critic), soft target updates
        (`rng` is for TD3's noise; DDPG draws none)."""
        target = self.td_target(batch)
        loss = self.critic_gradient(batch, target)
        self.critic_opt.step()
        if self.actor_moves:
            self.actor_gradient(batch.obs)
            self.actor_opt.step()
            self.actor_target.soft_update(self.actor, self.config.tau)
        self.critic_target.soft_update(self.critic, self.config.tau)
        self.updates += 1
        return loss

    # Saving -------------------------------------------------------------------------------
    def actor_state_dict(self) -> dict[str, torch.Tensor]:
        """The actor as gesture_gym.agents.networks.Actor's state dict (what a policy file holds)."""
        sd = self.actor.state_dict("net.")
        sd["action_scale"] = torch.from_numpy(self.scale.copy())
        sd["action_offset"] = torch.from_numpy(self.offset.copy())
        return sd

    def state_dict(self) -> dict[str, Any]:
        return {
            "actor": self.actor.state_dict(), "critic": self.critic.state_dict(),
            "actor_target": self.actor_target.state_dict(),
            "critic_target": self.critic_target.state_dict(),
            "actor_opt": self.actor_opt.state_dict(), "critic_opt": self.critic_opt.state_dict(),
            "updates": self.updates,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for name in ("actor", "critic", "actor_target", "critic_target"):
            getattr(self, name).load_state_dict(state[name])
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        self.updates = int(state["updates"])
