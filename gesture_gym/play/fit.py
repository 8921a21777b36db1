"""A match on a clip's clock: how many rounds the clip fills, said before the match rather than found after.

On the video's clock a round takes its countdown, its simulated seconds slowed by slow motion, and the
banner after it; a clip that ends sooner cuts the match short (the report marks it partial).
"""

from __future__ import annotations

from dataclasses import replace

from gesture_gym.game.modes import plan_turns
from gesture_gym.play.options import GameOptions


def match_seconds(opts: GameOptions, rounds: int) -> float:
    """Clip seconds that `rounds` rounds need (no pauses): turns of countdown and play, banners between."""
    cfg = opts.match
    turns = len(plan_turns(cfg.mode, 1, cfg.seed, cfg.players, cfg.agents)) * rounds
    play = turns * (opts.countdown + cfg.seconds / cfg.slowmo) + max(0, turns - 1) * opts.banner_seconds
    return (opts.hand.calibrate or 0.0) + play


def rounds_filled(opts: GameOptions, clip_seconds: float) -> int:
    """How many of the match's rounds a clip of `clip_seconds` plays to the end."""
    n = 0
    while n < opts.match.rounds and match_seconds(opts, n + 1) <= clip_seconds + 1e-9:
        n += 1
    return n


def fit_to_clip(opts: GameOptions, clip_seconds: float | None) -> tuple[GameOptions, str]:
    """The options to play a clip with, and what to say before the match ('' when it fills them).

    Rounds not asked for (`opts.fit_rounds`) become the rounds the clip fills (one at least); rounds
    asked for stay, with the warning that the last ones will be cut short."""
    if clip_seconds is None:
        return opts, ""
    cfg = opts.match
    filled = rounds_filled(opts, clip_seconds)
    if filled >= cfg.rounds:
        return opts, ""
    each = f"{cfg.seconds:g} s each"
    if opts.fit_rounds and filled >= 1:
        said = (f"the clip ({clip_seconds:.1f} s) fills {filled} of the default {cfg.rounds} rounds "
                f"({each}): playing {filled} (--rounds N with a longer clip plays more)")
        return replace(opts, match=replace(cfg, rounds=filled)), said
    if opts.fit_rounds:
        opts = replace(opts, match=replace(cfg, rounds=1))
        cfg = opts.match
    need = match_seconds(opts, cfg.rounds)
    said = (f"the clip ({clip_seconds:.1f} s) is shorter than the {cfg.rounds} round(s) of {each} asked "
            f"({need:.1f} s): round {filled + 1} will be cut short and the results marked partial "
            "(exit 2 unless --allow-partial); fewer --rounds or a shorter --round-seconds fit")
    return opts, said
