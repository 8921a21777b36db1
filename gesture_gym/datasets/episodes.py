"""A lane's human play as Minari episode buffers, with each episode's metadata (player, mapping, seed)."""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import datetime
from typing import Any

import gymnasium as gym
import numpy as np

from gesture_gym.game.transitions import EpisodeSteps, Transitions


@dataclass(frozen=True)
class Played:
    """Who played a lane, and how: what each episode of it carries as metadata."""

    player: str  # the name typed at the game, or the clip's name in a replay
    mapping: str  # the gesture mapping (roll, position, ...)
    source: str  # "play" (live, or play --video CLIP) or "replay"
    clip: str = ""  # the clip's or landmarks file's name, if any
    when: str = field(default_factory=lambda: datetime.now().astimezone().isoformat(timespec="seconds"))
    turn: int | None = None  # play: the turn of the session it was played in (R takes that turn back)
    run: str = ""  # play: the session's own mark, so a turn played again is taken back from it alone

    def metadata(self, ep: EpisodeSteps) -> dict[str, Any]:
        """Each episode's own metadata (Minari adds its id, steps and seed)."""
        meta = {"player": self.player, "mapping": self.mapping, "source": self.source, "clip": self.clip,
                "when": self.when}
        if self.turn is not None:
            meta.update(turn=self.turn, run=self.run)
        return meta


def buffers(transitions: Transitions, space: gym.Space, last_obs) -> list[tuple[Any, EpisodeSteps]]:
    """Minari EpisodeBuffers of a lane's episodes with at least one step, each with its steps.

    An episode still running when the lane stopped (the round's or the clip's end) ends truncated on
    the observation the lane was left in (`last_obs`)."""
    from minari.data_collector.episode_buffer import EpisodeBuffer

    out = []
    for ep in transitions.episodes:
        if not ep.actions:
            continue
        final = ep.final_observation if ep.ended else np.asarray(last_obs)
        terminations = [False] * len(ep.actions)
        truncations = [False] * len(ep.actions)
        terminations[-1] = ep.terminated
        truncations[-1] = ep.truncated or not ep.ended
        dtype = space.dtype if isinstance(space, gym.spaces.Box) else np.int64
        out.append((EpisodeBuffer(
            seed=ep.seed,
            observations=np.stack([*ep.observations, final]),
            actions=np.stack([np.asarray(a, dtype=dtype) for a in ep.actions]),
            rewards=np.asarray(ep.rewards, np.float64),
            terminations=np.asarray(terminations),
            truncations=np.asarray(truncations),
        ), ep))
    return out
