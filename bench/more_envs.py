"""Figures for the source page's other envs: baselines, the CSTR's DDPG-vs-PI comparison, pictures.

    .venv/bin/python bench/more_envs.py baselines [--episodes 100 --seed 1000]
    .venv/bin/python bench/more_envs.py cstr-vs-pi [--policy policies/cstr.pt] [--write]
    .venv/bin/python bench/more_envs.py pictures [--out docs/envs]

baselines: random (uniform) and do-nothing actions on the evaluation seeds `gesture-gym train` uses.
cstr-vs-pi: the DDPG policy and the tuned PI (gesture_gym/agents/baselines/cstr_pi.py) on the same seeded
setpoint schedules; --write stores the result in the policy's manifest under "baseline" (atomically).
pictures: one frame of each env with its shipped policy playing (or random actions), as PNG.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import sys
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

ENVS = ("acrobot", "mountaincar", "cstr", "lunarlander", "bipedalwalker")
PICTURE_STEP = {"acrobot": 500, "mountaincar": 60, "cstr": 300, "lunarlander": 120, "bipedalwalker": 200}


def baselines(episodes: int, seed: int) -> None:
    from gesture_gym import envs
    from gesture_gym.agents.evaluate import evaluate
    from gesture_gym.errors import UserError

    for name in ENVS:
        try:
            space = envs.make(name).action_space
        except UserError as exc:
            print(f"{name}: skipped ({exc})")
            continue
        rng = np.random.default_rng(0)
        low, high = space.low, space.high
        centre = ((low + high) / 2).astype(np.float32)
        make = functools.partial(envs.make, name)
        rand = evaluate(lambda _o, lo=low, hi=high, g=rng: g.uniform(lo, hi).astype(np.float32), make,
                        episodes, seed)
        still = evaluate(lambda _o, c=centre: c, make, episodes, seed)
        print(f"{name}: random {rand.line()}")
        print(f"{name}: centre action {still.line()}")


def cstr_vs_pi(policy_path: Path, episodes: int, seed: int, write: bool) -> dict:
    from gesture_gym.agents.baselines.cstr_pi import PIController, episode_return
    from gesture_gym.agents.evaluate import evaluate
    from gesture_gym.agents.policy import load_policy, manifest_path
    from gesture_gym.atomic import write_json
    from gesture_gym.envs.cstr import CSTREnv

    policy = load_policy(policy_path)
    seeds = range(seed, seed + episodes)
    env = CSTREnv()
    rows = {"ddpg": [episode_return(policy.act, s, env) for s in seeds]}
    rows["pi"] = []
    for s in seeds:
        pi = PIController(dt=env.step_minutes)
        rows["pi"].append(episode_return(pi.act, s, env))
    rows["constant_tc_300"] = [episode_return(lambda _o: np.zeros(1, np.float32), s, env) for s in seeds]
    check = evaluate(policy.act, policy.make_env, episodes, seed)  # the manifest's way: gym.make
    ddpg = np.array([r for r, _ in rows["ddpg"]])
    assert np.allclose(ddpg, check.returns), "CSTREnv and the registered env disagree"
    out = {
        "what": "return over the same seeded setpoint schedules (episode i: reset(seed=seed + i)), "
                "800 steps of 0.01 min, best possible 800",
        "seeds": [seeds.start, seeds.stop - 1],
        "command": f"python bench/more_envs.py cstr-vs-pi --policy {policy_path.as_posix()} "
                   f"--episodes {episodes} --seed {seed}",
    }
    for name, res in rows.items():
        r = np.array([x for x, _ in res])
        out[name] = {"mean": round(float(r.mean()), 3), "std": round(float(r.std()), 3),
                     "min": round(float(r.min()), 3), "max": round(float(r.max()), 3),
                     "runaways": int(sum(ran for _, ran in res))}
    out["pi"]["controller"] = ("PI kp 12 K/K, ki 8 K/(K·min), anti-windup "
                               "(gesture_gym/agents/baselines/cstr_pi.py)")
    print(json.dumps(out, indent=1))
    if write:
        mpath = manifest_path(policy.path)
        manifest = json.loads(mpath.read_text(encoding="utf-8"))
        manifest["baseline"] = out
        write_json(mpath, manifest)
        print(f"wrote the comparison into {mpath}")
    return out


def pictures(out: Path) -> None:
    import cv2

    from gesture_gym import envs
    from gesture_gym.agents.policy import load_policy, shipped_policy
    from gesture_gym.errors import UserError

    out.mkdir(parents=True, exist_ok=True)
    for name in ENVS:
        try:
            env = envs.make(name, render_mode="rgb_array")
        except UserError as exc:
            print(f"{name}: skipped ({exc})")
            continue
        try:
            act = load_policy(shipped_policy(name)).act
            who = "shipped policy"
        except UserError:
            act, who = (lambda _o, space=env.action_space: space.sample()), "random actions"
        obs, _ = env.reset(seed=3)
        for _ in range(PICTURE_STEP[name]):
            obs, _, terminated, truncated, _ = env.step(act(obs))
            if terminated or truncated:
                break
        path = out / f"{name}.png"
        cv2.imwrite(str(path), cv2.cvtColor(env.render(), cv2.COLOR_RGB2BGR))
        env.close()
        print(f"wrote {path} ({who})")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="what", required=True)
    b = sub.add_parser("baselines")
    b.add_argument("--episodes", type=int, default=100)
    b.add_argument("--seed", type=int, default=1000)
    c = sub.add_parser("cstr-vs-pi")
    c.add_argument("--policy", type=Path, default=Path("policies/cstr.pt"))
    c.add_argument("--episodes", type=int, default=100)
    c.add_argument("--seed", type=int, default=1000)
    c.add_argument("--write", action="store_true")
    pic = sub.add_parser("pictures")
    pic.add_argument("--out", type=Path, default=Path("docs/envs"))
    args = p.parse_args()
    from gesture_gym.agents.threads import single_thread

    single_thread()
    if args.what == "baselines":
        baselines(args.episodes, args.seed)
    elif args.what == "cstr-vs-pi":
        cstr_vs_pi(args.policy, args.episodes, args.seed, args.write)
    else:
        pictures(args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
