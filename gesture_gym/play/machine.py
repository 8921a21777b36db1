"""What happened to the machine while the window played, in loop time (no wall clock read here): the
first frame shown, the stalls (no frames) and slow tracking spells, tracking and drawing rates sampled
once a second; and the watch that turns the source's state into the stalled / tracking-slow overlays."""

from __future__ import annotations

import statistics
from collections.abc import Callable
from dataclasses import dataclass

from gesture_gym.play.players import Metrics
from gesture_gym.play.scenes.base import Toggle, Transition
from gesture_gym.play.ticks import Effects, SourceState

NO_FRAMES, TRACKING_SLOW = "no frames", "tracking slow"
SLOW_CLEARS_AFTER = 1.0  # seconds of keeping up before "tracking slow" goes (no flicker frame by frame)


@dataclass
class Spell:
    """A stall or a slow spell: from `start` for `seconds` (None: not over when the game ended)."""

    start: float
    reason: str
    seconds: float | None = None


WARM_UP_FRAMES = 10  # the tracker's first frames are slower (caches, the model's first runs): not counted


def _latency(ms: list[float]) -> dict | None:
    """Capture-to-action latency over the run's tracked frames after the warm-up: median and p95."""
    kept = ms[WARM_UP_FRAMES:]
    if not kept:
        return None
    ordered = sorted(kept)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    return {"median": round(statistics.median(kept), 1), "p95": round(p95, 1), "frames": len(kept)}


def _spread(values: list[float]) -> dict | None:
    if not values:
        return None
    return {"median": round(statistics.median(values), 1), "min": round(min(values), 1),
            "samples": len(values)}


class MachineLog:
    """The machine's record of one window's run (the results JSON's `machine`, on the wall clock)."""

    def __init__(self) -> None:
        self.first_frame: float | None = None  # loop time of the first frame shown
        self.spells: list[Spell] = []
        self._open: dict[str, Spell] = {}
        self.tracking_fps: list[float] = []
        self.draw_fps: list[float] = []
        self._next_sample = 1.0

    def loop(self, now: float, effects: Effects, source: SourceState, drew: bool, metrics: Metrics) -> None:
        """One loop of the driver: what the screen showed of the source, whether it drew, the rates
        (sampled only while the game tracks and draws at its own rate: not while T trains)."""
        if drew and effects.picture and self.first_frame is None:
            self.first_frame = now
        self.spell(NO_FRAMES, now, effects.stalled)
        self.spell(TRACKING_SLOW, now, effects.slow)
        if effects.track and effects.draw_fps is None:
            fps = source.tracking_fps
            self.sample(now, fps if source.arrivals else None, metrics.rate(metrics.draws) or None)

    def spell(self, reason: str, now: float, on: bool) -> None:
        if on and reason not in self._open:
            self._open[reason] = Spell(round(now, 3), reason)
            self.spells.append(self._open[reason])
        elif not on and reason in self._open:
            spell = self._open.pop(reason)
            spell.seconds = round(now - spell.start, 3)

    def sample(self, now: float, tracking_fps: float | None, draw_fps: float | None) -> None:
        """Once a second of loop time: the rates now (None: not measured this second)."""
        if now < self._next_sample:
            return
        self._next_sample = now + 1.0
        if tracking_fps is not None:
            self.tracking_fps.append(tracking_fps)
        if draw_fps is not None:
            self.draw_fps.append(draw_fps)

    def report(self, launched: float, loading_s: float | None, trainings: list[dict],
               loading_steps: list[tuple[str, float | None]] | None = None,
               latency_ms: list[float] | None = None) -> dict:
        """`launched`: seconds from the launch to loop time 0; `loading_s`: to the loading screen;
        `trainings`: each T's record; `loading_steps`: each loading step's seconds, in order; `latency_ms`: each
        tracked frame's capture-to-action latency."""
        first = None if self.first_frame is None else round(launched + self.first_frame, 3)
        steps = [{"step": k, "seconds": None if v is None else round(v, 3)} for k, v in loading_steps or ()]
        return {"loading_screen_s": None if loading_s is None else round(loading_s, 3),
                "first_frame_s": first, "loop_started_s": round(launched, 3), "loading_steps": steps,
                "latency_ms": _latency(latency_ms or []),
                "stalls": [{"start": s.start, "seconds": s.seconds, "reason": s.reason} for s in self.spells],
                "tracking_fps": _spread(self.tracking_fps), "draw_fps": _spread(self.draw_fps),
                "training": trainings}


class SourceWatch:
    """The source's state -> the "camera stopped" overlay (no frames: the round waits) and the
    "tracking slow" one (frames come, few are tracked: the round goes on), both logged."""

    def __init__(self, note: Callable[[float, str], None]) -> None:
        self.note = note
        self._kept_up_since: float | None = None  # while "tracking slow" shows: when it last kept up

    def changes(self, now: float, stalled: bool, source: SourceState,
                showing: Callable[[str], bool]) -> Transition:
        out = []
        if stalled != showing("stalled"):
            out.append(Toggle("stalled"))
            self.note(now, "stalled" if stalled else "camera back")
        slow = source.slow and not stalled
        if showing("tracking_slow") and not slow and not stalled:  # it goes only after a second kept up
            self._kept_up_since = now if self._kept_up_since is None else self._kept_up_since
            slow = now - self._kept_up_since < SLOW_CLEARS_AFTER
        else:
            self._kept_up_since = None
        if slow != showing("tracking_slow"):
            out.append(Toggle("tracking_slow"))
            self.note(now, "tracking slow" if slow else "tracking back")
        return tuple(out) or None
