"""HVAC's rules: a day's discomfort (K·h), electricity (kWh) and its cost, from the env's info; the
return is minus discomfort and cost, so higher is better as everywhere."""

from __future__ import annotations

from typing import Any

from gesture_gym.game.families.base import Family, Figures, by, mean

SUMS = ("discomfort_kh", "energy_kwh", "cost")


class HVAC(Family):
    """Scored by its return; the panel and the tables read the bill."""

    name = "hvac"
    goal = "Keep the class comfortable, cheaply"
    round_seconds = 28.8  # a day
    info_sums = SUMS
    lead_unit = "cost + K·h"  # the return is minus both: the lead and the margin are in them
    figures = Figures(("Discomfort", "Energy", "Cost", "Total"),
                      lambda sc: [f"{mean(sc, lambda s: s.sums['discomfort_kh']):.2f} K·h",
                                  f"{mean(sc, lambda s: s.sums['energy_kwh']):.2f} kWh",
                                  f"{mean(sc, lambda s: s.sums['cost']):.2f}",
                                  f"{-mean(sc, lambda s: s.ret):.2f}"],
                      "Total", lambda v: f"{-v:.2f}", lambda a, n: f"{-a.ret / n:.2f} cost + K·h")

    def board_score(self, score: Any) -> float:
        return score.ret

    def extra(self, score: Any) -> dict[str, float]:
        return {k: round(score.sums[k], 6) for k in SUMS}

    def headline(self, score: Any) -> tuple[str, str]:
        return f"{-score.ret:.2f}", "cost + K·h (low wins)"

    def rows(self, s: Any, headline: bool = True) -> list[tuple[str, str]]:
        rows = [("Discomfort", f"{s.sums['discomfort_kh']:.1f} K·h"),
                ("Energy", f"{s.sums['energy_kwh']:.1f} kWh"), ("Cost", f"{s.sums['cost']:.2f}")]
        if headline:
            rows.append(("Total", f"{-s.ret:.2f}"))
        return rows

    def margin(self, a: Any, b: Any) -> str:
        gap = by(abs(a.ret - b.ret), 2, " " + self.lead_unit)
        return (f"{gap} ({a.sums['discomfort_kh']:.2f} vs {b.sums['discomfort_kh']:.2f} K·h, "
                f"{a.sums['energy_kwh']:.1f} vs {b.sums['energy_kwh']:.1f} kWh)")

    def summary(self, s: Any) -> str:
        return (f"{s.sums['discomfort_kh']:.2f} K·h too hot or cold, {s.sums['energy_kwh']:.2f} kWh, "
                f"cost {s.sums['cost']:.2f}")
