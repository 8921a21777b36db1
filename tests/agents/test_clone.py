"""The class clone (#28): behaviour cloning on plain arrays, and `gesture-gym clone` on a real dataset of
replayed hands, kept as an agent that eval, the league and the game play."""

from __future__ import annotations

import io
import json
from contextlib import redirect_stderr
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("minari", reason="datasets need Minari: pip install -e '.[dev]'")

from gesture_gym.agents.clone import CloneConfig, best_episodes, fit, fold_rows, split_episodes
from gesture_gym.cli import main

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def test_a_split_holds_whole_episodes_out_and_keeps_some_to_learn_from():
    for n in (2, 3, 4, 10, 31):
        for seed in range(5):
            s = split_episodes(n, 0.25, seed)
            assert sorted(s.train + s.held_out) == list(range(n)) and s.train and s.held_out
            assert not set(s.train) & set(s.held_out)
    assert split_episodes(8, 0.25, 0).held_out != split_episodes(8, 0.25, 1).held_out
    with pytest.raises(ValueError, match="two episodes"):
        split_episodes(1, 0.25, 0)


def test_a_split_holds_whole_players_out_each_once_before_any_twice():
    players = ["ann"] * 6 + ["bob"] * 3 + ["cy"] * 3  # the shipped clips: one clip replayed from 3 seeds each
    held = []
    for seed in range(3):
        s = split_episodes(len(players), 0.25, seed, players)
        names = {players[i] for i in s.held_out}
        assert len(names) == 1 and not names & {players[i] for i in s.train}
        held.append(names.pop())
    assert sorted(held) == ["ann", "bob", "cy"]
    # one player only: single episodes are held out, as without players
    assert len(split_episodes(4, 0.25, 0, ["ann"] * 4).held_out) == 1


def test_validation_folds_keep_a_players_episodes_together():
    players = ["a", "a", "b", "b", "c", "c", "d"]
    folds = fold_rows(list(range(7)), [10] * 7, players, 5, np.random.default_rng(0))
    assert len(folds) == 4 and sorted(np.concatenate(folds).tolist()) == list(range(70))
    for rows in folds:
        assert {players[r // 10] for r in rows}.isdisjoint({players[r // 10] for f in folds if f is not rows
                                                            for r in f})
    one = fold_rows([3], [10] * 4, None, 5, np.random.default_rng(0))  # one episode: consecutive blocks
    assert [f.tolist() for f in one] == [[0, 1], [2, 3], [4, 5], [6, 7], [8, 9]]


def test_the_best_share_keeps_the_best_returns():
    assert best_episodes([-5.0, -1.0, -9.0, -2.0], [0, 1, 2, 3], 0.5) == [1, 3]
    assert best_episodes([-5.0, -1.0, -9.0, -2.0], [0, 2], 0.1) == [0]
    assert best_episodes([-5.0, -1.0], [0, 1], 1.0) == [0, 1]


def _episodes(rule, n=8, steps=120, seed=0):
    rng = np.random.default_rng(seed)
    obs = [rng.uniform(-1, 1, (steps, 3)).astype(np.float32) for _ in range(n)]
    return obs, [rule(o, rng).astype(np.float32) for o in obs]


def _fit(obs, acts, groups=None, **kw):
    return fit(obs, acts, [0.0] * len(obs), np.array([-2.0]), np.array([2.0]), CloneConfig(**kw), groups)


def test_a_rule_of_the_observation_is_learnt_far_better_than_a_constant():
    obs, acts = _episodes(lambda o, _: np.clip(1.5 * o[:, :1] - o[:, 2:3], -2, 2))
    r = _fit(obs, acts, max_epochs=150)
    assert r.held_out_mse < 0.1 * r.baseline_mse
    assert 1 <= r.epochs <= 150 and sorted(r.used_episodes) == r.split.train
    assert r.validation_mse < 0.1 * r.constant_validation_mse and set(r.cross_validation) == {
        "linear", "16", "64-64", "epochs"}


