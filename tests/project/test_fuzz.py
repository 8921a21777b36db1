"""#30: the fuzz harness (bench/fuzz.py) on a short budget: seeded mutations of a real SB3 zip, a CleanRL
save, the shipped .pt + .json, a play results JSON, a session league record and a sweep run's files,
each read as the app reads it, must give a result or a one-line refusal within the time bound."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
TRIALS = 25  # per target in CI; `python bench/fuzz.py --trials 2000` for the long run


def _fuzz():
    spec = importlib.util.spec_from_file_location("fuzz_bench", REPO / "bench" / "fuzz.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["fuzz_bench"] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def harness(tmp_path_factory: pytest.TempPathFactory):
    fuzz = _fuzz()
    return fuzz, fuzz.make_targets(tmp_path_factory.mktemp("fuzz-seeds"))


@pytest.mark.parametrize("target", ["sb3", "cleanrl", "ours", "results", "session", "sweep"])
def test_mutated_files_are_read_or_refused_in_one_line(harness, target: str, tmp_path: Path) -> None:
    fuzz, targets = harness
    tally = fuzz.run_target(targets[target], TRIALS, seed=1, work=tmp_path)
    assert tally.tried == TRIALS and tally.failures == []
    assert tally.results + tally.refusals == TRIALS


def test_the_unmutated_files_are_read(harness, tmp_path: Path) -> None:
    """The seeds are good files: without a mutation each reads as a result (so refusals mean something)."""
    _, targets = harness
    for target in targets.values():
        folder = tmp_path / target.name
        folder.mkdir()
        for name, data in target.files.items():
            (folder / name).write_bytes(data)
        assert target.read(folder) is not None, target.name


def test_the_mutations_are_seeded(harness) -> None:
    import random

    fuzz, targets = harness
    data = targets["sb3"].files["td3.zip"]
    assert fuzz.mutate_zip(data, random.Random(3)) == fuzz.mutate_zip(data, random.Random(3))
