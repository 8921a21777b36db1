"""The hand-written DDPG update against torch autograd, Adam against torch.optim.Adam, masking."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import torch.nn.functional as F
from torch import nn

from gesture_gym.agents.buffer import Batch, ReplayBuffer
from gesture_gym.agents.ddpg import DDPG, DDPGConfig, terminal_flag
from gesture_gym.agents.mlp import MLP, Adam


def torch_mlp(net: MLP) -> nn.Sequential:
    layers: list[nn.Module] = []
    for k, (w, b) in enumerate(zip(net.weights, net.biases, strict=True)):
        lin = nn.Linear(w.shape[1], w.shape[0])
        with torch.no_grad():
            lin.weight.copy_(torch.from_numpy(w))
            lin.bias.copy_(torch.from_numpy(b))
        layers.append(lin)
        if k < net.n_layers - 1:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


def flat(module: nn.Module) -> np.ndarray:
    return torch.cat([p.detach().reshape(-1) for p in module.parameters()]).numpy()


def random_batch(rng: np.random.Generator, b: int, obs_dim: int, act_dim: int) -> Batch:
    f = np.float32
    return Batch(
        rng.standard_normal((b, obs_dim)).astype(f),
        rng.uniform(-2, 2, (b, act_dim)).astype(f),
        rng.standard_normal((b, 1)).astype(f),
        rng.standard_normal((b, obs_dim)).astype(f),
        (rng.random((b, 1)) < 0.3).astype(f),
    )


def test_mlp_gradients_match_autograd() -> None:
    rng = np.random.default_rng(0)
    net = MLP([5, 16, 8, 3], rng)
    x = rng.standard_normal((7, 5)).astype(np.float32)
    g_out = rng.standard_normal((7, 3)).astype(np.float32)
    out = net.forward(x).copy()
    dx = net.backward(x, g_out).copy()

    ref = torch_mlp(net)
    xt = torch.from_numpy(x).requires_grad_(True)
    yt = ref(xt)
    (yt * torch.from_numpy(g_out)).sum().backward()
    np.testing.assert_allclose(out, yt.detach().numpy(), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(dx, xt.grad.numpy(), rtol=1e-4, atol=1e-6)
    ref_grad = torch.cat([p.grad.reshape(-1) for p in ref.parameters()]).numpy()
    np.testing.assert_allclose(net.grad, ref_grad, rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(net(x), out, rtol=1e-6)


def test_adam_matches_torch() -> None:
    rng = np.random.default_rng(1)
    net = MLP([4, 6, 2], rng)
    ref = torch_mlp(net)
    opt = torch.optim.Adam(ref.parameters(), lr=3e-3)
    ours = Adam(net, lr=3e-3)
    for _ in range(5):
        g = rng.standard_normal(net.grad.size).astype(np.float32)
        net.grad[...] = g
        ours.step()
        off = 0
        for p in ref.parameters():
            p.grad = torch.from_numpy(g[off : off + p.numel()].reshape(p.shape).copy())
            off += p.numel()
        opt.step()
    np.testing.assert_allclose(net.flat, flat(ref), rtol=1e-5, atol=1e-7)


def test_update_matches_a_torch_autograd_ddpg() -> None:
    """Three updates of ours and of a plain torch DDPG from the same weights end equal."""
    cfg = DDPGConfig(hidden=(32, 32), gamma=0.97, tau=0.05)
    low, high = np.array([-2.0, -1.0]), np.array([2.0, 3.0])
    agent = DDPG(3, low, high, cfg, np.random.default_rng(2))
    actor, critic = torch_mlp(agent.actor), torch_mlp(agent.critic)
    actor_t, critic_t = torch_mlp(agent.actor_target), torch_mlp(agent.critic_target)
    a_opt = torch.optim.Adam(actor.parameters(), lr=cfg.actor_lr)
    c_opt = torch.optim.Adam(critic.parameters(), lr=cfg.critic_lr)
    scale = torch.tensor([2.0, 2.0])
    offset = torch.tensor([0.0, 1.0])
    rng = np.random.default_rng(3)
    for _ in range(3):
        batch = random_batch(rng, 16, 3, 2)
        s, a, r, s2, d = (torch.from_numpy(x.copy()) for x in batch)
        with torch.no_grad():
            a2 = torch.tanh(actor_t(s2)) * scale + offset
            y = r + cfg.gamma * (1 - d) * critic_t(torch.cat([s2, a2], 1))
        loss = F.mse_loss(critic(torch.cat([s, a], 1)), y)
        c_opt.zero_grad()
        loss.backward()
        c_opt.step()
        actor_loss = -critic(torch.cat([s, torch.tanh(actor(s)) * scale + offset], 1)).mean()
        a_opt.zero_grad()
        actor_loss.backward()
        a_opt.step()
        with torch.no_grad():
            for net, tgt in ((actor, actor_t), (critic, critic_t)):
                for p, tp in zip(net.parameters(), tgt.parameters(), strict=True):
                    tp.mul_(1 - cfg.tau).add_(cfg.tau * p)
        our_loss = agent.update(batch)
        assert our_loss == pytest.approx(loss.item(), rel=1e-4)
    for ours, ref in ((agent.actor, actor), (agent.critic, critic),
                      (agent.actor_target, actor_t), (agent.critic_target, critic_t)):
        np.testing.assert_allclose(ours.flat, flat(ref), rtol=1e-4, atol=1e-5)
    assert agent.updates == 3


def hand_built_batch() -> tuple[ReplayBuffer, list[tuple[bool, bool]]]:
    cases = [(False, False), (True, False), (False, True), (True, True)]
    buf = ReplayBuffer(8, 1, 1)
    for i, _ in enumerate(cases):
        buf.add(np.array([0.1 * i]), np.array([0.0]), float(i + 1), np.array([0.5]), False)
    return buf, cases


@pytest.mark.parametrize("page_bug", [False, True])
def test_target_masks_only_termination(page_bug: bool) -> None:
    """terminated -> r; truncated -> r + gamma Q' (unless the page's bug is asked for)."""
    cfg = DDPGConfig(hidden=(8,), gamma=0.9, truncation_as_terminal=page_bug)
    agent = DDPG(1, np.array([-1.0]), np.array([1.0]), cfg, np.random.default_rng(4))
    buf, cases = hand_built_batch()
    for row, (terminated, truncated) in enumerate(cases):
        buf.data[row, -1] = terminal_flag(terminated, truncated, cfg.truncation_as_terminal)
    batch = buf.split(buf.data[: len(cases)])
    x = np.concatenate([batch.next_obs, np.tanh(agent.actor_target(batch.next_obs))], 1)
    q_next = agent.critic_target(x)[:, 0]
    assert abs(q_next[0]) > 1e-3  # so a dropped bootstrap shows
    target = agent.td_target(batch)[:, 0]
    rewards = np.array([1.0, 2.0, 3.0, 4.0])
    bootstrap = [not term and not (page_bug and trunc) for term, trunc in cases]
    expected = rewards + np.where(bootstrap, 0.9 * q_next, 0.0)
    np.testing.assert_allclose(target, expected, rtol=1e-6)
    # The truncated-only row (a time limit) keeps its bootstrap unless the bug is on.
    assert bool(target[2] != 3.0) == (not page_bug)


def test_exploration_stays_in_the_action_space() -> None:
    cfg = DDPGConfig(hidden=(8,), noise=5.0)
    agent = DDPG(2, np.array([-0.5]), np.array([0.25]), cfg, np.random.default_rng(5))
    rng = np.random.default_rng(6)
    acts = np.array([agent.explore(np.array([0.3, -0.2], np.float32), rng) for _ in range(200)])
    assert acts.min() >= -0.5 and acts.max() <= 0.25
    assert acts.min() == -0.5 and acts.max() == 0.25  # large noise reaches both bounds
    det = agent.act(np.zeros((4, 2), np.float32))
    assert det.shape == (4, 1) and np.all((det > -0.5) & (det < 0.25))


def test_buffer_wraps_and_samples_only_filled_rows() -> None:
    buf = ReplayBuffer(3, 1, 1)
    for i in range(5):
        buf.add(np.array([i]), np.array([0.0]), float(i), np.array([i + 1]), i == 4)
    assert len(buf) == 3 and buf.pos == 2
    assert sorted(buf.data[:, 2].tolist()) == [2.0, 3.0, 4.0]
    b = buf.sample(np.random.default_rng(0), 50)
    assert set(b.reward[:, 0].tolist()) <= {2.0, 3.0, 4.0}
    np.testing.assert_array_equal(b.next_obs[:, 0], b.obs[:, 0] + 1)
    np.testing.assert_array_equal(b.terminal[:, 0], (b.reward[:, 0] == 4.0).astype(np.float32))
    fresh = ReplayBuffer(3, 1, 1)
    fresh.load_state_dict(buf.state_dict())
    np.testing.assert_array_equal(fresh.data, buf.data)
    assert (fresh.pos, fresh.size) == (buf.pos, buf.size)


# Hardening: #30's planted bugs the suite missed or caught only by
# accident, each pinned here by a test that fails on it: the in-class budget in wall time (not CPU time), the
# position mapping on the palm centre (not the wrist), the DDPG soft update's direction and the actor's sign
# (each by a second assertion, independent of the autograd comparison in test_ddpg_update). The report's
# escaping: test_hardening_records.


def _batch(rng: np.random.Generator, n: int = 64) -> Batch:
    f = np.float32
    return Batch(rng.standard_normal((n, 3)).astype(f), rng.uniform(-2, 2, (n, 1)).astype(f),
                 rng.standard_normal((n, 1)).astype(f), rng.standard_normal((n, 3)).astype(f),
                 np.zeros((n, 1), f))


@pytest.mark.hardening
def test_an_update_leaves_targets_near_their_old_weights() -> None:
    """target' = (1 - tau) target + tau online', for the critic and the actor, after a real update."""
    agent = DDPG(3, np.array([-2.0]), np.array([2.0]), DDPGConfig(hidden=(16, 16), tau=0.01),
                 np.random.default_rng(0))
    before = {n: getattr(agent, n).flat.copy() for n in ("actor_target", "critic_target")}
    agent.updates = agent.config.critic_warmup  # the actor moves too
    agent.update(_batch(np.random.default_rng(1)))
    for online, target in (("actor", "actor_target"), ("critic", "critic_target")):
        expected = 0.99 * before[target] + 0.01 * getattr(agent, online).flat
        np.testing.assert_allclose(getattr(agent, target).flat, expected, rtol=1e-5, atol=1e-7)


@pytest.mark.hardening
def test_the_actor_step_raises_the_critics_value() -> None:
    """With the critic held still, one actor step makes mean Q(s, mu(s)) larger (a flipped sign lowers it)."""
    agent = DDPG(3, np.array([-2.0]), np.array([2.0]), DDPGConfig(hidden=(32, 32)), np.random.default_rng(4))
    agent.set_learning_rates(1e-3, 0.0)
    agent.updates = agent.config.critic_warmup
    batch = _batch(np.random.default_rng(5), 256)

    def value() -> float:
        x = np.concatenate([batch.obs, agent.act(batch.obs)], axis=1).astype(np.float32)
        return float(agent.critic(x).mean())

    before = value()
    agent.update(batch)
    assert value() > before + 1e-6
