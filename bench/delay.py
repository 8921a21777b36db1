"""What a delay does to each shipped policy: the 100-episode evaluation (seeds 1000-1099) when the
agent acts on what it saw 0-350 ms ago (every 50 ms); beside the shipped Pendulum policy the
master (the ladder's top) and the policies trained under a delay (each at its own delay).

    .venv/bin/python bench/delay.py [--episodes 100] [--other-episodes 20] [--envs pendulum cartpole]
                                    [--seed 1000]

A delay is rounded to whole env steps (Pendulum 50 ms a step, CartPole 20 ms, others their dt).
Game envs (pendulum, cartpole) get --episodes, the others --other-episodes (they are slower).
Prints a markdown table for the README.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import gymnasium as gym

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from gesture_gym.agents.delay import delay_steps, evaluate_delayed, manifest_delay  # noqa: E402
from gesture_gym.agents.policy import load_policy, policies_dir  # noqa: E402
from gesture_gym.envs import make, step_period  # noqa: E402
from gesture_gym.errors import UserError  # noqa: E402
from gesture_gym.game.contest import delay_trained  # noqa: E402

DELAYS = (0, 50, 100, 150, 200, 250, 300, 350)
GAME = ("pendulum", "cartpole")
ALL = ("pendulum", "cartpole", "cstr", "mountaincar", "acrobot", "lunarlander", "bipedalwalker")


def row(path: Path, episodes: int, delays=DELAYS, seed: int = 1000) -> tuple[str, list[str]]:
    policy = load_policy(path)
    probe = policy.make_env()
    dt = step_period(probe)
    probe.close()
    trained = manifest_delay(policy.manifest)
    cells = []
    for ms in delays:
        d = delay_steps(ms, dt)
        if trained and d != trained:
            cells.append("")  # a delay-trained policy plays only at its own delay
            continue
        # as the game plays every agent: on what it saw d steps ago (the first observation at
        # once, having seen nothing older), a delay-trained one given its actions in flight too
        r = evaluate_delayed(policy.act, lambda: make(policy.env_name, **policy.env_kwargs), d,
                             augmented=bool(trained), episodes=episodes, seed=seed)
        cells.append(f"{r.mean:.1f} +/- {r.std:.1f}")
    label = f"{path.stem}, the ladder's top" if path.parent.name == "ladder" else path.stem
    return f"{label} ({dt * 1000:.0f} ms a step)", cells


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--other-episodes", type=int, default=20)
    ap.add_argument("--envs", nargs="+", default=list(ALL))
    ap.add_argument("--seed", type=int, default=1000, help="first seed (default 1000, the evaluation's)")
    args = ap.parse_args()
    print("| policy | episodes | " + " | ".join(f"{ms} ms" for ms in DELAYS) + " |")
    print("|---|---|" + "---|" * len(DELAYS))
    paths = [policies_dir() / f"{e}.pt" for e in args.envs]
    if "pendulum" in args.envs:  # the master and the policies trained under a delay
        trained = [path for _, path in sorted(delay_trained("pendulum").items())]
        paths[1:1] = [p for p in (policies_dir() / "ladder" / "pendulum-5.pt", *trained) if p.is_file()]
    for path in paths:
        n = args.episodes if path.stem.split("-")[0] in GAME else args.other_episodes
        t0 = time.perf_counter()
        try:
            name, cells = row(path, n, seed=args.seed)
        except (UserError, gym.error.DependencyNotInstalled) as exc:
            print(f"| {path.stem} | skipped: {str(exc).splitlines()[0]} |")
            continue
        print(f"| {name} | {n} | " + " | ".join(cells) + f" |  <!-- {time.perf_counter() - t0:.0f} s -->",
              flush=True)


if __name__ == "__main__":
    main()
