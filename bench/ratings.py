"""Calibration and fairness of the ratings (#27): simulated students against the ladder and the
delay-trained agents on Pendulum, each match a real versus round of the game (Match, Turn, limits).

    .venv/bin/python bench/ratings.py [--matches 1200] [--warmup 300] [--fair-rounds 40] [--seed 1]
                                      [--log MATCHES.json] [--prior policies/ladder/pendulum-ratings.json]
    .venv/bin/python bench/ratings.py --replay MATCHES.json [--model pl|bt|tm] [--beta B] [--warmup 300]

Students: gesture_gym.agents.simulated at reaction delays 0-300 ms (every 50 ms), each with a steady
and a shaky hand (motor noise 0.15 and 0.3 of the full torque). Agents: ladder levels 1-5, each
also handicapped to see 100, 200 and 300 ms late, and every shipped policy trained under a delay
(policies/pendulum-fair at 50 ms, pendulum-delayMS, and their runs' snapshots: graded strengths),
each at its own delay. Each match
pairs a random student with a random agent; the model's predicted chance that the student wins is
written down before the round, then both are rated on its outcome (openskill, as the game rates).

Calibration: the predicted chance against the observed win fraction, in bins of 10 points, over all
matches and over those after the first --warmup (the ratings settled). Fairness: for the steady
student at 100, 200 and 300 ms, the agent matched by the game's rule (predicted nearest 50 %) and
the master (level 5) each play --fair-rounds new rounds against it.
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


def predicted(log: list[tuple[Competitor, Competitor, float]]
              ) -> tuple[list[tuple[float, float]], dict[str, Rating]]:
    """Each match's predicted chance that the student wins (written before it is rated) beside the
    outcome, rating the matches in order from nothing; and the ratings at the end."""
    ratings: dict[str, Rating] = {}
    rows = []
    for me, them, seen in log:
        mine = ratings.get(me.id) or Rating(ENV, me.id, me.label, me.kind)
        theirs = ratings.get(them.id) or Rating(ENV, them.id, them.label, them.kind)
        rows.append((win_chance(mine, theirs), seen))
        rank = (0, 0) if seen == 0.5 else (0, 1) if seen else (1, 0)
        for r in updated(RatedMatch(ENV, "versus", ((me,), (them,)), rank), ratings, 0.0):
            ratings[r.id] = r
    return rows, ratings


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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--matches", type=int, default=1200)
    ap.add_argument("--warmup", type=int, default=300, help="matches before the settled calibration")
    ap.add_argument("--fair-rounds", type=int, default=40)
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
    if args.matches < 1 or not 0 <= args.warmup < args.matches or args.fair_rounds < 1:
        sys.exit("bench/ratings.py: --matches >= 1, 0 <= --warmup < --matches, --fair-rounds >= 1")
    if args.replay is not None:
        replay(args)
        return
    t0 = time.perf_counter()
    rng = np.random.default_rng(args.seed)
    pool = agents()
    students = {(ms, nz): SimulatedPlayer(ms, seed=args.seed * 1000 + i, style=Style(noise=nz))
                for i, (ms, nz) in enumerate((ms, nz) for ms in DELAYS for nz in NOISES)}
    log: list[tuple[Competitor, Competitor, float]] = []  # (student, agent, 1 if the student won)
    keys, names = list(students), list(pool)
    for n in range(args.matches):
        ms, nz = keys[rng.integers(len(keys))]
        name = names[rng.integers(len(names))]
        seen = play(students[(ms, nz)], pool[name][1], 10_000 + n)
        log.append((student_id(ms, nz), pool[name][0], seen))
    if args.log is not None:
        args.log.write_text(json.dumps([[a.id, a.label, b.id, b.label, x] for a, b, x in log]))
    rows, ratings = predicted(log)
    print(f"bench/ratings.py --matches {args.matches} --warmup {args.warmup} --fair-rounds "
          f"{args.fair_rounds} --seed {args.seed}: {len(students)} students, {len(pool)} agents")
    print("\n| competitor | rating (mu - 3 sigma) | mu | sigma | matches |\n|---|---|---|---|---|")
    for r in sorted(ratings.values(), key=lambda r: -r.ordinal):
        print(f"| {r.label} | {r.ordinal:.1f} | {r.mu:.1f} | {r.sigma:.2f} | {r.matches} |")
    if args.prior is not None:
        from gesture_gym.atomic import write_json

        where = args.prior.resolve()
        shown = where.relative_to(REPO) if where.is_relative_to(REPO) else where.name
        command = (f"bench/ratings.py --matches {args.matches} --warmup {args.warmup} --fair-rounds "
                   f"{args.fair_rounds} --seed {args.seed} --prior {shown}")
        mine = {c.id for c, _ in pool.values()}
        write_json(args.prior, {"env": ENV, "made_by": command, "model": "openskill PlackettLuce (defaults)",
                                "ratings": [{"id": r.id, "label": r.label, "mu": round(r.mu, 4),
                                             "sigma": round(r.sigma, 4), "matches": r.matches}
                                            for r in sorted(ratings.values(), key=lambda r: r.id)
                                            if r.id in mine]})
    calibration(rows, "calibration, every match (ratings from nothing)")
    calibration(rows[args.warmup:], f"calibration, after the first {args.warmup} matches")

    print(f"\nfairness: {args.fair_rounds} new rounds each (seeds from 50000)")
    print("| student | matched agent | predicted it wins | it won | the master won |\n|---|---|---|---|---|")
    # the game's rule: the ladder's levels (at once or handicapped) and the delay-trained agents,
    # nearest an even match
    agent_ratings = {c.id: key for key, (c, _) in pool.items() if c.id in ratings}
    master_act = pool["level 5"][1]  # the master as the ladder ships it, seeing at once
    for ms in FAIR_DELAYS:
        me = student_id(ms, NOISES[0])
        found = nearest_even(ratings[me.id], [ratings[i] for i in agent_ratings])
        if found is None:
            continue
        chosen, chance = found
        name = agent_ratings[chosen.id]
        student = students[(ms, NOISES[0])]
        won = [1 - play(student, pool[name][1], 50_000 + k) for k in range(args.fair_rounds)]
        master = [1 - play(student, master_act, 50_000 + k) for k in range(args.fair_rounds)]
        print(f"| {me.label} | {name} | {100 * chance:.0f} % | {100 * np.mean(won):.0f} % | "
              f"{100 * np.mean(master):.0f} % |")
    print(f"\n{time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
