"""The sentences on screen: headlines and outcomes (each score's family words its figures), notes."""

from __future__ import annotations

from dataclasses import replace

NO_CAMERA_NOTE = "No camera found\nSteer with the arrow keys\nor hold the mouse button\nand move left / right"


def headline(score) -> tuple[str, str]:
    """A score's big figure and what it is: '73' 'score / 100', '4.2 s' 'longest balance', a return."""
    return score.rules.headline(score)


def headline_text(scores) -> str:
    """Several scores' headlines in a line: '73 score / 100, 12 score / 100'."""
    return ", ".join(" ".join(headline(s)) for s in scores.values())


def score_rows(s, headline: bool = True) -> list[tuple[str, str]]:
    """Label / value rows for a score panel (without the headline figure if not `headline`)."""
    return s.rules.rows(s, headline)


def margin(a, b) -> str:
    """How much better `a` did than `b`, in the unit a class reads ('by 312 points', 'by 2.4 s')."""
    return a.rules.margin(a, b)


def score_summary(s) -> str:
    """One player's whole match in a line: 'score 73 / 100, upright 6.1 s'."""
    return s.rules.summary(s)


def outcome_headline(out, names: dict[str, str], players: int = 1) -> str:
    """The results screen's headline: 'Agent wins 2-0 in rounds', 'Ada wins by 12 points (...)'; every
    figure per round, as the results table and the scoreboard give them."""
    if out.decided == "nothing":
        return "No rounds played"
    if out.decided == "alone":
        owner, = out.totals
        return f"{names.get(owner, owner)}: {score_summary(per_round(out, owner))}"
    if out.decided == "draw":
        return "A draw"
    if out.decided == "disturb":
        agent = out.totals["agent"]
        if out.winner == "humans":
            knocks = agent.rules.knocks(agent)
            people = " + ".join(names[h] for h in ("p1", "p2")[:players])
            return f"{people} wins: knocked the agent over {knocks} times"
        return f"Agent wins: {agent.rules.upright_word} {agent.upright_s:.1f} of {agent.seconds:.1f} s"
    who = names.get(out.winner, out.winner)
    if out.decided == "rounds":
        won = out.rounds_won
        return f"{who} wins {won.get(out.winner, 0)}-{won.get(out.runner_up, 0)} in rounds"
    return f"{who} wins {margin(per_round(out, out.winner), per_round(out, out.runner_up))}"


def per_round(out, owner: str):
    """`owner`'s match figures per round, as the results table and the scoreboard give them: the totals
    over the rounds played, each counter divided by their number (a 0-100 score is unchanged)."""
    total, n = out.totals[owner], max(1, out.rounds_played)
    if n == 1:
        return total
    return replace(total, ret=total.ret / n, steps=total.steps / n, upright_steps=total.upright_steps / n,
                   falls=total.falls / n, knockdowns=total.knockdowns / n, best_streak=total.best_streak / n,
                   sums={k: v / n for k, v in total.sums.items()})


def outcome_lines(out, names: dict[str, str]) -> list[str]:
    """The lines under it: the margin over all rounds, per round (when rounds decided), then each owner's
    figures per round: the same numbers as the results table's."""
    lines = [f"{names.get(o, o)}: " + ", ".join(f"{k.lower()} {v}" for k, v in score_rows(per_round(out, o)))
             for o in out.totals]
    if out.decided == "rounds":
        gap = margin(per_round(out, out.winner), per_round(out, out.runner_up))
        lines.insert(0, f"Over all rounds, per round: {gap}")
    return lines
