"""Seeded fuzzing of every file the app reads from a user: each trial mutates a real file and reads it
as the app does; the answer must be a result or a one-line refusal (UserError), within a time bound.

    .venv/bin/python bench/fuzz.py                      # 300 trials per target, seed 0
    .venv/bin/python bench/fuzz.py --trials 2000 --seed 7 --targets sb3 results

Targets: an SB3 TD3 zip and a CleanRL DDPG save (made by tests/zoo.py with a short real run), the
shipped Pendulum .pt with its .json, a results JSON of a real `play` (tests/golden), a session's league
record (a real league of the shipped policy), a sweep run's done.json + manifest + log. Mutations:
bytes flipped, cut, repeated or inserted; for zips a member mutated and the zip rebuilt; for JSON a
value swapped for a hostile one (NaN, 1e308, a 400-digit number, a string, null, a list, deep nesting).
Prints per target: files tried, results, refusals, failures (any other exception, or a trial over its
time bound), the slowest trial and the peak RSS; exits 1 if anything failed.
"""

from __future__ import annotations

import argparse
import io
import json
import random
import resource
import shutil
import sys
import tempfile
import time
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO), str(REPO / "tests")]
TIME_BOUND = 20.0  # seconds for one read: far above a refusal's few milliseconds
HOSTILE: list[Any] = [float("nan"), float("inf"), 1e308, 10**400, -1, 0, 3.7, True, None, "abc", "",
                      "\x1b]0;title\x07", [], {}, [1, 2, 3], "9" * 5000]


@dataclass
class Tally:
    tried: int = 0
    results: int = 0
    refusals: int = 0
    failures: list[str] = field(default_factory=list)
    slowest: float = 0.0


# ---- mutations ---------------------------------------------------------------------------------

def mutate_bytes(data: bytes, rng: random.Random) -> bytes:
    """One of: flip bytes, cut, repeat a chunk, insert random bytes, zero a span."""
    b = bytearray(data)
    kind = rng.randrange(5)
    if not b:
        return bytes(rng.randrange(256) for _ in range(16))
    i = rng.randrange(len(b))
    if kind == 0:
        for _ in range(rng.randint(1, 8)):
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
    elif kind == 1:
        del b[i:]
    elif kind == 2:
        j = min(len(b), i + rng.randint(1, 4096))
        b[i:i] = b[i:j] * rng.randint(1, 50)
    elif kind == 3:
        b[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 64)))
    else:
        b[i:i + rng.randint(1, 256)] = bytes(min(256, len(b) - i))
    return bytes(b)


def _paths(value: Any, at: tuple = ()) -> list[tuple]:
    out = [at]
    if isinstance(value, dict):
        for k, v in value.items():
            out += _paths(v, (*at, k))
    elif isinstance(value, list):
        for i, v in enumerate(value[:20]):
            out += _paths(v, (*at, i))
    return out


def mutate_json(data: bytes, rng: random.Random) -> bytes:
    """A value (anywhere) swapped for a hostile one, a key dropped, or the text itself mutated."""
    try:
        doc = json.loads(data)
    except ValueError:
        return mutate_bytes(data, rng)
    if rng.random() < 0.15:
        return mutate_bytes(data, rng)
    at = rng.choice(_paths(doc))
    new = rng.choice([*HOSTILE, "deep"])
    if new == "deep":  # nested deeper than any parser's recursion
        text, deep = json.dumps(doc), b"[" * 100_000 + b"]" * 100_000
        return text[:-1].encode() + b', "x": ' + deep + b"}" if text.endswith("}") else deep
    if not at:
        return json.dumps(new).encode()
    parent = doc
    for k in at[:-1]:
        parent = parent[k]
    if isinstance(parent, dict) and rng.random() < 0.2:
        parent.pop(at[-1], None)
    else:
        parent[at[-1]] = new
    return json.dumps(doc).encode()


