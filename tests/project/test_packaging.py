"""The wheel and the sdist carry policies/ and assets/ (as gesture_gym.policies and gesture_gym.assets)."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from gesture_gym.resources import assets_dir, policies_dir

REPO = Path(__file__).resolve().parents[2]
SKIP = shutil.ignore_patterns(".venv", ".git", "out", "runs", "build", "dist", "*.egg-info",
                              "__pycache__", ".pytest_cache", ".ruff_cache", "*.ckpt")


def shipped(folder: Path) -> set[str]:
    """The files of a data folder that must ship: everything but Python caches and scratch."""
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".ckpt", ".csv")
            and not p.name.startswith(".") and not (folder.name == "policies" and p.suffix == ".png")}


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """(wheel, sdist) built from a copy of the checkout by setuptools' own backend."""
    src = tmp_path_factory.mktemp("src") / "gesture-gym"
    shutil.copytree(REPO, src, ignore=SKIP)
    dist = src / "dist"
    built = []
    for hook in ("build_wheel", "build_sdist"):  # one process each: setuptools keeps state between them
        code = f"from setuptools import build_meta as b; import sys; print('BUILT', b.{hook}(sys.argv[1]))"
        done = subprocess.run([sys.executable, "-c", code, str(dist)], cwd=src, capture_output=True,
                              text=True, timeout=300, check=False)
        assert done.returncode == 0, done.stderr[-2000:]
        built.append(done.stdout.split("BUILT ")[-1].strip())
    wheel, sdist = built
    return dist / wheel, dist / sdist


def test_the_wheel_carries_every_policy_and_asset(built: tuple[Path, Path]) -> None:
    with zipfile.ZipFile(built[0]) as zf:
        names = set(zf.namelist())
    for package, folder in (("gesture_gym/policies", policies_dir()), ("gesture_gym/assets", assets_dir())):
        want = {f"{package}/{name}" for name in shipped(folder)}
        assert want <= names, sorted(want - names)
    for name in ("hand_landmarker.task", "demo_open_close.mp4", "truth/roll_sweep.mp4",
                 "truth/truth.json", "sounds/win.wav", "icon.png", "NOTICE", "README.md"):
        assert f"gesture_gym/assets/{name}" in names
    assert {"gesture_gym/policies/pendulum.pt", "gesture_gym/policies/pendulum.json"} <= names
    assert not any(n.startswith(("assets/", "policies/", "tests/", "scripts/")) for n in names)


def test_the_wheel_installs_gesture_gym_and_nothing_named_app(built: tuple[Path, Path]) -> None:
    """One top-level package, named as the distribution: a generic `app` would clash in site-packages."""
    with zipfile.ZipFile(built[0]) as zf:
        tops = {n.split("/", 1)[0] for n in zf.namelist() if not n.split("/", 1)[0].endswith(".dist-info")}
        top_level = [n for n in zf.namelist() if n.endswith(".dist-info/entry_points.txt")]
        entry_points = zf.read(top_level[0]).decode()
    assert tops == {"gesture_gym"}, tops
    assert "gesture-gym = gesture_gym.cli:main" in entry_points


def test_the_sdist_carries_them_where_the_repository_has_them(built: tuple[Path, Path]) -> None:
    with tarfile.open(built[1]) as tf:
        names = {n.split("/", 1)[1] for n in tf.getnames() if "/" in n}
    assert {"setup.py", "pyproject.toml", "assets/hand_landmarker.task", "assets/NOTICE",
            "policies/pendulum.pt", "gesture_gym/resources.py"} <= names
    assert {f"assets/{n}" for n in shipped(assets_dir())} <= names
