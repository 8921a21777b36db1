"""The scene stack: one base scene, overlays above it, and the rule for the sim clock.

The sim clock runs only while the base scene steps the sim and no overlay holds it.
"""

from __future__ import annotations

from typing import Any

from gesture_gym.play.scenes.base import SCENES, Overlay, Scene


class SceneStack:
    """A base of GameApp: `base`, `overlays`, and the session and presenter they show."""

    base: Scene
    overlays: list[Overlay]
    session: Any
    presenter: Any

    @property
    def phase(self) -> str:
        """The base scene's name: countdown, playing, turn_over, results, scoreboard, training."""
        return self.base.name

    def go(self, name: str, now: float, *args, **kwargs) -> Scene:
        """Make the registered scene `name` the base scene."""
        self.base = SCENES[name](*args, **kwargs)
        self.session.note(now, name)
        self.base.enter(self, now)
        self.presenter.scene = self.base
        return self.base

    def has(self, name: str) -> bool:
        return any(o.name == name for o in self.overlays)

    def push(self, overlay: Overlay, now: float) -> None:
        self.overlays.append(overlay)
        overlay.enter(self, now)

    def pop(self, overlay: Overlay | str) -> None:
        self.overlays = [o for o in self.overlays if o is not overlay and o.name != overlay]

    def toggle(self, name: str, now: float) -> bool:
        """Show or hide the overlay `name`; returns whether it shows now (paused ones are logged)."""
        on = not self.has(name)
        if on:
            self.push(SCENES[name](), now)
        else:
            self.pop(name)
        if name == "paused":
            self.session.note(now, "paused" if on else "resumed")
        return on

    def holds(self, what: str = "clock") -> bool:
        """Whether an overlay holds the sim clock ("clock") or a countdown ("countdown")."""
        return any(o.holds_clock if what == "clock" else o.holds_countdown for o in self.overlays)

    def sync_clock(self, now: float) -> None:
        self.session.set_clock(now, self.base.steps_sim and not self.holds())

    @property
    def stepping(self) -> bool:
        """Whether hand decisions step the turn now (else they are held for when it runs)."""
        return self.base.steps_sim and self.session.sim.running

    @property
    def wants_text(self) -> bool:
        return self.base.wants_text

    @property
    def trainer(self):
        return getattr(self.base, "run", None)
