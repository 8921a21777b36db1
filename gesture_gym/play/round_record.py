"""What a match keeps of each round for its pictures (tracks, plot data, the agent's value map), and
a turn as the results JSON writes it."""

from __future__ import annotations

from gesture_gym.errors import UserError
from gesture_gym.game.contest import value_model, value_source
from gesture_gym.game.ladder import load_ladder
from gesture_gym.game.match import Turn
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
    """The session's round pictures and ladder: a mixin over its match, spec, level and options."""

    def keep_tracks(self, turn: Turn) -> None:
        """Keep the turn's lanes as plot tracks; a round's plot data once all its turns are in."""
        r = turn.plan.round
        tracks = self.round_tracks.setdefault(r, [])
        for lane in turn.lanes:
            track = PlayerTrack(lane.plan.owner)
            for rec, obs in zip(lane.records, lane.observations, strict=True):
                track.add(rec.t, obs, rec.action, rec.episode)
            tracks[:] = [t for t in tracks if t.player != track.player] + [track]
        done = len([x for x in self.match.results if x.plan.round == r]) + 1
        if done == len(self.match.plans_of_round(r)) and family_of(self.spec.name):
            title = f"round {r}: what each player did ({self.spec.name})"
            self.round_plots[r] = plot_data(self.spec.name, tracks, title)

    @property
    def ladder_top(self) -> int | None:
        """The highest level of this env's ladder (None: it has none)."""
        try:
            return load_ladder(self.spec.name)[-1].level
        except UserError:
            return None

    def value_map(self):
        """(batched act, critic, the grid) of the agent's value map on Pendulum, else None; made
        once per env and agent."""
        path = value_source(self.spec.name, self.level, self.opts.policy)
        if path is None:
            return None
        if getattr(self, "_value", (None,))[0] != path:
            from gesture_gym.agents.value_map import value_map

            act, critic = value_model(path)
            self._value = (path, act, critic, value_map(act, critic))
        return self._value[1:]
