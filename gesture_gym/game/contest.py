"""Who the agent is in a contest: a ladder level, and how late it sees (`--agent-delay`).

A delayed agent keeps a memory of what it saw; `reset()` it when a turn starts.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import gymnasium as gym

from gesture_gym import envs
from gesture_gym.agents.delay import DelayedActor, delay_steps, manifest_delay, neutral_action
from gesture_gym.errors import UserError
from gesture_gym.game import families
from gesture_gym.game.ladder import Level, ladder_priors, load_ladder, pick_level
from gesture_gym.game.opponents import Opponent, default_policy, load_opponent, policy_opponent
from gesture_gym.game.ratings import agent, with_prior
from gesture_gym.game.ratings import delayed as rated_late


@dataclass(frozen=True)
class Contest:
    """The agent's settings: ladder level (None: the shipped agent) and delay in milliseconds."""

    level: int | None = None
    delay_ms: float = 0.0


def level_opponent(env_name: str, level: int) -> tuple[Opponent, Level]:
    """Ladder level `level`'s policy playing `env_name`, named for the screen."""
    lv = pick_level(env_name, level)
    top = load_ladder(env_name)[-1].level
    opp = policy_opponent(env_name, lv.policy)
    note = f"level {lv.level} of {top}: score {lv.score:.0f}/100, after {lv.episode} training episodes"
    if opp.trained_env != env_name:
        note += f" (trained on {opp.trained_env})"
    who = replace(opp.who, label=f"level {lv.level} ({env_name})") if opp.who else None
    return replace(opp, name=f"agent level {lv.level}", note=note, who=who), lv


def delayed(opponent: Opponent, env_name: str, ms: float, augmented_steps: int = 0) -> Opponent:
    """`opponent` acting on what it saw `ms` ago (rounded to env steps); a policy trained under a
    delay of `augmented_steps` is fed its actions in flight."""
    probe = envs.spaces(env_name)
    dt, space = probe.dt, probe.action
    if not isinstance(space, gym.spaces.Box):
        raise UserError(f"--agent-delay needs a continuous env, not {env_name}")
    steps = delay_steps(ms, dt)
    if augmented_steps and steps != augmented_steps:
        raise UserError(f"this policy was trained under {augmented_steps * dt * 1000:.0f} ms of "
                        f"delay: play it with --agent-delay {augmented_steps * dt * 1000:.0f}")
    if steps == 0 and not augmented_steps:
        return opponent
    actor = DelayedActor(opponent.act, steps, neutral_action(space), bool(augmented_steps))
    note = f"{opponent.note}; sees {steps * dt * 1000:.0f} ms late" if opponent.note else \
        f"sees {steps * dt * 1000:.0f} ms late"
    who = rated_late(opponent.who, steps * dt * 1000) if opponent.who else None
    return replace(opponent, act=actor, note=note, who=who)


def fair_opponent(env_name: str, path: str) -> Opponent:
    """A policy trained under a delay (its observation carries the actions in flight)."""
    from gesture_gym.agents.policy import load_policy

    policy = load_policy(path)
    if envs.get_spec(env_name).env_id != policy.env_id:
        raise UserError(f"{path} was trained on {policy.env_name}: play it with --env "
                        f"{policy.env_name}")
    d = manifest_delay(policy.manifest)
    return Opponent("fair agent", policy.act, f"trained under a delay of {d} env steps",
                    policy.env_name, agent(path, f"fair {Path(path).name}"))


