"""Training: it learns, it is seeded, it resumes exactly, and the command writes its files."""

from __future__ import annotations

import csv
import json
import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pygame
import pytest

from gesture_gym.agents.competence import CompetenceRun, class_config
from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.evaluate import evaluate
from gesture_gym.agents.train import Trainer
from gesture_gym.cli import main
from gesture_gym.envs import Competence
from gesture_gym.errors import UserError

TINY = {"hidden": (32, 32), "buffer_size": 5000}


def test_a_short_run_clearly_beats_the_random_policy() -> None:
    """Random or zero torque scores about -1210 on Pendulum; 30 episodes (6000 steps) of
    training score far better."""
    trainer = Trainer("pendulum", DDPGConfig(episodes=30), seed=0)
    stats = list(trainer.run())
    assert len(stats) == 30 and trainer.steps == 6000
    assert trainer.agent.updates == 6000 - 64 + 1
    policy = trainer.policy()
    result = evaluate(policy.act, policy.make_env, episodes=10, seed=1000)
    assert result.mean > -800, result.line()
    assert stats[-1].moving_avg > stats[9].moving_avg + 300


def test_same_seed_same_run_other_seed_other_run() -> None:
    def run(seed: int) -> tuple[list[float], np.ndarray]:
        t = Trainer("pendulum", DDPGConfig(episodes=2, **TINY), seed=seed)
        return [s.ret for s in t.run()], t.agent.actor.flat.copy()

    a, b, c = run(5), run(5), run(6)
    assert a[0] == b[0]
    np.testing.assert_array_equal(a[1], b[1])
    assert a[0] != c[0]


def test_resume_continues_exactly_where_the_checkpoint_left_off(tmp_path: Path) -> None:
    straight = Trainer("pendulum", DDPGConfig(episodes=4, **TINY), seed=1)
    list(straight.run())

    first = Trainer("pendulum", DDPGConfig(episodes=4, **TINY), seed=1)
    list(first.run(episodes=2))
    first.save_checkpoint(tmp_path / "run.ckpt")
    resumed = Trainer.from_checkpoint(tmp_path / "run.ckpt")
    assert resumed.episode == 2 and resumed.steps == 400
    list(resumed.run())

    assert [s.ret for s in resumed.history] == [s.ret for s in straight.history]
    for name in ("actor", "critic", "actor_target", "critic_target"):
        np.testing.assert_array_equal(getattr(resumed.agent, name).flat,
                                      getattr(straight.agent, name).flat)
    np.testing.assert_array_equal(resumed.agent.critic_opt.v, straight.agent.critic_opt.v)


def test_broken_checkpoints_are_refused(tmp_path: Path) -> None:
    path = tmp_path / "x.ckpt"
    path.write_bytes(b"not a checkpoint")
    with pytest.raises(UserError, match="truncated or corrupt"):
        Trainer.from_checkpoint(path)
    with pytest.raises(UserError, match="not found"):
        Trainer.from_checkpoint(tmp_path / "missing.ckpt")


@pytest.mark.parametrize("page_bug", [False, True])
def test_time_limits_are_stored_as_terminal_only_with_the_page_bug(page_bug: bool) -> None:
    cfg = DDPGConfig(episodes=1, truncation_as_terminal=page_bug, **TINY)
    t = Trainer("pendulum", cfg, seed=0)
    list(t.run())
    terminal = t.buffer.data[: t.buffer.size, -1]
    assert terminal.sum() == (1.0 if page_bug else 0.0)  # Pendulum only truncates, at step 200
    assert terminal[199] == (1.0 if page_bug else 0.0)


def test_warmup_takes_random_actions_and_delays_updates() -> None:
    t = Trainer("pendulum", DDPGConfig(episodes=2, warmup_steps=300, **TINY), seed=0)
    list(t.run())
    assert t.agent.updates == 400 - 300 + 1
    warm = t.buffer.data[:300, 3]
    assert warm.min() < -1.5 and warm.max() > 1.5  # uniform over [-2, 2]


