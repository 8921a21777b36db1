"""How closely the mapper's raw roll and palm x follow the ground-truth clips' schedules.

    .venv/bin/python bench/truth_clips.py

MediaPipe (VIDEO mode, one hand) on assets/truth/roll_sweep.mp4 and position_sweep.mp4, the mapper
in the app's default (mirrored) view; prints the error of the raw feature against truth.json (max,
p95, rms, mean) and of the smoothed value against the schedule's value. tests/project/test_truth_clips.py
asserts the tolerances these figures set.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym.control.mapper import GestureMapper, MapperConfig, dead_zone
from gesture_gym.resources import assets_dir
from gesture_gym.vision.frames import VideoSource
from gesture_gym.vision.model import find_model
from gesture_gym.vision.tracker import HandTracker

SPANS = {"roll": 45.0, "position": 0.25}


def main() -> int:
    truth_dir = assets_dir() / "truth"
    rows = json.loads((truth_dir / "truth.json").read_text())["frames"]
    model = find_model(download=False).data
    for clip, mapping, key, unit in (("roll_sweep.mp4", "roll", "roll_deg", "degrees"),
                                     ("position_sweep.mp4", "position", "palm_x", "of the width")):
        raws, values = [], []
        with VideoSource(truth_dir / clip) as src, HandTracker(model) as tracker:
            mapper = GestureMapper(-2.0, 2.0, MapperConfig(mapping=mapping, aspect=src.width / src.height))
            for frame in src:
                hf = tracker.track(frame)
                out = mapper.update(frame.t, hf.hands[0].landmarks if hf.hands else None)
                raws.append(np.nan if out.raw is None else out.raw)
                values.append(out.value)
        true = np.array([r[key] for r in rows])
        raw = np.degrees(raws) if mapping == "roll" else np.array(raws)
        err = raw - true
        norm = true / SPANS["roll"] if mapping == "roll" else (true - 0.5) / SPANS["position"]
        want = np.array([dead_zone(v, 0.05) for v in np.clip(norm, -1, 1)])
        verr = np.abs(np.array(values) - want)
        print(f"{clip}: {len(raw)} frames, {int(np.isnan(raw).sum())} without a hand; raw {mapping} error "
              f"max {np.nanmax(np.abs(err)):.4f}, p95 {np.nanpercentile(np.abs(err), 95):.4f}, "
              f"rms {np.sqrt(np.nanmean(err ** 2)):.4f}, mean {np.nanmean(err):+.4f} {unit}; "
              f"smoothed value error max {verr.max():.3f}, p95 {np.percentile(verr, 95):.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
