"""Datasets of human play in Minari's format (#28): `store` keeps them, `episodes` makes them from lanes."""

from __future__ import annotations

from gesture_gym.datasets.episodes import Played


def save_lane(name: str, env_name: str, lane, played: Played) -> int:
    """Append a human lane's episodes to dataset NAME; returns how many episodes were added."""
    from gesture_gym.datasets import store
    from gesture_gym.datasets.episodes import buffers

    env = lane.arena.env
    pairs = [(buf, played.metadata(ep)) for buf, ep in buffers(lane.transitions, env.action_space,
                                                               lane.arena.obs)]
    store.append(name, env_name, env, pairs)
    return len(pairs)


__all__ = ["Played", "save_lane"]