def contest_opponent(env_name: str, contest: Contest, policy: str | None = None
                     ) -> tuple[Opponent, Level | None]:
    """The agent for a contest: the level's (or `policy`, or the shipped one), delayed as asked; with
    a delay and neither, the shipped agent trained under the delay nearest it, at its own delay."""
    level, trained_delay = None, 0
    if contest.level is not None:
        if policy is not None:
            raise UserError("give --policy or --agent-level, not both")
        opp, level = level_opponent(env_name, contest.level)
    elif policy is not None and policy_delay(policy, env_name):
        trained_delay = policy_delay(policy, env_name)
        opp = fair_opponent(env_name, policy)
    elif policy is None and contest.delay_ms and (nearest := trained_nearest(env_name, contest.delay_ms)):
        trained_delay = policy_delay(str(nearest), env_name)  # the shipped agent trained nearest the delay
        opp = fair_opponent(env_name, str(nearest))
        trained_ms = trained_delay * envs.spaces(env_name).dt * 1000
        if abs(seen_late_ms(env_name, contest.delay_ms) - trained_ms) > 1e-6:
            opp = replace(opp, note=f"{opp.note} (the nearest to the {contest.delay_ms:.0f} ms asked)")
        contest = replace(contest, delay_ms=trained_ms)
    else:
        opp = load_opponent(env_name, policy)
    if contest.delay_ms or trained_delay:
        opp = delayed(opp, env_name, contest.delay_ms, trained_delay)
    if opp.who is not None:  # a shipped agent starts its rating where the bench measured it
        opp = replace(opp, who=with_prior(opp.who, ladder_priors(env_name)))
    return opp, level


def delay_pool(env_name: str) -> list[tuple[int, Path, bool]]:
    """The shipped policies trained under a delay on `env_name` (policies/<env>-*.pt with a manifest
    saying so): (the delay in env steps, the file, whether it is a run's earlier snapshot)."""
    import json

    from gesture_gym.agents.policy import policies_dir

    out = []
    for manifest in sorted(policies_dir().glob(f"{env_name}-*.json")):
        try:
            m = json.loads(manifest.read_text())
        except (OSError, ValueError):
            continue
        if not isinstance(m, dict) or not (steps := manifest_delay(m)):
            continue
        weights = manifest.with_name(str(m.get("weights", "")))
        if (m.get("env") or {}).get("name") == env_name and weights.suffix == ".pt" and weights.is_file():
            out.append((steps, weights, str((m.get("selection") or {}).get("rule", "")).startswith("snapshot")))
    return out


def delay_trained(env_name: str) -> dict[int, Path]:
    """Each delay's kept policy (not a run's snapshot) on `env_name`, by the delay in env steps."""
    out: dict[int, Path] = {}
    for steps, path, snapshot in delay_pool(env_name):
        if not snapshot:
            out.setdefault(steps, path)
    return out


def trained_nearest(env_name: str, ms: float) -> Path | None:
    """The shipped policy trained under the delay nearest `ms` (the shorter of two as near), or None."""
    have = delay_trained(env_name)
    if not have or not isinstance(envs.spaces(env_name).action, gym.spaces.Box):
        return None
    steps = delay_steps(ms, envs.spaces(env_name).dt)
    return have[min(have, key=lambda d: (abs(d - steps), d))]


def seen_late_ms(env_name: str, ms: float) -> float:
    """The delay an agent asked to see `ms` late really has: whole env steps, in ms."""
    dt = envs.spaces(env_name).dt
    return delay_steps(ms, dt) * dt * 1000


def policy_delay(path: str, env_name: str | None = None) -> int:
    """The delay in env steps the policy in `path` was trained under (0: none; an SB3 or CleanRL
    file, read for `env_name`, has none)."""
    from gesture_gym.agents.policy import load_policy

    return manifest_delay(load_policy(path, env_name).manifest)


def reset_agent(act: object) -> None:
    """Forget what a delayed agent saw (at a turn's start); nothing for other agents."""
    reset = getattr(act, "reset", None)
    if callable(reset):
        reset()



def value_source(env_name: str, level: Level | None, policy: str | None = None):
    """The policy file whose critic draws Pendulum's value map: the level's, or the agent's
    (`policy`, else the shipped one the game plays) if it has a critic, else the top of the
    ladder (the master); None off Pendulum or with none."""
    if not families.of_env(env_name).value_map:
        return None
    def candidates():  # the agent's file looked up only when the level has no critic
        if level is not None:
            yield level.policy
        yield Path(policy) if policy else default_policy(env_name)

    for path in candidates():
        if path is not None and path.with_name(f"{path.stem}-critic.pt").is_file():
            return path
    try:
        return load_ladder(env_name)[-1].policy
    except UserError:
        return None


def value_model(path):
    """(batched act, critic) of the policy in `path`, for gesture_gym.agents.value_map."""
    from gesture_gym.agents.policy import load_policy
    from gesture_gym.agents.snapshots import load_critic

    policy = load_policy(path)
    return policy.act, load_critic(path, policy.manifest)
