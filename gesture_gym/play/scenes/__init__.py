"""One class per screen (enter, command, update, draw) and the overlays stacked above them.

A scene registers under its name (`@register`); the app switches to one with `app.go(name, now, ...)`,
so a new screen (a level picker, a league table) is a new module here and a `go` where it starts.
"""

from gesture_gym.play.scenes import overlays, reaction, results, round, training  # noqa: F401  (they register)
from gesture_gym.play.scenes.base import SCENES, Overlay, Scene, register

__all__ = ["SCENES", "Overlay", "Scene", "register"]
