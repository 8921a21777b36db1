"""The mutation bench's groups name files that exist, and it refuses a missing one before it starts."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
BENCH = REPO / "bench" / "mutation.py"


def _bench():
    spec = importlib.util.spec_from_file_location("mutation_bench", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_group_names_modules_and_tests_that_exist() -> None:
    bench = _bench()
    assert {"core", "game", "envs", "more", "agents", "files"} <= set(bench.GROUPS)
    named = [f for modules, tests in bench.GROUPS.values() for f in modules + tests]
    assert [f for f in named if not (REPO / f).is_file()] == []
    assert len(bench.MODULES) == len(set(bench.MODULES))  # a module in one group only


def test_every_module_of_the_package_is_in_a_group() -> None:
    """#30: mlp.py, buffer.py, frames.py, the loaders, html.py, competence.py, grid.py were left out."""
    bench = _bench()
    package = sorted(p.relative_to(REPO).as_posix() for p in (REPO / "gesture_gym").rglob("*.py"))
    assert sorted(bench.MODULES) == package
    for named in ("gesture_gym/agents/mlp.py", "gesture_gym/agents/sb3.py", "gesture_gym/sweep/grid.py"):
        assert bench.tests_for([named]), named


def test_a_missing_test_file_is_refused_in_one_line_before_any_work() -> None:
    run = subprocess.run([sys.executable, str(BENCH), "--modules", "gesture_gym/atomic.py", "--tests",
                          "tests/test_atomic.py", "tests/test_no_such_file.py"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert run.stderr.strip().splitlines()[-1].endswith("no such test file: tests/test_no_such_file.py")
    assert "Traceback" not in run.stderr and run.stdout == ""


def test_a_jobs_count_below_one_is_refused_in_one_line() -> None:
    run = subprocess.run([sys.executable, str(BENCH), "--modules", "gesture_gym/atomic.py", "--jobs", "0"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert run.stderr.strip().splitlines()[-1].endswith("'0': give a whole number of 1 or more")
