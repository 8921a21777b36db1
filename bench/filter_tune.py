"""One Euro tuning on the recorded hand traces: jitter on a still hand, lag on fast moves.

Signals are the mapper's normalised values with the default calibrations: roll = trace roll
(radians; equal to the mirrored on-screen counter-clockwise roll) / 45 degrees, position =
(mirrored wrist x - 0.5) / 0.25 (the wrist stands in for the palm centre: the traces hold no other
landmark). Jitter = frame-to-frame std / sqrt(2) (equals the noise std for white noise) on frames
0-199 of one_hand_steady.mp4, where the hand is still; `std` is the plain std there (it includes the
hand's slow wander, which a filter should keep). Lag = the time shift (ms) that best aligns the
filtered signal with the raw one on one_hand_roll.mp4 (roll) / one_hand_sweep.mp4 (position).
Run: .venv/bin/python bench/filter_tune.py
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from gesture_gym.control import mappings
from gesture_gym.control.calibration import default_calibration
from gesture_gym.control.filters import OneEuroFilter

TRACES = Path(__file__).resolve().parents[1].parent / "shared" / "media" / "traces"
FPS = {"one_hand_steady.mp4": 29.776, "one_hand_roll.mp4": 30.008, "one_hand_sweep.mp4": 23.997}
STEADY_FRAMES = slice(0, 200)


def signal(name: str, mapping: str) -> tuple[np.ndarray, np.ndarray]:
    """(t, normalised value) over the frames with a hand."""
    frames = json.loads((TRACES / f"{name}.json").read_text())
    cal = default_calibration(mapping)
    t, v = [], []
    for i, f in enumerate(frames):
        if f["k"]:
            feature = math.radians(f["roll"]) if mapping == "roll" else 1.0 - f["x"]
            t.append(i / FPS[name])
            v.append((feature - cal.neutral) / cal.span)
    return np.array(t), np.array(v)


def run(t: np.ndarray, v: np.ndarray, min_cutoff: float, beta: float) -> np.ndarray:
    f = OneEuroFilter(min_cutoff, beta)
    return np.array([f(x, ti) for x, ti in zip(v, t, strict=True)])


def jitter(v: np.ndarray) -> float:
    return float(np.std(np.diff(v)) / math.sqrt(2))


def lag_ms(t: np.ndarray, raw: np.ndarray, out: np.ndarray) -> float:
    """The delay d (ms, 0..300) minimising the RMS of out(t) - raw(t - d)."""
    lags = np.arange(0.0, 0.3001, 0.001)
    keep = t >= t[0] + 0.3
    errors = [np.mean((out[keep] - np.interp(t[keep] - d, t, raw)) ** 2) for d in lags]
    return float(lags[int(np.argmin(errors))] * 1000)


def table(mapping: str, moving: str, candidates: list[tuple[float, float]]) -> None:
    ts, vs = signal("one_hand_steady.mp4", mapping)
    ts, vs = ts[STEADY_FRAMES], vs[STEADY_FRAMES]
    tm, vm = signal(moving, mapping)
    print(f"\n{mapping}: jitter/std on one_hand_steady.mp4 frames 0-199, lag on {moving}")
    print(f"  {'min_cutoff':>10} {'beta':>6} {'jitter':>8} {'std':>7} {'lag ms':>7}")
    print(f"  {'raw':>10} {'':>6} {jitter(vs):8.4f} {np.std(vs):7.4f} {0.0:7.0f}")
    for min_cutoff, beta in candidates:
        out_s = run(ts, vs, min_cutoff, beta)
        out_m = run(tm, vm, min_cutoff, beta)
        chosen = mappings.get(mapping)
        mark = " <- default" if (min_cutoff, beta) == (chosen.min_cutoff, chosen.beta) else ""
        print(f"  {min_cutoff:10.2f} {beta:6.2f} {jitter(out_s):8.4f} {np.std(out_s):7.4f}"
              f" {lag_ms(tm, vm, out_m):7.0f}{mark}")


def main() -> int:
    if not TRACES.is_dir():
        print("../shared/media/traces is absent: it holds the hand traces", file=sys.stderr)
        return 1
    cutoffs = [0.3, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0]
    betas = [0.0, 0.3, 1.0, 2.0, 3.0, 5.0, 10.0]
    for mapping, moving in (("roll", "one_hand_roll.mp4"), ("position", "one_hand_sweep.mp4")):
        chosen = mappings.get(mapping).min_cutoff
        table(mapping, moving, [(c, 0.0) for c in cutoffs] + [(chosen, b) for b in betas[1:]])
    return 0


if __name__ == "__main__":
    sys.exit(main())
