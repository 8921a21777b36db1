"""Training, one episode at a time: `Trainer.train_episode()` or `for stats in trainer.run(): ...`,
so a window can draw between episodes (or between steps, with `on_step`).

A checkpoint holds everything (networks, optimisers, buffer, random states, history), so a
resumed run continues exactly where an uninterrupted one would have gone.
"""

from __future__ import annotations

import io
import math
import random
import time
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch

from gesture_gym.agents.buffer import ReplayBuffer
from gesture_gym.agents.ddpg import DDPGConfig, terminal_flag
from gesture_gym.agents.mlp import F32, flush_denormals
from gesture_gym.agents.networks import Actor
from gesture_gym.agents.nstep import NStepWriter
from gesture_gym.agents.policy import Policy
from gesture_gym.agents.threads import single_thread
from gesture_gym.atomic import write_bytes
from gesture_gym.envs import get_spec, make
from gesture_gym.errors import UserError

CHECKPOINT_FORMAT = "gesture-gym-checkpoint"
MOVING_AVERAGE = 10  # episodes in the moving average of the return


class TrainingDiverged(UserError):
    """A loss or weight went non-finite: the trainer is back at the end of the last finite episode."""


@dataclass(frozen=True)
class EpisodeStats:
    """One finished training episode (`episode` counts from 1)."""

    episode: int
    ret: float
    length: int
    moving_avg: float
    steps: int  # env steps so far, all episodes
    updates: int
    wall: float  # training seconds so far (callbacks not counted)
    steps_per_s: float  # during this episode

    def to_row(self) -> dict[str, Any]:
        return asdict(self)


def _rng_state(gen: np.random.Generator) -> dict[str, Any]:
    return dict(gen.bit_generator.state)


def _rng_from_state(state: dict[str, Any]) -> np.random.Generator:
    bit_gen = getattr(np.random, state["bit_generator"])()
    bit_gen.state = state
    return np.random.Generator(bit_gen)


