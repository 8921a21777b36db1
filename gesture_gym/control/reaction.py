"""The reaction check: how long from a cue until the student's mapped action crosses a threshold.

Pure: fed (time, value in [-1, 1]) pairs of the mapped action, it schedules the cues (a random wait
so they cannot be foreseen), times each response, and throws out false starts. What it measures is
the whole chain a player's hand goes through: the camera, the tracking, the mapping and the person.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass, field

import numpy as np

THRESHOLD = 0.5  # of the action's half range, from where it was at the cue
TRIALS = 5
EARLY_S = 0.1  # a crossing sooner than this after the cue was a guess, not a reaction
WAIT_S = (1.5, 3.5)  # the random wait before each cue
TIMEOUT_S = 3.0  # no response by then: the trial is missed
STILL = 0.25  # the hand is back at rest when within this of the centre (before the next wait)


@dataclass
class ReactionCheck:
    """`update(t, value)` each frame; `state` says what to show; `done`, `median_ms` at the end."""

    trials: int = TRIALS
    seed: int = 0
    threshold: float = THRESHOLD
    wait: tuple[float, float] = WAIT_S  # the random wait's bounds, s
    times_ms: list[float] = field(default_factory=list)  # the reactions measured, in order
    false_starts: int = 0
    missed: int = 0
    state: str = "rest"  # rest (bring the hand back), wait (hold still), cue (turn now!), done
    cue_at: float | None = None

    def __post_init__(self) -> None:
        if self.trials < 1 or not 0 < self.threshold < 2 or not 0 <= self.wait[0] <= self.wait[1]:
            raise ValueError("a reaction check needs a trial, a threshold in (0, 2) and a wait of 0 s or more")
        self._rng = np.random.default_rng(self.seed)
        self.rest_value = 0.0
        self.last_note = ""

    @property
    def done(self) -> bool:
        return self.state == "done"

    @property
    def median_ms(self) -> float | None:
        return statistics.median(self.times_ms) if self.times_ms else None

    def update(self, t: float, value: float) -> str:
        """The mapped action's value at time `t`; returns the state after it."""
        if self.state == "rest" and abs(value) <= STILL:
            self.state, self.cue_at = "wait", t + float(self._rng.uniform(*self.wait))
        elif self.state == "wait":
            if abs(value) > self.threshold:  # moved before the cue: wait again
                self.false_starts += 1
                self.state, self.last_note = "rest", "too soon: wait for the cue"
            elif t >= self.cue_at:
                self.state, self.rest_value = "cue", value
        elif self.state == "cue":
            self._respond(t, value)
        return self.state

    def _respond(self, t: float, value: float) -> None:
        waited = t - self.cue_at
        if abs(value - self.rest_value) >= self.threshold:
            if waited < EARLY_S:
                self.false_starts += 1
                self.last_note = "too soon: wait for the cue"
            else:
                self.times_ms.append(1000.0 * waited)
                self.last_note = f"{1000.0 * waited:.0f} ms"
            self._next()
        elif waited > TIMEOUT_S:
            self.missed += 1
            self.last_note = "missed: turn your hand when the cue shows"
            self._next()

    def _next(self) -> None:
        self.state = "done" if len(self.times_ms) >= self.trials or self.missed >= self.trials else "rest"
        self.cue_at = None if self.state == "rest" else self.cue_at
