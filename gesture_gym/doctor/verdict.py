"""The doctor's verdicts from its figures (pure: numbers in, sentences out): whether the camera and the
tracking keep up, whether the screen draws smoothly, and per env how long T would take here to train
a competent agent, or the command that pre-trains one before class."""

from __future__ import annotations

from dataclasses import dataclass

from gesture_gym.play.options import SLOW_TRACKING_FPS

# What T's run (seed 0, the in-class settings) needs to become competent, from one real run each:
# `gesture-gym train --until-competent --env ENV --seed 0` (its log and manifest): env steps in all,
# of them the warm-up's (no updates, fast), and the validations' time as a share of the training's.
# Pendulum: 30 episodes, 6000 steps, training 25.3 s + validations 9.1 s; CartPole: 160 episodes,
# 14878 steps, training 114.1 s + validations 9.8 s (both on 2026-12-18 at a load of about 15).
NEEDS = {
    "pendulum": {"steps": 6000, "warmup": 2000, "validation_share": 0.36},
    "cartpole": {"steps": 14878, "warmup": 1000, "validation_share": 0.086},
}
SMOOTH_DRAW_FPS = 25.0  # below this the game screen stutters
MARGIN = 0.8  # T must fit its budget with this share of it to spare


@dataclass(frozen=True)
class Verdict:
    """One line of the doctor's answer: about what, whether it is fine, and what it says."""

    about: str
    ok: bool
    line: str


def camera_verdict(fps: float, live: bool, name: str) -> Verdict:
    if not live:
        return Verdict("camera", True, f"{name}: a file at its own {fps:.0f} fps (no camera measured)")
    if fps < 15:
        return Verdict("camera", False, f"{name} sends {fps:.0f} fps: too few for smooth steering; "
                                        "close other apps that use it, light the hand, or try another camera")
    return Verdict("camera", True, f"{name} sends {fps:.0f} fps")


def tracking_verdict(ms_median: float, ms_p95: float) -> Verdict:
    fps = 1000.0 / ms_median if ms_median > 0 else float("inf")
    said = f"tracking takes {ms_median:.0f} ms a frame (p95 {ms_p95:.0f} ms): about {fps:.0f} fps"
    if fps < SLOW_TRACKING_FPS:
        return Verdict("tracking", False, f"{said}; the game will say 'tracking slow' and the hand will "
                                          "lag: close other programs, or steer with the keys")
    return Verdict("tracking", True, said)


def drawing_verdict(fps: float, size: tuple[int, int]) -> Verdict:
    said = f"the game screen draws at {fps:.0f} fps at {size[0]}x{size[1]}"
    if fps < SMOOTH_DRAW_FPS:
        return Verdict("drawing", False, f"{said}: it will stutter; try a smaller window (--size 960x540)")
    return Verdict("drawing", True, said)


def training_seconds(env: str, steps_per_s: float) -> float | None:
    """About how long T's run takes here to be competent, from the probe's rate (None: no figures)."""
    need = NEEDS.get(env)
    if need is None or steps_per_s <= 0:
        return None
    training = (need["steps"] - need["warmup"]) / steps_per_s
    return training * (1.0 + need["validation_share"])


def training_verdict(env: str, steps_per_s: float, budget: float) -> Verdict:
    eta = training_seconds(env, steps_per_s)
    pretrain = f"pre-train: `gesture-gym train --until-competent --env {env}`, then play `--policy NAME`"
    if eta is None:
        return Verdict(env, False, f"{env}: no estimate here; {pretrain}")
    if eta <= MARGIN * budget:
        return Verdict(env, True, f"{env}: T will be competent in about {eta:.0f} s here "
                                  f"(budget {budget:.0f} s)")
    return Verdict(env, False, f"{env}: T would need about {eta:.0f} s here, more than its {budget:.0f} s "
                               f"budget allows; {pretrain} (or --train-budget {round(eta / MARGIN, -1):.0f})")
