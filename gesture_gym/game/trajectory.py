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

from gesture_gym.atomic import write_bytes, write_json


@dataclass(frozen=True)
class Axis:
    """One panel of the plot: the series drawn on it (name -> unit) and a label."""

    label: str
    unit: str
    series: tuple[str, ...]
    range: tuple[float, float] | None = None  # always shown (e.g. the whole circle, the limits)


# per family: the panels, top to bottom
AXES = {
    "pendulum": (Axis("angle from upright", "deg", ("angle",), (-180.0, 180.0)),
                 Axis("torque", "N·m", ("torque",), (-2.0, 2.0))),
    "cartpole": (Axis("pole angle", "deg", ("angle",), (-12.0, 12.0)),
                 Axis("cart position", "m", ("position",), (-2.4, 2.4)),
                 Axis("force", "N", ("force",), (-10.0, 10.0))),
    "cstr": (Axis("reactor temperature (white: setpoint)", "K", ("T", "setpoint")),
             Axis("coolant Tc", "K", ("Tc",), (250.0, 350.0))),
}


def family_of(env_name: str) -> str | None:
    """'pendulum', 'cartpole', 'cstr' or None (no plot for the env)."""
    for fam in AXES:
        if env_name.startswith(fam) and env_name != "cartpole-discrete":
            return fam
    return "cartpole" if env_name == "cartpole-discrete" else None


def physical(family: str, obs: np.ndarray, actions: np.ndarray, discrete: bool = False
             ) -> dict[str, list[float]]:
    """The named series of a family from rows of observations and actions (one row a step);
    `discrete`: CartPole-v1's push left/right (0/1) rather than a force in [-1, 1]."""
    o = np.asarray(obs, np.float64).reshape(len(obs), -1)
    a = np.asarray(actions, np.float64).reshape(len(actions), -1)
    if family == "pendulum":
        out = {"angle": np.degrees(np.arctan2(o[:, 1], o[:, 0])), "torque": a[:, 0]}
    elif family == "cartpole":
        force = (2.0 * a[:, 0] - 1.0) * 10.0 if discrete else a[:, 0] * 10.0
        out = {"angle": np.degrees(o[:, 2]), "position": o[:, 0], "force": force}
    elif family == "cstr":
        out = {"T": 350.0 + 50.0 * o[:, 1], "setpoint": 350.0 + 50.0 * o[:, 2],
               "Tc": 300.0 + 50.0 * a[:, 0]}
    else:
        raise ValueError(f"no plot for env family {family!r}")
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
    fam = family_of(env_name)
    if fam is None:
        raise ValueError(f"no trajectory plot for {env_name}")
    players = []
    for tr in tracks:
        series = physical(fam, np.array(tr.obs), np.array(tr.action),
                          env_name == "cartpole-discrete") if len(tr) else {
            s: [] for ax in AXES[fam] for s in ax.series}
        players.append({"player": tr.player, "steps": len(tr), "t": list(tr.t),
                        "episode": list(tr.episode), "series": series,
                        "obs": [list(o) for o in tr.obs]})
        if fam == "pendulum" and len(tr):
            players[-1]["series"]["speed"] = [round(o[2], 5) for o in tr.obs]
    return {"env": env_name, "family": fam, "title": title,
            "axes": [{"label": a.label, "unit": a.unit, "series": list(a.series),
                      "range": list(a.range) if a.range else None} for a in AXES[fam]],
            "players": players}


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
