"""The class clone on the shipped clips' dataset (#28): held-out action error against a constant action,
and its return beside the humans' own.

    .venv/bin/python bench/clone.py [--seeds 3] [--splits 5] [--best 1.0] [--no-shared]

Replays each clip (assets/: the demo clip, the two ground-truth clips; and ../shared/media's clips of
hands where that folder is there, a copy of a clip already taken left out; Pendulum, roll mapping) once
with MediaPipe keeping its landmarks, then replays the landmarks from `--seeds` env seeds into one
dataset (in a temporary data folder); prints per clip the torque's mean and spread, its correlation with
the angular velocity, and how far apart its episodes from env seeds 0 and 200 are (0 and 100 beside);
then runs `gesture-gym clone` on it for `--splits` split seeds and prints each run's held-out clips
(whole players are held out), the network and epoch count its grouped cross-validation chose, its
held-out RMSE (N m) and the constant action's on the same episodes, the returns of the clone and of the
humans from the humans' own starts and lengths, the fit's seconds, and the mean over the splits.
"""

from __future__ import annotations

import argparse
import hashlib
import io
import json
import os
import sys
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="env seeds each clip is replayed from")
    ap.add_argument("--splits", type=int, default=5, help="split seeds of the clone (0: the dataset only)")
    ap.add_argument("--best", type=float, default=1.0, help="clone --best SHARE")
    ap.add_argument("--no-shared", action="store_true", help="the three shipped clips only")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench-clone-") as tmp:
        os.environ["GESTURE_GYM_DATA"] = tmp
        return _bench(args, tmp)


def _bench(args: argparse.Namespace, tmp: str) -> int:
    from gesture_gym.cli import main as cli
    from gesture_gym.replay.run import ReplayOptions, run_replay

    clips = _clips(not args.no_shared)
    for clip in clips:
        marks = Path(tmp) / f"{clip.stem}.npz"
        run_replay(ReplayOptions(video=str(clip), out=f"{tmp}/r", write_video=False, keep_landmarks=str(marks),
                                 progress=False))
        for seed in range(args.seeds):
            with redirect_stderr(io.StringIO()):
                run_replay(ReplayOptions(video=str(marks), out=f"{tmp}/r", write_video=False, seed=100 * seed,
                                         dataset="shipped", player=clip.stem, progress=False))
    from gesture_gym.datasets import store

    info = store.info("shipped")
    print(f"dataset: {info.episodes} episodes, {info.steps} steps of {info.env} ({len(clips)} clips x "
          f"{args.seeds} seeds)")
    _describe(store.episodes("shipped"))
    print(f"{'split':>5} {'held-out clips':<52} {'chosen':>16} {'clone RMSE':>10} {'const RMSE':>10} "
          f"{'clone ret':>9} {'human ret':>9} {'eval (100)':>10} {'fit s':>6}")
    rows = []
    for split in range(args.splits):
        out = Path(tmp) / f"clone{split}.pt"
        with redirect_stdout(io.StringIO()):
            assert cli(["clone", "--dataset", "shipped", "--env", "pendulum", "--seed", str(split),
                        "--best", str(args.best), "--out", str(out)]) == 0
        m = json.loads(out.with_suffix(".json").read_text())
        c = m["clone"]
        half = 2.0  # Pendulum: torque in [-2, 2] N m
        beside = c["on_the_humans_starts"]
        rows.append((c["held_out_mse"] ** 0.5 * half, c["constant_action_mse"] ** 0.5 * half,
                     beside["clone_mean"], beside["humans_mean"], m["evaluation"]["mean"]))
        t = m["training"]
        chosen = f"{t['model']}, {t['epochs']}" if t["epochs"] else "the constant"
        held = f"{', '.join(c['held_out_players'])} ({len(c['held_out_episodes'])} ep)"
        print(f"{split:5d} {held:<52} {chosen:>16} {c['held_out_mse'] ** 0.5 * half:10.3f} "
              f"{c['constant_action_mse'] ** 0.5 * half:10.3f} {beside['clone_mean']:9.1f} "
              f"{beside['humans_mean']:9.1f} {m['evaluation']['mean']:10.1f} {t['wall_seconds']:6.1f}")
    if not rows:
        return 0
    clone, const, ret, humans, ev = (sum(r[i] for r in rows) / len(rows) for i in range(5))
    wins, worse = sum(r[0] < r[1] - 5e-4 for r in rows), sum(r[0] > r[1] + 5e-4 for r in rows)
    print(f"mean over {len(rows)} splits: clone RMSE {clone:.3f}, constant {const:.3f} (clone better on "
          f"{wins} of {len(rows)}, worse on {worse}, ratio {clone / const:.3f}); return from the humans' "
          f"starts: clone {ret:.1f}, humans {humans:.1f}; evaluation {ev:.1f}")
    return 0


def _describe(eps) -> None:
    """What the observation tells of the torque (its correlation with the angular velocity, per clip), and
    how near a clip's episodes from env seeds 0 and 200 are (mean |angle difference|; 0 and 100 beside)."""
    import numpy as np

    by_clip: dict[str, dict[int, tuple]] = {}
    for e, meta in eps:
        by_clip.setdefault(meta["player"], {})[int(meta["seed"])] = (np.asarray(e.observations[:-1]),
                                                                     np.asarray(e.actions).reshape(-1))

    def apart(a, b) -> float:
        n = min(len(a), len(b))
        d = np.arctan2(a[:n, 1], a[:n, 0]) - np.arctan2(b[:n, 1], b[:n, 0])
        return float(np.abs(np.angle(np.exp(1j * d))).mean())

    every = []
    for clip, runs in by_clip.items():
        obs = np.concatenate([o for o, _ in runs.values()])
        acts = np.concatenate([a for _, a in runs.values()])
        every.append((obs, acts))
        near = (f"; seeds 0/200 {apart(runs[0][0], runs[200][0]):.2f} rad apart, 0/100 "
                f"{apart(runs[0][0], runs[100][0]):.2f}" if {0, 100, 200} <= set(runs) else "")
        print(f"  {clip}: torque mean {acts.mean():+.2f} sd {acts.std():.2f} N m, its correlation with the "
              f"angular velocity {np.corrcoef(obs[:, 2], acts)[0, 1]:+.2f}{near}")
    obs, acts = (np.concatenate([x[k] for x in every]) for k in (0, 1))
    print(f"  all clips: correlation of torque and angular velocity {np.corrcoef(obs[:, 2], acts)[0, 1]:+.2f}")


def _clips(shared: bool) -> list[Path]:
    """The shipped clips, then ../shared/media's clips of hands (if there), each file's content once."""
    clips = [REPO / "assets" / "demo_open_close.mp4", REPO / "assets" / "truth" / "roll_sweep.mp4",
             REPO / "assets" / "truth" / "position_sweep.mp4"]
    media = REPO.parent / "shared" / "media"
    if shared and not media.is_dir():
        print(f"../shared/media is not here ({media}): the shipped clips only")
    elif shared:
        clips += [p for p in sorted(media.glob("*.mp4")) if "no_hand" not in p.name]
    seen, out = set(), []
    for clip in clips:
        digest = hashlib.sha256(clip.read_bytes()).hexdigest()
        if digest not in seen:
            seen.add(digest)
            out.append(clip)
    return out


if __name__ == "__main__":
    raise SystemExit(main())
