"""The `gesture-gym` command: parses arguments and hands each subcommand to its module."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from app import __version__
from app.errors import UserError

# Each module in app/commands/ defines `add_parser(subparsers)` and `run(args) -> int`.
COMMANDS = ("play", "replay", "demo", "train", "eval", "sweep", "model", "cameras", "record", "ladder",
            "league")


class _Parser(argparse.ArgumentParser):
    """argparse whose errors are one line with a hint, not a usage dump."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="gesture-gym", description=__doc__)
    parser.add_argument("--version", action="version", version=f"gesture-gym {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        module = importlib.import_module(f"app.commands.{name}")
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(args.run(args) or 0)
    except UserError as exc:
        sys.stderr.write(f"gesture-gym {args.command}: error: {exc}\n")
        return exc.exit_code
    except KeyboardInterrupt:
        sys.stderr.write(f"gesture-gym {args.command}: interrupted\n")
        return 130
