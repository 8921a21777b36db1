"""`gesture-gym eval`: the return of a policy over seeded episodes (seeds seed..seed+N-1)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from gesture_gym.agents import formats
from gesture_gym.commands.checks import COUNT, SEED
from gesture_gym.errors import UserError, printable


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "eval", help="evaluate a policy: mean, std, min, max of the return over seeded episodes",
        description="Run the policy's deterministic actions on the env of its manifest, episode i "
                    "starting from reset(seed=SEED+i).")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--policy", type=Path,
                     help=f"a kept agent's name or an agent file: {formats.short_text()} (the .pt with its "
                          ".json beside it; the others with --env)")
    src.add_argument("--shipped", metavar="ENV", help="the policy shipped in policies/ for ENV")
    src.add_argument("--list", action="store_true",
                     help="list the agents kept in the data folder (trained with "
                          "`train --until-competent` or in the game) and the runs under ./runs/ "
                          "(`train`'s); play one with --policy NAME")
    p.add_argument("--env", default=None,
                   help="the env an SB3 or CleanRL file plays (default for our files: their manifest's)")
    p.add_argument("--episodes", type=COUNT, default=100, help="episodes (default 100)")
    p.add_argument("--seed", type=SEED, default=1000, help="first seed (default 1000)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gesture_gym.agents.evaluate import evaluate
    from gesture_gym.agents.policy import load_policy, shipped_policy

    if args.list:
        return list_kept()
    if args.episodes < 1:
        raise UserError("--episodes must be at least 1")
    path = args.policy if args.policy is not None else shipped_policy(args.shipped)
    policy = load_policy(path, args.env)
    if args.env is not None and "source" not in policy.manifest:
        from gesture_gym.game.opponents import policy_opponent

        policy_opponent(args.env, path)  # refuses a policy whose spaces are not the env's
        policy.manifest = {**policy.manifest, "env": _env_entry(args.env)}
    try:
        env = policy.make_env()
    except Exception as exc:  # an env id or kwargs this install does not know
        raise UserError(f"cannot make the env of {path} ({policy.env_id}, {policy.env_kwargs}): "
                        f"{exc}") from None
    obs_shape = env.observation_space.shape
    env.close()
    if obs_shape != (policy.obs_dim,):
        raise UserError(f"{path} expects observations of size {policy.obs_dim}, but "
                        f"{policy.env_id} gives {obs_shape}: use a policy trained on this env")
    t0 = time.perf_counter()
    result = evaluate(policy.act, policy.make_env, args.episodes, args.seed)
    seconds = time.perf_counter() - t0
    agent = policy.manifest.get("label", policy.manifest.get("algorithm", "DDPG"))
    if args.json:
        out = {"policy": str(path), "agent": agent,
               "env": policy.manifest["env"], **result.to_dict(),
               "seconds": round(seconds, 3)}
        print(json.dumps(out, indent=1))
    else:
        print(f"{path}: {agent} on {policy.env_name} ({policy.env_id})")
        print(result.line())
    return 0


def list_kept() -> int:
    """Print the kept agents and the runs under ./runs/, one a line, saying which is which."""
    from gesture_gym.agents.kept import RUNS, agents_dir, list_agents, list_runs

    skipped: list = []
    agents, runs = list_agents(skipped=skipped), list_runs(skipped=skipped)
    folder = agents_dir()
    for path, why in skipped:
        sys.stderr.write(f"gesture-gym eval: left out {printable(path)}: a damaged manifest "
                         f"({printable(why, 200)})\n")
    if not agents:
        print(f"no kept agents in {folder}: train one with `gesture-gym train --until-competent "
              "--env cartpole` or with T in the game")
    else:
        print(f"{len(agents)} kept agent(s) in {folder}:")
    for a in agents:
        print(a.line())
    if runs:
        print(f"{len(runs)} run(s) under {RUNS}/ (written by `gesture-gym train`):")
    for a in runs:
        print(a.line())
    if agents or runs:
        print("play one: gesture-gym play --env ENV --policy NAME")
    return 0


def _env_entry(name: str) -> dict:
    from gesture_gym.envs import get_spec

    spec = get_spec(name)
    return {"name": spec.name, "id": spec.env_id, "kwargs": dict(spec.kwargs)}
