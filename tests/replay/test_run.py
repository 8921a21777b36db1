"""Headless replay on the real clips: real MediaPipe, real envs, real pygame drawing and encoding."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from functools import cache
from pathlib import Path

import cv2
import numpy as np
import pygame
import pytest

from gesture_gym.errors import UserError
from gesture_gym.game.options import HandOptions
from gesture_gym.replay.run import ReplayOptions, run_replay


@pytest.fixture(scope="module")
def replay(media, model_path, tmp_path_factory):
    """replay(clip, env, mapping=None, video=False) -> (results, out dir), each run once."""

    @cache
    def run(clip: str, env: str, mapping: str | None = None, video: bool = False, seed: int = 0):
        out = tmp_path_factory.mktemp(f"{Path(clip).stem}-{env}")
        r = run_replay(ReplayOptions(video=str(media / clip), env=env, hand=HandOptions(mapping), seed=seed,
                                     out=str(out), model=str(model_path), write_video=video,
                                     progress=False))
        return r, out

    return run


def trace_at(media: Path, clip: str, fps: float, ts: np.ndarray, key: str) -> np.ndarray:
    """The manifest trace's `key` of hand 0 at the newest frame at or before each t (nan: no hand)."""
    trace = json.loads((media / "traces" / f"{clip}.json").read_text())
    vals = np.array([f[key] if f["k"] else np.nan for f in trace], dtype=float)
    idx = np.minimum(np.floor(ts * fps + 1e-9).astype(int), len(vals) - 1)
    return vals[idx]


def test_results_hold_what_the_issue_names(replay, manifest):
    r, out = replay("one_hand_sweep.mp4", "cartpole", "position", video=True)
    # README: exactly these keys, and these in every step and episode
    assert set(r) == {"video", "env", "env_id", "env_kwargs", "mapping", "calibration", "mirror", "seed",
                      "fps", "dt", "frames", "frames_with_hand", "episode_return", "episodes", "steps"}
    assert (r["env"], r["env_id"], r["mapping"], r["mirror"], r["seed"]) == (
        "cartpole", "GestureGym/CartPoleContinuous-v1", "position", True, 0)
    assert r["dt"] == 0.02 and set(r["calibration"]) == {"neutral", "span"}
    assert all(set(s) == {"t", "hand", "action", "reward", "state", "episode"} for s in r["steps"])
    assert all(set(e) == {"seed", "return", "steps", "terminated", "truncated"} for e in r["episodes"])
    assert {s["state"] for s in r["steps"]} <= {"tracking", "holding", "lost"}
    m = manifest["one_hand_sweep.mp4"]
    assert r["frames"] == m["frames"]
    assert abs(r["frames_with_hand"] / r["frames"] - m["detected_fraction"]) <= 0.05
    assert json.loads((out / "results.json").read_text()) == r


def test_env_steps_at_its_physical_rate_on_the_video_clock(replay, manifest):
    m = manifest["one_hand_sweep.mp4"]
    last_t = (m["frames"] - 1) / m["fps"]
    for env, dt in (("cartpole", 0.02), ("pendulum", 0.05)):
        r, _ = replay("one_hand_sweep.mp4", env, "position")
        ts = np.array([s["t"] for s in r["steps"]])
        assert len(ts) == math.floor(last_t / dt + 1e-9) + 1
        np.testing.assert_allclose(np.diff(ts), dt, atol=1e-6)


def test_cartpole_episodes_that_end_inside_the_clip_are_reset_and_counted(replay):
    r, _ = replay("one_hand_sweep.mp4", "cartpole", "position")
    ended = [e for e in r["episodes"] if e["terminated"]]
    assert len(ended) >= 2  # a pole falls in well under a second if not balanced
    assert sum(e["steps"] for e in r["episodes"]) == len(r["steps"])
    assert r["episode_return"] == r["episodes"][0]["return"]
    assert [e["seed"] for e in r["episodes"]] == list(range(len(r["episodes"])))


def test_sweep_under_position_spans_half_the_range_and_follows_the_hand(replay, media, manifest):
    r, _ = replay("one_hand_sweep.mp4", "cartpole", "position")
    act = np.array([s["action"][0] for s in r["steps"] if s["state"] == "tracking"])
    assert act.max() - act.min() >= 1.0  # half of [-1, 1]
    steps = [s for s in r["steps"] if s["state"] == "tracking"]
    ts = np.array([s["t"] for s in steps])
    x = 1 - trace_at(media, "one_hand_sweep.mp4", manifest["one_hand_sweep.mp4"]["fps"], ts, "x")
    ok = ~np.isnan(x)
    assert np.corrcoef(act[ok], x[ok])[0, 1] > 0.8  # hand to the (mirrored) right pushes right


