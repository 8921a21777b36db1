"""The sentences and figures on screen, from plain numbers: headlines, notes, an env's goal."""

from __future__ import annotations

NO_CAMERA_NOTE = "No camera found\nSteer with the arrow keys\nor hold the mouse button\nand move left / right"
PRESET_NOTES = {
    "cartpole-gentle": "gentle physics: pole 3 m, g 4.9, track 7.2 m, falls at 24 deg",
    "pendulum-gentle": "gentle physics: g 4.0 instead of 9.81",
}
GOALS = {"pendulum": "Swing it up, keep it upright", "cartpole": "Keep the pole from falling",
         "cstr": "Hold the reactor on its setpoint", "mountaincar": "Rock the car up to the flag",
         "acrobot": "Swing the tip above the line", "lunarlander": "Land softly between the flags",
         "bipedalwalker": "Walk as far as you can"}


def headline(score) -> tuple[str, str]:
    """A score's big figure and what it is: '73' 'score / 100', '4.2 s' 'longest balance', a return."""
    if score.kind == "pendulum":
        return f"{score.normalised:.0f}", "score / 100"
    if score.kind == "cartpole":
        return f"{score.upright_s:.1f} s", "longest balance"
    return f"{score.ret:.1f}", "return"


def headline_text(scores) -> str:
    """Several scores' headlines in a line: '73 score / 100, 12 score / 100'."""
    return ", ".join(" ".join(headline(s)) for s in scores.values())
