"""Agents made as students make them: real Stable-Baselines3 runs and CleanRL's DDPG/TD3 actor, saved
their way. A few hundred training steps each: the files are real, the agents are not good."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

import gesture_gym.envs  # noqa: F401  (registers our env ids)

torch.set_num_threads(1)  # small networks: a second thread only contends (10x slower on a busy machine)


def pendulum() -> gym.Env:
    return gym.make("Pendulum-v1", g=9.81)


def sb3_zip(algo: str, path: Path, steps: int = 300, seed: int = 0, env: gym.Env | None = None,
            **kwargs) -> Path:
    """Train SB3's `algo` ('TD3', 'DDPG', 'SAC', 'PPO', 'A2C', 'DQN') for `steps` and save its zip."""
    import stable_baselines3 as sb3
    from stable_baselines3.common.logger import Logger

    env = env if env is not None else pendulum()
    cls = getattr(sb3, algo)
    if algo in ("TD3", "DDPG", "SAC", "DQN"):
        kwargs = {"learning_starts": 100, "buffer_size": 5000, "batch_size": 64, **kwargs}
    elif algo == "PPO":
        kwargs = {"n_steps": 128, "batch_size": 64, "n_epochs": 2, **kwargs}
    model = cls("MlpPolicy" if "policy" not in kwargs else kwargs.pop("policy"), env, seed=seed,
                device="cpu", **kwargs)
    model.set_logger(Logger(None, []))  # SB3's default logger leaves an empty folder in the temp dir
    model.learn(steps)
    model.save(path)
    return path.with_suffix(".zip")


class CleanRLActor(nn.Module):
    """The actor of CleanRL's ddpg_continuous_action.py (fc1, fc2, fc_mu; scale and bias buffers)."""

    def __init__(self, env: gym.Env, hidden: int = 256) -> None:
        super().__init__()
        self.fc1 = nn.Linear(int(np.prod(env.observation_space.shape)), hidden)
        self.fc2 = nn.Linear(hidden, hidden)
        self.fc_mu = nn.Linear(hidden, int(np.prod(env.action_space.shape)))
        high, low = env.action_space.high, env.action_space.low
        self.register_buffer("action_scale", torch.tensor((high - low) / 2.0, dtype=torch.float32))
        self.register_buffer("action_bias", torch.tensor((high + low) / 2.0, dtype=torch.float32))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = F.relu(self.fc1(x))
        x = F.relu(self.fc2(x))
        return torch.tanh(self.fc_mu(x)) * self.action_scale + self.action_bias


class CleanRLQ(nn.Module):
    def __init__(self, env: gym.Env, hidden: int = 256) -> None:
        super().__init__()
        n = int(np.prod(env.observation_space.shape)) + int(np.prod(env.action_space.shape))
        self.fc1, self.fc2, self.fc3 = nn.Linear(n, hidden), nn.Linear(hidden, hidden), nn.Linear(hidden, 1)

    def forward(self, x: torch.Tensor, a: torch.Tensor) -> torch.Tensor:
        x = torch.cat([x, a], 1)
        return self.fc3(F.relu(self.fc2(F.relu(self.fc1(x)))))


def cleanrl_save(path: Path, env: gym.Env | None = None, steps: int = 300, td3: bool = False,
                 seed: int = 0, hidden: int = 64) -> tuple[Path, CleanRLActor]:
    """CleanRL's DDPG loop (SB3's ReplayBuffer, as cleanrl_utils has it) for `steps`, saved its way:
    `torch.save((actor.state_dict(), qf1.state_dict()[, qf2.state_dict()]), path)`."""
    from stable_baselines3.common.buffers import ReplayBuffer

    torch.manual_seed(seed)
    env = env if env is not None else pendulum()
    actor, qf1, qf2 = CleanRLActor(env, hidden), CleanRLQ(env, hidden), CleanRLQ(env, hidden)
    q_opt = torch.optim.Adam(qf1.parameters(), lr=3e-4)
    a_opt = torch.optim.Adam(actor.parameters(), lr=3e-4)
    rb = ReplayBuffer(steps, env.observation_space, env.action_space, "cpu", handle_timeout_termination=False)
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    for step in range(steps):
        if step < steps // 3:
            action = env.action_space.sample()
        else:
            with torch.no_grad():
                action = actor(torch.as_tensor(obs[None], dtype=torch.float32))[0].numpy()
        next_obs, r, term, trunc, info = env.step(action)
        rb.add(obs, next_obs, action, np.array([r]), np.array([term]), [info])
        obs = env.reset()[0] if term or trunc else next_obs
        if step > steps // 3:
            data = rb.sample(32)
            with torch.no_grad():
                target = data.rewards.flatten() + 0.99 * (1 - data.dones.flatten()) * \
                    qf1(data.next_observations, actor(data.next_observations)).view(-1)
            loss = F.mse_loss(qf1(data.observations, data.actions).view(-1), target)
            q_opt.zero_grad()
            loss.backward()
            q_opt.step()
            actor_loss = -qf1(data.observations, actor(data.observations)).mean()
            a_opt.zero_grad()
            actor_loss.backward()
            a_opt.step()
    states = (actor.state_dict(), qf1.state_dict(), *((qf2.state_dict(),) if td3 else ()))
    torch.save(states, path)
    return path, actor.eval()


class Payload:
    """A pickle that runs code when loaded: it creates the file `marker` (proof that it ran)."""

    def __init__(self, marker: Path) -> None:
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))
