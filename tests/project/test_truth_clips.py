"""The ground-truth clips (assets/truth/): the mapper's roll and position follow the known schedules.

Real MediaPipe on the shipped clips, so these run on a fresh clone without ../shared. Measured by
bench/truth_clips.py (mediapipe 1.2.3): roll within 4.53 degrees of the schedule on every frame
(p95 3.59, rms 1.65), palm x within 0.0093 of the width (p95 0.0077); the tolerances below leave
a margin.
"""

from __future__ import annotations

import importlib.util
import json
import math
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.control.mapper import GestureMapper, MapperConfig, dead_zone
from gesture_gym.replay import ReplayOptions, run_replay
from gesture_gym.vision.frames import VideoSource
from gesture_gym.vision.tracker import HandTracker

REPO = Path(__file__).resolve().parents[2]
ROLL_TOLERANCE_DEG = 6.0
X_TOLERANCE = 0.015
SPANS = {"roll": 45.0, "position": 0.25}  # the mappings' default spans (degrees, width)


def truth(truth_dir: Path) -> dict:
    return json.loads((truth_dir / "truth.json").read_text())


@cache
def mapped(clip: Path, mapping: str, model: bytes) -> tuple[np.ndarray, np.ndarray]:
    """(raw feature per frame: degrees or x, nan without a hand; mapper value per frame)."""
    raws, values = [], []
    with VideoSource(clip) as src, HandTracker(model) as tracker:
        mapper = GestureMapper(-2.0, 2.0, MapperConfig(mapping=mapping, aspect=src.width / src.height))
        for frame in src:
            hf = tracker.track(frame)
            out = mapper.update(frame.t, hf.hands[0].landmarks if hf.hands else None)
            raws.append(np.nan if out.raw is None else out.raw)
            values.append(out.value)
    raw = np.array(raws)
    return (np.degrees(raw) if mapping == "roll" else raw), np.array(values)


def expected_value(mapping: str, true: np.ndarray) -> np.ndarray:
    """What the default mapper should output for the true feature (before smoothing)."""
    norm = true / SPANS["roll"] if mapping == "roll" else (true - 0.5) / SPANS["position"]
    return np.array([dead_zone(v, 0.05) for v in np.clip(norm, -1, 1)])


@pytest.mark.parametrize(("clip", "mapping", "key", "tolerance"), [
    ("roll_sweep.mp4", "roll", "roll_deg", ROLL_TOLERANCE_DEG),
    ("position_sweep.mp4", "position", "palm_x", X_TOLERANCE),
])
def test_mapper_follows_the_schedule(truth_dir: Path, model_bytes: bytes, clip: str, mapping: str,
                                     key: str, tolerance: float) -> None:
    rows = truth(truth_dir)["frames"]
    true = np.array([r[key] for r in rows])
    raw, value = mapped(truth_dir / clip, mapping, model_bytes)
    assert len(raw) == len(rows) and not np.isnan(raw).any()  # the hand is seen in every frame
    assert np.ptp(true) > (70 if mapping == "roll" else 0.35)  # the sweep spans the range
    error = np.abs(raw - true)
    assert error.max() <= tolerance, f"worst frame {int(error.argmax())}: {error.max():.3f}"
    # after One Euro smoothing the value still follows, a few frames behind at most
    assert np.abs(value - expected_value(mapping, true)).max() <= 0.2
    assert np.corrcoef(value, expected_value(mapping, true))[0, 1] > 0.99


def test_replay_drives_pendulum_with_the_scheduled_torque(truth_dir: Path, model_path: Path,
                                                          tmp_path: Path) -> None:
    """The whole pipeline (clip -> MediaPipe -> mapper -> Pendulum -> results.json) on a shipped clip."""
    t = truth(truth_dir)
    r = run_replay(ReplayOptions(video=str(truth_dir / "roll_sweep.mp4"), env="pendulum",
                                 out=str(tmp_path), model=str(model_path), write_video=False,
                                 progress=False))
    assert r["frames"] == r["frames_with_hand"] == len(t["frames"])
    fps = t["fps"]
    roll = np.array([row["roll_deg"] for row in t["frames"]])
    steps = r["steps"]
    assert len(steps) == math.floor((len(roll) - 1) / fps / 0.05) + 1
    idx = np.array([min(int(s["t"] * fps + 1e-9), len(roll) - 1) for s in steps])
    torque = np.array([s["action"][0] for s in steps])
    want = 2.0 * expected_value("roll", roll[idx])
    assert np.abs(torque - want).max() <= 0.5  # N·m of the +/-2 range, smoothing lag included
    assert torque.max() > 1.4 and torque.min() < -1.4


def test_the_script_makes_the_shipped_clips(truth_dir: Path, model_bytes: bytes, tmp_path: Path) -> None:
    """scripts/make_truth_clips.py, run again on its first second, gives the shipped frames and truth."""
    spec = importlib.util.spec_from_file_location("make_truth_clips", REPO / "scripts" / "make_truth_clips.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    shipped = truth(truth_dir)
    made = script.make(REPO / "assets" / shipped["source"], tmp_path, model_bytes, seconds=1.0)
    assert made["source_sha256"] == shipped["source_sha256"]
    n = len(made["frames"])
    assert n == round(shipped["fps"])
    for a, b in zip(made["frames"], shipped["frames"][:n], strict=True):
        assert (a["t"], a["roll_deg"], a["palm_x"]) == (b["t"], b["roll_deg"], b["palm_x"])
        assert a["roll_clip_rotation_deg"] == pytest.approx(b["roll_clip_rotation_deg"], abs=0.05)
    for clip in ("roll_sweep.mp4", "position_sweep.mp4"):
        with VideoSource(tmp_path / clip) as new, VideoSource(truth_dir / clip) as old:
            pairs = list(zip(new, old, strict=False))
            assert len(pairs) == n
            assert max(np.abs(a.rgb.astype(int) - b.rgb.astype(int)).mean() for a, b in pairs) < 1.0
