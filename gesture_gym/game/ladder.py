"""The agent ladder: levels 1-5 per game env, snapshots of one training run from a beginner's
agent to the master, each with its measured evaluation and 0-100 game score.

policies/ladder/ENV.json lists the levels; policies/ladder/ENV-N.pt (+ .json, + -critic.pt) is
level N's policy. Pure: reads JSON, picks levels, says what comes next.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gesture_gym import envs
from gesture_gym.errors import UserError
from gesture_gym.game import families


def ladder_dir() -> Path:
    """policies/ladder/ of the shipped policies (gesture_gym.policies once installed)."""
    from gesture_gym.resources import policies_dir

    return policies_dir() / "ladder"


def game_score(env_name: str, mean_return: float) -> float:
    """A mean episode return on the game's 0-100 scale, by the env's family (an env not in the list
    by its name's stem): Pendulum's score (0 doing nothing, 100 near the best), CartPole's share of
    the 10 s episode balanced."""
    family = envs.ENVS[env_name].family if env_name in envs.ENVS else env_name.split("-")[0]
    score = families.get(family).ladder_score(env_name, mean_return)
    if score is None:
        raise ValueError(f"no game score for {env_name}")
    return score


@dataclass(frozen=True)
class Level:
    """One rung: its number, policy file, the training episode it comes from, its figures."""

    level: int
    env: str
    policy: Path
    episode: int
    mean: float
    std: float
    score: float

    @property
    def label(self) -> str:
        """What the screen says: 'level 2 of 5 (score 31)'."""
        return f"level {self.level} (score {self.score:.0f})"


def ladder_env(env_name: str) -> str:
    """The env whose ladder plays `env_name` (a gentle preset plays its family's)."""
    return env_name.split("-")[0]


def load_ladder(env_name: str, folder: Path | None = None) -> list[Level]:
    """The levels for `env_name`, lowest first (UserError if the env has no ladder)."""
    name = ladder_env(env_name)
    folder = folder or ladder_dir()
    path = folder / f"{name}.json"
    if not path.is_file():
        have = sorted(p.stem for p in folder.glob("*.json") if "-" not in p.stem)
        raise UserError(f"no agent ladder for {env_name}: levels exist for "
                        f"{', '.join(have) or 'no env'}; drop --agent-level")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        levels = [Level(int(d["level"]), name, folder / d["policy"], int(d["episode"]),
                        float(d["mean"]), float(d["std"]), float(d["score"]))
                  for d in data["levels"]]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise UserError(f"{path} is not a readable ladder ({exc.__class__.__name__}): "
                        "restore it from the repository") from None
    return sorted(levels, key=lambda lv: lv.level)


def ladder_priors(env_name: str, folder: Path | None = None) -> dict[str, tuple[float, float]]:
    """The starting ratings of the env's agents (levels, handicapped levels, delay-trained agents) as
    bench/ratings.py measured them against simulated students: policies/ladder/ENV-ratings.json."""
    from gesture_gym.game.ratings import read_priors

    return read_priors((folder or ladder_dir()) / f"{ladder_env(env_name)}-ratings.json")


def pick_level(env_name: str, level: int, folder: Path | None = None) -> Level:
    """Level `level` of the env's ladder, or a one-line UserError naming the choices."""
    levels = load_ladder(env_name, folder)
    for lv in levels:
        if lv.level == level:
            return lv
    raise UserError(f"--agent-level must be {levels[0].level}-{levels[-1].level} for "
                    f"{ladder_env(env_name)}, not {level}")


def next_level(level: int, top: int, human_won: bool) -> int | None:
    """Beat it to climb: the level to offer after a match (None: no higher level to offer)."""
    if not human_won or level >= top:
        return None
    return level + 1


def cycle_level(level: int | None, top: int) -> int:
    """The window's level key: shipped agent -> 1 -> 2 ... -> top -> 1."""
    return 1 if level is None or level >= top else level + 1


def ladder_row(level: int, policy: str, manifest: dict[str, Any], env_name: str) -> dict[str, Any]:
    """A level's entry in ENV.json from its policy manifest (figures measured by the evaluation)."""
    ev = manifest["evaluation"]
    episode = manifest.get("selection", {}).get("episode", manifest["training"]["episodes"])
    return {"level": level, "policy": policy, "episode": int(episode), "mean": round(ev["mean"], 3),
            "std": round(ev["std"], 3), "min": round(ev["min"], 3), "episodes": ev["episodes"],
            "seed": ev["seed"], "score": round(game_score(env_name, ev["mean"]), 2)}
