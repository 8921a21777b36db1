"""Training until competent (#17): the targets, the stopping rule (met, budget out), the CLI, the
kept agents in the data folder."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import replace

import pytest

from gesture_gym.agents.competence import CompetenceRun, class_config, class_settings, target_of
from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.kept import list_agents, new_name, resolve
from gesture_gym.agents.policy import load_policy, policies_dir
from gesture_gym.agents.train import Trainer
from gesture_gym.cli import main
from gesture_gym.envs import ENVS, Competence
from gesture_gym.errors import UserError

GAME_ENVS = ("pendulum", "cartpole", "cartpole-gentle", "pendulum-gentle", "cstr", "acrobot", "mountaincar")


def test_mean_and_share_rules():
    mean = Competence(-200.0, episodes=3)
    assert mean.met([-100, -250, -240]) is True  # mean -196.7
    assert mean.met([-100, -260, -250]) is False
    share = Competence(500.0, rule="share", share=0.8, episodes=10)
    assert share.met([500.0] * 8 + [20.0, 30.0]) is True
    assert share.met([500.0] * 7 + [499.0] * 3) is False
    assert share.score([500.0] * 7 + [1.0] * 3) == pytest.approx(0.7)
    assert share.describe() == "return 500 on 8 of 10 validation starts"
    assert not share.met([])


def test_every_game_env_names_a_target_with_seeds_apart_from_the_evaluation():
    for name in GAME_ENVS:
        c = target_of(name)
        seeds = range(c.seed, c.seed + c.episodes)
        assert not set(seeds) & set(range(1000, 1100)), name
    with pytest.raises(UserError, match="no competence target"):
        target_of("lunarlander")


@pytest.mark.parametrize("name", ["cstr", "acrobot", "mountaincar"])
def test_shipped_fraction_targets_use_the_shipped_policys_score(name):
    manifest = json.loads((policies_dir() / f"{name}.json").read_text())
    shipped = manifest["evaluation"]["mean"]
    c = target_of(name)
    frac = float(c.basis.split("%")[0]) / 100
    expect = shipped * frac if shipped > 0 else shipped / frac
    assert c.target == pytest.approx(expect, abs=0.2)


def test_class_settings_apply_to_presets_and_leave_plain_train_alone():
    assert class_settings("cartpole-gentle") == class_settings("cartpole")
    assert class_config("cartpole").hidden != DDPGConfig().hidden
    assert class_config("cartpole", noise=0.05).noise == 0.05
    assert DDPGConfig() == DDPGConfig(hidden=(128, 128), noise=0.1, warmup_steps=0)


def test_an_envs_class_settings_are_read_from_its_registry_entry_alone(monkeypatch) -> None:
    """A toy env's settings and a changed entry's reach class_config: no table elsewhere keyed by name."""
    from gesture_gym import envs

    toy = Competence(-300.0, settings={"noise": 0.7, "hidden": (8, 8)})
    monkeypatch.setitem(envs.ENVS, "toy-swing", envs.EnvSpec("toy-swing", "Pendulum-v1", competence=toy))
    assert (class_config("toy-swing").noise, class_config("toy-swing").hidden) == (0.7, (8, 8))
    pendulum = envs.ENVS["pendulum"]
    changed = replace(pendulum.competence, settings={"warmup_steps": 7})
    monkeypatch.setitem(envs.ENVS, "pendulum", replace(pendulum, competence=changed))
    assert class_settings("pendulum") == {"warmup_steps": 7}
    assert class_settings("pendulum-gentle") == {"warmup_steps": 2000}  # its own entry, unchanged
    assert class_settings("lunarlander") == {}  # no target, no in-class settings


def _trainer(env="pendulum"):
    return Trainer(env, class_config(env, warmup_steps=0, hidden=(16, 16)), seed=0)


def test_stops_when_the_target_is_met():
    trainer = _trainer()
    easy = Competence(-5000.0, episodes=2, check_every=2)  # any Pendulum episode returns more
    run = CompetenceRun(trainer, budget=60, target=easy)
    episodes = [s.episode for s in run.run()]
    trainer.close()
    assert episodes == [1, 2]
    assert run.outcome.competent and run.outcome.episodes == 2
    assert [c.episode for c in run.outcome.checks] == [2]
    assert "competent after 2 episodes in" in run.outcome.line(easy)


def test_stops_when_the_budget_runs_out_and_trains_on_when_extended():
    trainer = _trainer()
    never = Competence(1.0, episodes=1, check_every=1)  # Pendulum's return is never positive
    run = CompetenceRun(trainer, budget=0.4, target=never)
    list(run.run())
    assert run.outcome.reason == "budget"
    assert 0.4 <= run.outcome.seconds < 5.0
    assert run.time_left == 0.0
    assert "not competent within" in run.outcome.line(never)
    done = trainer.episode
    run.extend(1.5)
    list(run.run())
    trainer.close()
    assert run.outcome.reason == "budget"
    assert trainer.episode > done and run.outcome.seconds >= 1.9


def test_a_stop_request_ends_the_run_as_stopped():
    trainer = _trainer()
    run = CompetenceRun(trainer, budget=60, target=Competence(1.0, check_every=100))
    for stats in run.run():
        if stats.episode == 1:
            trainer.request_stop()
    trainer.close()
    assert run.outcome.reason == "stopped" and run.outcome.episodes == 1


def test_budget_must_be_positive():
    trainer = _trainer()
    with pytest.raises(UserError, match="positive"):
        CompetenceRun(trainer, budget=0)
    trainer.close()


@pytest.fixture
def data_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    return tmp_path / "data" / "agents"


def test_cli_until_competent_keeps_the_agent_lists_it_and_loads_it_by_name(data_dir, monkeypatch, capsys):
    spec = ENVS["pendulum"]
    monkeypatch.setitem(ENVS, "pendulum", dataclasses.replace(
        spec, competence=Competence(-5000.0, episodes=1, check_every=1)))
    rc = main(["train", "--until-competent", "--env", "pendulum", "--hidden", "16", "16",
               "--warmup-steps", "0", "--eval-episodes", "1"])
    out = capsys.readouterr().out
    assert rc == 0 and "competent after 1 episodes" in out
    (kept,) = list_agents()
    assert kept.env == "pendulum" and kept.competence == "competent"
    assert kept.name.startswith("pendulum-20") and kept.path.parent == data_dir
    manifest = json.loads(kept.path.with_suffix(".json").read_text())
    assert manifest["competence"]["result"] == "competent"
    assert "--until-competent" in manifest["command"]
    assert load_policy(kept.name).env_name == "pendulum"
    assert main(["eval", "--list"]) == 0
    assert kept.name in capsys.readouterr().out


def test_cli_budget_out_says_so_and_how_to_train_on(data_dir, capsys):
    rc = main(["train", "--until-competent", "--budget", "1", "--env", "pendulum", "--hidden",
               "16", "16", "--eval-episodes", "1"])
    out = capsys.readouterr().out
    assert rc == 1
    assert "not competent within" in out and "train on with:" in out
    (kept,) = list_agents()
    assert kept.competence == "budget"


@pytest.mark.parametrize("argv, message", [
    (["--budget", "5"], "--budget needs --until-competent"),
    (["--until-competent", "--budget", "-1"], "from 1 to 86400"),
    (["--until-competent", "--budget", "0.001"], "from 1 to 86400"),  # trained nothing, 'best nan'

    (["--until-competent", "--env", "lunarlander"], "no competence target"),
])
def test_cli_bad_input_is_one_line_exit_2(data_dir, capsys, argv, message):
    assert main(["train", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_names_are_readable_and_unused(tmp_path):
    name = new_name("cartpole", tmp_path, when=0)
    assert name.startswith("cartpole-1970-01-01-") or name.startswith("cartpole-1969-12-31-")
    (tmp_path / f"{name}.pt").write_bytes(b"")
    assert new_name("cartpole", tmp_path, when=0) == f"{name}-2"


def test_resolve_prefers_a_real_path(data_dir, tmp_path):
    assert resolve(tmp_path / "x.pt") == tmp_path / "x.pt"
    data_dir.mkdir(parents=True)
    (data_dir / "a.json").write_text("{}")
    assert resolve("a") == data_dir / "a.pt"
    assert str(resolve("nothing")) == "nothing"
    assert list_agents() == []  # "{}" is not a policy manifest


def test_class_training_on_a_thread_trains_on_after_the_budget_and_keeps_the_agent(data_dir):
    import time as _time

    from gesture_gym.agents.class_run import ClassTraining

    never = Competence(1.0, episodes=1, check_every=1)  # Pendulum's return is never positive
    ticks = iter(range(10**9))  # a clock of calls, not of seconds: the same run however busy the machine
    ct = ClassTraining("pendulum", budget=0.5, render=False, target=never, hidden=(16, 16),
                       warmup_steps=0, clock=lambda: next(ticks) * 0.001)
    while ct.running:
        _time.sleep(0.05)
    assert ct.outcome.reason == "budget" and not ct.competent
    assert "not competent within" in ct.line()
    before = ct.trainer.steps
    ct.train_on(0.5)
    while ct.running:
        _time.sleep(0.05)
    assert ct.trainer.steps > before
    path = ct.keep()
    ct.stop()
    (kept,) = list_agents()
    assert kept.path == path and kept.competence == "budget"
    assert load_policy(path).env_name == "pendulum"


def test_a_class_training_stopped_before_its_thread_starts_stops(data_dir):
    """R right after T: the stop is asked before the training thread has begun; it must still stop
    (it used to be lifted as the thread began, and the agent trained on to the end)."""
    import time as _time

    from gesture_gym.agents.class_run import ClassTraining

    never = Competence(1.0, episodes=1, check_every=1)
    for _ in range(5):  # the thread may or may not have begun when stop() comes: both must stop
        ct = ClassTraining("pendulum", budget=600.0, render=False, target=never, hidden=(16, 16),
                           warmup_steps=0)
        ct.stop()
        deadline = _time.monotonic() + 10.0
        while ct.running and _time.monotonic() < deadline:
            _time.sleep(0.01)
        assert not ct.running and ct.outcome.reason == "stopped" and ct.episodes <= 1
