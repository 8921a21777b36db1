"""Mutation testing (mutmut) over the modules whose bugs hurt most; prints every surviving mutant.

    .venv/bin/pip install "mutmut==3.*"
    .venv/bin/python bench/mutation.py                       # every group below, under nice, one job
    .venv/bin/python bench/mutation.py --group game          # one group (core, game, envs, more, agents,
                                                             # files, rest-FOLDER) and its tests
    .venv/bin/python bench/mutation.py --modules gesture_gym/game/match.py   # some modules, their group's tests
    .venv/bin/python bench/mutation.py --keep DIR NAME...    # re-test named mutants in a kept copy

It runs in a copy of the tracked files in a temporary folder (with ../shared beside it where it
exists), so the worktree gets no mutants/ folder and no config; prints the counts, the wall time and
each survivor's diff. Too slow for CI on 2 cores: see the README for its time and the survivors.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# The modules mutated, in groups, each with the fast tests that could kill its mutants (mutmut runs,
# for each mutant, only those of the group's tests that reach the mutated function).
CORE_TESTS = [
    "tests/test_atomic.py", "tests/control/test_filters.py", "tests/control/test_mapper.py",
    "tests/control/test_geometry.py", "tests/envs/test_choosers.py", "tests/game/test_clock.py",
    "tests/game/test_arena.py", "tests/game/test_scoreboard.py", "tests/envs/test_envs.py",
    "tests/agents/test_ddpg.py", "tests/game/test_match.py", "tests/game/test_match_sample_and_hold.py",
    "tests/agents/test_ddpg_contract.py", "tests/control/test_calibration.py",
    "tests/agents/test_ddpg_config.py", "tests/control/test_mapper_mutants.py",
    "tests/envs/test_cartpole_continuous.py", "tests/agents/test_ddpg_mutants.py",
    "tests/game/test_scoreboard_mutants.py", "tests/game/test_scoreboard_level.py",
]
GAME_TESTS = [
    "tests/game/test_match.py", "tests/game/test_match_sample_and_hold.py", "tests/control/test_mapper.py",
    "tests/control/test_geometry.py", "tests/control/test_calibration.py", "tests/envs/test_choosers.py",
    "tests/control/test_filters.py", "tests/envs/test_envs.py", "tests/agents/test_ddpg_config.py",
    "tests/game/test_arena.py", "tests/game/families/test_pendulum.py", "tests/game/test_scoring.py",
    "tests/game/test_plans.py", "tests/game/test_outcome.py", "tests/game/test_match_mutants.py",
    "tests/game/modes/test_modes.py", "tests/envs/test_hvac.py",
]
ENVS_TESTS = [
    "tests/envs/test_cstr.py", "tests/envs/test_hvac.py", "tests/envs/test_envs_more.py",
    "tests/envs/test_envs.py", "tests/envs/test_hvac_model.py",
]
MORE_TESTS = [
    "tests/game/test_timeline.py", "tests/game/test_contest.py", "tests/game/test_ladder.py",
    "tests/game/test_league.py", "tests/ui/test_round_plots.py", "tests/envs/test_choosers.py",
    "tests/game/test_match_sample_and_hold.py", "tests/game/test_match.py", "tests/agents/test_delay.py",
    "tests/envs/test_envs.py", "tests/control/test_mapper.py", "tests/control/test_geometry.py",
    "tests/control/test_calibration.py", "tests/control/test_filters.py", "tests/agents/test_ddpg_config.py",
    "tests/game/test_arena.py", "tests/envs/test_envs_more.py", "tests/game/test_scoreboard_level.py",
    "tests/control/test_two_axis.py", "tests/envs/test_cstr.py", "tests/envs/test_hvac.py",
    "tests/envs/test_hvac_model.py", "tests/game/test_journal.py", "tests/envs/test_checked.py",
    "tests/game/test_trajectory.py", "tests/game/test_classic.py", "tests/game/test_opponents.py",
    "tests/agents/test_policy.py", "tests/game/test_controllers.py",
]
GROUPS: dict[str, tuple[list[str], list[str]]] = {
    "core": ([
        "gesture_gym/atomic.py",
        "gesture_gym/control/filters.py", "gesture_gym/control/mapper.py", "gesture_gym/control/calibration.py",
        "gesture_gym/control/geometry.py",
        "gesture_gym/game/clock.py", "gesture_gym/game/arena.py", "gesture_gym/game/scoreboard.py",
        "gesture_gym/agents/ddpg.py",
        "gesture_gym/envs/cartpole_continuous.py",
    ], CORE_TESTS),
    "game": ([
        "gesture_gym/game/match.py", "gesture_gym/game/scoring.py", "gesture_gym/game/outcome.py",
        "gesture_gym/game/figures.py", "gesture_gym/game/plans.py",
    ], GAME_TESTS),
    "envs": (["gesture_gym/envs/cstr.py", "gesture_gym/envs/hvac_model.py"], ENVS_TESTS),
    "more": ([  # the rest of gesture_gym/game and gesture_gym/envs but their pygame renderers
        "gesture_gym/game/timeline.py", "gesture_gym/game/fair.py", "gesture_gym/game/controllers.py",
        "gesture_gym/game/opponents.py",
        "gesture_gym/game/contest.py", "gesture_gym/game/ladder.py", "gesture_gym/game/league.py",
        "gesture_gym/game/journal.py",
        "gesture_gym/game/trajectory.py",
        "gesture_gym/envs/__init__.py", "gesture_gym/envs/hvac.py", "gesture_gym/envs/choosers.py",
        "gesture_gym/envs/checked.py",
        "gesture_gym/envs/acrobot.py",
    ], MORE_TESTS),
    "agents": ([  # the learner's parts and the readers of other people's agent files
        "gesture_gym/agents/mlp.py", "gesture_gym/agents/buffer.py", "gesture_gym/agents/policy.py",
        "gesture_gym/agents/foreign.py", "gesture_gym/agents/external.py", "gesture_gym/agents/sb3.py",
        "gesture_gym/agents/bounded.py", "gesture_gym/agents/competence.py",
    ], [
        "tests/agents/test_ddpg.py", "tests/agents/test_ddpg_contract.py", "tests/agents/test_policy.py",
        "tests/agents/test_external.py", "tests/agents/test_policy_hardening.py",
        "tests/agents/test_bounded.py", "tests/commands/test_eval.py", "tests/commands/test_league.py",
        "tests/agents/test_competence.py", "tests/agents/test_train.py",
        "tests/control/test_mapper_hardening.py", "tests/agents/test_mlp.py",
        "tests/agents/test_ddpg_config.py", "tests/agents/test_ddpg_mutants.py",
    ]),
    "files": ([  # what reads and writes a user's files
        "gesture_gym/vision/frames.py", "gesture_gym/vision/camera.py",
        "gesture_gym/report/html.py", "gesture_gym/report/lesson.py",
        "gesture_gym/report/svg.py", "gesture_gym/sweep/grid.py", "gesture_gym/schema.py",
        "gesture_gym/outputs.py", "gesture_gym/kept_settings.py",
    ], [
        "tests/vision/test_frames.py", "tests/report/test_lesson.py", "tests/commands/test_report.py",
        "tests/commands/test_league.py", "tests/commands/test_eval.py", "tests/test_schema.py",
        "tests/commands/test_play.py", "tests/commands/test_replay.py", "tests/commands/test_record.py",
        "tests/test_outputs.py", "tests/test_atomic.py", "tests/test_kept_settings.py",
        "tests/commands/test_train.py",
        "tests/commands/test_sweep.py",
    ]),
}


def _rest() -> dict[str, tuple[list[str], list[str]]]:
    """Every other module of the package, a group per folder ('rest-play', 'rest-ui', 'rest-top', ...),
    with the test files that name it."""
    taken = {m for modules, _ in GROUPS.values() for m in modules}
    tests = {t.relative_to(REPO).as_posix(): t.read_text(encoding="utf-8")
             for t in sorted((REPO / "tests").rglob("test_*.py"))}
    out: dict[str, tuple[list[str], list[str]]] = {}
    for path in sorted((REPO / "gesture_gym").rglob("*.py")):
        rel = path.relative_to(REPO).as_posix()
        if rel in taken:
            continue
        parts = path.relative_to(REPO / "gesture_gym").with_suffix("").parts
        mods, reach = out.setdefault(f"rest-{parts[0] if len(parts) > 1 else 'top'}", ([], []))
        mods.append(rel)
        dotted = ".".join(("gesture_gym", *parts)).removesuffix(".__init__")
        parent, _, name = dotted.rpartition(".")
        reach += [t for t, text in tests.items() if t not in reach
                  and (dotted in text or f"from {parent} import {name}" in text)]
    return out


GROUPS.update(_rest())
MODULES = [m for modules, _ in GROUPS.values() for m in modules]


def tests_for(modules: list[str]) -> list[str]:
    """The tests of every group that holds one of `modules` (all of them for a module in none)."""
    groups = [tests for mods, tests in GROUPS.values() if set(mods) & set(modules)]
    if not groups or any(m not in MODULES for m in modules):
        groups = [tests for _, tests in GROUPS.values()]
    return list(dict.fromkeys(t for tests in groups for t in tests))


def copy_repo(dest: Path) -> None:
    """The tracked files (and uncommitted edits to them) into dest."""
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=REPO,
                           capture_output=True, text=True, check=True).stdout.split("\n")
    for name in filter(None, files):
        src = REPO / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)
    for folder in ("policies", "assets"):  # the install maps them into the package (gesture_gym/resources.py)
        if (dest / folder).is_dir():
            shutil.copytree(dest / folder, dest / "gesture_gym" / folder, dirs_exist_ok=True)


def config(modules: list[str], tests: list[str]) -> str:
    def toml_list(xs: list[str]) -> str:
        return "[" + ", ".join(f'"{x}"' for x in xs) + "]"

    return (f"\n[tool.mutmut]\nsource_paths = {toml_list(modules)}\n"
            f"pytest_add_cli_args_test_selection = {toml_list(tests)}\n"
            f'pytest_add_cli_args = ["-p", "no:cacheprovider", "-q"]\n'
            f'also_copy = ["gesture_gym", "tests", "policies", "assets"]\n')


def _count(text: str) -> int:
    """An argparse type: a whole number of 1 or more."""
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: give a whole number of 1 or more")
    return int(text)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--modules", nargs="+", help="files to mutate (default: every group's)")
    p.add_argument("--group", choices=sorted(GROUPS), action="append",
                   help="mutate this group's modules (may be given again): " + ", ".join(
                       f"{g}: {len(m)} modules" for g, (m, _) in GROUPS.items()))
    p.add_argument("--tests", nargs="+", help="test files that may kill a mutant (default: the tests "
                   "of the modules' groups)")
    p.add_argument("names", nargs="*", help="only these mutants (mutmut's names, e.g. from an earlier run's "
                   "list of survivors); default: all")
    p.add_argument("--jobs", type=_count, default=1, help="mutants tested at once (default 1: the machine "
                   "is shared)")
    p.add_argument("--keep", help="work in this folder and keep it (default: a temporary one); run "
                   "again with the same folder after adding tests and mutmut re-tests only the "
                   "survivors the changed tests reach")
    args = p.parse_args()
    if args.modules is None:
        args.modules = [m for g in (args.group or GROUPS) for m in GROUPS[g][0]]
    elif args.group:
        p.error("give --modules or --group, not both")
    missing = [m for m in args.modules if not (REPO / m).is_file()]
    if missing:
        p.error(f"no such module: {', '.join(missing)}")
    if args.tests is None:
        args.tests = tests_for(args.modules)
    absent = [t for t in args.tests if not (REPO / t).is_file()]
    if absent:
        p.error(f"no such test file: {', '.join(absent)}")
    mutmut = Path(sys.executable).with_name("mutmut")
    if not mutmut.exists():
        sys.stderr.write('mutation: mutmut is not installed: run `.venv/bin/pip install "mutmut==3.*"`\n')
        return 2
    top = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="gesture-gym-mutation-"))
    work = top / "repo"
    work.mkdir(parents=True, exist_ok=True)
    copy_repo(work)  # over an earlier run's copy, if any: mutmut keeps the verdicts of unchanged code
    shared = REPO.parent / "shared"
    for beside in (top / "shared", work / "shared"):  # ../shared of the copy and of mutmut's mutants/
        if shared.is_dir() and not beside.exists():
            beside.symlink_to(shared.resolve())
    with open(work / "pyproject.toml", "a") as f:
        f.write(config(args.modules, args.tests))
    print(f"mutmut over {len(args.modules)} modules in {work} (an hour or more on 2 busy cores)", flush=True)
    start = time.monotonic()
    command = ["nice", "-n", "10", str(mutmut), "run", "--max-children", str(args.jobs), *args.names]
    run = subprocess.run(command, cwd=work, capture_output=True, text=True)
    seconds = time.monotonic() - start
    if run.returncode != 0:
        sys.stderr.write(run.stdout[-3000:] + run.stderr[-3000:])
        return 1
    results = subprocess.run([str(mutmut), "results", "--all", "true"], cwd=work, capture_output=True,
                             text=True).stdout
    status = dict(re.findall(r"^\s+(\S+): (.+)$", results, flags=re.M))
    counts: dict[str, int] = {}
    for s in status.values():
        counts[s] = counts.get(s, 0) + 1
    print(f"{len(status)} mutants of {len(args.modules)} modules in {seconds:.0f} s "
          f"({args.jobs} at once, nice 10): " + ", ".join(f"{n} {s}" for s, n in sorted(counts.items())))
    for name, s in status.items():
        if s in ("survived", "no tests", "suspicious") and (not args.names or name in args.names):
            diff = subprocess.run([str(mutmut), "show", name], cwd=work, capture_output=True,
                                  text=True).stdout
            changed = [line for line in diff.splitlines()
                       if line[:1] in "+-" and not line.startswith(("+++", "---"))]
            print(f"\n{s}: {name}\n  " + "\n  ".join(changed))
    if not args.keep:
        shutil.rmtree(top, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
