import pytest

from gesture_gym.game.clock import StepClock


def test_steps_fall_due_at_multiples_of_dt():
    c = StepClock(0.05)
    assert c.due(0.0) == 1  # step 0 happens at t = 0
    assert c.due(0.0, inclusive=False) == 0
    c.advance(1)
    assert c.due(0.049) == 0
    assert c.due(0.05) == 1
    assert c.due(0.05, inclusive=False) == 0
    assert c.due(0.2) == 4  # steps 1..4 at 0.05, 0.10, 0.15, 0.20


def test_float_time_on_a_boundary_is_not_lost():
    # 0.15 / 0.05 is 2.9999999999999996 in floating point: still step 3 is due at 0.15
    c = StepClock(0.05)
    assert c.due(3 * 0.05) == 4
    assert c.due(0.15) == 4


def test_frames_at_24_fps_drive_20_hz_steps_sample_and_hold():
    c = StepClock(0.05)
    taken = []
    for i in range(49):  # 2 s of video at 24 fps; steps before frame i still hold frame i - 1
        for frame, inclusive in ((i - 1, False), (i, True)):
            n = c.due(i / 24, inclusive)
            taken += [(c.step_time(c.k + j), frame) for j in range(n)]
            c.advance(n)
    assert len(taken) == 40 + 1  # steps 0..40 at t <= 2.0
    for t_k, frame in taken:  # each step used the newest frame at or before its time
        assert frame / 24 <= t_k + 1e-9 < (frame + 1) / 24


def test_bad_dt_is_refused():
    with pytest.raises(ValueError):
        StepClock(0.0)
