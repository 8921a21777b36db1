"""`gesture-gym league`: rank agent files (ours, SB3, CleanRL) on the same seeded starts, headless."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from gesture_gym.agents import formats
from gesture_gym.commands.checks import COUNT, SEED
from gesture_gym.envs import ENVS
from gesture_gym.errors import printable


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "league", help="rank agent files (ours, SB3 zips, CleanRL saves) on the same starts, headless",
        description="Every agent plays episodes from reset(seed=SEED+i) in lockstep; on each episode "
                    "each pair is a match (1 point for the higher return, 1/2 each for a tie). A folder gives "
                    "the agent files in it and in its subfolders (policies/ includes policies/ladder/). "
                    "Standings go to the scoreboard and the day's session (`gesture-gym report`).")
    p.add_argument("agents", nargs="+", metavar="FILE_OR_DIR",
                   help=f"agent files, or folders of them ({formats.suffix_text()})")
    p.add_argument("--env", default="pendulum", help=f"one of {', '.join(ENVS)} (default pendulum)")
    p.add_argument("--episodes", type=COUNT, default=20, help="episodes per agent (default 20)")
    p.add_argument("--seed", type=SEED, default=1000, help="first seed (default 1000)")
    p.add_argument("--name", dest="names", action="append", default=[], metavar="NAME",
                   help="names for the files in order (default: each file's name)")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--out", type=Path, default=None, metavar="JSON", help="also write the results here")
    p.add_argument("--scoreboard", default=None, metavar="FILE",
                   help="the scoreboard database (default: scoreboard.sqlite3 in the data folder)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gesture_gym.atomic import write_json
    from gesture_gym.envs import get_spec
    from gesture_gym.errors import UserError
    from gesture_gym.game import journal
    from gesture_gym.game.league import agent_files, load_entrants, refused_lines, run_league
    from gesture_gym.game.ratings import agent, each_alone
    from gesture_gym.game.scoreboard import Scoreboard
    from gesture_gym.outputs import agent_inputs, check_output

    if args.episodes < 1:
        raise UserError("--episodes must be at least 1")
    env = get_spec(args.env).name
    unread: list[tuple[str, str]] = []
    files = agent_files(args.agents, unread)
    for f, why in unread:
        sys.stderr.write(f"gesture-gym league: skipped {printable(f)}: {why}\n")
    check_output(args.out, "--out", [*agent_inputs(files), args.scoreboard])
    entrants, refused = load_entrants(files, env, args.names)
    for line in refused_lines(refused):
        sys.stderr.write(f"gesture-gym league: skipped {printable(line)}\n")
    result = run_league(entrants, env, args.episodes, args.seed, refused)
    for f, reason in result.refused[len(refused):]:
        sys.stderr.write(f"gesture-gym league: {printable(f)}: {printable(reason)}\n")
    out = result.to_dict()
    paths = {e.name: e.path for e in entrants}
    rated = each_alone(env, "league", [(agent(paths[s["name"]], s["name"]), s["rank"] - 1)
                                       for s in out["standings"]])
    board = Scoreboard(args.scoreboard)
    try:
        after = board.add_league([{**s, "league": result.created, "env": env, "episodes": args.episodes,
                                   "seed": args.seed, "agent": s["label"]} for s in out["standings"]], rated)
    finally:
        board.close()
    out["ratings"] = [{"name": r.label, "id": r.id, "mu": round(r.mu, 3), "sigma": round(r.sigma, 3),
                       "rating": round(r.ordinal, 3), "matches": r.matches} for r in after]
    by_id = {r.id: r.ordinal for r in after}
    rating_of = {s["name"]: by_id.get(agent(paths[s["name"]], s["name"]).id) for s in out["standings"]}
    out["session_file"] = str(journal.record("league", out, result.created))
    if args.out is not None:
        write_json(args.out, out)
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(table(out, rating_of))
    return 0


def table(out: dict, ratings: dict[str, float | None] | None = None) -> str:
    """The standings as text, one agent a line (with its rating after this league, where given), and
    what points, wins and the rating mean."""
    from gesture_gym.game.league import POINTS, WINS

    ratings = ratings or {}
    lines = [f"league on {out['env']}: {len(out['standings'])} agents, {out['episodes']} episodes "
             f"(seeds {out['seeds'][0]}-{out['seeds'][1]}), {out['seconds']:.1f} s",
             f"{'#':>3} {'agent':<24} {'kind':<12} {'points':>7} {'wins':>5} {'mean':>9} {'std':>7} "
             f"{'rating':>7}"]
    for s in out["standings"]:
        rating = ratings.get(s["name"])
        lines.append(f"{s['rank']:>3} {printable(s['name'])[:24]:<24} {printable(s['label'])[:12]:<12} "
                     f"{s['points']:>7.1f} "
                     f"{s['wins']:>5} {s['mean']:>9.1f} {s['std']:>7.1f} "
                     f"{'' if rating is None else f'{rating:.1f}':>7}")
    lines += [f"    {POINTS}", f"    {WINS}"]
    if ratings:
        lines.append(f"    rating: mu - 3 sigma on {out['env']} after this league "
                     f"(`gesture-gym ratings --env {out['env']}`)")
    if out["refused"]:
        lines.append(f"skipped {len(out['refused'])} file(s) that could not play (see above)")
    return "\n".join(lines)
