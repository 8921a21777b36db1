"""`gesture-gym settings [NAME on|off]`: the settings kept in the data folder, shown or set."""

from __future__ import annotations

import argparse

from gesture_gym import kept_settings
from gesture_gym.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    names = ", ".join(kept_settings.SETTINGS)
    p = sub.add_parser(
        "settings", help="keep a setting for every run (classroom on, landmarks-only on)",
        description="Show the settings kept in the data folder, or set one: `gesture-gym settings "
                    "classroom on` once, and every `play` is for the projector until `... classroom off`; "
                    "`... landmarks-only on`, and record, replay and play keep no picture of a student "
                    f"(a flag still overrides each for one run). The settings: {names}.",
    )
    p.add_argument("name", nargs="?", metavar="NAME", help=f"the setting ({names})")
    p.add_argument("value", nargs="?", metavar="on|off", help="keep it on or off")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.name is not None and args.value is None:
        raise UserError(f"say on or off: `gesture-gym settings {args.name} on`")
    now = kept_settings.kept() if args.name is None else kept_settings.keep(args.name, args.value)
    width = max(map(len, now)) + 2
    for name, on in now.items():
        print(f"{name:<{width}}{'on' if on else 'off':<5}{kept_settings.SETTINGS[name]}")
    print(f"kept in {kept_settings.path()}")
    return 0
