"""`gesture-gym cameras`: not built yet."""

from __future__ import annotations

import argparse

from app.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("cameras", help="(not built yet)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    raise UserError("`cameras` is not built yet")