def test_a_curved_rule_takes_a_hidden_layer():
    r = _fit(*_episodes(lambda o, _: np.clip(3 * o[:, :1] ** 2 - 1, -2, 2)))
    assert r.hidden != () and r.held_out_mse < 0.2 * r.baseline_mse
    linear = r.cross_validation["linear"]
    assert min(linear) > 0.9 * linear[0]  # a straight line cannot follow it: the linear map gains nothing


def test_actions_the_observation_does_not_tell_are_not_learnt():
    obs, acts = _episodes(lambda o, rng: rng.uniform(-2, 2, (len(o), 1)))
    r = _fit(obs, acts, max_epochs=150)
    assert r.epochs == 0  # no network beat the constant in cross-validation: it is the constant
    assert r.held_out_mse == pytest.approx(r.baseline_mse, rel=1e-3)


def test_where_the_observation_tells_nothing_the_clone_is_no_worse_than_the_constant():
    # hands that did not watch the env: actions around a mean of their own, whatever the state
    for seed in range(3):
        obs, acts = _episodes(lambda o, rng: 0.8 + 0.4 * rng.standard_normal((len(o), 1)), seed=seed)
        r = _fit(obs, acts, max_epochs=60, seed=seed)
        assert r.held_out_mse <= 1.02 * r.baseline_mse, (seed, r.held_out_mse, r.baseline_mse)


def _twins(seed: int):
    """Six players whose actions the state does not tell, each replayed three times over nearly the same
    states (as the shipped clips are from env seeds 0 and 200): a player's episodes are near copies."""
    rng = np.random.default_rng(seed)
    obs, acts, players = [], [], []
    for p in range(6):
        o = rng.uniform(-1, 1, (40, 3)).astype(np.float32)
        a = np.clip(rng.normal(0, 0.5) + 0.5 * rng.standard_normal((40, 1)), -2, 2).astype(np.float32)
        for _ in range(3):
            obs.append(o + rng.normal(0, 0.01, o.shape).astype(np.float32))
            acts.append(a)
            players.append(f"p{p}")
    return obs, acts, players


def test_copies_of_a_players_episodes_do_not_fool_the_choice_when_players_are_grouped():
    for seed in range(2):
        obs, acts, players = _twins(seed)
        alone = _fit(obs, acts, None, seed=seed)  # episodes as if each were another player's
        # the copies on both sides of every fold: the big net memorises them, and looks better than the
        # constant on held-out episodes whose copies it learnt from
        assert alone.hidden == (64, 64) and alone.validation_mse < 0.75 * alone.constant_validation_mse
        assert alone.held_out_mse < 0.75 * alone.baseline_mse
        r = _fit(obs, acts, players, seed=seed)
        assert {players[i] for i in r.split.held_out}.isdisjoint({players[i] for i in r.split.train})
        assert r.epochs == 0 and r.held_out_mse == pytest.approx(r.baseline_mse, rel=1e-4)


def test_a_rule_of_an_observation_on_a_large_scale_is_learnt_and_the_kept_net_takes_raw_observations():
    obs, acts = _episodes(lambda o, _: np.clip(1.5 * o[:, :1] - o[:, 2:3], -2, 2))
    big = [o * np.array([1.0, 1.0, 50.0], np.float32) for o in obs]  # a velocity in tens, beside cos/sin
    r = _fit(big, acts, max_epochs=150)
    assert r.held_out_mse < 0.1 * r.baseline_mse
    import torch

    with torch.no_grad():
        got = r.actor(torch.from_numpy(big[r.split.held_out[0]])).numpy()
    assert np.sqrt(np.mean((got - acts[r.split.held_out[0]]) ** 2)) < 0.3 * np.std(acts[r.split.held_out[0]])


