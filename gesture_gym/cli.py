"""The `gesture-gym` command: each subcommand is a module in gesture_gym/commands/."""

from __future__ import annotations

import argparse
import errno
import importlib
import os
import signal
import sys
import threading
import time
from collections.abc import Sequence

from gesture_gym import __version__
from gesture_gym.errors import UserError, printable

LAUNCHED = time.monotonic()  # the command's start: `play` counts its first frame from here

# Each module in gesture_gym/commands/ defines `add_parser(subparsers)` and `run(args) -> int`.
# In the order a teacher meets them: getting ready, the lesson, after it, then the agents' workshop.
STAGES = (
    ("before class", ("model", "cameras", "doctor", "settings", "demo", "record")),
    ("in class", ("play", "class")),
    ("after class", ("report", "league", "ratings", "dataset")),
    ("agents: train your own, check them, rank them",
     ("train", "eval", "ladder", "sweep", "replay", "clone")),
)
COMMANDS = tuple(name for _, names in STAGES for name in names)
MODULES = {"class": "classroom"}  # a command whose module cannot bear its name (`class` is a keyword)
DESCRIPTION = ("Steer a Gymnasium env with your hand in front of a webcam (or the keys and the mouse)\n"
               "and race an agent trained by this app. Most lessons need only `gesture-gym play`.")
EPILOG = ("Start with `gesture-gym demo` (no camera needed), then `gesture-gym play`.\n"
          "`gesture-gym COMMAND --help` tells more of each command.")


class _Parser(argparse.ArgumentParser):
    """argparse whose errors are one line with a hint, not a usage dump."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {printable(message)} (see `{self.prog} --help`)\n")
        raise SystemExit(2)


class _StagesFormatter(argparse.RawDescriptionHelpFormatter):
    """The command list under the headings of STAGES, each command with its one-line help."""

    def _format_action(self, action: argparse.Action) -> str:
        if not isinstance(action, argparse._SubParsersAction):
            return super()._format_action(action)
        helps = {a.dest: a.help for a in action._choices_actions}
        width = max(len(n) for n in helps) + 4
        lines = []
        for stage, names in STAGES:
            lines.append(f"  {stage}:")
            lines += [f"    {name:<{width}}{helps[name]}" for name in names]
        return "\n".join(lines) + "\n"


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="gesture-gym", description=DESCRIPTION, epilog=EPILOG,
                     formatter_class=_StagesFormatter)
    parser.add_argument("--version", action="version", version=f"gesture-gym {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser, title="commands")
    for name in COMMANDS:
        module = importlib.import_module(f"gesture_gym.commands.{MODULES.get(name, name)}")
        module.add_parser(sub)
    parser._action_groups.insert(0, parser._action_groups.pop())  # the commands before the options
    return parser


_signals: list[int] = []  # SIGTERMs received: the exit status says which signal stopped us


def _on_sigterm(signum: int, frame: object) -> None:
    """SIGTERM does what Ctrl-C does now (a command may hold SIGINT for a graceful stop)."""
    _signals.append(signum)
    handler = signal.getsignal(signal.SIGINT)
    if callable(handler):
        handler(signal.SIGINT, frame)
    else:
        raise KeyboardInterrupt


def install_signal_handlers() -> None:
    """Route SIGTERM through the SIGINT handler; keep SDL from taking the signals over."""
    os.environ.setdefault("SDL_NO_SIGNAL_HANDLERS", "1")  # else SDL turns SIGTERM into a quit event
    if threading.current_thread() is threading.main_thread():  # a sweep's Ray worker runs us off it
        signal.signal(signal.SIGTERM, _on_sigterm)


_HINTS = {errno.ENOSPC: "free some disk space and run it again",
          errno.EDQUOT: "free some disk space and run it again",
          errno.EACCES: "check the permissions or choose another path",
          errno.EPERM: "check the permissions or choose another path",
          errno.EROFS: "the file system is read-only: choose another path"}


def os_error_line(exc: OSError) -> str:
    """An OSError as one line: what failed, on which path, and what to do."""
    where = f" {exc.filename}" if exc.filename is not None else ""
    what = exc.strerror or str(exc) or exc.__class__.__name__
    return f"{what}:{where}: {_HINTS.get(exc.errno or 0, 'check the path and try again')}"


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a flag refused (one line, exit 2)
        return exc.code if isinstance(exc.code, int) else 2
    if args.command is None:
        parser.print_help()
        return 2
    install_signal_handlers()
    try:
        code = int(args.run(args) or 0)
    except UserError as exc:
        sys.stderr.write(f"gesture-gym {args.command}: error: {printable(exc)}\n")
        return exc.exit_code
    except KeyboardInterrupt:
        sys.stderr.write(f"gesture-gym {args.command}: interrupted"
                         f"{' (SIGTERM)' if _signals else ''}\n")
        return 143 if _signals else 130
    except OSError as exc:
        sys.stderr.write(f"gesture-gym {args.command}: error: {printable(os_error_line(exc))}\n")
        return 2
    return 143 if _signals and code == 130 else code
