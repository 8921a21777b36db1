"""The game's own commands (after the global ones and the base scene's): what each one does."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from gesture_gym.play.agent_choice import AgentChoice
from gesture_gym.play.inputs import Command
from gesture_gym.play.options import SLOWMO_STEPS
from gesture_gym.play.scenes.base import Go, Host, Say, Toggle, Transition
from gesture_gym.play.scenes.reaction import Reaction
from gesture_gym.play.sounds import toggle_mute
from gesture_gym.ui.sound import Sounds


class Commanded(Host, Protocol):
    """What the game's own commands use of the app (gesture_gym.play.game.GameApp)."""

    sounds: Sounds | None
    agents: AgentChoice

    def switch_env(self, now: float) -> None: ...
    def start_training(self, now: float) -> None: ...
    def calibrate(self, now: float) -> Transition: ...
    def cancel(self, now: float) -> None: ...
    def next_student(self, now: float) -> Transition: ...
    def set_slowmo(self, now: float, rate: float) -> None: ...


class OwnCommands:
    """A command -> its transition (or None) at loop time `now`, for the app to apply."""

    def __init__(self, app: Commanded) -> None:
        self.app = app
        self.table: dict[Command, Callable[[float], Transition]] = {
            Command.HELP: lambda now: Toggle("help"),
            Command.NEXT_ENV: app.switch_env,
            Command.SLOWMO: self.next_slowmo,
            Command.TRAIN: app.start_training,
            Command.SHARE_UP: lambda now: self.change_share(0.1),
            Command.SHARE_DOWN: lambda now: self.change_share(-0.1),
            Command.CALIBRATE: app.calibrate,
            Command.MUTE: lambda now: Say(toggle_mute(app.sounds)),
            Command.LEVEL: app.agents.change_level,
            Command.VALUE: self.value_map,
            Command.CANCEL: app.cancel,
            Command.REACTION: lambda now: Go(Reaction()),
            Command.NEXT_STUDENT: app.next_student,
            Command.MY_DELAY: app.agents.toggle_my_delay,
            Command.RESTART: app.restart_round,
        }

    def get(self, cmd: Command) -> Callable[[float], Transition] | None:
        return self.table.get(cmd)

    def next_slowmo(self, now: float) -> None:
        """S: the next slow-motion rate (1x, 0.5x, 0.25x, ...), for everyone."""
        rate = self.app.session.sim.rate
        i = SLOWMO_STEPS.index(rate) if rate in SLOWMO_STEPS else -1
        self.app.set_slowmo(now, SLOWMO_STEPS[(i + 1) % len(SLOWMO_STEPS)])

    def change_share(self, by: float) -> Transition:
        """+/-: the human's share of an assist round's action (modes that share it)."""
        s = self.app.session
        if not s.config.game_mode.shares:
            return None
        s.set_share(s.assist_share + by)
        return Say(f"your share: {s.assist_share:.0%}")

    def value_map(self, now: float) -> Transition:
        """V: the agent's value map over the camera, where there is one."""
        if self.app.session.value_map() is None:
            return Say("the value map is Pendulum's (an agent with a critic)")
        return Toggle("value")
