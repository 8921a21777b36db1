"""The headless front end: a recorded clip replayed through the hand pipeline (run), its video (recorder)."""
