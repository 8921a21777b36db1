"""'What would it do?': the clip's hand until S seconds, then an agent from that exact state.

The state is reached again, not copied: a fresh arena from the replay's seed is stepped with the
hand's own actions (at full precision) up to the takeover step, and its observation must equal the
one the hand acted on there, bit for bit. From there the agent plays on to the clip's end (episodes
that end are reset, as the replay resets them), beside the hand's recorded continuation.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gesture_gym.errors import UserError
from gesture_gym.game.arena import Arena
from gesture_gym.game.match import Lane, Limits
from gesture_gym.game.trajectory import PlayerTrack


def takeover_step(lane: Lane, at: float) -> int:
    """The first step at or after `at` seconds; a UserError if the clip has no step on both sides."""
    times = [r.t for r in lane.records]
    k = sum(1 for t in times if t < at - 1e-9)
    if k == 0 or k >= len(times):
        end = times[-1] if times else 0.0
        raise UserError(f"--takeover {at:g}: choose a time inside the clip's play, between {lane.arena.dt:g} "
                        f"and {end:.2f} s")
    return k


def _steps(lane: Lane) -> list[tuple[Any, Any, float]]:
    """The lane's (observation, action, reward) of every step so far, across its episodes."""
    return [(o, a, r) for ep in lane.transitions.episodes
            for o, a, r in zip(ep.observations, ep.actions, ep.rewards, strict=True)]


def _fork(env_name: str, seed: int, steps, k0: int, render_mode: str | None) -> Arena:
    """A fresh arena from `seed` stepped with the hand's first `k0` actions: the hand's state at k0."""
    arena = Arena(env_name, seed=seed, render_mode=render_mode)
    for _, action, _ in steps[:k0]:
        arena.step(action)
    if not np.array_equal(arena.obs, steps[k0][0]):
        arena.close()
        raise RuntimeError(f"{env_name} did not come back to the same state from the same actions")
    return arena


class Ghost:
    """The agent's future as the replay goes: from the takeover step on, a second arena (forked as
    `takeover` forks it) that the agent steps once for each step of the hand, for replay.mp4 to draw."""

    def __init__(self, env_name: str, seed: int, at: float, act, agent: str) -> None:
        self.env_name, self.seed, self.at, self.act, self.agent = env_name, seed, at, act, agent
        self.arena: Arena | None = None
        self.k0: int | None = None
        self.ret, self.steps = 0.0, 0
        self._picture, self._version = None, -1

    def follow(self, lane: Lane) -> None:
        """Catch up with the hand: fork once the hand reaches S, then one agent step per hand step."""
        records = lane.records
        if self.k0 is None:
            if not records or records[-1].t < self.at - 1e-9:
                return
            self.k0 = sum(1 for r in records if r.t < self.at - 1e-9)
            if self.k0 == 0:
                return  # S before the first step: `takeover` says so in one line
            self.arena = _fork(self.env_name, self.seed, _steps(lane), self.k0, "rgb_array")
            self.limits = Limits(self.arena.env.action_space)
        while self.arena is not None and self.k0 + self.steps < len(records):
            reward, _ = self.arena.step(self.limits.clip(self.act(self.arena.obs)))
            self.ret += reward
            self.steps += 1

    def picture(self) -> np.ndarray | None:
        """The agent's env as it is now (None before S)."""
        if self.arena is None:
            return None
        if self.arena.version != self._version:
            self._picture, self._version = self.arena.render(), self.arena.version
        return self._picture

    def close(self) -> None:
        if self.arena is not None:
            self.arena.close()


def takeover(env_name: str, seed: int, lane: Lane, at: float, act, agent: str) -> tuple[dict[str, Any],
                                                                                           list[PlayerTrack]]:
    """Both futures from the takeover step: the results' `takeover` entry and the plot's two tracks."""
    k0 = takeover_step(lane, at)
    steps = _steps(lane)
    arena = _fork(env_name, seed, steps, k0, None)
    try:
        limits = Limits(arena.env.action_space)
        hand, mine = PlayerTrack("p1"), PlayerTrack("agent")
        rows, ret = [], 0.0
        for k in range(k0, len(steps)):
            t = lane.records[k].t
            obs, episode = arena.obs, len(arena.episodes) - 1  # the same numbering as the hand's
            action = limits.clip(act(obs))
            mine.add(t, obs, action, episode)
            reward, _ = arena.step(action)
            ret += reward
            rows.append({"t": t, "action": [round(float(a), 6) for a in np.atleast_1d(action)],
                         "reward": round(reward, 6), "episode": episode})
    finally:
        arena.close()
    for k, (obs, action, _) in enumerate(steps):
        hand.add(lane.records[k].t, obs, action, lane.records[k].episode)
    hand_ret = sum(r for _, _, r in steps[k0:])
    entry = {"at": at, "step": k0, "t": lane.records[k0].t, "agent": agent, "same_state": True,
             "hand": {"return": round(hand_ret, 6), "steps": len(steps) - k0},
             "agent_future": {"return": round(ret, 6), "steps": rows}}
    return entry, [hand, mine]
