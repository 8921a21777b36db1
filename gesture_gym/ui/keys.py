"""The window's keys and what each does: one table for the help overlay (H) and `play --help`.

Plain data, no pygame: the command line reads it without opening a display."""

from __future__ import annotations

HELP_KEYS = (
    ("Left / Right or A / D", "steer without a hand (P1; 2 players: P1 A/D, P2 arrows)"),
    ("Mouse button + move", "steer with the mouse"),
    ("Space", "pause / resume"),
    ("R / N", "restart the round / next student (same settings, today's board)"),
    ("C", "recalibrate the hand (roll or move it fully both ways)"),
    ("Tab", "switch env (and gentler presets)"),
    ("S", "slow motion: 1x, 0.75x, 0.5x, 0.25x"),
    ("Up / Down", "assist mode: your share of the action"),
    ("T", "train a fresh agent, then challenge it"),
    ("M", "sound off / on"),
    ("L / V", "next agent level (the ladder) / the agent's value map, live (Pendulum)"),
    ("P / Enter", "results: the round pictures / keep the typed name (Backspace erases)"),
    ("K / E", "reaction check: time your hand / the agent sees as late as you, or at once"),
    ("H", "this help"),
    ("F3 / F11", "debug: fps and measured latency / fullscreen"),
    ("Esc", "quit"),
)


def keys_text(indent: str = "  ") -> str:
    """The table as aligned plain-text lines (for `play --help`)."""
    width = max(len(k) for k, _ in HELP_KEYS) + 2
    return "\n".join(f"{indent}{k:<{width}}{what}" for k, what in HELP_KEYS)
