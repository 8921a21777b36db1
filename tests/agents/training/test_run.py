"""The training service (#24): TrainRun with callbacks gives the Trainer's own policy to the bit;
callbacks see every step and episode and can halt; train's flags come from the configs' fields;
the command a manifest records parses back to the same settings; runs are listed and played by name."""

from __future__ import annotations

import argparse
import shlex
from dataclasses import fields
from pathlib import Path

import torch

from gesture_gym.agents.ddpg_config import DDPGConfig
from gesture_gym.agents.polish_config import PolishConfig
from gesture_gym.agents.settings import flag_of, help_of, settings_of
from gesture_gym.agents.train import Trainer
from gesture_gym.agents.training.callbacks import Callback
from gesture_gym.agents.training.command import train_command
from gesture_gym.agents.training.config import TrainConfig
from gesture_gym.agents.training.paths import RunPaths
from gesture_gym.agents.training.run import TrainRun
from gesture_gym.cli import build_parser, main
from gesture_gym.commands.config_flags import given

SMALL = DDPGConfig(hidden=(16, 16), episodes=3, batch_size=16, buffer_size=1000)


def _train_parser() -> argparse.ArgumentParser:
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices["train"]


class Counter(Callback):
    def __init__(self, halt_after: int | None = None) -> None:
        self.steps, self.episodes, self.ends, self.halt_after = 0, [], 0, halt_after

    def on_step(self, run):
        self.steps += 1

    def on_episode_end(self, run, stats):
        self.episodes.append(stats.episode)
        if stats.episode == self.halt_after:
            run.halt()

    def on_loop_end(self, run):
        self.ends += 1


def test_the_service_trains_the_trainers_own_policy_to_the_bit(tmp_path):
    alone = Trainer("pendulum", DDPGConfig(**{**SMALL.to_dict(), "hidden": (16, 16)}), seed=4)
    list(alone.run())
    counter = Counter()
    run = TrainRun(TrainConfig(ddpg=SMALL, seed=4, eval_episodes=1), "pendulum", [counter],
                   paths=RunPaths(tmp_path, "p"))
    run.train()
    a, b = alone.agent.actor_state_dict(), run.trainer.agent.actor_state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert counter.episodes == [1, 2, 3] and counter.steps == 600 and counter.ends == 1
    path = run.finish()
    assert path == tmp_path / "p.pt" and run.evaluation.episodes == 1


def test_a_callback_halts_the_run_at_the_end_of_an_episode(tmp_path):
    counter = Counter(halt_after=2)
    run = TrainRun(TrainConfig(ddpg=SMALL), "pendulum", [counter], paths=RunPaths(tmp_path, "p"))
    run.train()
    assert run.trainer.episode == 2 and counter.episodes == [1, 2] and counter.ends == 1


def test_every_setting_is_a_flag_whose_help_shows_the_fields_default():
    actions = {s: a for a in _train_parser()._actions for s in a.option_strings}
    for cls in (DDPGConfig, TrainConfig, PolishConfig):
        for f, s in settings_of(cls):
            action = actions[flag_of(f, s)]
            assert action.help == help_of(f, s), f.name
            if s.kind is not bool and s.shown is None and f.default is not None:
                shown = (" ".join(map(str, f.default)) if isinstance(f.default, tuple)
                         else f"{f.default:g}" if isinstance(f.default, float) else str(f.default))
                assert f"(default {shown})" in action.help, f.name
    ddpg = {f.name for f in fields(DDPGConfig)}
    assert ddpg == {f.name for f, _ in settings_of(DDPGConfig)}  # nothing left out


def test_the_recorded_command_parses_back_to_the_same_settings(tmp_path):
    ddpg = {"hidden": (32, 32), "noise": 0.25, "td3": True, "noise_final": 0.01, "n_step": 3}
    run = {"keep_best": 5, "eval_episodes": 7, "snapshot_at": (2, 4), "with_critic": True}
    cmd = train_command("pendulum", 3, 40, tmp_path, ddpg=ddpg, run=run)
    argv = shlex.split(cmd)[1:]
    assert argv[:2] == ["train", "--env"]
    args = _train_parser().parse_args(argv[1:])
    assert {k: v for k, v in given(args, DDPGConfig).items() if k != "episodes"} == ddpg
    assert {k: v for k, v in given(args, TrainConfig).items() if k != "seed"} == run
    assert args.seed == 3 and args.episodes == 40


def test_init_until_competent_and_budget_come_from_the_config_as_the_others_do(tmp_path):
    actions = {s: a for a in _train_parser()._actions for s in a.option_strings}
    settings = {f.name: (f, s) for f, s in settings_of(TrainConfig)}
    for name in ("init", "until_competent", "budget"):
        f, s = settings[name]
        action = actions[flag_of(f, s)]
        assert action.help == help_of(f, s) and action.default is None, name
    assert "(default 60)" in actions["--budget"].help and TrainConfig.budget == 60
    from gesture_gym.commands.train_competent import CompetenceMode

    unset = _train_parser().parse_args(["--until-competent"])
    assert CompetenceMode(unset, "pendulum").budget == TrainConfig.budget  # the help's default
    policy = tmp_path / "a b.pt"
    run = {"eval_episodes": 3, "init": policy, "until_competent": True, "budget": 5.0}
    cmd = train_command("pendulum", 0, 10, tmp_path, run=run, tail=("--resume",))
    assert cmd.endswith(f"--eval-episodes 3 --init {shlex.quote(policy.as_posix())} "
                        "--until-competent --budget 5 --resume")  # as the hand-written flags were
    args = _train_parser().parse_args(shlex.split(cmd)[2:])
    assert {k: v for k, v in given(args, TrainConfig).items() if k != "seed"} == run
    assert given(_train_parser().parse_args(["--budget", "2.5"]), TrainConfig) == {"budget": 2.5}


def test_flags_refuse_out_of_range_values_in_one_line(capsys):
    for argv in (["--hidden", "0"], ["--gamma", "1.5"], ["--keep-best", "-1"], ["--tau", "nan"]):
        assert main(["train", *argv]) == 2
        err = capsys.readouterr().err
        assert "out of range" in err or "not finite" in err, argv


def test_train_says_how_to_play_it_and_runs_play_by_name(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    monkeypatch.chdir(tmp_path)
    assert main(["train", "--episodes", "1", "--hidden", "8", "8", "--eval-episodes", "1",
                 "--seed", "2"]) == 0
    out = capsys.readouterr().out
    assert "play it: gesture-gym play --env pendulum --policy runs/pendulum-seed2/pendulum.pt" in out
    assert main(["eval", "--list"]) == 0
    listed = capsys.readouterr().out
    assert "run(s) under runs/" in listed
    line = next(ln for ln in listed.splitlines() if "pendulum-seed2" in ln)
    assert line.startswith("run ")
    assert main(["eval", "--policy", "pendulum-seed2", "--episodes", "1"]) == 0
    assert "DDPG on pendulum" in capsys.readouterr().out  # found under runs/ by its name


def test_sweeps_and_the_service_import_no_command():
    """The sweep's modules and the training service sit below the commands (no cycle)."""
    import subprocess
    import sys

    code = ("import sys; import gesture_gym.sweep.grid, gesture_gym.sweep.trial, "
            "gesture_gym.sweep.runner, gesture_gym.sweep.results, gesture_gym.agents.training.run, "
            "gesture_gym.agents.training.polish, gesture_gym.agents.competence; "
            "print(sorted(m for m in sys.modules if m.startswith(('gesture_gym.commands', "
            "'gesture_gym.cli'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).resolve().parents[3]).stdout
    assert out.strip() == "[]", out
