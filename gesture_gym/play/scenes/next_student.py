"""Between students (N): the day's leaderboard, and the next student's name typed before the round."""

from __future__ import annotations

from gesture_gym.game.scoreboard import clean_name
from gesture_gym.play.inputs import Command, Text
from gesture_gym.play.scenes.base import USED, Host, Scene, Transition, register
from gesture_gym.ui.day_view import draw_next_student


@register
class NextStudent(Scene):
    """The screen a teacher leaves up between turns: each player types a name (Enter alone keeps the
    last one), then the match starts with the same settings."""

    name = "next_student"
    layer = 3
    tracks = False

    def __init__(self) -> None:
        self.naming: list[str] = []
        self.typed = ""

    def enter(self, app: Host, now: float) -> Transition:
        s = app.session
        s.close_turn()  # the name comes before the round
        self.naming = [h.id for h in s.humans] if s.config.game_mode.humans_play else []
        s.note(now, "next student")
        return None if self.naming else app.opening(now)

    @property
    def wants_text(self) -> bool:
        return bool(self.naming)

    def command(self, app: Host, cmd, now: float) -> Transition | bool:
        if not self.naming:
            return False
        if isinstance(cmd, Text):
            self.typed = (self.typed + cmd.text)[:24]
        elif cmd is Command.ERASE:
            self.typed = self.typed[:-1]
        elif cmd is Command.CONFIRM:
            s = app.session
            hid = self.naming.pop(0)
            s.match.names[hid] = clean_name(self.typed, s.match.names[hid])
            s.named.add(hid)  # the results do not ask again
            s.note(now, f"next: {s.match.names[hid]}")
            self.typed = ""
            if not self.naming:
                return app.opening(now)
        return USED  # letters type the name: no commands here

    def draw(self, app: Host, surf, lay, now: float) -> None:
        if self.naming:
            draw_next_student(surf, app.presenter.results.next_student_view(self.naming[0], self.typed))
