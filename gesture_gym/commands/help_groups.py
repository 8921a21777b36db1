"""A command's flags under headings in its --help, the common ones first, whoever added them.

The flags are moved into argparse argument groups after they are all added, by their option
strings: a parser that generates its flags (from a config dataclass) keeps its groups."""

from __future__ import annotations

import argparse
from collections.abc import Sequence


def _place(action: argparse.Action, flags: Sequence[str]) -> int | None:
    """Where `flags` names one of the action's option strings, or a prefix ending in '*' ('--polish*')."""
    for i, f in enumerate(flags):
        if f in action.option_strings or (f.endswith("*") and
                                          any(o.startswith(f[:-1]) for o in action.option_strings)):
            return i
    return None


def group_flags(parser: argparse.ArgumentParser, groups: Sequence[tuple[str, Sequence[str]]],
                rest: str) -> None:
    """Put each option under the first of `groups` (title, flags) that names it, the others under `rest`,
    in that order, -h first; a group lists its flags in the order named, `rest` in the parser's."""
    options = [a for a in parser._actions if a.option_strings and not isinstance(a, argparse._HelpAction)]
    for g in parser._action_groups:
        g._group_actions[:] = [a for a in g._group_actions if a not in options]
    new = [parser.add_argument_group(title) for title, _ in groups]
    tail = parser.add_argument_group(rest)
    placed: list[list[tuple[int, argparse.Action]]] = [[] for _ in groups]
    for action in options:
        where = next(((g, i) for g, (_, flags) in enumerate(groups)
                      if (i := _place(action, flags)) is not None), None)
        if where is None:
            tail._group_actions.append(action)
        else:
            placed[where[0]].append((where[1], action))
    for group, actions in zip(new, placed, strict=True):
        group._group_actions[:] = [a for _, a in sorted(actions, key=lambda p: p[0])]
    parser._action_groups[:] = [g for g in parser._action_groups if g._group_actions]
