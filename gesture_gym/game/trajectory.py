"""What each player did in a round, as plot data: time series in physical units per env family.

Pendulum: angle from upright (degrees) and torque (N·m); CartPole: pole angle (degrees), cart
position (m) and force (N); CSTR: reactor T, its setpoint and the coolant Tc (K). Pure: plain arrays
in, plain lists out, written as JSON (the plot's data) and CSV (one row a step a player).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gesture_gym import envs
from gesture_gym.atomic import write_bytes, write_json
from gesture_gym.game import families


def family_of(env_name: str) -> str | None:
    """The name of the env's family if it has a plot ('pendulum', 'cartpole', 'cstr'), else None."""
    rules = families.of_env(env_name)
    return rules.name if rules.axes else None


def physical(family: str, obs: np.ndarray, actions: np.ndarray, discrete: bool = False
             ) -> dict[str, list[float]]:
    """The named series of a family from rows of observations and actions (one row a step);
    `discrete`: the env takes a choice (CartPole-v1's push left/right) rather than a value."""
    o = np.asarray(obs, np.float64).reshape(len(obs), -1)
    a = np.asarray(actions, np.float64).reshape(len(actions), -1)
    out = families.get(family).series(o, a, discrete)
    return {k: [round(float(v), 5) for v in vals] for k, vals in out.items()}


@dataclass
class PlayerTrack:
    """One player's steps: the time, the observation acted on, the action sent, the episode."""

    player: str
    t: list[float] = field(default_factory=list)
    obs: list[list[float]] = field(default_factory=list)
    action: list[list[float]] = field(default_factory=list)
    episode: list[int] = field(default_factory=list)

    def add(self, t: float, obs: np.ndarray, action: Any, episode: int = 0) -> None:
        self.t.append(round(float(t), 6))
        self.obs.append([float(v) for v in np.ravel(obs)])
        self.action.append([float(v) for v in np.ravel(np.asarray(action, np.float64))])
        self.episode.append(int(episode))

    def __len__(self) -> int:
        return len(self.t)


def plot_data(env_name: str, tracks: list[PlayerTrack], title: str = "") -> dict[str, Any]:
    """The plot's data: env, family, panels and each player's series (JSON-ready)."""
    rules = families.of_env(env_name)
    if not rules.axes:
        raise ValueError(f"no trajectory plot for {env_name}")
    discrete = envs.get_spec(env_name).discrete
    players = []
    for tr in tracks:
        series = physical(rules.name, np.array(tr.obs), np.array(tr.action), discrete) if len(tr) else {
            s: [] for ax in rules.axes for s in ax.series}
        series.update(rules.extra_series(tr.obs))
        players.append({"player": tr.player, "steps": len(tr), "t": list(tr.t),
                        "episode": list(tr.episode), "series": series,
                        "obs": [list(o) for o in tr.obs]})
    return {"env": env_name, "family": rules.name, "title": title,
            "axes": [_axis(a) for a in rules.axes], "players": players}


def _axis(a: families.Axis) -> dict[str, Any]:
    out = {"label": a.label, "unit": a.unit, "series": list(a.series),
           "range": list(a.range) if a.range else None}
    if a.wraps:
        out["wraps"] = True
    return out


def write_plot_data(data: dict[str, Any], json_path: str | Path, csv_path: str | Path) -> None:
    """The plot's data as JSON, and as CSV with one row a step a player (both atomic)."""
    write_json(json_path, data)
    names = sorted({k for p in data["players"] for k in p["series"]})
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["player", "step", "t", "episode", *names])
    for p in data["players"]:
        for k in range(p["steps"]):
            w.writerow([p["player"], k, p["t"][k], p["episode"][k],
                        *(p["series"].get(n, [math.nan] * p["steps"])[k] for n in names)])
    write_bytes(csv_path, buf.getvalue().encode())



def tracks_from_turn(turn: dict[str, Any]) -> list[PlayerTrack]:
    """Each lane's track from a turn's report: per step its time, the observation acted on
    ("obs"), the action sent and the episode. (Stepping the env again from the recorded actions
    would not do: open loop, an upright pendulum drifts off within a second.)"""
    tracks = []
    for lane in turn["lanes"]:
        track = PlayerTrack(lane["owner"])
        for step in lane["steps"]:
            if "obs" not in step:
                raise ValueError("this report's steps carry no observations: plot a newer one")
            track.add(step["t"], np.asarray(step["obs"]), step["action"], step["episode"])
        tracks.append(track)
    return tracks
