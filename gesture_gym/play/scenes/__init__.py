"""One class per screen (enter, command, update, draw) and the overlays stacked above them.

A scene returns its transition (`Go`, `Push`, `Pop`, `Toggle`: gesture_gym.play.scenes.base) and the
app applies it, so a new screen (a level picker, a league table) is a new module here and a `Go` where
it starts. Scenes register under their names, for `Toggle(name)` and the tests.
"""

from gesture_gym.play.scenes import next_student, overlays, reaction, results, round, training  # noqa: F401  (they register)
from gesture_gym.play.scenes.base import SCENES, Go, Host, Overlay, Pop, Push, Scene, Toggle, register

__all__ = ["SCENES", "Go", "Host", "Overlay", "Pop", "Push", "Scene", "Toggle", "register"]