def test_discrete_envs_are_refused() -> None:
    with pytest.raises(UserError, match="continuous"):
        Trainer("cartpole-discrete", DDPGConfig(episodes=1))


def cli(tmp_path: Path, *extra: str) -> int:
    return main(["train", "--env", "pendulum", "--episodes", "2", "--out", str(tmp_path),
                 "--hidden", "16", "16", "--buffer-size", "2000", "--eval-episodes", "3",
                 *extra])


def test_the_command_writes_policy_manifest_log_curve_and_resumes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert cli(tmp_path) == 0
    out = capsys.readouterr().out
    assert "evaluation: mean" in out
    m = json.loads((tmp_path / "pendulum.json").read_text())
    assert m["command"] == (f"gesture-gym train --env pendulum --episodes 2 --seed 0 --out "
                            f"{tmp_path.as_posix()} --hidden 16 16 --buffer-size 2000 "
                            "--eval-episodes 3")
    assert m["env"] == {"name": "pendulum", "id": "Pendulum-v1", "kwargs": {"g": 9.81}}
    assert m["hyperparameters"]["hidden"] == [16, 16]
    assert m["hyperparameters"]["actor_lr"] == 1e-3 and m["hyperparameters"]["batch_size"] == 64
    assert m["training"]["episodes"] == 2 and m["training"]["steps"] == 400
    assert m["evaluation"]["episodes"] == 3 and len(m["evaluation"]["returns"]) == 3
    assert set(m["versions"]) >= {"torch", "numpy", "gymnasium", "python"}
    rows = list(csv.DictReader((tmp_path / "pendulum-log.csv").open()))
    assert [r["episode"] for r in rows] == ["1", "2"]
    img = pygame.image.load(str(tmp_path / "pendulum-curve.png"))
    assert img.get_size() == (1200, 700)

    assert cli(tmp_path) == 2  # a second run into the same folder must say so
    assert "--resume" in capsys.readouterr().err

    assert main(["train", "--out", str(tmp_path), "--resume", "--episodes", "3",
                 "--eval-episodes", "2"]) == 0  # the env is the checkpoint's
    rows = list(csv.DictReader((tmp_path / "pendulum-log.csv").open()))
    assert [r["episode"] for r in rows] == ["1", "2", "3"]
    m = json.loads((tmp_path / "pendulum.json").read_text())
    assert len(m["commands"]) == 2 and m["commands"][1].endswith("--resume")
    assert m["training"]["episodes"] == 3

    assert main(["train", "--out", str(tmp_path), "--resume", "--gamma", "0.5"]) == 2
    assert "--gamma" in capsys.readouterr().err


