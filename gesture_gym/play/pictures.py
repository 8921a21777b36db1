"""Each round's pictures for the results screen and beside the results JSON: the players'
trajectories (gesture_gym.ui.round_plots) and, on Pendulum, the phase portrait over the agent's value map."""

from __future__ import annotations

from pathlib import Path

import pygame

from gesture_gym.game.trajectory import write_plot_data
from gesture_gym.play.session import Session
from gesture_gym.ui.round_plots import phase_surface, save_round_pictures, trajectory_surface


def round_stem(results: str | Path, r: int) -> Path:
    """out.json -> out-round1 (the pictures' and their data's common stem)."""
    p = Path(results)
    return p.with_name(f"{p.stem}-round{r}")


def named(s: Session, data: dict) -> dict:
    """Round plot data with each player's name: the typed one, the agent's (with its ladder level)."""
    players = [{**p, "name": s.player_label(p["player"])} for p in data["players"]]
    return {**data, "players": players}


def save_round(s: Session, r: int, results: str | Path) -> dict[str, Path]:
    """Write round r's plot data (JSON, CSV) and pictures (PNG) beside `results`."""
    data = named(s, s.rounds.plots[r])
    stem = round_stem(results, r)
    write_plot_data(data, stem.with_name(f"{stem.name}.json"), stem.with_name(f"{stem.name}.csv"))
    model = s.value_map()
    return save_round_pictures(stem, data, model[2] if model else None)


def save_kept_round(s: Session, r: int) -> None:
    """Round r's plots beside the results JSON (RESULTS-roundR.png, -phase.png, .json, .csv), if the
    run keeps results and the round has plot data."""
    if s.opts.results and r in s.rounds.plots:
        save_round(s, r, s.opts.results)


class RoundPictures:
    """The pictures of the last finished round (the results screen's), each drawn at the size it is
    shown, its labels at the size asked for, and kept; `page` is the one P shows full size."""

    def __init__(self) -> None:
        self._key: tuple | None = None
        self._drawn: dict[tuple, pygame.Surface] = {}
        self.page = 0

    def count(self, s: Session) -> int:
        """How many pictures the last round has (0: none)."""
        return (1 + (s.value_map() is not None)) if s.rounds.plots else 0

    def of(self, s: Session) -> list[pygame.Surface]:
        """Each picture at its saved size (1200x800, 1200x640)."""
        return [self.drawn(s, k) for k in range(self.count(s))]

    def drawn(self, s: Session, k: int, size: tuple[int, int] | None = None,
              text_size: int | None = None) -> pygame.Surface:
        """Picture `k` (0: the trajectories, 1: the phase portrait) at `size`, labels at `text_size`."""
        r = max(s.rounds.plots)
        match = (id(s.match), r, tuple(sorted(s.match.names.items())))  # typed names redraw them
        if match != self._key:
            self._key, self._drawn, self.page = match, {}, 0
        size = size or ((1200, 800) if k == 0 else (1200, 640))
        key = (k, tuple(size), text_size)
        if key not in self._drawn:
            data = named(s, s.rounds.plots[r])
            if k == 0:
                self._drawn[key] = trajectory_surface(data, size, text_size)
            else:
                self._drawn[key] = phase_surface(s.value_map()[2], data, size, text_size=text_size)
        return self._drawn[key]