@pytest.fixture(scope="module")
def class_data(tmp_path_factory) -> Path:
    """A data folder whose dataset 'lesson' is the demo clip's hand replayed from three seeds (6 episodes)."""
    from gesture_gym.replay.run import ReplayOptions, run_replay

    data = tmp_path_factory.mktemp("clone-data")
    mp = pytest.MonkeyPatch()
    mp.setenv("GESTURE_GYM_DATA", str(data))
    marks = data / "demo.npz"
    run_replay(ReplayOptions(video=str(ASSETS / "demo_open_close.mp4"), out=str(data / "r"), write_video=False,
                             keep_landmarks=str(marks), progress=False))
    with redirect_stderr(io.StringIO()):
        for seed in (0, 10, 20):
            run_replay(ReplayOptions(video=str(marks), out=str(data / "r"), write_video=False, seed=seed,
                                     dataset="lesson", player=f"p{seed}", progress=False))
    yield data
    mp.undo()


def test_clone_keeps_an_agent_that_eval_the_league_and_the_game_play(class_data, monkeypatch, capsys, tmp_path):
    import minari
    import torch

    from gesture_gym.agents.policy import load_policy

    monkeypatch.setenv("GESTURE_GYM_DATA", str(class_data))
    argv = ["clone", "--dataset", "lesson", "--env", "pendulum", "--episodes", "3", "--max-epochs", "60"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "held-out action error: RMSE" in out and "a constant action" in out and "humans" in out
    path = class_data / "agents" / "class-lesson.pt"
    m = json.loads(path.with_suffix(".json").read_text())
    assert m["algorithm"] == "behaviour cloning" and m["evaluation"]["episodes"] == 3
    c = m["clone"]
    assert c["episodes"] == 6 and len(c["held_out_episodes"]) == 2 and set(c["trained_on"]).isdisjoint(
        c["held_out_episodes"])
    # the error the manifest states is the saved policy's on the held-out episodes, read back with Minari
    policy = load_policy("class-lesson")
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(class_data / "datasets"))
    ds = minari.load_dataset("lesson-v0")
    held = [ds[i] for i in c["held_out_episodes"]]
    obs = np.concatenate([e.observations[:-1] for e in held]).astype(np.float32)
    acts = np.concatenate([e.actions for e in held])
    with torch.no_grad():
        pred = policy.actor(torch.from_numpy(obs)).numpy()
    assert float((((pred - acts) / 2.0) ** 2).mean()) == pytest.approx(c["held_out_mse"], abs=1e-6)
    beside = c["on_the_humans_starts"]
    assert beside["episodes"] == 6 and len(beside["humans"]) == 6
    assert beside["humans"] == [round(float(np.sum(e.rewards)), 3) for e in ds]
    # kept with the class's agents: listed, evaluated and played by name
    assert main(["eval", "--list"]) == 0
    assert "class-lesson" in capsys.readouterr().out
    assert main(["eval", "--policy", "class-lesson", "--episodes", "2"]) == 0
    assert "mean" in capsys.readouterr().out
    results = tmp_path / "play.json"
    argv = ["play", "--headless", "--video", "demo", "--policy", "class-lesson", "--results", str(results)]
    assert main(argv) == 0
    played = json.loads(results.read_text())
    lanes = [lane for t in played["turns"] for lane in t["lanes"]]
    assert played["agent"]["name"] == "the class" and any(lane["owner"] == "agent" for lane in lanes)
    league = tmp_path / "league"
    league.mkdir()
    for suffix in (".pt", ".json"):
        (league / f"class-lesson{suffix}").write_bytes(path.with_suffix(suffix).read_bytes())
    assert main(["league", str(league), "--env", "pendulum", "--episodes", "2"]) == 0
    assert "class-lesson" in capsys.readouterr().out


def test_clone_refuses_what_it_cannot_learn_from_in_one_line(class_data, monkeypatch, capsys):
    monkeypatch.setenv("GESTURE_GYM_DATA", str(class_data))

    def one_line(argv, *words):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1, err
        assert all(w in err[0] for w in words), err[0]

    one_line(["clone", "--dataset", "lesson", "--env", "cartpole"], "holds pendulum play", "--env pendulum")
    one_line(["clone", "--dataset", "nothing", "--env", "pendulum"], "no dataset 'nothing'")
    one_line(["clone", "--dataset", "lesson", "--env", "pendulum", "--best", "0"], "--best")
