"""The scene and overlay contract, the transitions scenes return, and the registry of scenes by name.

A scene never changes the stack itself: `update` and `command` return a transition as a value
(`Go` replaces the base scene, `Push` / `Pop` / `Toggle` an overlay, `Say` a passing message, a
tuple several in order), and
the app applies it. Scenes see the app through `Host`, the few things of it they use.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

if TYPE_CHECKING:
    from gesture_gym.play.gesturing import GestureCommands
    from gesture_gym.play.present import Presenter
    from gesture_gym.play.session import Session
    from gesture_gym.play.ticks import SourceState
    from gesture_gym.play.training import TrainingRun

SCENES: dict[str, type[Scene]] = {}


def register(cls: type[Scene]) -> type[Scene]:
    """Class decorator: the scene or overlay reachable by its name (`Toggle(name)`, the tests)."""
    SCENES[cls.name] = cls
    return cls


@dataclass(frozen=True)
class Go:
    """Make `scene` the base scene."""

    scene: Scene


@dataclass(frozen=True)
class Push:
    """Stack `overlay` over the base scene."""

    overlay: Overlay


@dataclass(frozen=True)
class Pop:
    """Take `overlay` (an overlay, or every one of that name) off the stack."""

    overlay: Overlay | str


@dataclass(frozen=True)
class Toggle:
    """Show the registered overlay `name`, or hide it if it shows."""

    name: str


@dataclass(frozen=True)
class Say:
    """A passing message at the bottom of the screen (and in the log) for `seconds`."""

    message: str
    seconds: float = 2.5


# None: nothing changes; a tuple: each in order
Transition = Go | Push | Pop | Toggle | Say | tuple | None
USED = ()  # a command a scene used that changes nothing on the stack


class Host(Protocol):
    """What scenes use of the app (gesture_gym.play.game.GameApp)."""

    session: Session
    presenter: Presenter
    hands_free: GestureCommands | None
    source: SourceState  # the source's state at the last tick

    @property
    def phase(self) -> str: ...
    @property
    def trainer(self) -> TrainingRun | None: ...
    def has(self, name: str) -> bool: ...
    def holds(self, what: str = "clock") -> bool: ...
    def sync_clock(self, now: float) -> None: ...
    def say(self, message: str, now: float, seconds: float = 2.5) -> None: ...
    def begin_turn(self, now: float) -> Transition: ...
    def end_turn(self, now: float) -> Transition: ...
    def restart_round(self, now: float) -> Transition: ...
    def new_match(self, now: float) -> Transition: ...
    def opening(self, now: float) -> Transition: ...
    def cancel_training(self, now: float) -> None: ...


class Scene:
    """A screen: the base of the stack. Only a scene with `steps_sim` lets the sim clock run."""

    name: ClassVar[str] = ""
    steps_sim: ClassVar[bool] = False
    layer: ClassVar[int] = 0  # drawing order among the scene and the overlays (low first)
    draw_fps: ClassVar[float | None] = None  # a base scene's redraw rate (None: the env's render rate)
    tracks: ClassVar[bool] = True  # whether hands are tracked under this base scene

    def enter(self, app: Host, now: float) -> Transition:
        """Became the base scene (or was stacked) at loop time `now`; a transition if it moves on at once."""
        return None

    def command(self, app: Host, cmd: Any, now: float) -> Transition | bool:
        """A command (gesture_gym.play.inputs): False if not this scene's (the app's own commands then
        run), else the transition it makes (`USED` for none)."""
        return False

    def update(self, app: Host, now: float) -> Transition:
        """Move on to loop time `now`; the transition it makes, if any."""
        return None

    def draw(self, app: Host, surf: Any, lay: Any, now: float) -> None:
        """Draw over the game screen (already drawn into the pygame surface `surf`, with the layout
        `lay` of gesture_gym.ui.game_view)."""

    @property
    def wants_text(self) -> bool:
        """Whether letters type text here (a name) instead of being commands."""
        return False

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


class Overlay(Scene):
    """Stacked over the base scene; says whether it holds the sim clock (and a countdown)."""

    holds_clock: Any = False  # a bool, or a property of the overlay's state
    holds_countdown: Any = False
