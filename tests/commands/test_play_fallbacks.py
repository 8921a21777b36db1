"""`gesture-gym play` where there is no camera or no display: it still does something real."""

from __future__ import annotations

import json
import os
import subprocess
import sys


def _play(args, cwd, timeout=120):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.pop("SDL_VIDEODRIVER", None)
    return subprocess.run([sys.executable, "-m", "gesture_gym", "play", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


def test_a_camera_asked_for_by_number_that_does_not_open_is_a_one_line_error(tmp_path):
    p = _play(["--camera", "7"], tmp_path)
    assert p.returncode == 2
    errors = [ln for ln in p.stderr.splitlines() if "error" in ln]
    assert len(errors) == 1 and "camera 7" in errors[0] and "gesture-gym cameras" in errors[0]
    assert "Traceback" not in p.stderr


def test_no_display_and_no_camera_plays_the_demo_clip_and_keeps_its_frame_and_results(tmp_path):
    p = _play(["--countdown", "0", "--round-seconds", "2", "--rounds", "1"], tmp_path)
    assert p.returncode == 0, p.stderr
    assert "no display and no camera, so the demo clip plays headless" in p.stderr
    report = json.loads((tmp_path / "out" / "play" / "results.json").read_text())
    assert report["source"].endswith("demo_open_close.mp4") and report["clock"] == "video"
    assert any(s["hand"] for s in report["turns"][0]["lanes"][0]["steps"])  # the clip's hand plays
    lane = report["turns"][0]["lanes"]
    assert report["mode"] == "versus" and len(lane) == 2
    agent = next(x for x in lane if x["owner"] == "agent")
    assert len(agent["steps"]) >= 30  # 2 s of Pendulum at 20 steps a second, really stepped
    assert (tmp_path / "out" / "play" / "screen.png").stat().st_size > 10_000
    assert "wins" in p.stdout or "draw" in p.stdout.lower()


def test_play_takes_the_mapper_flags_and_calibrates_from_the_clip(media, model_path, tmp_path):
    import math

    from gesture_gym.play.driver import LiveOptions, run_live
    from tests.game_kit import options

    game = options(mode="solo", rounds=1, round_seconds=4.0, countdown=0.0, calibrate=1.0)
    report = run_live(LiveOptions(game=game, video=str(media / "one_hand_roll.mp4"), headless=True,
                                  model=str(model_path), scoreboard=str(tmp_path / "board.sqlite3")))
    said = [what for _, what in report["log"]]
    assert "calibrating" in said and "calibrated" in said  # one second of the clip's hand frames
    assert any(w.startswith("say: calibrated P1: upright at") for w in said)
    from gesture_gym.cli import build_parser
    from gesture_gym.commands.mapper_args import mapper_config

    args = build_parser().parse_args(["play", "--span", "30", "--dead-zone", "0.1", "--calibrate", "2"])
    cfg = mapper_config(args, "roll")
    assert cfg.calibration.span == math.radians(30) and cfg.dead_zone == 0.1 and args.calibrate == 2.0
