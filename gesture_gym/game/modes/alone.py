"""Modes with one side only: you alone (solo), the agent alone (watch)."""

from __future__ import annotations

from gesture_gym.game.modes.base import Mode
from gesture_gym.game.plans import AGENT, LanePlan


class Solo(Mode):
    name = "solo"
    help = "you alone"
    turn_line, turn_line_two = "your go", "both players at once"
    needs_agent = False
    rated = False
    board_group = ("solo", "turns", "versus")
    after_training = "versus"

    def turns(self, people, agents):
        return [tuple(LanePlan((p,)) for p in people)]


class Watch(Mode):
    name = "watch"
    help = "the agent alone"
    turn_line = "watch the agent"
    humans_play = False
    ranks = False
    rated = False
    after_training = "versus"
    fixed_tips = ("Watch the agent play", "T: train a fresh one, then play it")

    def turns(self, people, agents):
        return [(LanePlan((AGENT,)),)]
