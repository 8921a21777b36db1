"""The command line's help is written for a teacher: commands in the order of a lesson, every key of
the window in `play --help`, `train`'s flags under headings with the common ones first."""

from __future__ import annotations

import argparse
import re

import pygame
import pytest

from gesture_gym.cli import COMMANDS, STAGES, main
from gesture_gym.commands.help_groups import group_flags
from gesture_gym.play.inputs import KEY_COMMANDS
from gesture_gym.ui.keys import HELP_KEYS


def _help(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main([*argv, "--help"]) == 0
    return capsys.readouterr().out


def test_top_level_help_lists_the_commands_in_the_order_of_a_lesson(capsys: pytest.CaptureFixture[str]) -> None:
    out = _help([], capsys)
    assert "subcommand" not in out and "module" not in out  # no developer docstring
    listed = re.findall(r"^    (\w+)\s{2,}\S", out, re.M)
    assert listed == list(COMMANDS) and sorted(listed) == sorted(set(listed))
    assert listed.index("play") < listed.index("report") < listed.index("train")
    headings = [h for h in re.findall(r"^  (\S.*):$", out, re.M)]
    assert headings == [stage for stage, _ in STAGES][: len(headings)] and len(headings) == len(STAGES)
    assert out.index("commands:") < out.index("options:")


def _key_labels() -> set[str]:
    labels = set()
    for keys, _ in HELP_KEYS:
        for part in re.split(r" / | or |\+", keys):
            labels.add(part.strip().lower())
    return labels


NAMES = {"escape": "esc", "return": "enter", "keypad enter": "enter", "backspace": "backspace"}


def test_every_key_of_the_window_is_in_play_help_and_the_overlay(capsys: pytest.CaptureFixture[str]) -> None:
    out = _help(["play"], capsys)
    labels = _key_labels()
    for key in KEY_COMMANDS:
        name = NAMES.get(pygame.key.name(key), pygame.key.name(key))
        assert name in labels or name in out.lower(), f"{name} is missing from the key table"
    for letter in "TLVPMHCRS":
        assert re.search(rf"^  {letter}\b", out, re.M) or re.search(rf"^  \S.* / {letter}\b|^  {letter} /",
                                                                  out, re.M), letter
    for keys, what in HELP_KEYS:
        assert f"{keys}" in out and what in out


def test_train_help_puts_the_common_flags_first(capsys: pytest.CaptureFixture[str]) -> None:
    out = _help(["train"], capsys)
    sections = re.split(r"\n\n(?=\S[^\n]*:\n)", out.split("options:\n", 1)[1])
    first = sections[1]
    assert first.startswith("the common flags:")
    for flag in ("--env", "--episodes", "--until-competent", "--budget", "--out"):
        assert re.search(rf"^  {flag}\b", first, re.M), flag
    assert first.index("--until-competent") < first.index("--seed")
    flags = re.findall(r"^  (--[\w-]+)", out, re.M)
    assert len(flags) == len(set(flags)) > 40  # each flag once, none lost
    assert "--hidden" in sections[-1] and "--polish-sigma" in "".join(sections[2:-1])


def test_grouping_keeps_a_flag_it_does_not_know_under_the_rest() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--generated-later", type=int)
    p.add_argument("--env")
    p.add_argument("--polish-lr")
    group_flags(p, [("common", ["--env"]), ("polish", ["--polish*"])], "more")
    titles = {g.title: [a.dest for a in g._group_actions] for g in p._action_groups}
    assert titles["common"] == ["env"] and titles["polish"] == ["polish_lr"]
    assert titles["more"] == ["generated_later"]
    assert p.parse_args(["--generated-later", "3", "--env", "x"]).generated_later == 3