def test_roll_clip_under_roll_follows_the_roll(replay, media, manifest):
    r, _ = replay("one_hand_roll.mp4", "pendulum")
    assert r["mapping"] == "roll"
    steps = [s for s in r["steps"] if s["state"] == "tracking"]
    ts = np.array([s["t"] for s in steps])
    torque = np.array([s["action"][0] for s in steps])
    # Trace roll is clockwise-positive on the unmirrored image = counter-clockwise on the mirrored
    # screen, which is Pendulum's positive torque.
    roll = trace_at(media, "one_hand_roll.mp4", manifest["one_hand_roll.mp4"]["fps"], ts, "roll")
    assert np.corrcoef(torque, roll)[0, 1] > 0.8
    assert torque.max() - torque.min() >= 2.0  # half of [-2, 2]


def test_no_hand_clip_gives_zero_action_and_hand_lost_throughout(replay):
    r, _ = replay("no_hand_qrcode.mp4", "pendulum")
    assert r["frames_with_hand"] == 0
    assert all(s["action"] == [0.0] and not s["hand"] and s["state"] == "lost" for s in r["steps"])


def test_appear_disappear_shows_hand_lost_around_its_gaps(replay, manifest):
    m = manifest["one_hand_appear_disappear.mp4"]
    r, _ = replay("one_hand_appear_disappear.mp4", "pendulum")
    grace = 0.3
    (a0, a1), (b0, b1) = m["hand_segments"]
    gaps = [(0.0, a0 / m["fps"]), ((a1 + 1) / m["fps"], b0 / m["fps"]),
            ((b1 + 1) / m["fps"], (m["frames"] - 1) / m["fps"])]
    tol = 1 / m["fps"]  # tracking may differ from the manifest's run by a frame
    for start, end in gaps:
        inside = [s for s in r["steps"] if start + tol <= s["t"] < end - tol]
        assert inside, (start, end)
        assert all(not s["hand"] and s["state"] in ("holding", "lost") for s in inside)
        late = [s for s in inside if s["t"] >= start + grace + tol]
        assert all(s["state"] == "lost" for s in late)
    mid_gap = [s for s in r["steps"] if gaps[1][0] <= s["t"] < gaps[1][0] + grace]
    assert any(s["state"] == "holding" for s in mid_gap)  # the grace period holds the last action
    during = [s for s in r["steps"] if a0 / m["fps"] + tol <= s["t"] < (a1 + 1) / m["fps"] - tol]
    assert during and all(s["hand"] and s["state"] == "tracking" for s in during)


def test_same_inputs_give_byte_identical_results(media, model_path, tmp_path):
    outs = []
    for name in ("a", "b"):
        run_replay(ReplayOptions(video=str(media / "one_hand_roll.mp4"), env="pendulum", seed=3,
                                 out=str(tmp_path / name), model=str(model_path),
                                 write_video=False, progress=False))
        outs.append((tmp_path / name / "results.json").read_bytes())
    assert outs[0] == outs[1]


def colour_count(img: np.ndarray, rgb: tuple[int, int, int], region) -> int:
    """Pixels of a BGR frame within a few levels of `rgb` (the encoder blurs colours) in region."""
    x, y, w, h = region
    sub = img[y : y + h, x : x + w].astype(int)
    return int((np.abs(sub - np.array(rgb[::-1])).max(axis=2) < 45).sum())


def test_replay_video_is_the_annotated_picture(replay, manifest, media):
    from gesture_gym.ui import theme
    from gesture_gym.ui.panels import fit

    clip = "one_hand_appear_disappear.mp4"  # a hand, gone, back, gone: every badge
    r, out = replay(clip, "pendulum", video=True)
    cap = cv2.VideoCapture(str(out / "replay.mp4"))
    frames = []
    while (got := cap.read())[0]:
        frames.append(got[1])
    cap.release()
    assert len(frames) == r["frames"] and frames[0].shape == (540, 960, 3)
    m = manifest[clip]
    picture = fit((m["width"], m["height"]), pygame.Rect(8, 8, 464, 524))  # the camera, left half
    corner = (picture.x, picture.y, 330, 60)  # where the badge sits
    trace = json.loads((media / "traces" / f"{clip}.json").read_text())
    fps, seen = r["fps"], set()
    for i, img in enumerate(frames):
        states = {s["state"] for s in r["steps"] if i / fps - 1e-9 <= s["t"] < (i + 1) / fps - 1e-9}
        if len(states) != 1:
            continue
        (state,) = states
        seen.add(state)
        yellow = colour_count(img, theme.WARN, corner)  # "HAND LOST - holding"
        red = colour_count(img, theme.BAD, corner)  # "NO HAND"
        green = colour_count(img, theme.SKELETON, (picture.x, picture.y, picture.w, picture.h))
        if state == "tracking":
            assert green > 150 and yellow < 100 and red < 100, (i, green, yellow, red)
            ys, xs = np.nonzero(np.abs(img.astype(int) - np.array(theme.SKELETON[::-1])).max(axis=2) < 45)
            inside = (xs >= picture.left) & (xs < picture.right) & (ys >= picture.top) & (ys < picture.bottom)
            cx = (xs[inside].mean() - picture.x) / picture.w
            cy = (ys[inside].mean() - picture.y) / picture.h
            if trace[i]["k"]:  # the skeleton is drawn where the hand is (mirrored picture)
                assert abs(cx - (1 - trace[i]["x"])) < 0.15 and abs(cy - trace[i]["y"]) < 0.25, i
        elif state == "holding":
            assert yellow > 3000 and red < 100 and green < 60, (i, yellow)
        else:
            assert red > 2000 and yellow < 100 and green < 60, (i, red)
    assert seen == {"tracking", "holding", "lost"}
    assert not list(out.glob(".*"))  # no temporary files left


