"""The machine's record and the source watch, on plain values (no window, no camera)."""

from __future__ import annotations

from gesture_gym.play.machine import MachineLog, SourceWatch
from gesture_gym.play.players import Metrics
from gesture_gym.play.scenes.base import Toggle
from gesture_gym.play.ticks import Effects, SourceState


def test_slow_tracking_is_said_at_once_and_goes_after_a_second_kept_up():
    notes, shown = [], set()
    watch = SourceWatch(lambda t, what: notes.append((t, what)))

    def tick(now, **state):
        change = watch.changes(now, False, SourceState(arrivals=True, **state), shown.__contains__)
        for t in change or ():
            assert isinstance(t, Toggle)
            shown.symmetric_difference_update({t.name})

    tick(0.0, slow=True)
    assert shown == {"tracking_slow"}
    tick(0.5)  # one frame kept up: not yet
    tick(1.2, slow=True)  # slow again: the second starts afresh
    tick(1.4)
    tick(2.3)
    assert shown == {"tracking_slow"}
    tick(2.5)
    assert shown == set() and [w for _, w in notes] == ["tracking slow", "tracking back"]


def test_a_stopped_camera_is_not_also_slow():
    shown = {"tracking_slow"}
    watch = SourceWatch(lambda t, what: None)
    change = watch.changes(1.0, True, SourceState(stalled=True, slow=True, arrivals=True), shown.__contains__)
    assert set(change) == {Toggle("stalled"), Toggle("tracking_slow")}


def test_the_record_keeps_spells_rates_and_the_first_frame_shown():
    log, m = MachineLog(), Metrics()
    m.draws.extend([0.0, 0.5, 1.0])  # 2 draws a second
    log.loop(0.2, Effects(picture=False), SourceState(), drew=True, metrics=m)
    assert log.first_frame is None  # no camera picture on screen yet
    log.loop(0.4, Effects(picture=True, slow=True), SourceState(arrivals=True, tracking_fps=3.0), True, m)
    log.loop(1.1, Effects(picture=True), SourceState(arrivals=True, tracking_fps=12.0), True, m)
    log.loop(2.3, Effects(picture=True, stalled=True), SourceState(arrivals=True, stalled=True), True, m)
    log.loop(3.0, Effects(picture=True, track=False, draw_fps=4.0), SourceState(arrivals=True), True, m)
    out = log.report(1.5, 0.2, [{"episodes": 3}])
    assert out["first_frame_s"] == 1.9 and out["loading_screen_s"] == 0.2 and out["loop_started_s"] == 1.5
    assert out["stalls"] == [{"start": 0.4, "seconds": 0.7, "reason": "tracking slow"},
                             {"start": 2.3, "seconds": 0.7, "reason": "no frames"}]
    assert out["tracking_fps"] == {"median": 12.0, "min": 12.0, "samples": 1}  # sampled once a second
    assert out["draw_fps"]["median"] == 2.0 and out["training"] == [{"episodes": 3}]


def test_the_record_keeps_latency_after_the_warm_up_and_each_loading_step():
    log = MachineLog()
    ms = [900.0] * 10 + [40.0] * 90 + [200.0] * 10  # the warm-up's 10 slow frames are not counted
    out = log.report(1.0, 0.2, [], [("the camera", 0.4), ("the hand model", 2.5), ("the envs", None)], ms)
    assert out["latency_ms"] == {"median": 40.0, "p95": 200.0, "frames": 100}
    assert out["loading_steps"] == [{"step": "the camera", "seconds": 0.4},  # in the order they ran
                                    {"step": "the hand model", "seconds": 2.5},
                                    {"step": "the envs", "seconds": None}]
    assert log.report(1.0, 0.2, [], [], ms[:10])["latency_ms"] is None  # nothing after the warm-up
