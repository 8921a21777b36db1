"""The game's simulated clock (gesture_gym/game/timeline.py): slow motion, pauses, and late frames that never
land before a step already taken."""

from __future__ import annotations

import math

import pytest

from gesture_gym.game.timeline import SimClock


def test_runs_at_its_rate_from_its_start():
    c = SimClock(0.5, t=10.0)
    assert c.running and c.rate == 0.5
    assert [c.sim(t) for t in (10.0, 12.0, 14.0)] == [0.0, 1.0, 2.0]
    assert c.sim(9.0) == 0.0  # before the start: the start
    assert SimClock().sim(3.0) == 3.0


def test_a_pause_stops_the_clock_and_a_resume_runs_it_on_from_there():
    c = SimClock(1.0)
    c.pause(4.0)
    assert not c.running and c.sim(4.0) == 4.0 and c.sim(100.0) == 4.0
    c.pause(50.0)  # pausing again changes nothing
    assert c.sim(100.0) == 4.0
    c.resume(10.0)
    assert c.running and c.sim(10.0) == 4.0 and c.sim(12.5) == 6.5
    c.resume(11.0)  # resuming a running clock changes nothing
    assert c.sim(12.5) == 6.5
    assert c.sim(9.0) == 4.0  # a frame from the pause lands at the pause's time


def test_a_resume_before_the_pause_time_does_not_run_time_backwards():
    c = SimClock(1.0)
    c.pause(5.0)
    c.resume(3.0)  # an out-of-order loop time
    assert c.sim(5.0) == 5.0 and c.sim(6.0) == 6.0


def test_a_new_rate_applies_from_its_time_on():
    c = SimClock(1.0)
    c.set_rate(2.0, 0.25)
    assert c.rate == 0.25
    assert c.sim(2.0) == 2.0 and c.sim(6.0) == 3.0
    assert c.sim(1.0) == 2.0  # a late frame lands at the change, not before it
    c.pause(6.0)
    c.set_rate(8.0, 1.0)  # changed while paused: still paused, then runs at the new rate
    assert c.sim(8.0) == 3.0
    c.resume(9.0)
    assert c.sim(10.0) == 4.0


@pytest.mark.parametrize("rate", [0.0, -1.0, math.inf, math.nan])
def test_a_rate_must_be_positive_and_finite(rate):
    with pytest.raises(ValueError, match=f"^the simulation rate must be a positive number, got {rate}$"):
        SimClock(rate)
    c = SimClock()
    with pytest.raises(ValueError, match="simulation rate must be a positive number"):
        c.set_rate(1.0, rate)
    assert c.rate == 1.0 and c.sim(2.0) == 2.0


def test_the_agent_delay_takes_0_to_2000_ms_or_fair():
    from gesture_gym.game.fair import FAIR_MS, agent_delay_ms

    assert [agent_delay_ms(v) for v in ("0", "0.5", "2000", " Fair ")] == [0.0, 0.5, 2000.0, FAIR_MS]
    for bad in ("-0.5", "2000.5"):
        with pytest.raises(ValueError, match=f"^--agent-delay must be 0-2000 ms, not {bad}$"):
            agent_delay_ms(bad)
    with pytest.raises(ValueError, match=r"^--agent-delay takes milliseconds, 'fair' or 'me', not 'soon'$"):
        agent_delay_ms("soon")
