"""The scene and overlay contract, and the registry of scenes by name."""

from __future__ import annotations

from typing import Any, ClassVar

# Scenes are called with the app (gesture_gym.play.game.GameApp, which imports them: hence Any here), a
# command (gesture_gym.play.inputs), a pygame surface and the game screen's layout
# (gesture_gym.ui.game_view.Layout).
GameApp = Any

SCENES: dict[str, type[Scene]] = {}


def register(cls: type[Scene]) -> type[Scene]:
    """Class decorator: make the scene reachable as `app.go(cls.name, ...)`."""
    SCENES[cls.name] = cls
    return cls


class Scene:
    """A screen: the base of the stack. Only a scene with `steps_sim` lets the sim clock run."""

    name: ClassVar[str] = ""
    steps_sim: ClassVar[bool] = False
    layer: ClassVar[int] = 0  # drawing order among the scene and the overlays (low first)

    def enter(self, app: GameApp, now: float) -> None:
        """Became the base scene at loop time `now`."""

    def command(self, app: GameApp, cmd: Any, now: float) -> bool:
        """A command; True if this scene used it (the app's own commands then do not run)."""
        return False

    def update(self, app: GameApp, now: float) -> None:
        """Move on to loop time `now`."""

    def draw(self, app: GameApp, surf: Any, lay: Any, now: float) -> None:
        """Draw over the game screen (already drawn into `surf` with layout `lay`)."""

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
