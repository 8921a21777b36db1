"""The headless front end: a recorded clip replayed through the hand pipeline (run), its video (recorder)."""

from gesture_gym.replay.run import ReplayOptions, run_replay

__all__ = ["ReplayOptions", "run_replay"]
