"""`gesture-gym clone --dataset NAME --env E`: the class clone, a behaviour-cloned agent of the humans'
play, kept with the class's agents (`eval --list`, `--policy NAME`, the league, the game's lane)."""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path

import numpy as np

from gesture_gym.commands.checks import SEED, integer, number
from gesture_gym.envs import ENVS, get_spec
from gesture_gym.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("clone", help="train 'the class': an agent that plays as the class's hands did",
                       description="Behaviour cloning: a network learns the humans' observation -> action "
                       "pairs of a dataset (from `play/replay --dataset NAME`), the network and its "
                       "epochs chosen by cross-validation over players, checked on held-out players' "
                       "episodes, and is kept as an agent (`eval --list`, `play --policy NAME`).")
    p.add_argument("--dataset", required=True, metavar="NAME", help="the dataset of the class's play")
    p.add_argument("--env", required=True, help=f"the dataset's env: one of {', '.join(ENVS)}")
    p.add_argument("--out", default=None, metavar="FILE.pt",
                   help="where to keep the clone (default: class-NAME in the kept agents' folder)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the split and the fit (default 0)")
    p.add_argument("--best", type=number(0, 1, lo_open=True), default=1.0, metavar="SHARE",
                   help="learn only from this share of the training episodes, best returns first "
                        "(default 1: all)")
    p.add_argument("--max-epochs", type=integer(1, 100000), default=400,
                   help="epochs at most; cross-validation picks how many (default 400)")
    p.add_argument("--episodes", type=integer(1, 10000), default=100,
                   help="evaluation episodes, seeds 1000.. as for every agent (default 100)")
    p.set_defaults(run=run)


def _kept_path(name: str) -> Path:
    from gesture_gym.agents.kept import agents_dir

    folder = agents_dir()
    folder.mkdir(parents=True, exist_ok=True)
    stem, n = f"class-{name}", 1
    while (folder / f"{stem}.pt").exists() and n < 1000:
        n += 1
        stem = f"class-{name}-{n}"
    return folder / f"{stem}.pt"


def run(args: argparse.Namespace) -> int:
    from gesture_gym.datasets import store

    spec = get_spec(args.env)
    store.require_minari()
    ds = store.open_dataset(store.check_name(args.dataset))
    if store.env_of(ds) != spec.name:
        raise UserError(f"dataset {args.dataset!r} holds {store.env_of(ds)} play, not {spec.name}: "
                        f"give --env {store.env_of(ds)}")
    out = Path(args.out).with_suffix(".pt") if args.out else _kept_path(args.dataset)
    if args.out:
        from gesture_gym.outputs import check_output

        check_output(out, "--out")
    eps = store.episodes(args.dataset, ds)
    if len(eps) < 2:
        raise UserError(f"dataset {args.dataset!r} has {len(eps)} episode: a clone needs two or more "
                        "(one to learn from, one to check on): add a lesson first")
    from gesture_gym.agents.clone import CloneConfig, fit
    from gesture_gym.agents.evaluate import evaluate
    from gesture_gym.agents.policy import save_policy
    from gesture_gym.agents.trained import Policy
    from gesture_gym.envs import make

    obs = [np.asarray(e.observations[:-1], np.float32) for e, _ in eps]
    actions = [np.asarray(e.actions, np.float32).reshape(len(e.actions), -1) for e, _ in eps]
    returns = [float(np.sum(e.rewards)) for e, _ in eps]
    players = [str(meta.get("player", "")) for _, meta in eps]
    space = ds.action_space
    config = CloneConfig(seed=args.seed, best_share=args.best, max_epochs=args.max_epochs)
    from gesture_gym.agents.threads import single_thread

    single_thread()  # small matrices: a second thread gains nothing, and on a busy machine it is far slower
    t0 = time.monotonic()
    result = fit(obs, actions, returns, space.low, space.high, config, players)
    wall = time.monotonic() - t0
    manifest = _manifest(spec, space, config, result, obs, wall)
    policy = Policy(result.actor, manifest)
    evaluation = evaluate(policy.act, lambda: make(spec.name), episodes=args.episodes)
    beside = _on_their_starts(policy, spec.name, eps, result.split.held_out)
    manifest.update({
        "evaluation": evaluation.to_dict(),
        "clone": {"dataset": args.dataset, "episodes": len(eps), "held_out_episodes": result.split.held_out,
                  "trained_on": result.used_episodes, "held_out_mse": round(result.held_out_mse, 6),
                  "constant_action_mse": round(result.baseline_mse, 6),
                  "validation_mse": round(result.validation_mse, 6),
                  "constant_validation_mse": round(result.constant_validation_mse, 6),
                  "held_out_players": sorted({players[i] for i in result.split.held_out}),
                  "error_units": "mean squared error of the action in units of half its range",
                  "on_the_humans_starts": beside},
        "command": "gesture-gym " + shlex.join(sys.argv[1:]) if sys.argv[1:] else "gesture-gym clone",
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    })
    path = save_policy(out, result.actor.state_dict(), manifest)
    _say(args, result, beside, evaluation, space, path)
    return 0