class Trainer:
    """DDPG on one env: seeded (python, numpy, torch, env, noise), stepped an episode at a time."""

    def __init__(self, env_name: str, config: DDPGConfig | None = None, seed: int = 0,
                 render_mode: str | None = None) -> None:
        single_thread()
        self.spec = get_spec(env_name)
        self.config = config or DDPGConfig()
        self.seed = int(seed)
        self.env = make(self.spec.name, render_mode=render_mode)
        space = self.env.action_space
        if self.config.delay_steps and isinstance(space, gym.spaces.Box):
            from gesture_gym.agents.delay import DelayedAction

            self.env = DelayedAction(self.env, self.config.delay_steps)
        if not isinstance(space, gym.spaces.Box):
            self.env.close()
            raise UserError(f"DDPG needs a continuous (Box) action space; {self.spec.name} has "
                            f"{space}: choose a continuous env")
        obs_space = self.env.observation_space
        if not isinstance(obs_space, gym.spaces.Box) or len(obs_space.shape) != 1:
            self.env.close()
            raise UserError(f"DDPG here needs a flat Box observation; {self.spec.name} has "
                            f"{obs_space}: choose another env")
        random.seed(self.seed)
        torch.manual_seed(self.seed)
        init_seq, run_seq = np.random.SeedSequence(self.seed).spawn(2)
        self.rng = np.random.default_rng(run_seq)  # exploration noise, warm-up, minibatches
        self.obs_dim = int(obs_space.shape[0])
        self.low = space.low.astype(F32).reshape(-1)
        self.high = space.high.astype(F32).reshape(-1)
        try:
            from gesture_gym.agents.td3 import make_agent

            self.agent = make_agent(self.obs_dim, self.low, self.high, self.config,
                                    np.random.default_rng(init_seq))
        except ValueError as exc:
            self.env.close()
            raise UserError(f"{self.spec.name}: {exc}") from None
        self.buffer = ReplayBuffer(self.config.buffer_size, self.obs_dim, self.low.size)
        self.writer = NStepWriter(self.buffer, self.config.n_step, self.config.gamma)
        self.steps = 0
        self.wall = 0.0
        self.history: list[EpisodeStats] = []
        self.episode_step = 0  # steps so far in the current episode
        self.best: dict[str, Any] | None = None  # the best validated actor (see validate)
        self.meta: dict[str, Any] = {}  # the caller's notes (e.g. commands), kept in checkpoints
        self._env_seeded = False
        self._stop = False

    # Running ------------------------------------------------------------------------------
    @property
    def episode(self) -> int:
        """Episodes finished so far."""
        return len(self.history)

    @property
    def done(self) -> bool:
        return self.episode >= self.config.episodes

    def request_stop(self) -> None:
        """Stop at the end of the current env step (e.g. from a SIGINT handler)."""
        self._stop = True

    @property
    def stopped(self) -> bool:
        return self._stop

    def clear_stop(self) -> None:
        """Allow training on after a stop (e.g. a spent time budget)."""
        self._stop = False

    def _reset(self) -> np.ndarray:
        if not self._env_seeded:
            obs, _ = self.env.reset(seed=self.seed)
            self._env_seeded = True
        else:
            obs, _ = self.env.reset()
        return np.asarray(obs, F32)

    def train_episode(self, on_step: Callable[[Trainer], None] | None = None) -> EpisodeStats | None:
        """Run one episode, learning as it goes; None if a stop was requested before it ended.

        `on_step(trainer)` runs after every env step; its time is not counted as training.
        """
        env, agent, buf, rng, cfg = self.env, self.agent, self.buffer, self.rng, self.config
        writer = self.writer
        writer.clear()
        low, high = self.low, self.high
        starts = cfg.learning_starts
        self._apply_schedule()
        t0 = time.perf_counter()
        callback_time = 0.0
        start = self._snapshot()
        obs = self._reset()
        ret, length = 0.0, 0
        loss = 0.0
        with flush_denormals(), np.errstate(over="ignore", invalid="ignore"):  # caught below
            while True:
                if self.steps < cfg.warmup_steps:
                    action = rng.uniform(low, high).astype(F32)
                else:
                    action = agent.explore(obs, rng)
                next_obs, reward, terminated, truncated, _ = env.step(action)
                writer.add(obs, action, float(reward), next_obs,
                           terminal_flag(terminated, truncated, cfg.truncation_as_terminal),
                           terminated or truncated)
                self.steps += 1
                if self.steps >= starts and len(buf):  # n-step: the first rows come n-1 steps late
                    for _ in range(cfg.updates_per_step):
                        loss = agent.update(buf.sample(rng, cfg.batch_size), rng)
                    if not math.isfinite(loss):
                        break
                ret += float(reward)
                length += 1
                self.episode_step = length
                obs = np.asarray(next_obs, F32)
                if on_step is not None:
                    c0 = time.perf_counter()
                    on_step(self)
                    callback_time += time.perf_counter() - c0
                if terminated or truncated or self._stop:
                    break
        elapsed = time.perf_counter() - t0 - callback_time
        self.wall += elapsed
        if not math.isfinite(loss) or not self.agent_finite():
            self._restore(start)
            raise TrainingDiverged(
                f"training went non-finite in episode {self.episode + 1} (critic loss {loss:g}): "
                f"stopped after episode {self.episode}, the last finite one; lower --actor-lr / "
                "--critic-lr and train again")
        if not (terminated or truncated):
            self._restore(start)  # interrupted: as if the episode never began (resume is exact)
            return None
        recent = [s.ret for s in self.history[-(MOVING_AVERAGE - 1):]] + [ret]
        stats = EpisodeStats(self.episode + 1, ret, length, float(np.mean(recent)), self.steps,
                             agent.updates, self.wall, length / max(elapsed, 1e-9))
        self.history.append(stats)
        return stats

    def _apply_schedule(self) -> None:
        """This episode's noise and learning rates (gesture_gym.agents.schedule: decay, if asked for)."""
        from gesture_gym.agents.schedule import scheduled

        now = scheduled(self.config, self.episode)
        self.agent.noise_std = now.noise * self.agent.scale
        self.agent.set_learning_rates(now.actor_lr, now.critic_lr)

    def agent_finite(self) -> bool:
        """Whether every weight of the actor and critic is finite."""
        nets = (self.agent.actor, self.agent.critic)
        return all(bool(np.isfinite(a).all()) for n in nets for a in (*n.weights, *n.biases))

    def _snapshot(self) -> dict[str, Any]:
        """The state at an episode boundary, to come back to if the episode does not finish."""
        self.buffer.mark()
        return {"agent": self.agent.state_dict(), "rng": _rng_state(self.rng),
                "env_rng": _rng_state(self.env.unwrapped.np_random),
                "env_seeded": self._env_seeded, "steps": self.steps}

    def _restore(self, snap: dict[str, Any]) -> None:
        self.agent.load_state_dict(snap["agent"])
        self.buffer.rewind()
        self.rng = _rng_from_state(snap["rng"])
        self.env.unwrapped.np_random = _rng_from_state(snap["env_rng"])
        self._env_seeded = snap["env_seeded"]
        self.steps = snap["steps"]
        self.episode_step = 0

    def run(self, episodes: int | None = None,
            on_step: Callable[[Trainer], None] | None = None) -> Iterator[EpisodeStats]:
        """Yield each finished episode until `episodes` (default: the config's) or a stop."""
        total = self.config.episodes if episodes is None else episodes
        while self.episode < total and not self._stop:
            stats = self.train_episode(on_step)
            if stats is not None:
                yield stats

    # The policy ---------------------------------------------------------------------------
    def manifest(self) -> dict[str, Any]:
        """Everything about this run a policy manifest records (agents.training.manifest)."""
        from gesture_gym.agents.training.manifest import run_manifest

        return run_manifest(self)

    def policy(self, state: dict[str, torch.Tensor] | None = None) -> Policy:
        """The current deterministic policy (a copy: training on does not change it), or the
        one of an actor `state`."""
        actor = Actor(self.obs_dim, self.low.size, self.config.hidden, self.low, self.high)
        actor.load_state_dict(state if state is not None else self.agent.actor_state_dict())
        return Policy(actor, self.manifest())

    def validate(self, episodes: int, seed: int) -> bool:
        """Evaluate the current policy on seeds `seed..seed+episodes-1` and keep it if it is at
        least as good as the best so far (by mean, then min; a tie keeps the later, more trained
        one); True if it was kept. Use seeds apart from the evaluation's."""
        from gesture_gym.agents.evaluate import evaluate

        policy = self.policy()
        r = evaluate(policy.act, policy.make_env, episodes, seed)
        score = (r.mean, r.min)
        if self.best is not None and score < (self.best["mean"], self.best["min"]):
            return False
        self.best = {"episode": self.episode, "steps": self.steps, "mean": r.mean, "min": r.min,
                     "episodes": episodes, "seed": seed, "actor": self.agent.actor_state_dict(),
                     "critic": self.agent.critic.state_dict()}
        return True

    # Checkpoints --------------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        env_rng = self.env.unwrapped.np_random
        return {
            "format": CHECKPOINT_FORMAT, "version": 1,
            "env_name": self.spec.name, "seed": self.seed, "config": self.config.to_dict(),
            "agent": self.agent.state_dict(), "buffer": self.buffer.state_dict(),
            "rng": _rng_state(self.rng), "env_rng": _rng_state(env_rng),
            "env_seeded": self._env_seeded, "steps": self.steps, "wall": self.wall,
            "history": [s.to_row() for s in self.history], "meta": self.meta, "best": self.best,
        }

    def save_checkpoint(self, path: str | Path) -> None:
        """Write the whole training state to `path` atomically."""
        buf = io.BytesIO()
        torch.save(self.state_dict(), buf)
        write_bytes(path, buf.getvalue())

    @staticmethod
    def checkpoint_env(path: str | Path) -> str | None:
        """The env name a checkpoint was trained on (None if it cannot be read)."""
        try:
            state = torch.load(path, map_location="cpu", weights_only=True)
            return str(state["env_name"])
        except Exception:
            return None

    @classmethod
    def from_checkpoint(cls, path: str | Path, render_mode: str | None = None) -> Trainer:
        """A trainer in exactly the state `save_checkpoint` wrote."""
        path = Path(path)
        if not path.is_file():
            raise UserError(f"checkpoint {path} not found: train without --resume first")
        try:
            state = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as exc:
            raise UserError(f"checkpoint {path} is not readable (truncated or corrupt: "
                            f"{exc.__class__.__name__}): delete it and train afresh") from None
        if not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT:
            raise UserError(f"{path} is not a gesture-gym training checkpoint: "
                            "give the .ckpt that `gesture-gym train` wrote")
        trainer = cls(state["env_name"], DDPGConfig.from_dict(state["config"]), state["seed"],
                      render_mode=render_mode)
        try:
            trainer.load_state_dict(state)
        except (KeyError, ValueError, RuntimeError) as exc:
            raise UserError(f"checkpoint {path} does not fit this run ({exc}): "
                            "delete it and train afresh") from None
        return trainer

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.agent.load_state_dict(state["agent"])
        self.buffer.load_state_dict(state["buffer"])
        self.rng = _rng_from_state(state["rng"])
        self.env.unwrapped.np_random = _rng_from_state(state["env_rng"])
        self._env_seeded = bool(state["env_seeded"])
        self.steps = int(state["steps"])
        self.wall = float(state["wall"])
        self.history = [EpisodeStats(**row) for row in state["history"]]
        self.meta = dict(state.get("meta", {}))
        self.best = state.get("best")

    def close(self) -> None:
        self.env.close()
