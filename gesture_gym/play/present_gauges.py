"""Session -> the action gauges: each player's, the agent's and what a shared lane applies."""

from __future__ import annotations

from gesture_gym.game.controllers import Decision
from gesture_gym.game.plans import AGENT
from gesture_gym.play.present_results import COLOURS
from gesture_gym.play.session import Session
from gesture_gym.ui import theme
from gesture_gym.ui.game_view import TEAM, GaugeView


class Gauges:
    """The gauges of the game screen, from the session's humans, agent and turn."""

    def __init__(self, session: Session) -> None:
        self.s = session

    def views(self) -> list[GaugeView]:
        """A gauge per human (its input source named), then the agent's and what a shared lane applies."""
        s = self.s
        out = []
        turn = s.turn
        limits = turn.lanes[0].limits if turn is not None else None
        for h in s.humans:
            d = h.decision or Decision(0, 0.0, "lost", False)
            value = limits.value(d.action) if limits is not None and h.decision is not None else 0.0
            out.append(self._gauge(f"{s.name_of(h.id, short=True)}  {h.source}", COLOURS[h.id], value,
                                   d.action if h.decision is not None else None, limits))
        if s.opponent is not None and turn is not None and not s.config.game_mode.from_files:
            lane = next((la for la in turn.lanes if AGENT in la.plan.drivers), None)
            a = lane.last.get(AGENT) if lane is not None else None
            label = "AGENT" if lane is not None else "AGENT (waits)"
            out.append(self._gauge(label, theme.AGENT, 0.0 if a is None else lane.limits.value(a), a,
                                   lane.limits if lane is not None else None))
            if lane is not None and lane.plan.combine in ("add", "blend"):
                applied = lane.applied
                out.append(self._gauge("APPLIED (sum)" if lane.plan.combine == "add" else "APPLIED (blend)",
                                       TEAM, lane.limits.value(applied), applied, lane.limits))
        return out

    def _gauge(self, label: str, colour, value: float, action, limits) -> GaugeView:
        """A gauge of `action` (None: nothing yet); an env with named action parts shows each."""
        spec = self.s.spec
        readout = "" if action is None else spec.describe(action)
        if not spec.axis_labels:
            return GaugeView(label, colour, value, readout)
        values = (0.0,) * len(spec.axis_labels) if action is None or limits is None else limits.values(action)
        return GaugeView(label, colour, value, readout, values, spec.axis_labels)
