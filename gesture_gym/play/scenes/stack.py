"""The scene stack: one base scene, overlays above it, the transitions applied, and the rule for the
sim clock: it runs only while the base scene steps the sim and no overlay holds it."""

from __future__ import annotations

from typing import TYPE_CHECKING

from gesture_gym.play.scenes.base import SCENES, Go, Host, Overlay, Pop, Push, Say, Scene, Toggle, Transition

if TYPE_CHECKING:
    from gesture_gym.play.present import Presenter
    from gesture_gym.play.session import Session


class SceneStack:
    """`base` and `overlays` over the session, kept by the app (which is the host scenes see)."""

    def __init__(self, session: Session, presenter: Presenter, base: Scene) -> None:
        self.session, self.presenter = session, presenter
        self.base = base
        self.overlays: list[Overlay] = []
        presenter.scene = base

    @property
    def phase(self) -> str:
        """The base scene's name: countdown, playing, turn_over, results, scoreboard, training."""
        return self.base.name

    def apply(self, change: Transition, host: Host, now: float) -> None:
        """Make the change a scene (or the app) asked for; what entering a scene asks for, after it."""
        if change is None:
            return
        if isinstance(change, tuple):
            for each in change:
                self.apply(each, host, now)
        elif isinstance(change, Go):
            self.base = change.scene
            self.session.note(now, change.scene.name)
            self.presenter.scene = change.scene
            self.apply(change.scene.enter(host, now), host, now)
        elif isinstance(change, Push):
            self.overlays.append(change.overlay)
            self.apply(change.overlay.enter(host, now), host, now)
        elif isinstance(change, Pop):
            self.overlays = [o for o in self.overlays if o is not change.overlay and o.name != change.overlay]
        elif isinstance(change, Toggle):
            self.toggle(change.name, host, now)
        elif isinstance(change, Say):
            self.apply((Pop("toast"), Push(SCENES["toast"](change.message, now + change.seconds))), host, now)
            self.session.note(now, f"say: {change.message}")
        else:
            raise TypeError(f"not a scene transition: {change!r}")

    def toggle(self, name: str, host: Host, now: float) -> bool:
        """Show or hide the overlay `name`; returns whether it shows now (paused ones are logged)."""
        on = not self.has(name)
        self.apply(Push(SCENES[name]()) if on else Pop(name), host, now)
        if name == "paused":
            self.session.note(now, "paused" if on else "resumed")
        return on

    def has(self, name: str) -> bool:
        return any(o.name == name for o in self.overlays)

    def find(self, name: str) -> Overlay | None:
        return next((o for o in self.overlays if o.name == name), None)

    def holds(self, what: str = "clock") -> bool:
        """Whether an overlay holds the sim clock ("clock") or a countdown ("countdown")."""
        return any(o.holds_clock if what == "clock" else o.holds_countdown for o in self.overlays)

    def clock_runs(self) -> bool:
        return self.base.steps_sim and not self.holds()

    def layers(self) -> list[Scene]:
        """The base scene and the overlays in drawing order."""
        return sorted([self.base, *self.overlays], key=lambda sc: sc.layer)
