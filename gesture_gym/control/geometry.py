"""Hand geometry on MediaPipe's 21 normalised image landmarks (x right, y down, selfie-mirrored)."""

from __future__ import annotations

import math

import numpy as np

WRIST, THUMB_TIP, INDEX_MCP, MIDDLE_MCP, RING_MCP, PINKY_MCP = 0, 4, 5, 9, 13, 17
PALM = (WRIST, INDEX_MCP, MIDDLE_MCP, RING_MCP, PINKY_MCP)
MCPS = (INDEX_MCP, MIDDLE_MCP, RING_MCP, PINKY_MCP)
FINGERTIPS = (8, 12, 16, 20)  # the thumb (4) is left out: a thumbs-up is a closed hand

# openness(): mean fingertip-to-palm-centre distance over mean wrist-to-MCP distance, mapped
# linearly so FIST_RATIO -> 0 and OPEN_RATIO -> 1. That ratio on real MediaPipe output
# (bench/landmark_check.py): fist / thumbs-up 0.22-0.25 (one_hand_roll.mp4, still_thumb_up.jpg),
# one finger up ~0.5, a V ~0.8, open palm 1.2-1.35 (one_hand_open_close.mp4), 1.8 (still_one_hand).
FIST_RATIO = 0.3
OPEN_RATIO = 1.2


def _xy(landmarks: np.ndarray, aspect: float) -> np.ndarray:
    """The (21, 2) x, y with x scaled by the image's width/height so angles and lengths are true."""
    pts = np.asarray(landmarks, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[0] != 21 or pts.shape[1] < 2:
        raise ValueError(f"landmarks must be a (21, 2|3) array, got shape {pts.shape}")
    xy = pts[:, :2].copy()
    xy[:, 0] *= aspect
    return xy


def roll(landmarks: np.ndarray, aspect: float = 1.0) -> float:
    """Radians of wrist->middle MCP from image vertical, counter-clockwise on screen positive.

    0 = fingers up, +pi/2 = fingers to screen left, result in (-pi, pi]. `aspect` is the image's
    width / height (normalised x and y have different pixel scales unless it is 1).
    """
    xy = _xy(landmarks, aspect)
    dx, dy = xy[MIDDLE_MCP] - xy[WRIST]
    return -math.atan2(dx, -dy) if (dx or dy) else 0.0


def palm_centre(landmarks: np.ndarray) -> tuple[float, float]:
    """(x, y): the mean of the wrist and the four finger MCPs, in normalised image units."""
    xy = _xy(landmarks, 1.0)[list(PALM)].mean(axis=0)
    return float(xy[0]), float(xy[1])


def openness(landmarks: np.ndarray, aspect: float = 1.0) -> float:
    """0 for a fist .. 1 for an open palm, independent of the hand's size and roll."""
    xy = _xy(landmarks, aspect)
    centre = xy[list(PALM)].mean(axis=0)
    palm = np.linalg.norm(xy[list(MCPS)] - xy[WRIST], axis=1).mean()
    if palm <= 1e-9:
        return 0.0
    ratio = np.linalg.norm(xy[list(FINGERTIPS)] - centre, axis=1).mean() / palm
    return float(np.clip((ratio - FIST_RATIO) / (OPEN_RATIO - FIST_RATIO), 0.0, 1.0))


def height(landmarks: np.ndarray) -> float:
    """1 - palm centre y: 0 at the bottom of the image .. 1 at the top."""
    return 1.0 - palm_centre(landmarks)[1]


# A right hand, palm to the camera, in palm lengths: (across to screen right, along the fingers).
# Open pose (21 points), and the fist pose of the same joints; synthetic_hand blends the two.
_OPEN = np.array([
    (0.00, 0.00),
    (-0.30, 0.25), (-0.52, 0.48), (-0.68, 0.72), (-0.80, 0.95),   # thumb
    (-0.30, 0.95), (-0.35, 1.40), (-0.38, 1.72), (-0.40, 1.98),   # index
    (0.00, 1.00), (0.00, 1.50), (0.00, 1.84), (0.00, 2.12),       # middle
    (0.25, 0.93), (0.28, 1.40), (0.30, 1.72), (0.32, 1.97),       # ring
    (0.48, 0.82), (0.55, 1.15), (0.59, 1.40), (0.62, 1.62),       # pinky
])
_FIST = np.array([
    (0.00, 0.00),
    (-0.30, 0.25), (-0.45, 0.45), (-0.35, 0.65), (-0.15, 0.70),   # thumb folded over the fingers
    (-0.30, 0.95), (-0.30, 1.15), (-0.28, 0.95), (-0.26, 0.78),   # index
    (0.00, 1.00), (0.00, 1.20), (0.00, 0.98), (0.00, 0.80),       # middle
    (0.25, 0.93), (0.25, 1.12), (0.24, 0.92), (0.23, 0.76),       # ring
    (0.48, 0.82), (0.48, 0.98), (0.46, 0.82), (0.44, 0.68),       # pinky
])


def synthetic_hand(
    wrist: tuple[float, float] = (0.5, 0.7),
    roll_rad: float = 0.0,
    scale: float = 0.2,
    open_: float = 1.0,
) -> np.ndarray:
    """A (21, 3) hand as MediaPipe would report it: wrist at `wrist`, rolled `roll_rad`
    (counter-clockwise on screen), palm length `scale` (normalised units), `open_` 0 fist .. 1 open.
    """
    local = _FIST + float(np.clip(open_, 0.0, 1.0)) * (_OPEN - _FIST)
    fingers = np.array([-math.sin(roll_rad), -math.cos(roll_rad)])  # along the fingers, y down
    across = np.array([math.cos(roll_rad), -math.sin(roll_rad)])
    xy = np.asarray(wrist, dtype=np.float64) + scale * (
        local[:, :1] * across + local[:, 1:] * fingers
    )
    return np.column_stack([xy, np.zeros(21)])


def mirror(landmarks: np.ndarray) -> np.ndarray:
    """The same hand in the horizontally flipped image (x -> 1 - x)."""
    out = np.array(landmarks, dtype=np.float64, copy=True)
    out[:, 0] = 1.0 - out[:, 0]
    return out
