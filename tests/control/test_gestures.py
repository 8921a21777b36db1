"""Static gestures and the hold timer (gesture_gym/control/gestures.py): synthetic hands, then real frames
(the shared stills and clips, tracked by MediaPipe), and no command from a steering hand.

The clips are tracked as the other tests track them (two hands, unmirrored: one cached pass): a
gesture reads the same in the mirrored picture the game uses (tested)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym.control.geometry import mirror, palm_centre, synthetic_hand
from gesture_gym.control.gestures import COMMANDS, GestureHold, HoldState, classify, gesture_hand
from gesture_gym.vision.camera import open_source
from tests.tracks import clip_path, track_clip

FPS = 30.0


def hold_over(hold: GestureHold, hands, aspect: float = 1.0, t0: float = 0.0) -> list[HoldState]:
    return [hold.update(t0 + i / FPS, h, aspect) for i, h in enumerate(hands)]


def fired(states: list[HoldState]) -> list[str]:
    return [s.fired for s in states if s.fired]


def test_a_gesture_reads_the_same_mirrored() -> None:
    for h in (synthetic_hand(open_=1.0), synthetic_hand(open_=0.0),
              synthetic_hand(open_=1.0, roll_rad=math.radians(30))):
        assert classify(mirror(h)) == classify(h) is not None


def test_synthetic_open_palm_and_fist() -> None:
    assert classify(synthetic_hand(open_=1.0)) == "open_palm"
    assert classify(synthetic_hand(open_=0.0)) == "fist"
    assert classify(synthetic_hand(open_=0.5)) is None  # half-closed is nothing
    assert classify(synthetic_hand(open_=1.0, roll_rad=math.radians(70))) is None  # not upright


def test_hold_fires_once_after_the_hold_then_waits_for_release() -> None:
    hold = GestureHold(hold=1.0)
    states = hold_over(hold, [synthetic_hand()] * 60)
    assert [s.fired for s in states].index("open_palm") == 30  # 1.0 s at 30 fps
    assert fired(states) == ["open_palm"] and states[30].command == COMMANDS["open_palm"] == "pause"
    assert states[15].progress == pytest.approx(0.5) and states[15].gesture == "open_palm"
    more = hold_over(hold, [None] * 10 + [synthetic_hand()] * 40, t0=2.0)
    assert fired(more) == ["open_palm"]  # let go, then held again: fires again


def test_a_moving_hand_never_fires() -> None:
    hands = []
    for i in range(90):  # an open palm sweeping left and right, as when steering by position
        h = synthetic_hand(wrist=(0.5 + 0.25 * math.sin(i / 6), 0.7), scale=0.15)
        hands.append(h)
    states = hold_over(GestureHold(), hands)
    assert fired(states) == [] and max(s.progress for s in states) < 0.5


def test_a_dropped_frame_is_forgiven_but_a_change_starts_over() -> None:
    open_, fist = synthetic_hand(open_=1.0), synthetic_hand(open_=0.0)
    states = hold_over(GestureHold(grace=0.15), [open_] * 20 + [None] * 2 + [open_] * 12)
    assert fired(states) == ["open_palm"]
    states = hold_over(GestureHold(), [open_] * 20 + [fist] * 20 + [open_] * 20)
    assert fired(states) == []


def test_only_a_second_hand_may_gesture_while_a_round_plays() -> None:
    assert gesture_hand([(0.5, 0.5)], steering=(0.5, 0.5), playing=True) is None
    assert gesture_hand([(0.5, 0.5)], steering=None, playing=False) == 0
    assert gesture_hand([(0.2, 0.5), (0.8, 0.5)], steering=(0.75, 0.5), playing=True) == 0
    assert gesture_hand([(0.2, 0.5), (0.8, 0.5)], steering=(0.25, 0.5), playing=True) == 1
    assert gesture_hand([], steering=None, playing=False) is None


def _aspect(name: str) -> float:
    with open_source(clip_path(name)) as src:
        return src.width / src.height


@pytest.mark.parametrize(("still", "expected"), [
    ("still_thumb_up.jpg", ["thumbs_up"]),
    ("still_one_hand.jpg", ["open_palm"]),
    ("still_two_hands.jpg", ["fist", "fist"]),
    ("still_no_hand.jpg", []),
])
def test_real_stills(media, model_path, still: str, expected: list[str]) -> None:
    (hf,) = track_clip(still)
    aspect = _aspect(still)
    assert [classify(h.landmarks, aspect) for h in hf.hands] == expected


def test_real_thumbs_up_held_on_a_still_confirms_once(media, model_path) -> None:
    name = "still_thumb_up.jpg"
    with open_source(clip_path(name)) as src:
        aspect = src.width / src.height
    hand = track_clip(name)[0].hands[0].landmarks
    states = hold_over(GestureHold(), [hand] * 45, aspect)
    assert [s.command for s in states if s.fired] == ["confirm"]


def _fired_on(name: str) -> list[tuple[float, str]]:
    aspect = _aspect(name)
    hold = GestureHold()
    out = []
    for hf in track_clip(name):
        state = hold.update(hf.t, hf.hands[0].landmarks if hf.hands else None, aspect)
        if state.fired:
            out.append((hf.t, state.fired))
    return out


def test_real_clips_thumbs_up_and_pointing_up(media, model_path) -> None:
    roll = _fired_on("one_hand_roll.mp4")
    assert [g for t, g in roll if 2.5 < t < 4.5] == ["thumbs_up"]  # the thumbs-up from ~2.6 s
    counting = [g for _, g in _fired_on("one_hand_open_close.mp4")]
    assert counting.count("pointing_up") >= 1 and "open_palm" in counting  # "one", then five fingers
    assert "fist" not in counting and "thumbs_up" not in counting
    assert _fired_on("no_hand_qrcode.mp4") == []


def test_quick_open_close_never_fires_a_fist(media, model_path) -> None:
    # two_hands.mp4 opens and closes both hands every ~0.5 s: no fist is held long enough
    assert "fist" not in [g for _, g in _fired_on("two_hands.mp4")]


@pytest.mark.parametrize("clip", ["one_hand_sweep.mp4", "one_hand_roll.mp4", "one_hand_steady.mp4"])
def test_steering_hands_send_no_command_during_a_round(media, model_path, clip: str) -> None:
    """The game's rule on the steering clips, looking for two hands as the game does: zero."""
    aspect = _aspect(clip)
    hold, steering, commands = GestureHold(), None, []
    for hf in track_clip(clip):
        palms = [palm_centre(h.landmarks) for h in hf.hands]
        who = gesture_hand(palms, steering, playing=True)
        state = hold.update(hf.t, None if who is None else hf.hands[who].landmarks, aspect)
        commands += [state.command] if state.fired else []
        if palms:
            steering = palms[0] if steering is None else min(palms, key=lambda p: math.dist(p, steering))
    assert commands == []
    assert np.isfinite(aspect)


def test_hands_free_rule_second_hand_only_while_playing() -> None:
    from gesture_gym.control.gestures import HandsFree

    steer = synthetic_hand(wrist=(0.3, 0.7), open_=1.0)
    other = synthetic_hand(wrist=(0.75, 0.7), open_=0.0)
    hf = HandsFree()
    alone = [hf.update(i / FPS, [steer], playing=True) for i in range(45)]
    assert not any(s.hold.fired for s in alone)  # the steering hand's open palm: nothing
    both = [hf.update(2 + i / FPS, [steer, other], playing=True) for i in range(45)]
    assert [s.hold.command for s in both if s.hold.fired] == ["cancel"]  # the second hand's fist
    assert both[-1].palm[0] > 0.6  # the ring sits on the second hand
    two_players = HandsFree()
    states = [two_players.update(i / FPS, [steer, other], playing=True, steers=2) for i in range(45)]
    assert not any(s.hold.fired for s in states)  # both hands steer: no gestures in a round
    states = [two_players.update(2 + i / FPS, [steer], playing=False, steers=2) for i in range(45)]
    assert [s.hold.command for s in states if s.hold.fired] == ["pause"]  # between rounds: yes
