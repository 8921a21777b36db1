"""The class's datasets: Minari datasets in the data folder, appended per lesson, written whole or not at all.

Each dataset NAME is the Minari dataset `NAME-v0` under `<data folder>/datasets/` (that folder is a
`MINARI_DATASETS_PATH`: `minari.load_dataset("NAME-v0")` reads it). A write copies the dataset to a
hidden staging folder, appends there, then swaps it in with two renames under a lock; a write killed
at any point leaves the old dataset (a kill between the renames is put right by the next command).
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import re
import shutil
import tempfile
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gesture_gym.errors import UserError, install_hint
from gesture_gym.paths import data_dir

MARK = "gesture_gym"  # our key in a dataset's metadata: {"env": short name, "format": 1}
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_]*(?:-[A-Za-z0-9_]+)*")


def root() -> Path:
    """Where the datasets live (a Minari datasets folder)."""
    return data_dir() / "datasets"


def check_name(name: str) -> str:
    """A dataset name: letters, digits, _ and - (not ending in -vN, which Minari reads as a version)."""
    if not _NAME.fullmatch(name or "") or re.search(r"-v\d+$", name) or len(name) > 64:
        raise UserError(f"dataset name {name!r}: use letters, digits, _ and - (e.g. class-3b), "
                        "not ending in -v and a number")
    return name


def check_dataset(name: str, env_name: str) -> None:
    """Before long work: the name is good, Minari is installed, and a dataset of that name (if any)
    is ours, whole, and of `env_name`; else a one-line UserError."""
    check_name(name)
    require_minari()
    if (folder(name) / "data").exists():
        ds = open_dataset(name)
        if env_of(ds) != env_name:
            raise UserError(f"dataset {name!r} holds {env_of(ds)} play, not {env_name}: give another "
                            "--dataset NAME")


def require_minari() -> None:
    """Minari (and what its Arrow files need) is installed, or a one-line UserError naming the install."""
    try:
        import minari  # noqa: F401
        import PIL  # noqa: F401
        import pyarrow  # noqa: F401
    except ImportError:
        raise UserError(f"datasets need Minari: {install_hint('data')}") from None


def dataset_id(name: str) -> str:
    return f"{check_name(name)}-v0"


def folder(name: str) -> Path:
    return root() / dataset_id(name)


_held: list[Path] = []  # the datasets folders this process holds the lock of (locked() nests)


@contextlib.contextmanager
def locked() -> Iterator[Path]:
    """The datasets folder, held by this process alone; half-done writes of killed ones put right."""
    base = root()
    if base in _held:
        yield base
        return
    base.mkdir(parents=True, exist_ok=True)
    with open(base / ".lock", "w") as lock:
        try:
            import fcntl
        except ImportError:  # Windows: no advisory lock; one writer at a time is the user's to keep
            fcntl = None
        if fcntl is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)
        _held.append(base)
        try:
            _recover(base)
            yield base
        finally:
            _held.remove(base)


def _recover(base: Path) -> None:
    """Put back a dataset whose swap was killed between its two renames; drop stale staging folders."""
    for old in base.glob(".old-*"):
        target = base / old.name.removeprefix(".old-").rsplit(".", 1)[0]
        if target.exists():
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(old, target)
    for stale in [*base.glob(".staging-*"), *base.glob(".deleted-*")]:
        shutil.rmtree(stale, ignore_errors=True)


@dataclass(frozen=True)
class Info:
    """What `dataset list` shows of one dataset."""

    name: str
    env: str
    episodes: int
    steps: int
    players: int
    size_kb: float


@contextlib.contextmanager
def reading(name: str, where: Path | None = None) -> Iterator[None]:
    """Any failure to read dataset NAME (pyarrow, json, Minari's own asserts) as one line."""
    try:
        yield
    except UserError:
        raise
    except Exception as exc:
        raise UserError(f"dataset {name!r} ({where or folder(name)}) is damaged ({type(exc).__name__}): delete "
                        f"it with `gesture-gym dataset delete {name}` or restore it from a copy") from None


def open_dataset(name: str, path: Path | None = None):
    """The MinariDataset NAME (from `path`, a dataset folder, if given); a damaged or foreign one is
    a one-line UserError."""
    from minari import MinariDataset

    if path is None:
        with locked():  # a write killed half-way is put right before anyone reads
            pass
    where = path or folder(name)
    if not (where / "data").is_dir():
        raise UserError(f"no dataset {name!r} in {root()}: `gesture-gym dataset list` shows those kept")
    with reading(name, where), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ds = MinariDataset(where / "data")
        meta = ds.storage.metadata
    if not isinstance(meta.get(MARK), dict) or "env" not in meta[MARK]:
        raise UserError(f"dataset {name!r} ({where}) was not written by gesture-gym: it cannot be used "
                        "here; give another --dataset NAME")
    return ds


def episodes(name: str, ds=None) -> list[tuple[Any, dict[str, Any]]]:
    """Every episode of dataset NAME (Minari's EpisodeData) with its metadata, read whole or refused."""
    ds = ds or open_dataset(name)
    with reading(name):
        metas = episode_metadata(ds)
        return list(zip(ds.iterate_episodes(), metas, strict=True))


def env_of(ds) -> str:
    return str(ds.storage.metadata[MARK]["env"])


def episode_metadata(ds) -> list[dict[str, Any]]:
    return list(ds.storage.get_episode_metadata(range(ds.total_episodes)))


def info(name: str) -> Info:
    ds = open_dataset(name)
    with reading(name):
        metas = episode_metadata(ds)
    size = sum(f.stat().st_size for f in folder(name).rglob("*") if f.is_file()) / 1000
    return Info(name, env_of(ds), ds.total_episodes, ds.total_steps,
                len({m.get("player", "") for m in metas}), round(size, 1))


def names() -> list[str]:
    """The datasets kept, by name (hidden staging folders and other Minari datasets' folders aside)."""
    base = root()
    if not base.is_dir():
        return []
    with locked():
        pass
    return sorted(p.name.removesuffix("-v0") for p in base.iterdir()
                  if p.is_dir() and not p.name.startswith(".") and p.name.endswith("-v0"))


def append(name: str, env_name: str, env, episodes: Sequence[tuple[Any, dict[str, Any]]],
           description: str = "") -> int:
    """Add (EpisodeBuffer, metadata) pairs to dataset NAME (made if new); returns its episode count."""
    if not episodes:
        return 0
    dsid = dataset_id(name)
    with locked() as base:
        staging = Path(tempfile.mkdtemp(dir=base, prefix=".staging-"))
        try:
            if (base / dsid).exists():
                ds = open_dataset(name)
                if env_of(ds) != env_name:
                    raise UserError(f"dataset {name!r} holds {env_of(ds)} play, not {env_name}: give "
                                    "another --dataset NAME")
                shutil.copytree(base / dsid, staging / dsid)
                ds = open_dataset(name, staging / dsid)
                first = ds.total_episodes
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    ds.update_dataset_from_buffer([b for b, _ in episodes])
            else:
                ds, first = _create(staging, dsid, env_name, env, [b for b, _ in episodes], description), 0
            ds.storage.update_episode_metadata([m for _, m in episodes],
                                               range(first, first + len(episodes)))
            total = ds.total_episodes
            _swap(base, staging / dsid, base / dsid)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
    return total


def _create(staging: Path, dsid: str, env_name: str, env, buffers: list, description: str):
    from minari import create_dataset_from_buffers

    from gesture_gym import __version__

    saved = os.environ.get("MINARI_DATASETS_PATH")
    os.environ["MINARI_DATASETS_PATH"] = str(staging)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            spec = dataclasses.replace(env.spec, kwargs={k: v for k, v in env.spec.kwargs.items()
                                                         if k != "render_mode"})  # Minari makes it as it likes
            ds = create_dataset_from_buffers(
                dsid, buffers, env=spec, eval_env=spec, algorithm_name="human play (gesture-gym)",
                author="gesture-gym class", author_email="-", code_permalink=f"gesture-gym {__version__}",
                description=description or f"Human play of {env_name} recorded by gesture-gym",
                data_format="arrow", observation_space=env.observation_space,
                action_space=env.action_space)
    finally:
        if saved is None:
            os.environ.pop("MINARI_DATASETS_PATH", None)
        else:
            os.environ["MINARI_DATASETS_PATH"] = saved
    ds.storage.update_metadata({MARK: {"env": env_name, "format": 1}})
    return ds


def _swap(base: Path, new: Path, target: Path) -> None:
    """`new` replaces `target` (if any) by two renames; the old copy is removed after."""
    old = None
    if target.exists():
        old = base / f".old-{target.name}.{os.getpid()}"
        os.rename(target, old)
    os.rename(new, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    with contextlib.suppress(OSError):
        fd = os.open(base, os.O_RDONLY)
        os.fsync(fd)
        os.close(fd)


def delete(name: str) -> None:
    dsid = dataset_id(name)
    with locked() as base:
        if not (base / dsid).exists():
            raise UserError(f"no dataset {name!r} in {base}: `gesture-gym dataset list` shows those kept")
        old = base / f".deleted-{dsid}.{os.getpid()}"
        os.rename(base / dsid, old)  # gone from view at once; the files go after
        shutil.rmtree(old, ignore_errors=True)


def _copied(name: str, ds, dropped: Callable[[dict[str, Any]], bool] | None = None) -> list:
    """(EpisodeBuffer, metadata) pairs of dataset NAME's episodes, as append takes them, less `dropped`'s."""
    from minari.data_collector.episode_buffer import EpisodeBuffer

    pairs = []
    for ep, meta in episodes(name, ds):
        if dropped is not None and dropped(meta):
            continue
        pairs.append((EpisodeBuffer(seed=meta.get("seed"), observations=ep.observations,
                                    actions=ep.actions, rewards=ep.rewards,
                                    terminations=ep.terminations, truncations=ep.truncations),
                      {k: v for k, v in meta.items() if k not in ("id", "total_steps", "seed")}))
    return pairs


def merge(sources: Sequence[str], into: str) -> int:
    """Copy every episode (and its metadata) of `sources` into dataset `into`; returns its episode count."""
    if into in sources:
        raise UserError(f"merge into {into!r}, which is also a source: give a new name for the merged one")
    loaded = [open_dataset(s) for s in sources]
    envs = {env_of(d) for d in loaded}
    if len(envs) > 1:
        raise UserError(f"these datasets hold play of different envs ({', '.join(sorted(envs))}): merge "
                        "those of one env")
    pairs = [pair for src, ds in zip(sources, loaded, strict=True) for pair in _copied(src, ds)]
    env = loaded[0].recover_environment()
    try:
        return append(into, envs.pop(), env, pairs, description=f"merged from {', '.join(sources)}")
    finally:
        env.close()


def remove(name: str, dropped: Callable[[dict[str, Any]], bool]) -> int:
    """Take the episodes whose metadata `dropped` picks out of dataset NAME (written anew, staged and
    swapped in as `append` is; gone when none is left); returns how many were taken."""
    dsid = dataset_id(name)
    with locked() as base:
        ds = open_dataset(name)
        kept = _copied(name, ds, dropped)
        gone = ds.total_episodes - len(kept)
        if not gone:
            return 0
        if not kept:
            delete(name)
            return gone
        env_name, env = env_of(ds), ds.recover_environment()
        staging = Path(tempfile.mkdtemp(dir=base, prefix=".staging-"))
        try:
            described = str(ds.storage.metadata.get("description") or "")
            new = _create(staging, dsid, env_name, env, [b for b, _ in kept], described)
            new.storage.update_episode_metadata([m for _, m in kept], range(len(kept)))
            _swap(base, staging / dsid, base / dsid)
        finally:
            env.close()
            shutil.rmtree(staging, ignore_errors=True)
    return gone


def describe(name: str) -> dict[str, Any]:
    """A dataset's summary for `dataset show`: its figures and each episode's metadata and return."""
    ds = open_dataset(name)
    rows = []
    for ep, meta in episodes(name, ds):
        rows.append({"episode": int(ep.id), "player": meta.get("player", ""),
                     "mapping": meta.get("mapping", ""), "source": meta.get("source", ""),
                     "clip": meta.get("clip", ""), "when": meta.get("when", ""), "seed": meta.get("seed"),
                     "steps": len(ep.actions), "return": round(float(np.sum(ep.rewards)), 3),
                     "terminated": bool(ep.terminations[-1]), "truncated": bool(ep.truncations[-1])})
    meta = ds.storage.metadata
    return {"name": name, "minari_id": ds.spec.dataset_id, "env": env_of(ds), "env_id": ds.env_spec.id
            if ds.env_spec else None, "episodes": ds.total_episodes, "steps": ds.total_steps,
            "path": str(folder(name)), "minari_version": meta.get("minari_version"), "rows": rows}


def dumps(obj: Any) -> str:
    return json.dumps(obj, indent=1, sort_keys=True)
