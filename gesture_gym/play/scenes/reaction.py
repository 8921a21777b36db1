"""The reaction check (K, or `play --reaction`): cue, turn the hand, timed; the median kept by name.

The time runs from the cue to the player's mapped action crossing the threshold, so it holds the
camera, the tracking and the person. Enter afterwards plays a new match with the agent seeing that
late (`--agent-delay me` does the same from the command line)."""

from __future__ import annotations

from dataclasses import replace

from gesture_gym.control.reaction import ReactionCheck
from gesture_gym.errors import UserError
from gesture_gym.game import reactions
from gesture_gym.game.scoreboard import clean_name
from gesture_gym.play.inputs import Command
from gesture_gym.play.scenes.base import USED, Go, Host, Say, Scene, Transition, register
from gesture_gym.ui import theme
from gesture_gym.ui.reaction_view import ReactionView, draw_reaction


@register
class Reaction(Scene):
    """Trials until the check is done; the sim clock stands still meanwhile."""

    name = "reaction"

    def __init__(self, seed: int = 0) -> None:
        self.check = ReactionCheck(seed=seed)
        self.kept: dict | None = None
        self.error = ""

    def enter(self, app: Host, now: float) -> Transition:
        app.session.close_turn()  # the check comes before (or between) the rounds
        app.session.note(now, "reaction check")
        return None

    def command(self, app: Host, cmd, now: float) -> Transition | bool:
        if cmd is Command.REACTION:  # K again: measure afresh
            return Go(Reaction(self.check.seed + 1))
        if cmd is Command.CONFIRM and self.check.done:
            s = app.session
            if self.kept is None:
                return app.new_match(now)
            s.opts = replace(s.opts, agent_delay_ms=self.kept["median_ms"])
            late = f"the agent sees {self.kept['median_ms']:.0f} ms late, as you do"
            return app.new_match(now), Say(late, 4.0)
        if cmd is Command.RESTART:  # R: back to the game as it was set
            return app.new_match(now)
        return USED if cmd is not Command.HELP else False  # the game's other keys wait until it is over

    def update(self, app: Host, now: float) -> Transition:
        s = app.session
        if self.check.done or not s.humans:
            return None
        decision = s.humans[0].decision
        self.check.update(now, 0.0 if decision is None else float(decision.value))
        if self.check.done and self.check.times_ms:
            name = clean_name(s.match.names.get("p1", ""), "Player 1")
            try:
                self.kept = reactions.keep(name, self.check.times_ms, self.check.false_starts,
                                           self.check.missed)
            except (OSError, UserError) as exc:
                self.error = f"could not keep it: {exc}"
            s.note(now, f"reaction {name}: {self.check.median_ms:.0f} ms")
        return None

    def view(self, app: Host) -> ReactionView:
        c, s = self.check, app.session
        decision = s.humans[0].decision if s.humans else None
        value = 0.0 if decision is None else float(decision.value)
        how = "turn your hand" if s.has_camera else "press Left or Right"
        rest = c.rest_value if c.state == "cue" else 0.0
        times = "   ".join(f"{t:.0f}" for t in c.times_ms)
        trial = "times" if c.done else f"trial {min(len(c.times_ms) + 1, c.trials)} of {c.trials}"
        lines = [trial + (f":  {times} ms" if times else "")]
        if c.last_note:
            lines.append(c.last_note)
        footer = "K: start again   R: back to the game   Esc: quit"
        if c.state == "rest":
            title, sub, colour = "READY", "bring your hand back to the middle and hold it still", theme.MUTED
        elif c.state == "wait":
            title, sub, colour = "WAIT...", f"hold still; when the screen says GO, {how}", theme.WARN
        elif c.state == "cue":
            title, sub, colour = "GO!", f"{how} now, either way", theme.GOOD
        else:
            median = c.median_ms
            title = "no reaction" if median is None else f"{median:.0f} ms"
            name = clean_name(s.match.names.get("p1", ""), "Player 1")
            sub = (f"{name}'s median of {len(c.times_ms)} (camera, tracking and you)" if median is not None
                   else "no trial got a response")
            colour = theme.HUMAN
            if self.kept is not None:
                lines.append(f"kept for {name}: the agent can see as late (--agent-delay me)")
                footer = f"Enter: play the agent {median:.0f} ms late   " + footer
            if self.error:
                lines.append(self.error)
        return ReactionView(title, sub, colour, value, rest, c.threshold, lines, footer)

    def draw(self, app: Host, surf, lay, now: float) -> None:
        draw_reaction(surf, self.view(app))
