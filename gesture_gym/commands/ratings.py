"""`gesture-gym ratings`: one rating for hands and agents, per env, from the scoreboard."""

from __future__ import annotations

import argparse
import json

from gesture_gym.envs import ENVS


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "ratings", help="the ratings of players and agents per env (openskill), from the scoreboard",
        description="Every player (by typed name) and every agent (by its file's content) has a rating "
                    "per env, updated after every rated match (turns, versus, disturb, league). The "
                    "rating shown is mu - 3 sigma of openskill's Plackett-Luce model: it grows as "
                    "matches make the model sure.")
    p.add_argument("--env", default=None, help=f"one of {', '.join(ENVS)} (default: every env rated)")
    p.add_argument("--player", default=None, metavar="NAME",
                   help="also the predicted chance of each agent on the env to beat NAME")
    p.add_argument("--json", action="store_true", help="print the ratings as JSON")
    p.add_argument("--scoreboard", default=None, metavar="FILE",
                   help="the scoreboard database (default: scoreboard.sqlite3 in the data folder)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gesture_gym.envs import get_spec
    from gesture_gym.errors import UserError
    from gesture_gym.game.ratings import read_table, win_chance
    from gesture_gym.game.scoreboard import FILE_NAME, clean_name
    from gesture_gym.paths import data_dir

    env = get_spec(args.env).name if args.env is not None else None
    path = args.scoreboard if args.scoreboard is not None else data_dir() / FILE_NAME
    table = read_table(path, env)
    rows = [{"env": r.env, "name": r.label, "kind": r.kind, "rating": round(r.ordinal, 2),
             "mu": round(r.mu, 3), "sigma": round(r.sigma, 3), "matches": r.matches, "id": r.id}
            for r in table]
    if args.player is not None:
        if env is None:
            raise UserError("--player needs --env: a rating is per env")
        name = clean_name(args.player, "")
        me = next((r for r in table if r.kind == "player" and r.label == name), None)
        if me is None:
            have = sorted(r.label for r in table if r.kind == "player")
            raise UserError(f"no player called {args.player!r} has a rating on {env}: "
                            + (f"rated players are {', '.join(have)}" if have else "nobody has one yet"))
        for row, r in zip(rows, table, strict=True):
            if r.kind == "agent":
                row["beats_player"] = round(win_chance(r, me), 3)
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print(text_table(rows, args.player))
    return 0


def text_table(rows: list[dict], player: str | None = None) -> str:
    """The ratings as text, by env, best first."""
    if not rows:
        return "no rated matches yet: play turns, versus, disturb or a league, then look again"
    lines = []
    for env in dict.fromkeys(r["env"] for r in rows):
        lines.append(f"ratings on {env} (shown: mu - 3 sigma)")
        head = f"{'#':>3} {'name':<32} {'kind':<6} {'rating':>7} {'mu':>7} {'sigma':>6} {'matches':>7}"
        lines.append(head + (f"  beats {player[:12]}" if player else ""))
        for i, r in enumerate(x for x in rows if x["env"] == env):
            chance = f"  {100 * r['beats_player']:>5.0f} %" if "beats_player" in r else ""
            lines.append(f"{i + 1:>3} {r['name'][:32]:<32} {r['kind']:<6} {r['rating']:>7.2f} {r['mu']:>7.2f} "
                         f"{r['sigma']:>6.2f} {r['matches']:>7}{chance}")
    return "\n".join(lines)