def mutate_zip(data: bytes, rng: random.Random, json_members: tuple[str, ...] = ("data",)) -> bytes:
    """Half the time the zip's bytes; else one member mutated (as JSON where it is) and the zip rebuilt,
    sometimes with a member that inflates (zeros deflate a thousandfold)."""
    if rng.random() < 0.4:
        return mutate_bytes(data, rng)
    with zipfile.ZipFile(io.BytesIO(data)) as zf:
        members = {n: zf.read(n) for n in zf.namelist()}
    name = rng.choice(sorted(members))
    roll = rng.random()
    if roll < 0.15:
        members[name] = bytes(rng.choice([1 << 20, 70 << 20]))  # inflates past a member's bound, or not
    elif name in json_members:
        members[name] = mutate_json(members[name], rng)
    elif name.endswith(".pth") and rng.random() < 0.6:
        members[name] = mutate_zip(members[name], rng, ()) if members[name][:2] == b"PK" else \
            mutate_bytes(members[name], rng)
    else:
        members[name] = mutate_bytes(members[name], rng)
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zf:
        for n, d in members.items():
            zf.writestr(n, d)
    return out.getvalue()


# ---- targets: a real file each, and how the app reads it -------------------------------------------

@dataclass
class Target:
    name: str
    files: dict[str, bytes]  # file name -> real bytes, written together into a trial's folder
    mutate: dict[str, Callable[[bytes, random.Random], bytes]]  # which files may be mutated, how
    read: Callable[[Path], Any]  # read the trial's folder as the app does


def _policy(name: str) -> Callable[[Path], Any]:
    def read(folder: Path) -> Any:
        from gesture_gym.agents.policy import load_policy

        policy = load_policy(folder / name, "pendulum")
        import numpy as np

        return policy.act(np.zeros(policy.obs_dim, np.float32))
    return read


def _results(folder: Path) -> Any:
    from gesture_gym.report.html import match_section
    from gesture_gym.report.lesson import match

    return match_section([match(folder / "results.json")])


def _session(folder: Path) -> Any:
    import os

    from gesture_gym.report.html import render
    from gesture_gym.report.lesson import gather

    day = "2026-12-18"
    record = folder / "data" / "sessions" / day / "120000-league.json"
    record.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy(folder / "league.json", record)
    before = os.environ.get("GESTURE_GYM_DATA")
    os.environ["GESTURE_GYM_DATA"] = str(folder / "data")
    try:
        return render(gather(day, folder / "s.sqlite3"))
    finally:
        if before is None:
            os.environ.pop("GESTURE_GYM_DATA", None)
        else:
            os.environ["GESTURE_GYM_DATA"] = before


def _sweep(folder: Path) -> Any:
    from gesture_gym.sweep.grid import Run
    from gesture_gym.sweep.results import RunResult

    return RunResult.read(Run("default", (), 0, ("train",)), folder)


