"""Noise and learning-rate decay over a run: linear from the start values to the final ones."""

from __future__ import annotations

from dataclasses import dataclass

from gesture_gym.agents.ddpg import DDPGConfig


@dataclass(frozen=True)
class Scheduled:
    """The exploration noise (fraction of max action) and learning rates for one episode."""

    noise: float
    actor_lr: float
    critic_lr: float


def progress(episode: int, episodes: int) -> float:
    """0 at the first episode (index 0), 1 at the last, linear between."""
    if episodes <= 1:
        return 1.0 if episode > 0 else 0.0
    return min(1.0, max(0.0, episode / (episodes - 1)))


def scheduled(config: DDPGConfig, episode: int) -> Scheduled:
    """The settings for episode index `episode`: `noise` falls to `noise_final` (if set) and both
    learning rates to `lr_decay` times their start, linearly over `config.episodes`."""
    p = progress(episode, config.episodes)
    noise = config.noise if config.noise_final is None else (
        config.noise + (config.noise_final - config.noise) * p)
    lr_factor = 1.0 + (config.lr_decay - 1.0) * p
    return Scheduled(noise, config.actor_lr * lr_factor, config.critic_lr * lr_factor)
