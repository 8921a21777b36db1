"""Agents trained in class, kept in the per-user data folder under a readable name (env, date,
time) so tomorrow's class can face yesterday's agent: `gesture-gym eval --list`, `--policy NAME`.
Runs that `gesture-gym train` wrote under ./runs/ are listed and played by name the same way
(`pendulum-seed0`, or `FOLDER/STEM` where a folder holds more than one policy)."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gesture_gym.paths import data_dir

FOLDER = "agents"
RUNS = Path("runs")  # train's default --out parent, relative to where it was run


def agents_dir() -> Path:
    """Where agents trained in class are kept: `<data folder>/agents`."""
    return data_dir() / FOLDER


def new_name(env_name: str, folder: Path | None = None, when: float | None = None) -> str:
    """A readable, unused file stem: 'cartpole-2026-12-15-0245' (then '-2', '-3' if taken)."""
    folder = folder if folder is not None else agents_dir()
    stem = f"{env_name}-{time.strftime('%Y-%m-%d-%H%M', time.localtime(when))}"
    name, n = stem, 1
    while any((folder / f"{name}{suffix}").exists() for suffix in (".pt", ".json", ".ckpt")):
        n += 1
        name = f"{stem}-{n}"
    return name


def resolve(path: str | Path) -> Path:
    """`path` itself if it is a file; else a kept agent called that (with or without .pt); else a
    run under ./runs/ called that (as `eval --list` names it)."""
    p = Path(path)
    if p.is_file():
        return p
    if len(p.parts) == 1:
        kept = agents_dir() / (p.name if p.suffix in (".pt", ".json") else f"{p.name}.pt")
        if kept.with_suffix(".json").is_file():
            return kept.with_suffix(".pt")
    run = next((a.path for a in list_runs() if a.name == p.as_posix().removesuffix(".pt")), None)
    return run if run is not None else p


@dataclass(frozen=True)
class KeptAgent:
    """One kept agent, as `eval --list` shows it."""

    name: str
    path: Path
    env: str
    created: str
    episodes: int
    seconds: float
    competence: str  # "competent", "budget" (ran out first), or "" for a plain run
    evaluation: float | None
    kind: str = "kept"  # "kept" (the data folder) or "run" (./runs/)

    def line(self) -> str:
        status = {"competent": "competent", "budget": "NOT competent (budget ran out)"}.get(
            self.competence, "")
        ev = f"eval {self.evaluation:.1f}" if self.evaluation is not None else "not evaluated"
        return (f"{self.kind:<5} {self.name:<34} {self.env:<16} {self.episodes:>5} ep {self.seconds:>6.1f} s  "
                f"{ev:<14} {status}").rstrip()


def _kept(path: Path, m: dict[str, Any]) -> KeptAgent:
    training = m.get("training") or {}
    comp = m.get("competence") or {}
    ev = (m.get("evaluation") or {}).get("mean")
    return KeptAgent(path.stem, path.with_suffix(".pt"), str(m["env"]["name"]),
                     str(m.get("created", "")), int(training.get("episodes", 0)),
                     float(comp.get("seconds", training.get("wall_seconds", 0.0))),
                     str(comp.get("result", "")), None if ev is None else float(ev))


def list_agents(folder: Path | None = None, skipped: list[tuple[Path, str]] | None = None) -> list[KeptAgent]:
    """The kept agents in `folder` (default agents_dir()), oldest first; a damaged manifest is left
    out (and added to `skipped` with the reason, when given)."""
    from gesture_gym import schema

    folder = folder if folder is not None else agents_dir()
    out = []
    for path in sorted(folder.glob("*.json")) if folder.is_dir() else []:
        if not path.with_suffix(".pt").is_file():
            continue
        try:
            m = schema.load(path, schema.ANY_OBJECT, schema.MANIFEST_LIMIT)
            if m.get("format") != "gesture-gym-policy":
                continue
            if (problem := schema.check(m, schema.KEPT)) is not None:
                raise ValueError(problem)
            out.append(_kept(path, m))
        except (OSError, ValueError) as exc:
            if skipped is not None:
                skipped.append((path, exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)))
    return sorted(out, key=lambda a: (a.created, a.name))


def list_runs(root: Path | None = None, skipped: list[tuple[Path, str]] | None = None
              ) -> list[KeptAgent]:
    """The policies `train` wrote under `root` (default ./runs/), named by folder (or FOLDER/STEM
    where a folder holds several); damaged manifests left out as by list_agents."""
    root = root if root is not None else RUNS
    out = []
    for folder in sorted(p for p in root.iterdir() if p.is_dir()) if root.is_dir() else []:
        found = list_agents(folder, skipped)
        for a in sorted(found, key=lambda a: a.name):
            name = folder.name if len(found) == 1 else f"{folder.name}/{a.name}"
            out.append(KeptAgent(name, a.path, a.env, a.created, a.episodes, a.seconds,
                                 a.competence, a.evaluation, kind="run"))
    return out
