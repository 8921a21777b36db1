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
    """The pictures of the last finished round, drawn once and kept (the results screen's)."""

    def __init__(self) -> None:
        self._key: tuple | None = None
        self.surfaces: list[pygame.Surface] = []

    def of(self, s: Session) -> list[pygame.Surface]:
        if not s.rounds.plots:
            return []
        r = max(s.rounds.plots)
        key = (id(s.match), r, tuple(sorted(s.match.names.items())))
        if key != self._key:
            data = named(s, s.rounds.plots[r])
            model = s.value_map()
            self.surfaces = [trajectory_surface(data)]
            if model is not None:
                self.surfaces.append(phase_surface(model[2], data))
            self._key = key
        return self.surfaces
