"""DDPG's contract beyond the update: the documented defaults, which settings are refused, the config
round trip a checkpoint relies on, acting in an asymmetric action space, exploration noise, and the
state a checkpoint and a policy file carry."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from gesture_gym.agents.ddpg import DDPG, DDPGConfig
from gesture_gym.agents.networks import Actor

LOW, HIGH = np.array([-2.0, 1.0]), np.array([2.0, 5.0])  # scale (2, 2), offset (0, 3)


def agent(seed: int = 0, **cfg) -> DDPG:
    return DDPG(3, LOW, HIGH, DDPGConfig(hidden=(16, 8), **cfg), np.random.default_rng(seed))


def test_the_defaults_are_the_documented_ones():
    # docs/reference/commands.md (train): 2x128, buffer 100000, Adam 1e-3 both, batch 64, gamma 0.99,
    # tau 0.005, noise 0.1, 200 episodes, warm-up 0, the bootstrap Gymnasium's
    c = DDPGConfig()
    assert c.to_dict() == {
        "hidden": [128, 128], "buffer_size": 100_000, "actor_lr": 1e-3, "critic_lr": 1e-3,
        "batch_size": 64, "gamma": 0.99, "tau": 0.005, "noise": 0.1, "episodes": 200,
        "warmup_steps": 0, "truncation_as_terminal": False, "noise_final": None, "lr_decay": 1.0,
        "delay_steps": 0, "updates_per_step": 1, "td3": False,
        "critic_warmup": 0, "n_step": 1,
    }
    assert c.learning_starts == 64 and DDPGConfig(warmup_steps=500).learning_starts == 500


EDGES = [  # (field, the last accepted value, the first refused one); the buffer holds a batch (64)
    ("hidden", (1,), (0,)), ("hidden", (4, 1), ()), ("buffer_size", 64, 63), ("actor_lr", 1e-12, 0.0),
    ("critic_lr", 1e-12, 0.0), ("batch_size", 1, 0), ("gamma", 0.0, -0.01), ("gamma", 1.0, 1.01),
    ("tau", 1.0, 1.01), ("tau", 1e-9, 0.0), ("noise", 0.0, -0.1), ("episodes", 0, -1),
    ("warmup_steps", 0, -1), ("noise_final", 0.0, -0.1), ("lr_decay", 1.0, 1.5), ("lr_decay", 1e-9, 0.0),
    ("delay_steps", 0, -1), ("delay_steps", 100, 101), ("updates_per_step", 1, 0),
    ("n_step", 1, 0), ("n_step", 1000, 1001),
]


@pytest.mark.parametrize(("name", "ok", "bad"), EDGES)
def test_each_setting_is_refused_just_past_its_edge_and_named(name, ok, bad):
    assert getattr(DDPGConfig(**{name: ok}), name) == ok
    with pytest.raises(ValueError, match=rf"invalid DDPG setting\(s\): {name}$"):
        DDPGConfig(**{name: bad})


def test_a_config_survives_its_dict_round_trip():
    c = DDPGConfig(hidden=(64, 32, 16), gamma=0.9, noise_final=0.02, delay_steps=3)
    d = c.to_dict()
    assert d["hidden"] == [64, 32, 16] and isinstance(d["hidden"], list)
    back = DDPGConfig.from_dict({**d, "from_a_newer_version": 1})  # unknown keys are ignored
    assert back == c and back.hidden == (64, 32, 16)


def test_act_is_the_policy_files_actor_in_an_asymmetric_space():
    a = agent()
    obs = np.random.default_rng(1).standard_normal((50, 3)).astype(np.float32)
    mine = a.act(obs)
    actor = Actor(3, 2, (16, 8), LOW, HIGH)
    actor.load_state_dict(a.actor_state_dict())
    with torch.no_grad():
        theirs = actor(torch.from_numpy(obs)).numpy()
    np.testing.assert_allclose(mine, theirs, rtol=1e-5, atol=1e-6)
    assert np.all(mine >= LOW) and np.all(mine <= HIGH)
    assert mine[:, 1].mean() == pytest.approx(3.0, abs=1.0)  # centred on the offset, not on 0
    sd = a.actor_state_dict()
    assert sd["action_scale"].tolist() == [2.0, 2.0] and sd["action_offset"].tolist() == [0.0, 3.0]


def test_exploration_is_unbiased_gaussian_noise_of_noise_times_max_action():
    a = agent(noise=0.05)
    obs = np.zeros(3, np.float32)
    centre = a.act(obs)
    rng = np.random.default_rng(2)
    delta = np.array([a.explore(obs, rng) - centre for _ in range(4000)])
    assert np.abs(delta.mean(axis=0)).max() < 0.01
    np.testing.assert_allclose(delta.std(axis=0), [0.1, 0.1], rtol=0.06)  # 0.05 x scale 2
    assert delta.dtype == np.float32


def test_a_checkpointed_agent_learns_on_exactly_as_the_original():
    a, b = agent(1, gamma=0.9), agent(7, gamma=0.9)
    rng = np.random.default_rng(3)
    from gesture_gym.agents.buffer import Batch

    def batch():
        f = np.float32
        return Batch(rng.standard_normal((8, 3)).astype(f), rng.uniform(-2, 2, (8, 2)).astype(f),
                     rng.standard_normal((8, 1)).astype(f), rng.standard_normal((8, 3)).astype(f),
                     np.zeros((8, 1), f))

    first = batch()
    a.update(first)
    a.update(first)
    b.load_state_dict(a.state_dict())
    assert b.updates == 2
    nxt = batch()
    assert a.update(nxt) == b.update(nxt)
    for name in ("actor", "critic", "actor_target", "critic_target"):
        np.testing.assert_array_equal(getattr(a, name).flat, getattr(b, name).flat)
