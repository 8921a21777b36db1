"""The end of a match: Results (with the players' names typed in) and the Scoreboard."""

from __future__ import annotations

from gesture_gym.game.scoreboard import clean_name
from gesture_gym.play.inputs import Command, Text
from gesture_gym.play.report import save_results
from gesture_gym.play.scenes.base import USED, Go, Host, Scene, Toggle, Transition, register
from gesture_gym.ui import screens, theme
from gesture_gym.ui.round_plots import draw_pictures


def _pictures(app: Host, cmd) -> Transition | bool:
    """P (or Enter over them): the round's pictures full size, one at a time, if there are any (the
    last one's P goes back); False: not P."""
    if cmd is Command.PICTURES or (cmd is Command.CONFIRM and app.has("pictures")):
        pics = app.presenter.pictures
        count = pics.count(app.session)
        if not count:
            return USED
        if app.has("pictures") and pics.page + 1 < count:
            pics.page += 1
            return USED
        pics.page = 0
        return Toggle("pictures")
    return False


@register
class Results(Scene):
    """Who won; each human who played types a name (Enter), then the scores are saved."""

    name = "results"
    layer = 3

    def __init__(self) -> None:
        self.naming: list[str] = []
        self.typed = ""

    def enter(self, app: Host, now: float) -> Transition:
        s = app.session
        played = {p for res in s.match.results for p in res.plan.humans}
        self.naming = [h.id for h in s.humans if h.id in played and s.config.game_mode.humans_play
                       and h.id not in s.named]  # a name typed before the round is not asked again
        return None

    @property
    def wants_text(self) -> bool:
        return bool(self.naming)

    def command(self, app: Host, cmd, now: float) -> Transition | bool:
        if (shown := _pictures(app, cmd)) is not False:
            return shown
        if self.naming:  # letters type the name, so they are no commands here
            if isinstance(cmd, Text):
                self.typed = (self.typed + cmd.text)[:24]
            elif cmd is Command.ERASE:
                self.typed = self.typed[:-1]
            elif cmd is Command.CONFIRM:
                names = app.session.match.names
                hid = self.naming.pop(0)
                names[hid] = clean_name(self.typed, names[hid])
                self.typed = ""
                if not self.naming:
                    save_results(app.session, now)
                    return Go(Scoreboard())
            return USED
        if cmd is Command.CONFIRM:
            save_results(app.session, now)
            return Go(Scoreboard())
        if cmd is Command.RESTART:
            return app.new_match(now)
        return False

    def draw(self, app: Host, surf, lay, now: float) -> None:
        area = screens.results(surf, app.presenter.results.results_view(self.naming, self.typed))
        pics = app.presenter.pictures
        count = pics.count(app.session)
        if count and area.h >= 40:  # the last round's pictures in miniature in the room left (P: full size)
            with theme.as_role("preview"):  # the saved pictures, scaled down: P shows each readable
                drawn = pics.of(app.session)
            draw_pictures(surf, area, drawn, "")


@register
class Scoreboard(Scene):
    """The best scores on this env; Enter or R play again."""

    name = "scoreboard"
    layer = 3

    def command(self, app: Host, cmd, now: float) -> Transition | bool:
        if (shown := _pictures(app, cmd)) is not False:
            return shown
        if cmd in (Command.CONFIRM, Command.RESTART):
            return app.new_match(now)
        return False

    def draw(self, app: Host, surf, lay, now: float) -> None:
        screens.scoreboard(surf, app.presenter.results.board_view())
