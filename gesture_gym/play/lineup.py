"""Who plays beside the humans in a match: the agent (shipped, a ladder level, one that sees late, the
one trained in this window) or a league's agents from their files."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from gesture_gym.game.contest import Contest, contest_opponent
from gesture_gym.game.ladder import Level
from gesture_gym.game.match import MatchConfig
from gesture_gym.game.opponents import Opponent, load_opponent, policy_opponent
from gesture_gym.game.plans import league_agent
from gesture_gym.game.scoreboard import clean_name
from gesture_gym.play.options import GameOptions


@dataclass
class Lineup:
    """A match's agents: `opponent` (at ladder `level`, if one), or a league's agents by driver id
    with the names they play under."""

    opponent: Opponent | None = None
    level: Level | None = None
    league: dict[str, Opponent] = field(default_factory=dict)
    names: dict[str, str] = field(default_factory=dict)

    @classmethod
    def choose(cls, opts: GameOptions, config: MatchConfig, trained: Opponent | None,
               agent_level: int | None) -> Lineup:
        """The agents of a match of `config` (its env and mode); `trained`: the agent trained in this
        window, played until the env changes; `agent_level`: the ladder level asked (None: none)."""
        env_name, mode = config.env, config.game_mode
        if mode.from_files:
            return cls.league_of(opts, config)
        if trained is not None and trained.trained_env == env_name:
            return cls(trained)
        if not mode.needs_agent:
            return cls()
        policy = opts.policy if env_name == opts.match.env and agent_level is None else None
        if agent_level is None and not opts.agent_delay_ms and policy is None:
            return cls(load_opponent(env_name, policy))
        opponent, level = contest_opponent(env_name, Contest(agent_level, opts.agent_delay_ms), policy)
        return cls(opponent, level)

    @classmethod
    def league_of(cls, opts: GameOptions, config: MatchConfig) -> Lineup:
        """The league's agents from their files, named by --name (after the players') or file name."""
        given = opts.names[config.players:]
        out = cls()
        for i, path in enumerate(opts.league):
            driver = league_agent(i + 1)
            out.league[driver] = policy_opponent(config.env, path)
            out.names[driver] = clean_name(given[i] if i < len(given) else "", Path(path).stem)
        return out
