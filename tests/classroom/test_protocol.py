"""What a page may send: hand frames checked as a whole, refused in words the page can show."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gesture_gym.classroom.protocol import Refused, parse_hand


def frame(points) -> str:
    return json.dumps({"type": "hand", "t": 1.0, "hands": [points]})


@pytest.mark.parametrize("bad", [True, None, "0.5", [0.5], 10 ** 300, 11.0, -10.5])
def test_a_landmark_that_is_not_a_number_in_range_is_refused(bad):
    points = [[0.5, 0.5, 0.0] for _ in range(21)]
    points[7][1] = bad
    with pytest.raises(Refused, match="landmark"):
        parse_hand(frame(points))


def test_a_good_frame_keeps_its_values_and_cannot_be_changed():
    points = np.linspace(-1, 1, 63).reshape(21, 3).round(6)
    hand = parse_hand(frame(points.tolist()))
    assert hand.landmarks.dtype == np.float32 and hand.landmarks.shape == (21, 3)
    assert np.array_equal(hand.landmarks, points.astype(np.float32))
    with pytest.raises(ValueError):
        hand.landmarks[0, 0] = 2.0
