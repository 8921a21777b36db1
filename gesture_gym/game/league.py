"""A league: agents from files race in lockstep from the same starts; standings by round-robin points.

Every agent plays episode i from `reset(seed=seed + i)`. Points and wins are defined once, in
POINTS and WINS (shown wherever the standings are). Standings: points, then mean return. Pure logic:
no pygame; the game's league mode and `gesture-gym league` share it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gesture_gym import envs
from gesture_gym.agents import formats
from gesture_gym.agents.bounded import NonFiniteAction
from gesture_gym.errors import UserError

WINDOW_MAX = 6  # lanes the window shows side by side
TIE = 1e-6
POINTS = "points: on each episode, 1 for every other agent it beat, 1/2 for a tie"
WINS = "wins: episodes where it had the best return of all (shared on a tie; none in a league of one)"
OTHER_ENV = "an agent for "  # how a refusal for a file of another env starts: folded into one line


@dataclass
class Entrant:
    """One agent in the league: its name (the file's stem or --name), what it is, how it acts."""

    name: str
    path: Path | None
    label: str
    act: Callable[[np.ndarray], Any]


def _is_agent_file(f: Path) -> bool:
    """An agent's file: not a critic written beside its policy (NAME-critic.pt, for the value map)."""
    return f.is_file() and f.suffix.lower() in formats.suffixes() and not f.stem.endswith("-critic")


def _not_plain(folder: Path, skipped: list[tuple[str, str]] | None) -> None:
    """Entries of `folder` named like agents that are not plain files (a FIFO, a device, a folder
    called x.pt): left out unread, and listed in `skipped` when given."""
    if skipped is None:
        return
    for f in sorted(folder.iterdir()):
        if f.suffix.lower() in formats.suffixes() and not f.is_file():
            kind = "a folder" if f.is_dir() else "not a plain file (a FIFO, a device or a broken link)"
            skipped.append((str(f), f"{kind}: left out unread"))


def agent_files(paths: Iterable[str | Path], skipped: list[tuple[str, str]] | None = None) -> list[Path]:
    """The agent files among `paths`: a folder gives the files in it and in its subfolders one deep
    (policies/ gives policies/ladder/ too), sorted; a path that is neither is refused. Entries of a
    folder named like agents that are not plain files go to `skipped` with the reason."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out += sorted(f for f in p.iterdir() if _is_agent_file(f))
            _not_plain(p, skipped)
            for sub in sorted(d for d in p.iterdir() if d.is_dir() and not d.name.startswith((".", "_"))):
                out += sorted(f for f in sub.iterdir() if _is_agent_file(f))
                _not_plain(sub, skipped)
        elif p.is_file():
            out.append(p)
        else:
            raise UserError(f"{p} is neither an agent file nor a folder of them: check the path")
    if not out:
        raise UserError(f"no agent files found ({formats.suffix_text()}): give files "
                        "or a folder that holds them")
    return list(dict.fromkeys(out))


def load_entrants(files: Sequence[Path], env_name: str, names: Sequence[str] = ()
                  ) -> tuple[list[Entrant], list[tuple[str, str]]]:
    """Load each file for `env_name`: (entrants, refused as (file, one-line reason))."""
    from gesture_gym.game.opponents import policy_opponent

    entrants, refused = [], []
    taken: set[str] = set()
    for i, path in enumerate(files):
        other = _other_env(path, env_name)
        if other is not None:
            refused.append((str(path), f"{OTHER_ENV}{other}"))
            continue
        try:
            opp = policy_opponent(env_name, path)
        except UserError as exc:
            refused.append((str(path), str(exc)))
            continue
        name = names[i] if i < len(names) and names[i] else path.stem
        base, n = name, 2
        while name in taken:  # two files called ddpg.pt in different folders
            name, n = f"{base}-{n}", n + 1
        taken.add(name)
        entrants.append(Entrant(name, path, opp.name.removesuffix(" agent"), opp.act))
    return entrants, refused


def _other_env(path: Path, env_name: str) -> str | None:
    """The env family our policy file's manifest names, where it is another family than `env_name`'s."""
    import json

    try:
        env = json.loads(path.with_suffix(".json").read_text(encoding="utf-8"))["env"]
        trained = envs.get_spec(str(env["name"])).family
    except (OSError, ValueError, KeyError, TypeError, UserError):
        return None
    return trained if trained != envs.get_spec(env_name).family else None


def refused_lines(refused: Sequence[tuple[str, str]]) -> list[str]:
    """What could not play, for people: the files of other envs folded into one line, others one each."""
    other = [(Path(f).name, r.removeprefix(OTHER_ENV)) for f, r in refused if r.startswith(OTHER_ENV)]
    lines = [f"{Path(f).name}: {r}" for f, r in refused if not r.startswith(OTHER_ENV)]
    if other:
        names = ", ".join(dict.fromkeys(env for _, env in other))
        lines.append(f"{len(other)} file{'s' if len(other) > 1 else ''} for other envs ({names})")
    return lines


@dataclass
class Race:
    """All entrants on their own env, stepped together from the same seeded start."""

    env_name: str
    entrants: list[Entrant]
    seed: int
    render_mode: str | None = None
    envs_: list = field(default_factory=list)
    obs: list = field(default_factory=list)
    returns: np.ndarray = field(default_factory=lambda: np.zeros(0))
    done: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    steps: int = 0
    failed: dict[int, str] = field(default_factory=dict)  # lane -> why it stopped (a non-finite action)

    def __post_init__(self) -> None:
        self.envs_ = [envs.make(self.env_name, render_mode=self.render_mode) for _ in self.entrants]
        self.obs = [e.reset(seed=self.seed)[0] for e in self.envs_]
        self.returns = np.zeros(len(self.entrants))
        self.done = np.zeros(len(self.entrants), bool)

    def step(self, extra: Sequence[Any] | None = None) -> bool:
        """One step for every lane still running (an agent's own action, or `extra[i]` where given);
        True while any lane runs."""
        for i, (entrant, env) in enumerate(zip(self.entrants, self.envs_, strict=True)):
            if self.done[i]:
                continue
            try:
                action = extra[i] if extra is not None and extra[i] is not None else entrant.act(self.obs[i])
            except NonFiniteAction as exc:  # this agent is out; the others race on
                self.failed[i], self.done[i] = str(exc), True
                continue
            self.obs[i], r, term, trunc, _ = env.step(action)
            self.returns[i] += float(r)
            self.done[i] = term or trunc
        self.steps += 1
        return not bool(self.done.all())

    def run(self) -> np.ndarray:
        while self.step():
            pass
        return self.returns.copy()

    def close(self) -> None:
        for e in self.envs_:
            e.close()


@dataclass(frozen=True)
class Standing:
    rank: int
    name: str
    label: str
    points: float  # see POINTS
    wins: int  # see WINS
    mean: float
    std: float
    min: float
    max: float

    def to_dict(self) -> dict[str, Any]:
        return {k: (round(v, 4) if isinstance(v, float) else v) for k, v in self.__dict__.items()}


def standings(names: Sequence[str], labels: Sequence[str], returns: np.ndarray) -> list[Standing]:
    """Round-robin standings from `returns[episode, agent]`: points, then mean return, then name."""
    returns = np.asarray(returns, float).reshape(-1, len(names))
    diff = returns[:, :, None] - returns[:, None, :]  # [episode, a, b]
    points = ((diff > TIE) + 0.5 * (np.abs(diff) <= TIE)).sum(axis=(0, 2)) - 0.5 * returns.shape[0]
    wins = (returns >= returns.max(axis=1, keepdims=True) - TIE).sum(axis=0) * (len(names) > 1)
    means = returns.mean(axis=0)
    order = sorted(range(len(names)), key=lambda i: (-points[i], -means[i], names[i]))
    out, rank = [], 0
    for pos, i in enumerate(order):
        if pos == 0 or (points[i], means[i]) != (points[order[pos - 1]], means[order[pos - 1]]):
            rank = pos + 1
        col = returns[:, i]
        out.append(Standing(rank, names[i], labels[i], float(points[i]), int(wins[i]), float(col.mean()),
                            float(col.std()), float(col.min()), float(col.max())))
    return out


@dataclass
class LeagueResult:
    env: str
    episodes: int
    seed: int
    entrants: list[Entrant]
    returns: np.ndarray  # [episode, agent]
    refused: list[tuple[str, str]]
    seconds: float
    created: float = field(default_factory=time.time)
    seed_stride: int = 1  # episode i starts from seed + stride * i (the window's rounds: 100)

    @property
    def table(self) -> list[Standing]:
        return standings([e.name for e in self.entrants], [e.label for e in self.entrants], self.returns)

    def to_dict(self) -> dict[str, Any]:
        spec = envs.get_spec(self.env)
        files = {e.name: (str(e.path) if e.path else None) for e in self.entrants}
        return {
            "kind": "league", "env": spec.name, "env_id": spec.env_id, "env_kwargs": dict(spec.kwargs),
            "episodes": self.episodes, "seeds": [self.seed, self.seed + self.seed_stride * (self.episodes - 1)],
            "created": time.strftime("%Y-%m-%dT%H:%M:%S%z", time.localtime(self.created)),
            "seconds": round(self.seconds, 3),
            "standings": [{**s.to_dict(), "file": files[s.name]} for s in self.table],
            "returns": {e.name: [round(float(r), 4) for r in self.returns[:, i]]
                        for i, e in enumerate(self.entrants)},
            "refused": [{"file": f, "reason": r} for f, r in self.refused],
        }


def run_league(entrants: list[Entrant], env_name: str, episodes: int, seed: int = 1000,
               refused: list[tuple[str, str]] | None = None,
               progress: Callable[[int], None] | None = None) -> LeagueResult:
    """Every entrant on episodes seed..seed+episodes-1, in lockstep per episode."""
    if not entrants:
        raise UserError("no agent in the league could be loaded: " +
                        "; ".join(r for _, r in (refused or [])[:3]))
    t0 = time.perf_counter()
    entrants, refused = list(entrants), list(refused or [])
    rows: list[np.ndarray] = []
    for k in range(episodes):
        race = Race(env_name, entrants, seed + k)
        try:
            row = race.run()
        finally:
            race.close()
        if race.failed:  # out of the league with its reason, as a file that could not play
            keep = [i for i in range(len(entrants)) if i not in race.failed]
            refused += [(str(entrants[i].path or entrants[i].name), f"left out in episode {k + 1}: {why}")
                        for i, why in race.failed.items()]
            entrants, rows, row = [entrants[i] for i in keep], [r[keep] for r in rows], row[keep]
            if not entrants:
                raise UserError("no agent in the league could play: " + "; ".join(r for _, r in refused[-3:]))
        rows.append(row)
        if progress is not None:
            progress(k + 1)
    return LeagueResult(env_name, episodes, seed, entrants, np.array(rows), refused,
                        time.perf_counter() - t0)
