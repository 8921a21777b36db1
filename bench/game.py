"""The game loop live, from a clip paced at 30 fps: env rate, tracking rate, capture-to-action latency.

    .venv/bin/python bench/game.py [--clip one_hand_sweep.mp4] [--seconds 20] [--envs pendulum cartpole]

Runs the real wall-clock loop of `gesture-gym play` (tracker thread, 60 fps redraw at 1280x720 on
SDL's dummy driver, versus mode: a hand lane and an agent lane) with the clip's frames re-timed to
30 fps, as a camera would deliver them. Prints, per env:
- env rate: steps taken per wall second against the physical rate (Pendulum 20/s, CartPole 50/s),
  and the worst lag of the simulation behind the wall clock;
- tracking: tracked frames reaching the game per second, and the late frames dropped;
- capture-to-action latency: from a frame's capture time to the moment the game has its action
  (mapped, and handed to the lanes), p50 / p95 / max; then the wait for the next env step (p50);
- draw rate. Other work on the machine slows all of these: run it twice.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ["SDL_VIDEODRIVER"] = "dummy"
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
MEDIA = REPO.parent / "shared" / "media"
SHARED_MODEL = REPO.parent / "shared" / "models" / "hand_landmarker.task"

from gesture_gym.vision.frames import Frame, VideoSource  # noqa: E402


class Paced(VideoSource):
    """A clip whose frames come at `fps` (frame k at k / fps), whatever its own rate."""

    def __init__(self, path: Path, fps: float = 30.0) -> None:
        super().__init__(path)
        self.fps = fps

    def __iter__(self):
        for frame in super().__iter__():
            yield Frame(frame.rgb, frame.index / self.fps, frame.index)


def pct(xs, q: float) -> float:
    return float(np.percentile(xs, q)) if len(xs) else float("nan")


def run(env: str, clip: Path, seconds: float, model: str | None) -> dict:
    from gesture_gym.game.match import MatchConfig
    from gesture_gym.play.driver import LiveOptions, run_live
    from gesture_gym.play.options import GameOptions

    ticks: list[tuple[float, float, int, float]] = []  # (loop t, wall t, steps, sim t)

    def hook(app, now: float) -> None:
        turn = app.session.turn
        if turn is None:
            return
        ticks.append((now, time.monotonic(), turn.clock.k, app.session.sim.sim(now)))

    source = Paced(clip)
    opts = LiveOptions(game=GameOptions(MatchConfig(env=env, mode="versus", rounds=1,
                                                    round_seconds=seconds + 30), countdown=0.0),
                       headless=True, clock="wall", seconds=seconds, model=model,
                       scoreboard=str(Path(tempfile.mkdtemp()) / "bench.sqlite3"))
    holder = {}

    def grab(game, now):
        holder["game"] = game
        hook(game, now)

    run_live(opts, source=source, hook=grab)
    game = holder["game"].session
    m = game.metrics
    lat = np.array(m.all_latency_ms[10:])  # skip the first frames (model warm-up)
    ready = np.array(m.all_captured[10:]) + lat / 1000  # loop time the action was ready
    dt = game.turn.dt if game.turn is not None else 0.05
    # then it waits for the next env step (at k * dt: no countdown, no pause, real time): < dt
    step_waits = (np.ceil(ready / dt - 1e-9) * dt - ready) * 1000
    t = np.array([x[0] for x in ticks])
    k = np.array([x[2] for x in ticks])
    sim = np.array([x[3] for x in ticks])
    warm = t >= 2.0
    span = t[warm][-1] - t[warm][0]
    steps = k[warm][-1] - k[warm][0]
    lag = float(np.max(sim[warm] - (k[warm] - 1) * dt)) if warm.any() else float("nan")
    return {
        "env": env, "dt": dt, "steps_per_s": steps / span, "target": 1.0 / dt, "lag_ms": lag * 1000,
        "frames": m.frames_total, "seconds": seconds, "draw_fps": m.draws_total / seconds,
        "lat_p50": pct(lat, 50), "lat_p95": pct(lat, 95), "lat_max": float(lat.max()) if len(lat) else 0,
        "wait_p50": pct(step_waits, 50),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clip", default="one_hand_sweep.mp4")
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--envs", nargs="+", default=["pendulum", "cartpole"])
    ap.add_argument("--model", default=str(SHARED_MODEL) if SHARED_MODEL.is_file() else None)
    args = ap.parse_args()
    clip = MEDIA / args.clip if not Path(args.clip).is_file() else Path(args.clip)
    print(f"clip {clip.name} re-timed to 30 fps, {args.seconds:g} s per env, versus mode, "
          f"1280x720 redraw; {os.cpu_count()} cores")
    for env in args.envs:
        r = run(env, clip, args.seconds, args.model)
        print(f"{r['env']:>9}: env {r['steps_per_s']:5.1f} steps/s (physical {r['target']:.0f}/s, "
              f"last step <= {r['lag_ms']:.0f} ms old) | tracking {r['frames'] / r['seconds']:5.1f} fps | "
              f"capture->action p50 {r['lat_p50']:5.1f} ms  p95 {r['lat_p95']:5.1f} ms  "
              f"max {r['lat_max']:5.1f} ms (+ p50 {r['wait_p50']:.0f} ms to the next env step) | "
              f"draw {r['draw_fps']:4.1f} fps")


if __name__ == "__main__":
    main()
