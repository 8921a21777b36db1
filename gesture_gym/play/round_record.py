"""What a match keeps of each round for its pictures (tracks, plot data, the agent's value map), and
a turn as the results JSON writes it."""

from __future__ import annotations

from gesture_gym.game.contest import value_model, value_source
from gesture_gym.game.ladder import Level
from gesture_gym.game.match import Match, Turn
from gesture_gym.game.trajectory import PlayerTrack, family_of, plot_data


def turn_report(turn: Turn, finished: bool = True) -> dict:
    """A turn as the results JSON keeps it: its plan, and each lane's score, seeds and steps."""
    return {
        "round": turn.plan.round, "turn": turn.plan.turn, "seed": turn.plan.seed,
        "finished": finished,
        "lanes": [{"owner": lane.plan.owner, "drivers": list(lane.plan.drivers),
                   "combine": lane.plan.combine, "score": lane.score.as_dict(),
                   "episode_seeds": [e.seed for e in lane.arena.episodes if e.steps],
                   "steps": [r.as_dict() for r in lane.records],
                   "driver_actions": lane.driver_actions} for lane in turn.lanes],
    }


class RoundRecord:
    """One match's rounds as its pictures need them: each round's lanes as tracks, then its plot data."""

    def __init__(self, env_name: str) -> None:
        self.env_name = env_name
        self.tracks: dict[int, list[PlayerTrack]] = {}  # each round's lanes, for its plots
        self.plots: dict[int, dict] = {}  # each finished round's plot data

    def keep(self, turn: Turn, match: Match) -> None:
        """Keep the turn's lanes as plot tracks (before `match` counts it); a round's plot data once
        all its turns are in."""
        r = turn.plan.round
        tracks = self.tracks.setdefault(r, [])
        for lane in turn.lanes:
            track = PlayerTrack(lane.plan.owner)
            for rec, obs in zip(lane.records, lane.observations, strict=True):
                track.add(rec.t, obs, rec.action, rec.episode)
            tracks[:] = [t for t in tracks if t.player != track.player] + [track]
        done = len([x for x in match.results if x.plan.round == r]) + 1
        if done == len(match.plans_of_round(r)) and family_of(self.env_name):
            title = f"round {r}: what each player did ({self.env_name})"
            self.plots[r] = plot_data(self.env_name, tracks, title)


class ValueMaps:
    """The agent's value map on Pendulum (batched act, critic, the grid), made once per agent file."""

    def __init__(self) -> None:
        self._made: tuple | None = None

    def get(self, env_name: str, level: Level | None, policy: str | None):
        """(act, critic, value map) of the agent played, or None when it has no critic."""
        path = value_source(env_name, level, policy)
        if path is None:
            return None
        if self._made is None or self._made[0] != path:
            from gesture_gym.agents.value_map import value_map

            act, critic = value_model(path)
            self._made = (path, act, critic, value_map(act, critic))
        return self._made[1:]
