"""The class's room on a clock the test gives: lanes spread over the step period, every round full."""

from __future__ import annotations

import pytest

pytest.importorskip("starlette", reason="the class server's extra is not installed: pip install -e '.[class]'")

from gesture_gym.classroom.protocol import Join
from gesture_gym.classroom.room import PHASES, Room


def test_a_tick_steps_a_share_of_the_lanes_and_every_lane_plays_its_whole_round(tmp_path):
    room = Room("pendulum", round_seconds=2.0, out=tmp_path, code="ACDEF")
    students = [room.join(Join("ACDEF", f"s{i}", None, 0.75)) for i in range(10)]
    room.start_round()
    total = students[0].turn.total_steps
    most, ticks = 0, 0
    while room.playing and ticks < 1000:
        before = [s.turn.clock.k if s.turn else total for s in students]
        room.tick(0.01)
        ticks += 1
        after = [s.turn.clock.k if s.turn else total for s in students]
        most = max(most, sum(a > b for a, b in zip(after, before, strict=True)))
    assert not room.playing
    assert most <= -(-len(students) // PHASES), "a tick stepped more lanes than one phase holds"
    assert sorted(r["score"]["steps"] for r in room.results) == [total] * len(students)
    assert room.steps == total * len(students)  # what the bench divides the ticks' CPU time by
