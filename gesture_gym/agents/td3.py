"""TD3's three changes to DDPG (Fujimoto et al. 2018; laid out as CleanRL's
td3_continuous_action.py): twin critics with the smaller target, target policy smoothing, and
delayed actor and target updates. `gesture-gym train --td3`."""

from __future__ import annotations

from typing import Any

import numpy as np

from gesture_gym.agents.buffer import Batch
from gesture_gym.agents.ddpg import DDPG, DDPGConfig
from gesture_gym.agents.mlp import F32, MLP, Adam

POLICY_NOISE = 0.2  # target smoothing noise std, as a fraction of max action (CleanRL's)
NOISE_CLIP = 0.5  # ... clipped to this fraction
POLICY_DELAY = 2  # the actor and the targets move every this many critic updates


class TD3(DDPG):
    """DDPG with a second critic (and target); `update(batch, rng)` draws the smoothing noise."""

    def __init__(self, obs_dim: int, low: np.ndarray, high: np.ndarray, config: DDPGConfig,
                 rng: np.random.Generator) -> None:
        super().__init__(obs_dim, low, high, config, rng)
        self.critic2 = MLP(self.critic.sizes, rng)
        self.critic2_target = MLP(self.critic.sizes)
        self.critic2_target.copy_from(self.critic2)
        self.critic2_opt = Adam(self.critic2, config.critic_lr)

    def set_learning_rates(self, actor_lr: float, critic_lr: float) -> None:
        super().set_learning_rates(actor_lr, critic_lr)
        self.critic2_opt.lr = critic_lr

    def target_action(self, next_obs: np.ndarray, rng: np.random.Generator | None) -> np.ndarray:
        """mu'(s') plus clipped Gaussian noise (none without `rng`), clipped to the action space."""
        a2 = np.tanh(self.actor_target.forward(next_obs)) * self.scale + self.offset
        if rng is None:
            return a2
        noise = np.clip(rng.normal(0.0, POLICY_NOISE, a2.shape), -NOISE_CLIP, NOISE_CLIP)
        return np.clip(a2 + (noise * self.scale).astype(F32), self.low, self.high)

    def td_target(self, batch: Batch, rng: np.random.Generator | None = None) -> np.ndarray:
        """r + gamma * (1 - terminal) * min(Q1'(s', a'), Q2'(s', a')), a' the smoothed mu'(s')."""
        x, _, _ = self._buffers(batch.obs.shape[0])
        o = self.obs_dim
        x[:, :o] = batch.next_obs
        x[:, o:] = self.target_action(batch.next_obs, rng)
        q2 = np.minimum(self.critic_target.forward(x), self.critic2_target.forward(x))
        return batch.reward + F32(self.config.gamma) * (1.0 - batch.terminal) * q2

    def update(self, batch: Batch, rng: np.random.Generator | None = None) -> float:
        """Both critics every call; the actor (against critic 1) and all targets every
        POLICY_DELAY calls."""
        target = self.td_target(batch, rng)
        loss = self.critic_gradient(batch, target)
        self.critic_opt.step()
        self.critic_gradient(batch, target, self.critic2)
        self.critic2_opt.step()
        self.updates += 1
        if self.updates % POLICY_DELAY == 0:
            pairs = [(self.critic_target, self.critic), (self.critic2_target, self.critic2)]
            if self.updates > self.config.critic_warmup:
                self.actor_gradient(batch.obs)
                self.actor_opt.step()
                pairs.append((self.actor_target, self.actor))
            for target_net, net in pairs:
                target_net.soft_update(net, self.config.tau)
        return loss

    def state_dict(self) -> dict[str, Any]:
        return {**super().state_dict(), "critic2": self.critic2.state_dict(),
                "critic2_target": self.critic2_target.state_dict(),
                "critic2_opt": self.critic2_opt.state_dict()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        super().load_state_dict(state)
        self.critic2.load_state_dict(state["critic2"])
        self.critic2_target.load_state_dict(state["critic2_target"])
        self.critic2_opt.load_state_dict(state["critic2_opt"])


def make_agent(obs_dim: int, low: np.ndarray, high: np.ndarray, config: DDPGConfig,
               rng: np.random.Generator) -> DDPG:
    """TD3 if the config asks for it, else DDPG."""
    return (TD3 if config.td3 else DDPG)(obs_dim, low, high, config, rng)
