"""Training speed on Pendulum-v1 (g = 9.81): gesture-gym's DDPG against Stable-Baselines3's DDPG.

Both use the source page's hyperparameters (2x128, Adam 1e-3, batch 64, buffer 100000, gamma 0.99,
tau 0.005, noise 0.1 * max_action, 200 episodes), one torch thread, run one after the other per
seed in the same process. Every 1000 env steps the deterministic policy is evaluated on seeds
1000-1099 (evaluation time is not counted); printed: seconds from the start of training until the
mean first reaches -200, and until it reaches -165 with no episode below -400; the time for all
200 episodes; updates per second; the final evaluation; one action's latency; one update's cost.

    .venv/bin/pip install stable-baselines3        # the bench extra; never a runtime dependency
    .venv/bin/python bench/train.py                # 3 seeds: ours, ours + warm-up, SB3 (~20 min)
    .venv/bin/python bench/train.py --seeds 0 --no-sb3
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np
import torch

from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.evaluate import evaluate
from gesture_gym.agents.train import Trainer
from gesture_gym.envs import make

COMPETENT = -200.0
GOOD, WORST = -165.0, -400.0


@dataclass
class Run:
    name: str
    seed: int
    t_competent: float | None = None
    steps_competent: int | None = None
    t_good: float | None = None
    steps_good: int | None = None
    train_s: float = 0.0
    steps: int = 0
    updates: int = 0
    final_mean: float = float("nan")
    final_min: float = float("nan")
    checks: list[tuple[int, float, float]] = field(default_factory=list)

    @property
    def updates_per_s(self) -> float:
        return self.updates / self.train_s if self.train_s else float("nan")


class Clock:
    """Training seconds since start, with evaluation time taken out."""

    def __init__(self) -> None:
        self.start = time.perf_counter()
        self.paused = 0.0

    def now(self) -> float:
        return time.perf_counter() - self.start - self.paused


def check(run: Run, clock: Clock, steps: int, act, eval_episodes: int, needed: bool) -> None:
    """Evaluate at `steps` (clock paused) and record the first times the thresholds are met."""
    t = clock.now()
    if not needed:
        return
    e0 = time.perf_counter()
    r = evaluate(act, lambda: make("pendulum"), eval_episodes, 1000)
    run.checks.append((steps, r.mean, r.min))
    if run.t_competent is None and r.mean >= COMPETENT:
        run.t_competent, run.steps_competent = t, steps
    if run.t_good is None and r.mean >= GOOD and r.min >= WORST:
        run.t_good, run.steps_good = t, steps
    clock.paused += time.perf_counter() - e0


def run_ours(seed: int, episodes: int, warmup: int, every: int, eval_episodes: int) -> Run:
    run = Run("ours" if not warmup else f"ours+warmup{warmup}", seed)
    clock = Clock()
    trainer = Trainer("pendulum", DDPGConfig(episodes=episodes, warmup_steps=warmup), seed)

    def on_step(t: Trainer) -> None:
        if t.steps % every == 0:
            needed = run.t_competent is None or run.t_good is None
            if needed:
                policy = t.policy()
                check(run, clock, t.steps, policy.act, eval_episodes, True)

    for _ in trainer.run(on_step=on_step):
        pass
    run.train_s = clock.now()
    run.steps, run.updates = trainer.steps, trainer.agent.updates
    policy = trainer.policy()
    final = evaluate(policy.act, policy.make_env, 100, 1000)
    run.final_mean, run.final_min = final.mean, final.min
    trainer.close()
    return run


def run_sb3(seed: int, episodes: int, every: int, eval_episodes: int, sb3_sigma: float) -> Run:
    from stable_baselines3 import DDPG
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.noise import NormalActionNoise

    run = Run("sb3-ddpg" if sb3_sigma == 0.1 else f"sb3-ddpg-sigma{sb3_sigma:g}", seed)
    clock = Clock()
    env = make("pendulum")
    # SB3 adds the noise to the action rescaled to [-1, 1]: sigma 0.1 there is 0.1 * max_action.
    model = DDPG(
        "MlpPolicy", env, learning_rate=1e-3, buffer_size=100_000, learning_starts=64,
        batch_size=64, tau=0.005, gamma=0.99, train_freq=1, gradient_steps=1,
        action_noise=NormalActionNoise(np.zeros(1), np.full(1, sb3_sigma)),
        policy_kwargs={"net_arch": [128, 128]}, seed=seed, device="cpu",
    )

    def act(obs: np.ndarray) -> np.ndarray:
        with torch.inference_mode():
            a = model.actor(torch.as_tensor(obs[None], dtype=torch.float32)).numpy()[0]
        return model.policy.unscale_action(a)

    class Check(BaseCallback):
        def _on_step(self) -> bool:
            if self.num_timesteps % every == 0:
                needed = run.t_competent is None or run.t_good is None
                check(run, clock, self.num_timesteps, act, eval_episodes, needed)
            return True

    model.set_logger(Logger(None, []))  # SB3's default logger leaves an empty folder in the temp dir
    model.learn(total_timesteps=episodes * 200, callback=Check())
    run.train_s = clock.now()
    run.steps = int(model.num_timesteps)
    run.updates = int(model._n_updates)
    final = evaluate(act, lambda: make("pendulum"), 100, 1000)
    run.final_mean, run.final_min = final.mean, final.min
    env.close()
    return run


def fmt(t: float | None, steps: int | None) -> str:
    return "never" if t is None else f"{t:6.1f} s ({steps} steps)"


def median(values: list[float | None]) -> float | None:
    """Median, counting a threshold never met as infinitely late."""
    vals = [v if v is not None else float("inf") for v in values]
    m = statistics.median(vals) if vals else None
    return None if m is None or m == float("inf") else m


def act_latency(trainer_seed: int = 0) -> tuple[float, float]:
    from gesture_gym.agents.policy import load_policy, shipped_policy

    try:
        policy = load_policy(shipped_policy("pendulum"))
    except Exception:
        t = Trainer("pendulum", DDPGConfig(episodes=1), trainer_seed)
        policy = t.policy()
    obs = np.array([0.3, -0.9, 1.2], np.float32)
    for _ in range(2000):
        policy.act(obs)
    ts = []
    for _ in range(20000):
        t0 = time.perf_counter()
        policy.act(obs)
        ts.append(time.perf_counter() - t0)
    a = np.array(ts) * 1e6
    return float(np.median(a)), float(np.percentile(a, 99))


def update_costs(n: int = 2000) -> dict[str, float]:
    """Microseconds per update at the page's sizes: ours and torch autograd variants."""
    from gesture_gym.agents.buffer import ReplayBuffer
    from gesture_gym.agents.ddpg import DDPG
    from gesture_gym.agents.mlp import flush_denormals
    from gesture_gym.agents.threads import single_thread

    single_thread()
    rng = np.random.default_rng(0)
    buf = ReplayBuffer(100_000, 3, 1)
    buf.data[:] = rng.standard_normal(buf.data.shape).astype(np.float32)
    buf.data[:, -1] = 0
    buf.size = buf.capacity
    out: dict[str, float] = {}
    agent = DDPG(3, np.array([-2.0]), np.array([2.0]), DDPGConfig(), rng)
    with flush_denormals():
        for _ in range(n // 4):
            agent.update(buf.sample(rng, 64))
        t0 = time.perf_counter()
        for _ in range(n):
            agent.update(buf.sample(rng, 64))
        out["numpy, hand-written gradients (ours)"] = (time.perf_counter() - t0) / n * 1e6

    import torch.nn.functional as F
    from torch import nn

    data = torch.from_numpy(buf.data)

    def torch_run(label: str, fused: bool, flush: bool) -> None:
        def mlp(i: int, o: int) -> nn.Sequential:
            return nn.Sequential(nn.Linear(i, 128), nn.ReLU(), nn.Linear(128, 128), nn.ReLU(),
                                 nn.Linear(128, o))

        actor, critic, actor_t, critic_t = mlp(3, 1), mlp(4, 1), mlp(3, 1), mlp(4, 1)
        actor_t.load_state_dict(actor.state_dict())
        critic_t.load_state_dict(critic.state_dict())
        a_opt = torch.optim.Adam(actor.parameters(), lr=1e-3, fused=fused or None)
        c_opt = torch.optim.Adam(critic.parameters(), lr=1e-3, fused=fused or None)
        pairs = [list(actor_t.parameters()) + list(critic_t.parameters()),
                 list(actor.parameters()) + list(critic.parameters())]

        def update() -> None:
            b = data[torch.from_numpy(rng.integers(0, len(data), 64))]
            s, a, r, s2, d = b[:, :3], b[:, 3:4], b[:, 4:5], b[:, 5:8], b[:, 8:9]
            with torch.no_grad():
                y = r + 0.99 * (1 - d) * critic_t(torch.cat([s2, torch.tanh(actor_t(s2)) * 2], 1))
            loss = F.mse_loss(critic(torch.cat([s, a], 1)), y)
            c_opt.zero_grad()
            loss.backward()
            c_opt.step()
            actor_loss = -critic(torch.cat([s, torch.tanh(actor(s)) * 2], 1)).mean()
            a_opt.zero_grad()
            actor_loss.backward()
            a_opt.step()
            with torch.no_grad():
                torch._foreach_lerp_(pairs[0], pairs[1], 0.005)

        torch.set_flush_denormal(flush)
        for _ in range(n // 4):
            update()
        t0 = time.perf_counter()
        for _ in range(n):
            update()
        out[label] = (time.perf_counter() - t0) / n * 1e6
        torch.set_flush_denormal(False)

    torch_run("torch autograd, Adam (for-each), foreach lerp", False, False)
    torch_run("torch autograd, fused Adam, foreach lerp", True, False)
    torch_run("torch autograd, fused Adam, foreach lerp, denormals flushed", True, True)
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--episodes", type=int, default=200)
    p.add_argument("--warmup", type=int, default=2000, help="ours with this warm-up too (0: skip)")
    p.add_argument("--no-sb3", action="store_true")
    p.add_argument("--sb3-sigma", type=float, default=0.1,
                   help="SB3's noise sigma in its [-1, 1] action units (0.1 = the page's 0.1 * "
                        "max_action; 0.2 doubles it)")
    p.add_argument("--check-every", type=int, default=1000)
    p.add_argument("--eval-episodes", type=int, default=100)
    p.add_argument("--no-micro", action="store_true", help="skip the per-update microbenchmark")
    args = p.parse_args()
    torch.set_num_threads(1)
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start; "
          f"torch {torch.__version__}, {torch.get_num_threads()} thread")
    have_sb3 = not args.no_sb3
    if have_sb3:
        try:
            import stable_baselines3

            print(f"stable-baselines3 {stable_baselines3.__version__}")
        except ImportError:
            print("stable-baselines3 is not installed (pip install stable-baselines3): skipped")
            have_sb3 = False

    runs: list[Run] = []
    for seed in args.seeds:
        todo = [lambda s=seed: run_ours(s, args.episodes, 0, args.check_every, args.eval_episodes)]
        if args.warmup:
            todo.append(lambda s=seed: run_ours(s, args.episodes, args.warmup, args.check_every,
                                                args.eval_episodes))
        if have_sb3:
            todo.append(lambda s=seed: run_sb3(s, args.episodes, args.check_every,
                                               args.eval_episodes, args.sb3_sigma))
        for job in todo:
            r = job()
            runs.append(r)
            print(f"{r.name:18s} seed {r.seed}: to {COMPETENT:.0f}: {fmt(r.t_competent, r.steps_competent)};"
                  f" to {GOOD:.0f}/{WORST:.0f}: {fmt(r.t_good, r.steps_good)}; "
                  f"{r.steps} steps in {r.train_s:.1f} s ({r.updates_per_s:.0f} updates/s); "
                  f"final {r.final_mean:.1f} (min {r.final_min:.1f})", flush=True)

    print(f"\nmedians over seeds {args.seeds} (load average now {os.getloadavg()[0]:.2f}):")
    names = list(dict.fromkeys(r.name for r in runs))
    med: dict[str, dict[str, float | None]] = {}
    for name in names:
        rs = [r for r in runs if r.name == name]
        med[name] = {"competent": median([r.t_competent for r in rs]),
                     "good": median([r.t_good for r in rs]),
                     "full": statistics.median(r.train_s for r in rs),
                     "ups": statistics.median(r.updates_per_s for r in rs),
                     "final": statistics.median(r.final_mean for r in rs)}
        m = med[name]
        comp = "never" if m["competent"] is None else f"{m['competent']:.1f} s"
        good = "never" if m["good"] is None else f"{m['good']:.1f} s"
        print(f"  {name:18s} to {COMPETENT:.0f}: {comp:>8s}   to {GOOD:.0f}/{WORST:.0f}: {good:>8s}"
              f"   {args.episodes} episodes: {m['full']:.1f} s   {m['ups']:.0f} updates/s"
              f"   final {m['final']:.1f}")
    sb3 = [n for n in names if n.startswith("sb3")]
    if sb3:
        base = med[sb3[0]]
        for name in names:
            if name.startswith("sb3"):
                continue
            parts = []
            for key, label in (("competent", f"to {COMPETENT:.0f}"), ("good", f"to {GOOD:.0f}"),
                               ("full", f"{args.episodes} episodes")):
                a, b = base[key], med[name][key]
                parts.append(f"{label} {a / b:.1f}x" if a and b else f"{label} n/a")
            print(f"  {sb3[0]} / {name}: " + ", ".join(parts))

    p50, p99 = act_latency()
    print(f"\none action (Policy.act, one observation): median {p50:.1f} us, p99 {p99:.1f} us")
    if not args.no_micro:
        print("one update at the page's sizes (batch 64, 2x128), 1 thread:")
        for label, us in update_costs().items():
            print(f"  {label:62s} {us:7.0f} us  ({1e6 / us:.0f}/s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
