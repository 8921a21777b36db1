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


def takeover(env_name: str, seed: int, lane: Lane, at: float, act, agent: str) -> tuple[dict[str, Any],
                                                                                           list[PlayerTrack]]:
    """Both futures from the takeover step: the results' `takeover` entry and the plot's two tracks."""
    k0 = takeover_step(lane, at)
    steps = [(o, a, r) for ep in lane.transitions.episodes
             for o, a, r in zip(ep.observations, ep.actions, ep.rewards, strict=True)]
    arena = Arena(env_name, seed=seed, render_mode=None)
    try:
        for _, action, _ in steps[:k0]:
            arena.step(action)
        if not np.array_equal(arena.obs, steps[k0][0]):
            raise RuntimeError(f"{env_name} did not come back to the same state from the same actions")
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
