"""The game's "fair" agent delay: this machine's measured capture-to-action latency plus an
allowance for the camera, so the agent sees the env as late as a hand through a camera does."""

from __future__ import annotations

from gesture_gym.agents.delay import delay_steps

# bench/game.py, versus mode on Pendulum (README "Speed"): p50 from a frame's capture to its action
CAPTURE_TO_ACTION_MS = 14.2
# a 30 fps webcam delivers a frame up to one frame period after the light reached it
# (../shared/ANCHORS.md "Human perception"): the stated allowance for the camera itself
CAMERA_ALLOWANCE_MS = 33.3
FAIR_MS = CAPTURE_TO_ACTION_MS + CAMERA_ALLOWANCE_MS


def agent_delay_ms(value: str) -> float:
    """`--agent-delay` as milliseconds: a number, or 'fair' (FAIR_MS)."""
    if value.strip().lower() == "fair":
        return FAIR_MS
    try:
        ms = float(value)
    except ValueError:
        raise ValueError(f"--agent-delay takes milliseconds, 'fair' or 'me', not {value!r}") from None
    if not 0 <= ms <= 2000:
        raise ValueError(f"--agent-delay must be 0-2000 ms, not {value}")
    return ms


def fair_steps(dt: float) -> int:
    """The fair delay in env steps of `dt` s (Pendulum 1 step of 50 ms, CartPole 2 of 20 ms)."""
    return delay_steps(FAIR_MS, dt)
