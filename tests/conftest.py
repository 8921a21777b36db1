"""Shared fixtures: the shipped model and clips (assets/), ../shared where present, headless SDL.

The real hand pipeline runs on what the repository ships (assets/), so a fresh clone without
../shared still runs it; ../shared's other clips add coverage where they are present.

Layout: tests/<package>/test_<module>.py holds the tests of gesture_gym/<package>/<module>.py (a
package's own __init__ is tests/<package>/test_<package>.py); a module with many tests adds
test_<module>_<aspect>.py beside it. Tests written in a campaign carry its mark (`pytest -m mutant`,
`-m hardening`, `-m property`, pyproject.toml). tests/project/ holds what pins the project as a whole
rather than one module: packaging, docs, structure, registries, the golden pins, the shipped agents and
clips, the fuzzer and the mutation bench. Helpers (no tests): zoo.py, tracks.py, bundles.py, mjpeg.py,
game_kit.py, golden/.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
MEDIA = SHARED / "media"
MODEL = SHARED / "models" / "hand_landmarker.task"
ASSETS = REPO / "assets"
DEMO_NAME = "one_hand_open_close.mp4"  # ../shared's name of assets/demo_open_close.mp4 (same bytes)

# Tests use the shared model where it exists (never a download), and never touch the user's own
# cache or data folders (scoreboards, models).
if MODEL.is_file():
    os.environ.setdefault("GESTURE_GYM_MODEL", str(MODEL))
_SANDBOX = Path(tempfile.mkdtemp(prefix="gesture-gym-tests-"))
os.environ["GESTURE_GYM_CACHE"] = str(_SANDBOX / "cache")
os.environ["GESTURE_GYM_DATA"] = str(_SANDBOX / "data")
try:  # Hypothesis keeps its examples and constants in the sandbox, not in a .hypothesis/ of the checkout
    from hypothesis import configuration as _hypothesis

    _hypothesis.set_hypothesis_home_dir(str(_SANDBOX / "hypothesis"))
except ImportError:
    pass


@pytest.fixture(autouse=True, scope="module")
def _own_data_folder(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Each test module its own data folder, set before its module fixtures: the day's report, kept
    agents and sessions are that module's alone (with one folder for the run, a report test read the
    sessions of whichever modules ran before it)."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("GESTURE_GYM_DATA", str(tmp_path_factory.mktemp("data")))
        yield


@pytest.fixture(scope="session")
def media() -> Path:
    """../shared/media (real recorded hands), or skip."""
    if not (MEDIA / "manifest.json").is_file():
        pytest.skip("../shared/media is absent: the recorded hand clips live there")
    return MEDIA


@pytest.fixture(scope="session")
def manifest(media: Path) -> dict:
    return json.loads((media / "manifest.json").read_text())["files"]


@pytest.fixture(scope="session")
def model_path() -> Path:
    """../shared/models/hand_landmarker.task, else the shipped assets/hand_landmarker.task."""
    return MODEL if MODEL.is_file() else ASSETS / "hand_landmarker.task"


@pytest.fixture(scope="session")
def demo_clip() -> Path:
    """The Apache-2.0 demo clip: ../shared/media's copy where present, else the shipped one."""
    shared = MEDIA / DEMO_NAME
    return shared if shared.is_file() else ASSETS / "demo_open_close.mp4"


@pytest.fixture(scope="session")
def truth_dir() -> Path:
    """The shipped ground-truth clips (assets/truth/, made by scripts/make_truth_clips.py)."""
    return ASSETS / "truth"


@pytest.fixture(scope="session")
def model_bytes(model_path: Path) -> bytes:
    return model_path.read_bytes()


@pytest.fixture(scope="session")
def cleanrl(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A student's CleanRL DDPG save for Pendulum, from a short real run (tests/zoo.py)."""
    from tests import zoo

    path, _ = zoo.cleanrl_save(tmp_path_factory.mktemp("cleanrl") / "student.cleanrl_model", steps=40)
    return path
