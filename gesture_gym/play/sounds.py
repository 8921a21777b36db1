"""The game's sound cues: session events (play.events) -> sounds (ui.sound), for the back row.

Countdown beeps (3, 2, 1, go), a cue when a player's pendulum swings up or drops from the top or
a pole falls, and a sting at the end of a match: a win when a human won, a lose when the agent did.
The agent's own swings and falls stay silent, so the sounds say what the players did.
"""

from __future__ import annotations

from gesture_gym.game.plans import AGENT
from gesture_gym.play import events
from gesture_gym.play.events import Event
from gesture_gym.ui.sound import Sounds

PLAYER_CUES = {events.SWUNG_UP: "swing_up", events.DROPPED: "fall", events.FELL: "fall"}


def cue(event: Event) -> str | None:
    """The sound for `event`, or None."""
    if event.kind == events.COUNTDOWN_TICK:
        return "countdown"
    if event.kind == events.PLAY_STARTED:
        return "go"
    if event.kind in PLAYER_CUES:
        return PLAYER_CUES[event.kind] if event.data.get("owner") != AGENT else None
    if event.kind == events.MATCH_OVER:
        winner = event.data.get("winner")
        return None if winner is None else "lose" if winner == AGENT else "win"
    return None


class SoundCues:
    """A session listener that plays each event's cue."""

    def __init__(self, sounds: Sounds) -> None:
        self.sounds = sounds

    def __call__(self, event: Event) -> None:
        if (name := cue(event)) is not None:
            self.sounds.play(name)


def toggle_mute(sounds: Sounds | None) -> str:
    """M: sound off or on; what to say (and why there is no sound, if so)."""
    if sounds is None or not sounds.available:
        why = sounds.reason if sounds is not None else "sound is off in this run"
        return f"no sound: {why}"
    return "sound off (M)" if sounds.toggle_mute() else "sound on"
