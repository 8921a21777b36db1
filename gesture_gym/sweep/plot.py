"""The sweep's figure: per setting, the mean over seeds of the learning curve (each run's 10-episode
moving average) with a band of one standard deviation, written atomically as a PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gesture_gym.atomic import atomic_path
from gesture_gym.sweep.results import RunResult


def curves_by_setting(results: list[RunResult]) -> dict[str, np.ndarray]:
    """setting -> (seeds, episodes) array of moving averages, cut to the shortest run."""
    by: dict[str, list[tuple[float, ...]]] = {}
    for r in results:
        by.setdefault(r.run.setting, []).append(r.moving)
    return {s: np.array([c[: min(map(len, cs))] for c in cs]) for s, cs in by.items()}


def warm() -> None:
    """Import matplotlib for the figure ahead of the summary (its import is most of the summary's
    seconds): called on a spare core once the sweep's last runs are under way."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot


def save_plot(path: Path, results: list[RunResult], title: str, target: float | None = None) -> None:
    """Mean curve and +/- one std band per setting; a dashed line at the competence target."""
    warm()
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 5.2), dpi=110)
    for setting, arr in curves_by_setting(results).items():
        x = np.arange(1, arr.shape[1] + 1)
        mean, std = arr.mean(axis=0), arr.std(axis=0)
        (line,) = ax.plot(x, mean, lw=1.8, label=f"{setting or 'default'} ({arr.shape[0]} seeds)")
        ax.fill_between(x, mean - std, mean + std, color=line.get_color(), alpha=0.18, lw=0)
    if target is not None:
        ax.axhline(target, color="0.3", ls="--", lw=1, label=f"competence target {target:g}")
    ax.set_xlabel("episode")
    ax.set_ylabel("return (10-episode moving average)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
