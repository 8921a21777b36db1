"""`gesture-gym class`: the class server; students' browsers join with a code and send landmarks."""

from __future__ import annotations

import argparse
import os
import socket
import sys
from pathlib import Path

from gesture_gym.envs import ENVS
from gesture_gym.errors import UserError, install_hint

DEFAULT_PORT = 8765


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "class", help="a class server: every student plays from their own browser, the projector shows all",
        description="Serves the student page (camera and hand tracking in the browser; only landmarks "
                    "are sent, never a picture) and the teacher's page (every lane, the leaderboard, the "
                    "round controls) on this machine's network address. Each student's lane is a versus "
                    "round against the agent, played and scored on the server.")
    p.add_argument("--env", default="pendulum", help=f"one of {', '.join(ENVS)} (default pendulum)")
    p.add_argument("--host", default=None,
                   help="the address to serve on (default: this machine's address on the room's network)")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"the port (default {DEFAULT_PORT})")
    p.add_argument("--seconds", type=float, default=None, help="a round's length (default: the env's)")
    p.add_argument("--policy", default=None, metavar="FILE", help="the agent (default: the shipped one)")
    p.add_argument("--code", default=None, help="the join code (default: a new one)")
    p.add_argument("--https", action="store_true",
                   help="serve HTTPS with a self-signed certificate made for this address (browsers open a "
                        "camera only on https:// or localhost; each student accepts the certificate once)")
    p.add_argument("--certfile", type=Path, default=None, metavar="PEM",
                   help="serve HTTPS with this certificate (browsers open a camera only on https:// or "
                        "localhost), with --keyfile")
    p.add_argument("--keyfile", type=Path, default=None, metavar="PEM", help="the certificate's private key")
    p.add_argument("--out", type=Path, default=Path("out/class"),
                   help="where every finished round is kept (class-rounds.json; default out/class)")
    p.set_defaults(run=run)


def lan_address() -> str:
    """This machine's address on its network (the one a route out would use), else loopback."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect(("10.255.255.255", 1))  # no packet is sent: it only picks the interface
            return s.getsockname()[0]
        except OSError:
            return "127.0.0.1"


def _checked_host(args: argparse.Namespace) -> str:
    """The address to serve on, once every setting is checked (one-line UserErrors), and the
    certificate for --https made."""
    from gesture_gym.outputs import check_output

    if not 1 <= args.port <= 65535:
        raise UserError(f"--port must be 1 to 65535, not {args.port}")
    if args.seconds is not None and not 1.0 <= args.seconds <= 600.0:
        raise UserError(f"--seconds must be between 1 and 600, not {args.seconds}")
    if args.code is not None and not (args.code.isalnum() and 3 <= len(args.code) <= 12):
        raise UserError("--code must be 3 to 12 letters or digits")
    if (args.certfile is None) != (args.keyfile is None):
        raise UserError("--certfile and --keyfile go together: give both, or neither")
    for given in (args.certfile, args.keyfile):
        if given is not None and not given.is_file():
            raise UserError(f"{given} is not a file: give the certificate's PEM files")
    check_output(args.out / "class-rounds.json", "--out", [], folder_made=True)
    args.out.mkdir(parents=True, exist_ok=True)
    host = args.host or lan_address()
    try:
        with socket.create_server((host, args.port)):
            pass
    except OSError as exc:
        why = os.strerror(exc.errno) if exc.errno else str(exc)
        raise UserError(f"cannot serve on {host}:{args.port} ({why}): choose another --port or --host"
                        ) from None
    if args.https and args.certfile is None:
        from gesture_gym.classroom.tls import self_signed

        args.certfile, args.keyfile = self_signed(host)
    return host


def run(args: argparse.Namespace) -> int:
    try:
        import uvicorn

        from gesture_gym.classroom.app import ClassServer
    except ImportError:
        raise UserError(f"the class server needs its extra: {install_hint('class')}") from None
    import torch

    from gesture_gym.classroom.room import Room
    from gesture_gym.game.scoreboard import Scoreboard

    host = _checked_host(args)
    board = Scoreboard()  # the desktop game's own: the ratings and `gesture-gym report` read it
    room = Room(args.env, args.seconds, policy=args.policy, out=args.out,
                code=args.code.upper() if args.code else None, board=board)
    url = f"{'https' if args.certfile else 'http'}://{host}:{args.port}"
    server = ClassServer(room, join_url=f"{url}/?code={room.code}")
    warning = ("Each browser warns once that the certificate is self-signed: choose Advanced, then go on "
               "to the address\n" if args.https else "")
    sys.stdout.write(f"Join code: {room.code}\nStudents open: {url}/\n{warning}"
                     f"Teacher's page: {url}/teacher?key={server.teacher_key}\n"
                     f"Rounds are kept in {args.out / 'class-rounds.json'} and on the scoreboard "
                     f"{board.path}\n")
    sys.stdout.flush()
    torch.set_num_threads(1)  # one lane's agent step is a small MLP: threads would only contend
    uvicorn.run(server.app, host=host, port=args.port, log_level="warning", ws_max_size=65536,
                ws_per_message_deflate=False,  # hand frames are small: compressing them costs more
                ssl_certfile=args.certfile, ssl_keyfile=args.keyfile)
    return 0
