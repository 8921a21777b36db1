"""The sentences and figures on screen, from plain numbers: headlines, notes, an env's goal."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

NO_CAMERA_NOTE = "No camera found\nSteer with the arrow keys\nor hold the mouse button\nand move left / right"
PRESET_NOTES = {
    "cartpole-gentle": "gentle physics: pole 3 m, g 4.9, track 7.2 m, falls at 24 deg",
    "pendulum-gentle": "gentle physics: g 4.0 instead of 9.81",
}
GOALS = {"pendulum": "Swing it up, keep it upright", "cartpole": "Keep the pole from falling",
         "cstr": "Hold the reactor on its setpoint", "mountaincar": "Rock the car up to the flag",
         "acrobot": "Swing the tip above the line", "lunarlander": "Land softly between the flags",
         "bipedalwalker": "Walk as far as you can", "hvac": "Keep the class comfortable, cheaply"}
HAND_TIPS = {  # how a hand drives, per mapping (a two-axis mapping: steering; lifting)
    "roll": "Turn your hand like a knob", "position": "Move your hand left and right",
    "height": "Raise and lower your hand", "openness": "Open and close your hand",
    "roll+height": "Lean your hand to steer; raise it to lift",
    "roll+openness": "Lean your hand to steer; open it to lift",
    "position+height": "Move your hand: left / right steers, up lifts",
}


def headline(score) -> tuple[str, str]:
    """A score's big figure and what it is: '73' 'score / 100', '4.2 s' 'longest balance', a return."""
    if score.kind == "pendulum":
        return f"{score.normalised:.0f}", "score / 100"
    if score.kind == "cartpole":
        return f"{score.upright_s:.1f} s", "longest balance"
    if score.kind == "hvac":
        return f"{-score.ret:.2f}", "cost + K·h (low wins)"
    return f"{score.ret:.1f}", "return"


def headline_text(scores) -> str:
    """Several scores' headlines in a line: '73 score / 100, 12 score / 100'."""
    return ", ".join(" ".join(headline(s)) for s in scores.values())


def score_rows(s, headline: bool = True) -> list[tuple[str, str]]:
    """Label / value rows for a score panel (without the headline figure if not `headline`)."""
    ret = ("Return", f"{s.ret:.0f}" if abs(s.ret) >= 100 else f"{s.ret:.1f}")
    if s.kind == "pendulum":
        rows = [ret, ("Upright", f"{s.upright_s:.1f} s")]
        if headline:
            rows.append(("Score", f"{s.normalised:.0f} / 100"))
    elif s.kind == "cartpole":
        rows = [("Longest", f"{s.upright_s:.1f} s")] if headline else []
        rows += [("Falls", str(s.falls)), ("Now up", f"{s.streak * s.dt:.1f} s")]
    elif s.kind == "hvac":
        rows = [("Discomfort", f"{s.discomfort_kh:.1f} K·h"), ("Energy", f"{s.energy_kwh:.1f} kWh"),
                ("Cost", f"{s.cost:.2f}")]
        if headline:
            rows.append(("Total", f"{-s.ret:.2f}"))
    else:
        rows = [ret]
    return rows


def _by(gap: float, digits: int, unit: str = "", one: str | None = None) -> str:
    """'by 2.4 s'; a gap that shows as zero at this precision reads 'by less than 0.1 s'."""
    shown = f"{gap:.{digits}f}"
    if gap > 0 and float(shown) == 0:
        return f"by less than {10.0 ** -digits:.{digits}f}{unit if one is None else one}"
    return f"by {shown}{unit}"


def margin(a, b) -> str:
    """How much better `a` did than `b`, in the unit a class reads ('by 312 points', 'by 2.4 s')."""
    if a.kind == "pendulum":
        gap = _by(abs(a.normalised - b.normalised), 0, " points", " point")
        return f"{gap} ({a.ret:.0f} vs {b.ret:.0f})"
    if a.kind == "cartpole":
        gap = _by(abs(a.upright_s - b.upright_s), 1, " s of balance")
        return f"{gap} ({a.upright_s:.1f} vs {b.upright_s:.1f} s)"
    if a.kind == "hvac":
        return (f"{_by(abs(a.ret - b.ret), 2)} ({a.discomfort_kh:.2f} vs {b.discomfort_kh:.2f} K·h, "
                f"{a.energy_kwh:.1f} vs {b.energy_kwh:.1f} kWh)")
    return f"{_by(abs(a.ret - b.ret), 1)} ({a.ret:.1f} vs {b.ret:.1f})"


