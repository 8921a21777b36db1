"""Which agent plays and how late it sees, as the keys choose it in the game: L and E."""

from __future__ import annotations

from dataclasses import replace

from gesture_gym.play.scenes.base import Host, Say, Transition


class AgentChoice:
    """L: the agent ladder's next level (or, after a match, the agent predicted nearest an even one);
    E: the agent sees as late as player 1's kept reaction. Each starts a new match and says who plays."""

    def __init__(self, host: Host) -> None:
        self.host = host

    def change_level(self, now: float, level: int | None = None) -> Transition:
        """L: play the agent ladder's next level (or `level`), from a new match."""
        from gesture_gym.game.ladder import cycle_level
        from gesture_gym.play.rated import matched_level

        s = self.host.session
        top = s.ladder_top
        if top is None or s.opponent is None:
            return Say(f"no agent ladder for {s.spec.name}", 2.5)
        matched = matched_level(s) if level is None and s.match.finished else None
        if matched is not None:  # after a match: the agent predicted nearest an even match,
            s.opts = replace(s.opts, agent_delay_ms=matched.delay_ms)  # with its handicap
        if matched is not None and matched.level is None:  # an agent trained for that delay
            s.agent_level, s.opts = None, replace(s.opts, policy=matched.policy)
        else:
            level = matched.level if matched is not None else level
            s.agent_level = cycle_level(s.agent_level, top) if level is None else level
        return self.host.new_match(now), self.who_plays()

    def toggle_my_delay(self, now: float) -> Transition:
        """E: the agent sees as late as player 1's kept reaction (`--agent-delay me`), or at once again."""
        from gesture_gym.errors import UserError
        from gesture_gym.game import reactions
        from gesture_gym.game.scoreboard import clean_name

        s = self.host.session
        name = clean_name(s.match.names.get("p1", ""), "Player 1")
        try:
            mine = min(2000.0, reactions.median_ms(name))
        except UserError:
            return Say(f"no reaction kept for {name}: K measures it", 4.0)
        s.opts = replace(s.opts, agent_delay_ms=0.0 if s.opts.agent_delay_ms == mine else mine)
        return self.host.new_match(now), self.who_plays()

    def who_plays(self) -> Say:
        """Who the agent is now and how late it sees."""
        from gesture_gym.game.contest import seen_late_ms

        s = self.host.session
        ms = seen_late_ms(s.spec.name, s.opts.agent_delay_ms) if s.opts.agent_delay_ms else 0.0
        late = f", seeing {ms:.0f} ms late" if ms else ""
        who = f"agent {s.level.label}" if s.level else s.opponent.name if s.opponent else "no agent"
        return Say(f"{who}{late}", 4.0)