def make_targets(work: Path) -> dict[str, Target]:
    """The real files, made once in `work`."""
    import zoo

    from gesture_gym.agents.policy import load_policy
    from gesture_gym.game.league import Entrant, run_league
    from gesture_gym.resources import policies_dir

    sb3 = zoo.sb3_zip("TD3", work / "td3", steps=120)
    cleanrl, _ = zoo.cleanrl_save(work / "student.cleanrl_model", steps=40)
    ours = {n: (policies_dir() / n).read_bytes() for n in ("pendulum.pt", "pendulum.json")}
    good = load_policy(policies_dir() / "pendulum.pt")
    league = run_league([Entrant("ada", None, "DDPG", good.act), Entrant("bo", None, "DDPG", good.act)],
                        "pendulum", 2, 1000).to_dict()
    done = {"name": "pendulum", "setting": "default", "seed": 0}
    log = "episode,return,moving_avg,wall_s\n1,-1200.5,-1200.5,0.4\n2,-900.1,-1050.3,0.8\n"
    manifest = json.loads(ours["pendulum.json"])
    manifest["competence_record"] = {"first_met": {"seconds": 3.2, "episode": 2}}
    return {
        "sb3": Target("sb3", {"td3.zip": sb3.read_bytes()}, {"td3.zip": mutate_zip}, _policy("td3.zip")),
        "cleanrl": Target("cleanrl", {"s.cleanrl_model": cleanrl.read_bytes()},
                          {"s.cleanrl_model": lambda d, r: mutate_zip(d, r, ())}, _policy("s.cleanrl_model")),
        "ours": Target("ours", ours, {"pendulum.pt": lambda d, r: mutate_zip(d, r, ()),
                                      "pendulum.json": mutate_json}, _policy("pendulum.pt")),
        "results": Target("results", {"results.json": (REPO / "tests/golden/play_versus_open_close.json")
                                      .read_bytes()}, {"results.json": mutate_json}, _results),
        "session": Target("session", {"league.json": json.dumps({"kind": "league", **league}).encode()},
                          {"league.json": mutate_json}, _session),
        "sweep": Target("sweep", {"done.json": json.dumps(done).encode(),
                                  "pendulum.json": json.dumps(manifest).encode(),
                                  "pendulum-log.csv": log.encode()},
                        {"done.json": mutate_json, "pendulum.json": mutate_json,
                         "pendulum-log.csv": mutate_bytes}, _sweep),
    }


def run_target(target: Target, trials: int, seed: int, work: Path) -> Tally:
    """`trials` seeded mutations of the target's files, each read as the app does."""
    from gesture_gym.errors import UserError

    rng = random.Random(f"{seed}:{target.name}")
    tally = Tally()
    for k in range(trials):
        folder = work / f"{target.name}-{k}"
        folder.mkdir(parents=True)
        victim = rng.choice(sorted(target.mutate))
        for name, data in target.files.items():
            (folder / name).write_bytes(target.mutate[name](data, rng) if name == victim else data)
        t0 = time.perf_counter()
        try:
            target.read(folder)
            tally.results += 1
        except UserError as exc:
            if "\n" in str(exc):
                tally.failures.append(f"trial {k} ({victim}): a refusal of several lines: {str(exc)[:120]!r}")
            tally.refusals += 1
        except Exception as exc:  # what the harness is for: anything else is a bug
            tally.failures.append(f"trial {k} ({victim}): {exc.__class__.__name__}: {str(exc)[:160]}")
        took = time.perf_counter() - t0
        tally.slowest = max(tally.slowest, took)
        if took > TIME_BOUND:
            tally.failures.append(f"trial {k} ({victim}): {took:.1f} s, over the {TIME_BOUND:g} s bound")
        tally.tried += 1
        shutil.rmtree(folder, ignore_errors=True)
    return tally


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--trials", type=int, default=300, help="mutated files per target (default 300)")
    p.add_argument("--seed", type=int, default=0, help="the mutations' seed (default 0)")
    p.add_argument("--targets", nargs="+", default=None, help="sb3 cleanrl ours results session sweep")
    args = p.parse_args(argv)
    if args.trials < 1:
        p.error("--trials must be at least 1")
    import torch

    torch.set_num_threads(1)
    failed = 0
    with tempfile.TemporaryDirectory(prefix="gesture-gym-fuzz-") as tmp:
        targets = make_targets(Path(tmp))
        for name in args.targets or list(targets):
            if name not in targets:
                p.error(f"unknown target {name!r}: choose from {', '.join(targets)}")
            t0 = time.perf_counter()
            tally = run_target(targets[name], args.trials, args.seed, Path(tmp) / "trials")
            rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
            print(f"{name:<8} tried {tally.tried:>5}  results {tally.results:>5}  "
                  f"refusals {tally.refusals:>5}  failures {len(tally.failures):>3}  "
                  f"slowest {tally.slowest:5.2f} s  "
                  f"peak RSS {rss:5.0f} MB  ({time.perf_counter() - t0:.0f} s)", flush=True)
            for line in tally.failures[:20]:
                print(f"    {line}")
            failed += len(tally.failures)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