def score_summary(s) -> str:
    """One player's whole match in a line: 'score 73 / 100, upright 6.1 s'."""
    if s.kind == "pendulum":
        return f"score {s.normalised:.0f} / 100, upright {s.upright_s:.1f} s"
    if s.kind == "cartpole":
        return f"longest balance {s.upright_s:.1f} of {s.seconds:.1f} s, {s.falls} falls"
    if s.kind == "hvac":
        return f"{s.discomfort_kh:.2f} K·h too hot or cold, {s.energy_kwh:.2f} kWh, cost {s.cost:.2f}"
    return f"return {s.ret:.1f}"


def outcome_headline(out, names: dict[str, str], players: int = 1) -> str:
    """The results screen's headline: 'Agent wins 2-0 in rounds', 'Ada wins by 12 points (...)'."""
    if out.decided == "nothing":
        return "No rounds played"
    if out.decided == "alone":
        (owner, s), = out.totals.items()
        return f"{names.get(owner, owner)}: {score_summary(s)}"
    if out.decided == "draw":
        return "A draw"
    if out.decided == "disturb":
        agent = out.totals["agent"]
        if out.winner == "humans":
            knocks = agent.falls if agent.kind == "cartpole" else agent.knockdowns
            people = " + ".join(names[h] for h in ("p1", "p2")[:players])
            return f"{people} wins: knocked the agent over {knocks} times"
        upright = "balanced" if agent.kind == "cartpole" else "upright"
        return f"Agent wins: {upright} {agent.upright_s:.1f} of {agent.seconds:.1f} s"
    who = names.get(out.winner, out.winner)
    if out.decided == "rounds":
        won = out.rounds_won
        return f"{who} wins {won.get(out.winner, 0)}-{won.get(out.runner_up, 0)} in rounds"
    return f"{who} wins {margin(out.totals[out.winner], out.totals[out.runner_up])}"


def outcome_lines(out, names: dict[str, str]) -> list[str]:
    """The lines under it: the margin over all rounds (when rounds decided), then each owner's totals."""
    lines = [f"{names.get(o, o)}: " + ", ".join(f"{k.lower()} {v}" for k, v in score_rows(s))
             for o, s in out.totals.items()]
    if out.decided == "rounds":
        lines.insert(0, f"Over all rounds: {margin(out.totals[out.winner], out.totals[out.runner_up])}")
    return lines


def _mean(scores, key) -> float:
    return sum(key(s) for s in scores) / len(scores)


@dataclass(frozen=True)
class Figures:
    """How one score family reads on the results table and the scoreboard."""

    columns: tuple[str, ...]  # the results table's figure columns
    cells: Callable[[list], list[str]]  # one player's rounds -> those figures
    board_column: str  # the scoreboard's figure column
    board: Callable[[float], str]  # a scoreboard entry's figure
    agent: Callable[[object, int], str]  # the agent's total over n rounds, for comparison


def _ret(scores) -> str:
    return f"{_mean(scores, lambda s: s.ret):.0f}"


def _up(scores) -> str:
    return f"{_mean(scores, lambda s: s.upright_s):.1f} s"


FIGURES = {
    "pendulum": Figures(("Score", "Upright", "Return"),
                        lambda sc: [f"{_mean(sc, lambda s: s.normalised):.0f}", _up(sc), _ret(sc)],
                        "Score", lambda v: f"{v:.0f}", lambda a, n: f"{a.normalised:.0f} / 100"),
    "cartpole": Figures(("Longest balance", "Falls", "Return"),
                        lambda sc: [_up(sc), str(sum(s.falls for s in sc)), _ret(sc)],
                        "Longest", lambda v: f"{v:.1f} s", lambda a, n: f"{a.upright_s / n:.1f} s"),
    "hvac": Figures(("Discomfort", "Energy", "Cost", "Total"),
                    lambda sc: [f"{_mean(sc, lambda s: s.discomfort_kh):.2f} K·h",
                                f"{_mean(sc, lambda s: s.energy_kwh):.2f} kWh",
                                f"{_mean(sc, lambda s: s.cost):.2f}", f"{-_mean(sc, lambda s: s.ret):.2f}"],
                    "Total", lambda v: f"{-v:.2f}", lambda a, n: f"{-a.ret / n:.2f} cost + K·h"),
    "other": Figures(("Return",), lambda sc: [_ret(sc)],
                     "Longest", lambda v: f"{v:.1f} s", lambda a, n: f"{a.ret / n:.0f}"),
}
