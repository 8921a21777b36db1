"""Calibration and fairness of the ratings (#27): simulated students against the ladder and the
delay-trained agents on Pendulum, each match a real versus round of the game (Match, Turn, limits).

    .venv/bin/python bench/ratings.py [--matches 3000] [--warmup 600] [--matched 0.5] [--nearest 1]
                                      [--fair-rounds 200] [--seed 1] [--log MATCHES.json]
                                      [--prior policies/ladder/pendulum-ratings.json]
    .venv/bin/python bench/ratings.py --replay MATCHES.json [--model pl|bt|tm] [--beta B] [--warmup 300]

Students: gesture_gym.agents.simulated at reaction delays 0-300 ms (every 50 ms), each with a steady
and a shaky hand (motor noise 0.15 and 0.3 of the full torque). Agents: ladder levels 1-5, each
also handicapped to see 100, 200 and 300 ms late, and every shipped policy trained under a delay
(policies/pendulum-fair at 50 ms, pendulum-delayMS, and their runs' snapshots: graded strengths),
each at its own delay. Each match is a random student against a random agent or, after the
warm-up, in a --matched share of the matches the agent predicted nearest an even match for that
student (as a class's L plays them: the ratings measured where the rule picks, not only on foregone
matches; --nearest K picks one of the K nearest instead); the model's predicted chance that the
student wins is written down before the round, then both are rated on its outcome (openskill, as
the game rates).

Calibration: the predicted chance against the observed win fraction, in bins of 10 points, over all
matches and over those after the first --warmup (the ratings settled). Fairness: for the steady
student at 100, 200 and 300 ms, the agent matched by the game's rule (predicted nearest 50 %) and
the master (level 5) each play --fair-rounds new rounds against it, with 95 % Wilson intervals.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from openskill.models import BradleyTerryFull, PlackettLuce, ThurstoneMostellerFull

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from gesture_gym.agents.simulated import SimulatedPlayer, Style  # noqa: E402
from gesture_gym.game.contest import Contest, contest_opponent, delay_pool, reset_agent  # noqa: E402
from gesture_gym.game.controllers import Decision  # noqa: E402
from gesture_gym.game.match import Match, MatchConfig  # noqa: E402
from gesture_gym.game.ratings import (  # noqa: E402
    Competitor,
    RatedMatch,
    Rating,
    nearest_even,
    updated,
    win_chance,
)
from gesture_gym.play.rated import HANDICAPS_MS  # noqa: E402

ENV = "pendulum"
DT = 0.05  # Pendulum's step in s
MODELS = {"pl": PlackettLuce, "bt": BradleyTerryFull, "tm": ThurstoneMostellerFull}
DELAYS = (0, 50, 100, 150, 200, 250, 300)
NOISES = (0.15, 0.3)
FAIR_DELAYS = (100, 200, 300)
BIN_MIN = 20
TOLERANCE = 0.10


def play(student: SimulatedPlayer, act, seed: int) -> float:
    """One versus round of the game from `seed`: 1 if the student wins, 0 if the agent does, 1/2 a draw."""
    match = Match(MatchConfig(env=ENV, mode="versus", rounds=1, seed=seed), {"p1": "student"})
    reset_agent(act)
    student.reset()
    turn = match.start(act, 0.0, None)
    lane = next(lane for lane in turn.lanes if lane.plan.owner == "p1")
    for k in range(turn.total_steps):
        a = student(lane.arena.obs)
        turn.use("p1", Decision(a, float(a[0]) / student.max_torque, "tracked", True))
        turn.advance(k * turn.dt)
    match.finish(turn)
    turn.close()
    winner = match.outcome().winner
    return 0.5 if winner is None else float(winner == "p1")


def agents() -> dict[str, tuple[Competitor, object]]:
    """The ladder's levels, each also seeing HANDICAPS_MS late, and the delay-trained agents, as the
    game loads them (`--agent-level N --agent-delay MS`, `--policy FILE --agent-delay MS`)."""
    out = {}
    for level in range(1, 6):
        for ms in HANDICAPS_MS:
            opp, _ = contest_opponent(ENV, Contest(level, ms))
            out[f"level {level}" + (f" @ {ms} ms" if ms else "")] = (replace(opp.who, prior=None), opp.act)
    for steps, path, _ in delay_pool(ENV):  # each delay-trained run's kept policy and snapshots
        ms = steps * DT * 1000
        opp, _ = contest_opponent(ENV, Contest(None, ms), str(path))
        out[f"{path.stem} ({ms:.0f} ms)"] = (replace(opp.who, prior=None), opp.act)  # rated from nothing here
    return out


def student_id(ms: float, noise: float) -> Competitor:
    name = f"student {ms:.0f} ms, noise {noise:g}"
    return Competitor(f"player:{name}", name, "player")


def rate(ratings: dict[str, Rating], me: Competitor, them: Competitor, seen: float) -> float:
    """Rate one match of `me` (the student) and `them` in `ratings`, in place; the chance that `me`
    wins as predicted before it."""
    mine = ratings.get(me.id) or Rating(ENV, me.id, me.label, me.kind)
    theirs = ratings.get(them.id) or Rating(ENV, them.id, them.label, them.kind)
    chance = win_chance(mine, theirs)
    rank = (0, 0) if seen == 0.5 else (0, 1) if seen else (1, 0)
    match = RatedMatch(ENV, "versus", ((me,), (them,)), rank)
    for r in updated(match, {mine.id: mine, theirs.id: theirs}, 0.0):
        ratings[r.id] = r
    return chance


def predicted(log: list[tuple[Competitor, Competitor, float]]
              ) -> tuple[list[tuple[float, float]], dict[str, Rating]]:
    """Each match's predicted chance that the student wins (written before it is rated) beside the
    outcome, rating the matches in order from nothing; and the ratings at the end."""
    ratings: dict[str, Rating] = {}
    return [(rate(ratings, me, them, seen), seen) for me, them, seen in log], ratings


def season(students: dict, pool: dict, args: argparse.Namespace
           ) -> tuple[list[tuple[Competitor, Competitor, float]], list[tuple[float, float]], dict[str, Rating]]:
    """--matches matches, rated as they are played: a random student each, against a random agent or,
    after the warm-up, in a --matched share of them the agent predicted nearest an even match for it
    (the game's L), or one of the --nearest K nearest. The log, the (prediction, outcome) rows, the
    ratings."""
    rng = np.random.default_rng(args.seed)
    keys, names = list(students), list(pool)
    by_id = {c.id: name for name, (c, _) in pool.items()}
    ratings: dict[str, Rating] = {}
    log, rows = [], []
    for n in range(args.matches):
        ms, nz = keys[rng.integers(len(keys))]
        name = names[rng.integers(len(names))]
        me = student_id(ms, nz)
        if n >= args.warmup and args.matched and rng.random() < args.matched and me.id in ratings:
            near = sorted((abs(win_chance(ratings[i], ratings[me.id]) - 0.5), i) for i in by_id if i in ratings)
            near = near[:args.nearest]  # one: the game's own pick (no draw, so --nearest 1 replays it)
            name = by_id[near[rng.integers(len(near)) if len(near) > 1 else 0][1]] if near else name
        seen = play(students[(ms, nz)], pool[name][1], 10_000 + n)
        log.append((me, pool[name][0], seen))
        rows.append((rate(ratings, me, pool[name][0], seen), seen))
    return log, rows, ratings


def wilson(wins: float, n: int, z: float = 1.96) -> tuple[float, float]:
    """The 95 % Wilson score interval of a win fraction over `n` rounds (draws count a half)."""
    p = wins / n
    mid, half = (p + z * z / (2 * n)), z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (mid - half) / (1 + z * z / n), (mid + half) / (1 + z * z / n)


def fairness(students: dict, pool: dict, ratings: dict[str, Rating], rounds: int) -> None:
    """For the steady student at FAIR_DELAYS, the agent the game's rule matches (among the levels,
    their handicaps and the delay-trained agents) and the master each play `rounds` new rounds."""
    print(f"\nfairness: {rounds} new rounds each (seeds from 50000); 95 % Wilson intervals")
    print("| student | matched agent | predicted it wins | it won (95 % interval) | the master won "
          "(95 % interval) | 35-65 % / > 90 % |\n|---|---|---|---|---|---|")
    agent_ratings = {c.id: key for key, (c, _) in pool.items() if c.id in ratings}
    master_act = pool["level 5"][1]  # the master as the ladder ships it, seeing at once
    for ms in FAIR_DELAYS:
        me = student_id(ms, NOISES[0])
        found = nearest_even(ratings[me.id], [ratings[i] for i in agent_ratings]) if me.id in ratings else None
        if found is None:
            print(f"| {me.label} | not rated: play more --matches | | | | |")
            continue
        chosen, chance = found
        name = agent_ratings[chosen.id]
        student = students[(ms, NOISES[0])]
        won = sum(1 - play(student, pool[name][1], 50_000 + k) for k in range(rounds))
        master = sum(1 - play(student, master_act, 50_000 + k) for k in range(rounds))
        (lo, hi), (mlo, mhi) = wilson(won, rounds), wilson(master, rounds)
        sure = "met" if lo >= 0.35 and hi <= 0.65 else "in range, interval not inside" \
            if 0.35 <= won / rounds <= 0.65 else "NOT met"
        print(f"| {me.label} | {name} | {100 * chance:.0f} % | {100 * won / rounds:.1f} % ({100 * lo:.0f}-"
              f"{100 * hi:.0f} %) | {100 * master / rounds:.1f} % ({100 * mlo:.0f}-{100 * mhi:.0f} %) | "
              f"{sure} / {'met' if mlo > 0.9 else 'NOT met'} |")


def calibration(rows: list[tuple[float, float]], title: str) -> bool:
    """Print the bins; True when every bin with BIN_MIN or more matches is within TOLERANCE."""
    print(f"\n{title}: {len(rows)} matches")
    print("| predicted (student wins) | matches | mean predicted | observed | off by |")
    print("|---|---|---|---|---|")
    pred = np.array([p for p, _ in rows])
    seen = np.array([o for _, o in rows])
    ok = True
    for lo in np.arange(0.0, 1.0, 0.1):
        inside = (pred >= lo) & ((pred < lo + 0.1) | (lo >= 0.9))
        n = int(inside.sum())
        if not n:
            continue
        off = float(seen[inside].mean() - pred[inside].mean())
        counted = n >= BIN_MIN
        ok &= not counted or abs(off) <= TOLERANCE
        mark = "" if not counted else " ok" if abs(off) <= TOLERANCE else " OUT"
        print(f"| {lo:.1f}-{lo + 0.1:.1f} | {n} | {pred[inside].mean():.3f} | {seen[inside].mean():.3f} | "
              f"{100 * off:+.1f} pp{mark} |")
    print(f"every bin with >= {BIN_MIN} matches within {100 * TOLERANCE:.0f} pp: {'yes' if ok else 'NO'}")
    return ok


def replay(args: argparse.Namespace) -> None:
    """Rate a saved log again with another model: its calibration, nothing played."""
    import gesture_gym.game.ratings as rating_model

    rows = json.loads(args.replay.read_text())
    log = [(Competitor(a, al, "player"), Competitor(b, bl, "agent"), float(x)) for a, al, b, bl, x in rows]
    rating_model.MODEL = MODELS[args.model](**({} if args.beta is None else {"beta": args.beta}))
    print(f"bench/ratings.py --replay {args.replay.name} --model {args.model} --beta {args.beta}: "
          f"{len(log)} matches")
    rated, _ = predicted(log)
    calibration(rated, "calibration, every match (ratings from nothing)")
    calibration(rated[args.warmup:], f"calibration, after the first {args.warmup} matches")


def settings(args: argparse.Namespace) -> str:
    """The command line this run's figures come from."""
    return (f"bench/ratings.py --matches {args.matches} --warmup {args.warmup} --matched {args.matched:g} "
            f"--nearest {args.nearest} --fair-rounds {args.fair_rounds} --seed {args.seed}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--matches", type=int, default=3000)
    ap.add_argument("--warmup", type=int, default=600, help="matches before the settled calibration")
    ap.add_argument("--matched", type=float, default=0.5, metavar="SHARE",
                    help="after the warm-up, this share of the matches against the agent the game's rule "
                         "matches to the student (0: every opponent at random)")
    ap.add_argument("--nearest", type=int, default=1, metavar="K",
                    help="a matched match's agent: one of the K predicted nearest an even match "
                         "(1: the nearest)")
    ap.add_argument("--fair-rounds", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--log", type=Path, default=None, metavar="JSON", help="write the matches played here")
    ap.add_argument("--replay", type=Path, default=None, metavar="JSON",
                    help="rate a --log of matches again instead of playing (with --model, --beta)")
    ap.add_argument("--model", choices=sorted(MODELS), default="pl",
                    help="with --replay: openskill's Plackett-Luce (the game's), Bradley-Terry, "
                         "Thurstone-Mosteller")
    ap.add_argument("--beta", type=float, default=None,
                    help="with --replay: the model's beta (default its own)")
    ap.add_argument("--prior", type=Path, default=None, metavar="JSON",
                    help="write the agents' ratings here (policies/ladder/pendulum-ratings.json: the game's "
                         "starting ratings for them)")
    args = ap.parse_args()
    if args.matches < 1 or not 0 <= args.warmup < args.matches or args.fair_rounds < 1 \
            or not 0 <= args.matched <= 1 or args.nearest < 1:
        sys.exit("bench/ratings.py: --matches >= 1, 0 <= --warmup < --matches, 0 <= --matched <= 1, "
                 "--nearest >= 1, --fair-rounds >= 1")
    if args.replay is not None:
        replay(args)
        return
    t0 = time.perf_counter()
    pool = agents()
    students = {(ms, nz): SimulatedPlayer(ms, seed=args.seed * 1000 + i, style=Style(noise=nz))
                for i, (ms, nz) in enumerate((ms, nz) for ms in DELAYS for nz in NOISES)}
    log, rows, ratings = season(students, pool, args)
    if args.log is not None:
        args.log.write_text(json.dumps([[a.id, a.label, b.id, b.label, x] for a, b, x in log]))
    print(f"{settings(args)}: {len(students)} students, {len(pool)} agents")
    print("\n| competitor | rating (mu - 3 sigma) | mu | sigma | matches |\n|---|---|---|---|---|")
    for r in sorted(ratings.values(), key=lambda r: -r.ordinal):
        print(f"| {r.label} | {r.ordinal:.1f} | {r.mu:.1f} | {r.sigma:.2f} | {r.matches} |")
    if args.prior is not None:
        from gesture_gym.atomic import write_json

        where = args.prior.resolve()
        shown = where.relative_to(REPO) if where.is_relative_to(REPO) else where.name
        command = f"{settings(args)} --prior {shown}"
        mine = {c.id for c, _ in pool.values()}
        write_json(args.prior, {"env": ENV, "made_by": command, "model": "openskill PlackettLuce (defaults)",
                                "ratings": [{"id": r.id, "label": r.label, "mu": round(r.mu, 4),
                                             "sigma": round(r.sigma, 4), "matches": r.matches}
                                            for r in sorted(ratings.values(), key=lambda r: r.id)
                                            if r.id in mine]})
    calibration(rows, "calibration, every match (ratings from nothing)")
    calibration(rows[args.warmup:], f"calibration, after the first {args.warmup} matches")

    fairness(students, pool, ratings, args.fair_rounds)
    print(f"\n{time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