def _manifest(spec, space, config, result, obs, wall: float) -> dict:
    """The clone's manifest before its evaluation: what the policy loader checks, and how it was fitted."""
    from gesture_gym.agents.clone import model_name
    from gesture_gym.agents.training.manifest import versions

    return {
        "algorithm": "behaviour cloning",
        "env": {"name": spec.name, "id": spec.env_id, "kwargs": dict(spec.kwargs)},
        "observation_dim": int(obs[0].shape[1]), "action_low": space.low.tolist(),
        "action_high": space.high.tolist(),
        "network": {"hidden": list(result.hidden), "activation": "relu",
                    "output": "tanh * action_scale + action_offset"},
        "hyperparameters": {k: _plain(getattr(config, k)) for k in config.__dataclass_fields__},
        "training": {"seed": config.seed, "episodes": len(result.used_episodes),
                     "steps": int(sum(len(obs[i]) for i in result.used_episodes)), "epochs": result.epochs,
                     "model": model_name(result.hidden, "MLP "), "folds": result.folds,
                     "cross_validation": {k: [round(v, 6) for v in vs]
                                          for k, vs in result.cross_validation.items()},
                     "wall_seconds": round(wall, 3)},
        "versions": versions(),
    }


def _plain(value):
    """A config value as JSON keeps it: tuples (of tuples) as lists."""
    return [_plain(v) for v in value] if isinstance(value, tuple) else value


def _say(args, result, beside: dict, evaluation, space, path: Path) -> None:
    from gesture_gym.agents.clone import model_name

    say = sys.stdout.write
    half = float(np.mean((space.high - space.low) / 2))
    chosen = (f"{model_name(result.hidden, 'MLP ')}, {result.epochs} epochs" if result.epochs else
              "the constant (no network beat it)")
    say(f"clone of {args.dataset!r}: {len(result.used_episodes)} episodes learnt, "
        f"{len(result.split.held_out)} held out (whole players); chosen by {result.folds}-fold grouped "
        f"cross-validation: {chosen}\n")
    say(f"held-out action error: RMSE {np.sqrt(result.held_out_mse) * half:.3f} (a constant action: "
        f"{np.sqrt(result.baseline_mse) * half:.3f}); MSE in half-ranges {result.held_out_mse:.4f} "
        f"(constant: {result.baseline_mse:.4f})\n")
    say(f"on the humans' own starts and lengths: clone {beside['clone_mean']:.1f}, humans "
        f"{beside['humans_mean']:.1f} (mean return over {beside['episodes']} episodes)\n")
    say(f"evaluation: {evaluation.line()}\n")
    say(f"kept {path} (play it: --policy {path if args.out else path.stem})\n")


def _on_their_starts(policy, env_name: str, eps, held_out) -> dict:
    """The clone played from each human episode's seed for as many steps: returns beside the humans'."""
    from gesture_gym.envs import make

    env = make(env_name)
    clone, humans = [], []
    try:
        for e, meta in eps:
            seed = meta.get("seed")
            if seed is None:
                continue
            obs, _ = env.reset(seed=int(seed))
            total = 0.0
            for _ in range(len(e.actions)):
                obs, r, terminated, truncated, _ = env.step(policy.act(obs))
                total += float(r)
                if terminated or truncated:
                    break
            clone.append(round(total, 3))
            humans.append(round(float(np.sum(e.rewards)), 3))
    finally:
        env.close()
    return {"episodes": len(clone), "clone": clone, "humans": humans,
            "clone_mean": float(np.mean(clone)) if clone else 0.0,
            "humans_mean": float(np.mean(humans)) if humans else 0.0,
            "held_out": list(held_out)}