def test_bad_inputs_are_one_line_errors_and_leave_no_output(media, model_path, tmp_path):
    text = tmp_path / "notes.mp4"
    text.write_text("not a video\n")
    truncated = tmp_path / "cut.mp4"
    truncated.write_bytes((media / "one_hand_roll.mp4").read_bytes()[:4000])
    cases = {
        "missing": (str(tmp_path / "nope.mp4"), "pendulum"),
        "text": (str(text), "pendulum"),
        "truncated": (str(truncated), "pendulum"),
        "env": (str(media / "one_hand_roll.mp4"), "lunar"),
    }
    for name, (video, env) in cases.items():
        out = tmp_path / f"out-{name}"
        with pytest.raises(UserError) as err:
            run_replay(ReplayOptions(video=video, env=env, out=str(out), model=str(model_path),
                                     progress=False))
        assert "\n" not in str(err.value)
        assert not (out / "results.json").exists() and not (out / "replay.mp4").exists()


def test_cli_errors_have_no_traceback(media, model_path, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    runs = [
        ["replay", str(tmp_path / "missing.mp4")],
        ["replay", str(media / "one_hand_roll.mp4"), "--env", "lunar"],
        ["replay", str(media / "one_hand_roll.mp4"), "--mapping", "wave"],
        ["replay", str(media / "one_hand_roll.mp4"), "--out", str(blocker / "sub")],
        ["replay", str(media / "one_hand_roll.mp4"), "--model", str(blocker)],
    ]
    for argv in runs:
        p = subprocess.run([sys.executable, "-m", "gesture_gym", *argv, "--out", str(tmp_path / "o")]
                           if "--out" not in argv else [sys.executable, "-m", "gesture_gym", *argv],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 2, argv  # README: bad input is exit status 2
        assert "Traceback" not in p.stderr, p.stderr
        lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and "error" in lines[0], (argv, p.stderr)
    assert not (tmp_path / "o" / "results.json").exists()


def test_calibrate_from_the_first_seconds_of_hand_frames(media, model_path, tmp_path):
    r = run_replay(ReplayOptions(video=str(media / "one_hand_roll.mp4"), env="pendulum",
                                 hand=HandOptions(calibrate=2.0), out=str(tmp_path), model=str(model_path),
                                 write_video=False, progress=False))
    cal = r["calibration"]
    # against the manifest's own trace of the hand over those 2 s (roll per frame, on a 352x640 clip):
    # neutral is its median, span the wider of p95 / p05 from it, or the 20-degree floor
    fps = r["fps"]
    trace = json.loads((media / "traces" / "one_hand_roll.mp4.json").read_text())
    rolls = np.radians([f["roll"] for i, f in enumerate(trace) if f["k"] and i / fps <= 2.0 + 1e-9])
    rolls = np.arctan(np.tan(rolls) * 352 / 640)  # the trace's angles are in normalised x, y: as seen
    median = float(np.median(rolls))
    p05, p95 = np.percentile(rolls, [5, 95])
    assert cal["neutral"] == pytest.approx(median, abs=math.radians(3))
    assert median < math.radians(-3)  # the clip starts tilted: neutral is not upright
    assert cal["span"] == pytest.approx(max(p95 - median, median - p05, math.radians(20)), abs=math.radians(3))


def test_mapper_flags_reach_the_mapper():
    from gesture_gym.cli import build_parser
    from gesture_gym.commands.mapper_args import mapper_config

    args = build_parser().parse_args(["replay", "x.mp4", "--env", "cartpole", "--neutral", "0.4",
                                      "--span", "0.2", "--dead-zone", "0.1", "--gain", "2"])
    cfg = mapper_config(args, "position")
    assert cfg.mapping == "position"
    assert (cfg.calibration.neutral, cfg.calibration.span) == (0.4, 0.2)
    assert (cfg.dead_zone, cfg.gain) == (0.1, 2.0)
    args = build_parser().parse_args(["replay", "x.mp4", "--span", "30"])
    assert mapper_config(args, "roll").calibration.span == pytest.approx(math.radians(30))
    from gesture_gym.cli import main

    assert main(["replay", "x.mp4", "--span", "-1"]) == 2  # refused as the flags are read (#10)
