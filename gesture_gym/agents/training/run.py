"""`TrainRun(config, env, callbacks)`: the one training service. `train()` runs the episodes with
the callbacks around them; `finish()` lets them choose or polish the actor, evaluates it and
writes the policy and its manifest (built in agents.training.manifest)."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from gesture_gym.agents.train import TrainingDiverged
from gesture_gym.agents.training.callbacks import Callback
from gesture_gym.agents.training.config import TrainConfig
from gesture_gym.agents.training.manifest import policy_manifest
from gesture_gym.agents.training.paths import RunPaths

LAST = {"rule": "the weights at the end of training"}


class TrainRun:
    """One run: `env` is an env name (a fresh Trainer is made from `config`) or a Trainer (a
    resumed or warm-started one); files go under `paths`; `command` is how a user remakes it."""

    def __init__(self, config: TrainConfig, env: Any, callbacks: Sequence[Callback] = (), *,
                 paths: RunPaths | None = None, command: str = "",
                 render_mode: str | None = None) -> None:
        if isinstance(env, str):
            from gesture_gym.agents.train import Trainer

            env = Trainer(env, config.ddpg, config.seed, render_mode=render_mode)
        self.trainer = env
        self.config = config
        self.callbacks = list(callbacks)
        self.paths = paths if paths is not None else RunPaths(Path("runs"), self.trainer.spec.name)
        self.command = command
        self.actor_state: dict[str, Any] | None = None
        self.selection: dict[str, Any] = dict(LAST)
        self.evaluation: Any = None
        self._halt = False
        steppers = [cb for cb in self.callbacks if type(cb).on_step is not Callback.on_step]
        self._on_step = (lambda _t: [cb.on_step(self) for cb in steppers]) if steppers else None

    def halt(self) -> None:
        """End the loop once the current episode is over (a callback's stop)."""
        self._halt = True

    def episodes(self) -> Iterator[Any]:
        """Train, yielding each finished episode after the callbacks have seen it, until the
        config's episodes, a halt, or a stop request (e.g. Ctrl-C)."""
        t = self.trainer
        self._halt = False
        for cb in self.callbacks:
            cb.on_training_start(self)
        try:
            while t.episode < t.config.episodes and not t.stopped:
                for cb in self.callbacks:
                    cb.on_episode_start(self)
                if self._halt:
                    break
                stats = t.train_episode(self._on_step)
                if stats is None:
                    break
                for cb in self.callbacks:
                    cb.on_episode_end(self, stats)
                yield stats
                if self._halt:
                    break
        except TrainingDiverged:
            for cb in self.callbacks:
                cb.on_diverged(self)  # the trainer is back at its last finite episode
            raise
        finally:
            for cb in self.callbacks:
                cb.on_loop_end(self)

    def train(self) -> None:
        """Run the episodes (see `episodes`)."""
        for _ in self.episodes():
            pass

    def finish(self) -> Path:
        """Choose the actor (callbacks), evaluate it, write the policy + manifest; its path."""
        from gesture_gym.agents.evaluate import evaluate
        from gesture_gym.agents.policy import save_policy
        from gesture_gym.agents.snapshots import save_critic

        t = self.trainer
        self.actor_state = t.agent.actor_state_dict()
        self.selection = dict(LAST)
        for cb in self.callbacks:
            cb.on_training_end(self)
        policy = t.policy(self.actor_state)
        cfg = self.config
        self.evaluation = evaluate(policy.act, policy.make_env, cfg.eval_episodes, cfg.eval_seed)
        commands = list(t.meta.get("commands", [self.command]))
        entries: dict[str, Any] = {"commands": commands, "training": {"complete": t.done}}
        for cb in self.callbacks:
            entries.update(cb.entries(self))
        manifest = policy_manifest(
            t, selection=self.selection, evaluation=self.evaluation,
            command=commands[0] if len(commands) == 1 else " && ".join(commands), entries=entries)
        if cfg.with_critic:
            manifest["critic"] = save_critic(self.paths.policy, t)
        return save_policy(self.paths.policy, self.actor_state, manifest)

    def write_snapshot(self) -> Path:
        """The current policy as NAME-epEP.pt + manifest, evaluated as the final one is."""
        from gesture_gym.agents.evaluate import evaluate
        from gesture_gym.agents.policy import save_policy
        from gesture_gym.agents.snapshots import save_critic

        t, cfg = self.trainer, self.config
        ep = t.episode
        policy = t.policy()
        result = evaluate(policy.act, policy.make_env, cfg.eval_episodes, cfg.eval_seed)
        manifest = policy_manifest(
            t, selection={"rule": f"snapshot after episode {ep} of the run", "episode": ep,
                          "steps": t.steps}, evaluation=result, command=self.command)
        path = self.paths.snapshot(ep)
        if cfg.with_critic:
            manifest["critic"] = save_critic(path, t, t.agent.critic.state_dict())
        return save_policy(path, t.agent.actor_state_dict(), manifest)