def test_ctrl_c_saves_and_exits_cleanly(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        code = main(["train", "--env", "pendulum", "--episodes", "500", "--out", str(tmp_path),
                     "--eval-episodes", "2"])
    finally:
        timer.cancel()
    assert code == 130
    out = capsys.readouterr().out
    assert "stopped pendulum" in out and "--resume" in out
    m = json.loads((tmp_path / "pendulum.json").read_text())
    assert 0 <= m["training"]["episodes"] < 500 and m["training"]["complete"] is False
    resumed = Trainer.from_checkpoint(tmp_path / "pendulum.ckpt")
    assert resumed.episode == m["training"]["episodes"]
    assert resumed.steps == 200 * resumed.episode  # the interrupted episode leaves no trace


def test_bad_flags_are_one_line_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["train", "--env", "nope", "--out", str(tmp_path)]) == 2
    assert main(["train", "--tau", "0", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "unknown env" in err[0] and "tau" in err[1]


def test_keep_best_ships_the_validated_weights(tmp_path: Path) -> None:
    assert main(["train", "--env", "pendulum", "--episodes", "3", "--out", str(tmp_path),
                 "--hidden", "16", "--keep-best", "1", "--val-episodes", "3",
                 "--eval-episodes", "2"]) == 0
    from gesture_gym.agents.policy import load_policy

    policy = load_policy(tmp_path / "pendulum.pt")
    sel = policy.manifest["selection"]
    assert 1 <= sel["episode"] <= 3 and sel["validation"]["seed"] == 100_000
    again = evaluate(policy.act, policy.make_env, episodes=3, seed=100_000)
    assert again.mean == pytest.approx(sel["validation"]["mean"])
    assert "--keep-best 1 --val-episodes 3" in policy.manifest["command"]
    ckpt = Trainer.from_checkpoint(tmp_path / "pendulum.ckpt")
    assert ckpt.best is not None and ckpt.best["episode"] == sel["episode"]


def test_resume_finds_the_env_of_the_checkpoint(tmp_path: Path) -> None:
    assert main(["train", "--env", "cartpole", "--episodes", "2", "--out", str(tmp_path),
                 "--hidden", "16", "--eval-episodes", "2"]) == 0
    assert main(["train", "--out", str(tmp_path), "--resume", "--episodes", "3",
                 "--eval-episodes", "2"]) == 0
    m = json.loads((tmp_path / "cartpole.json").read_text())
    assert m["env"]["name"] == "cartpole" and m["training"]["episodes"] == 3


def test_force_starts_over_in_a_folder_that_holds_a_run(tmp_path: Path) -> None:
    assert cli(tmp_path, "--episodes", "3") == 0
    first = (tmp_path / "pendulum.pt").read_bytes()
    assert cli(tmp_path, "--seed", "1", "--force") == 0
    rows = list(csv.DictReader((tmp_path / "pendulum-log.csv").open()))
    assert [r["episode"] for r in rows] == ["1", "2"]  # a new run, not the old one continued
    m = json.loads((tmp_path / "pendulum.json").read_text())
    assert m["training"]["episodes"] == 2 and m["training"]["seed"] == 1
    assert len(m["commands"]) == 1 and "--seed 1" in m["commands"][0]  # the old run's command is gone
    assert (tmp_path / "pendulum.pt").read_bytes() != first
    assert Trainer.from_checkpoint(tmp_path / "pendulum.ckpt").episode == 2


@pytest.mark.parametrize(("every", "saved_at"), [(2, [2, 4, 5]), (10, [5])])
def test_checkpoint_every_n_episodes_and_at_the_end(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                    every: int, saved_at: list[int]) -> None:
    seen: list[tuple[int, int]] = []
    real = Trainer.save_checkpoint

    def spy(self: Trainer, path: Path) -> None:
        real(self, path)
        seen.append((self.episode, Trainer.from_checkpoint(path).episode))

    monkeypatch.setattr(Trainer, "save_checkpoint", spy)
    assert cli(tmp_path, "--episodes", "5", "--checkpoint-every", str(every)) == 0
    assert [e for e, _ in seen] == saved_at
    assert all(e == on_disk for e, on_disk in seen)  # what was written is that episode's state
    assert main(["train", "--out", str(tmp_path / "x"), "--checkpoint-every", "0"]) == 2


# Hardening: #30's planted bugs the suite missed or caught only by
# accident, each pinned here by a test that fails on it: the in-class budget in wall time (not CPU time), the
# position mapping on the palm centre (not the wrist), the DDPG soft update's direction and the actor's sign
# (each by a second assertion, independent of the autograd comparison in test_ddpg_update). The report's
# escaping: test_hardening_records.


@pytest.mark.hardening
def test_the_class_budget_is_wall_time_not_cpu_time() -> None:
    """A run that waits (a window drawing, a busy machine) spends its budget all the same: 20 ms asleep
    a step and a 0.3 s budget is about 15 steps; on CPU time it would be hundreds."""
    trainer = Trainer("pendulum", class_config("pendulum", warmup_steps=0, hidden=(8, 8)), seed=0)
    run = CompetenceRun(trainer, budget=0.3, target=Competence(1.0, episodes=1, check_every=100))
    t0 = time.perf_counter()
    list(run.run(on_step=lambda t: time.sleep(0.02)))
    wall = time.perf_counter() - t0
    trainer.close()
    assert run.outcome.reason == "budget"
    assert trainer.steps <= 16 and wall < 3.0, (trainer.steps, wall)
    assert run.outcome.seconds == pytest.approx(wall, abs=0.25)
