"""`gesture-gym doctor`: its verdicts from figures (pure), and a real short run on the shipped demo clip
(MediaPipe, the game screen drawn on SDL's dummy driver, DDPG trained for a second)."""

from __future__ import annotations

import json

import pytest

from gesture_gym.cli import main
from gesture_gym.doctor import verdict
from gesture_gym.game import journal


def test_the_estimate_is_the_training_steps_at_the_probes_rate_plus_the_validations():
    need = verdict.NEEDS["pendulum"]
    eta = verdict.training_seconds("pendulum", 100.0)
    assert eta == pytest.approx((need["steps"] - need["warmup"]) / 100.0 * (1 + need["validation_share"]))
    assert verdict.training_seconds("pendulum", 200.0) == pytest.approx(eta / 2)  # twice as fast, half
    assert verdict.training_seconds("pendulum", 0.0) is None
    assert verdict.training_seconds("hvac", 100.0) is None  # no reference run: no estimate


def test_t_fits_its_budget_or_the_verdict_names_the_pretraining_command():
    fast = verdict.training_verdict("pendulum", 1000.0, 60.0)  # about 5 s
    assert fast.ok and fast.line.startswith("pendulum: T will be competent in about 5 s here")
    slow = verdict.training_verdict("cartpole", 50.0, 60.0)  # about 300 s
    assert not slow.ok and "`gesture-gym train --until-competent --env cartpole`" in slow.line
    assert "--train-budget" in slow.line
    edge = 0.8 * 60.0  # the margin: T must fit in 80 % of its budget
    rate = (6000 - 2000) * 1.36 / edge
    assert verdict.training_verdict("pendulum", rate * 1.01, 60.0).ok
    assert not verdict.training_verdict("pendulum", rate * 0.99, 60.0).ok


def test_tracking_below_the_games_slow_rate_is_told_as_the_game_will_say_it():
    assert verdict.tracking_verdict(50.0, 80.0).ok  # 20 fps
    late = verdict.tracking_verdict(150.0, 400.0)  # under 7 fps
    assert not late.ok and "about 7 fps" in late.line and "'tracking slow'" in late.line
    assert not verdict.drawing_verdict(12.0, (1280, 720)).ok
    assert verdict.drawing_verdict(40.0, (1280, 720)).ok
    assert verdict.camera_verdict(30.0, False, "clip.mp4").ok  # a file is not measured
    assert not verdict.camera_verdict(8.0, True, "camera 0").ok


def test_doctor_measures_and_keeps_its_report(demo_clip, model_path, tmp_path, capsys):
    out = tmp_path / "doctor.json"
    argv = ["doctor", "--video", str(demo_clip), "--seconds", "1", "--train-seconds", "1",
            "--envs", "pendulum", "--size", "640x360", "--model", str(model_path), "--out", str(out)]
    assert main(argv) == 0
    said = capsys.readouterr().out
    report = json.loads(out.read_text())
    assert report["camera"]["name"] == demo_clip.name and report["camera"]["live"] is False
    assert report["tracking"]["frames"] >= 5 and report["tracking"]["ms_median"] > 0
    assert report["drawing"]["size"] == [640, 360] and report["drawing"]["frames"] >= 1
    (probe,) = report["training"]
    assert probe["env"] == "pendulum" and probe["steps"] > 0 and probe["validation_s"] > 0
    assert [v["about"] for v in report["verdicts"]] == ["camera", "tracking", "drawing", "pendulum"]
    assert any(line.startswith("  ") and "pendulum: T " in line for line in said.splitlines())
    assert "verdict: " in said and "kept: " in said
    (kept,) = journal.records(kind="doctor")[-1:]
    assert kept[1]["tracking"] == report["tracking"]  # the same report, in the day's session folder


def test_doctor_refuses_bad_input_before_measuring(tmp_path, capsys):
    assert main(["doctor", "--out", str(tmp_path / "no" / "such" / "r.json")]) == 2
    err = capsys.readouterr().err
    assert "does not exist" in err and "Traceback" not in err
    assert main(["doctor", "--size", "tiny"]) == 2
    assert "--size 'tiny': write WIDTHxHEIGHT" in capsys.readouterr().err
    assert main(["doctor", "--video", str(tmp_path / "missing.mp4")]) == 2


@pytest.mark.parametrize("env", sorted(verdict.NEEDS))
def test_the_steps_table_holds_for_a_real_run_of_t(env):
    """The doctor's estimate rests on NEEDS: T's run (seed 0, the in-class settings) trained here
    for real must become competent within a quarter of the table's steps, on every env the table
    names (CartPole's row: 160 episodes, about 15 s on a quiet 2-core machine)."""
    import time

    from gesture_gym.agents.class_run import ClassTraining
    from gesture_gym.agents.competence import class_config

    need = verdict.NEEDS[env]
    assert class_config(env).warmup_steps == need["warmup"]
    run = ClassTraining(env, 1800.0, seed=0)
    try:
        while not run.ended:
            time.sleep(0.5)
    finally:
        run.stop()
    assert run.error is None, run.error
    outcome = run.outcome
    assert outcome.competent, outcome.line(run.target)
    assert abs(outcome.steps - need["steps"]) <= 0.25 * need["steps"], outcome.steps
