"""The game on a busy laptop (#25): T in the window against `train --until-competent` beside the same load.

    .venv/bin/python bench/weak_laptop.py [--envs pendulum cartpole] [--busy 2] [--budget 60]

Starts ../shared/tools/loopback_camera.py (a clip served as a 30 fps MJPEG camera on loopback) and
first, without the busy processes, plays a Pendulum round for `--latency-seconds` (capture-to-action
latency on this machine as it is: the "quiet" figure). Then it starts ../shared/tools/busy.sh (N
spinning processes: a stand-in for a browser and a video call), plays the same round again (the
latency under load), then per env:
- `gesture-gym play --headless --clock wall --camera URL --press t@3 --results R`: T in the game,
  camera and tracking running; prints the machine record: loading screen and first frame (s after
  launch) with each loading step's seconds, T's episodes, wall seconds and competence, the stalls by
  reason, tracking and drawing fps, capture-to-action latency (median, p95);
- `gesture-gym train --until-competent --env ENV` beside the same load: its seconds to competence.
The two alternate `--repeats` times per env (T, train, T, train, ...), so a change in the load falls
on both; it prints each pair and the ratio of the medians. Prints the load average beside each.
Everything it starts is stopped at the end.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
PY = sys.executable


def _load() -> str:
    return " ".join(f"{x:.1f}" for x in os.getloadavg())


def _start_camera(clip: Path, seconds: float) -> tuple[subprocess.Popen, str]:
    proc = subprocess.Popen([PY, str(SHARED / "tools" / "loopback_camera.py"), str(clip), "--fps", "30",
                             "--seconds", str(seconds)], stdout=subprocess.PIPE, text=True)
    url = proc.stdout.readline().strip()
    return proc, url


def play(env: str, url: str, out: Path, seconds: float, *extra: str) -> dict:
    """One headless `play` on the camera stream; its results' machine record."""
    results = out / f"play-{env}-{len(list(out.glob('play-*')))}.json"
    argv = [PY, "-m", "gesture_gym", "play", "--headless", "--clock", "wall", "--camera", url, "--env", env,
            "--mode", "versus", "--rounds", "1", "--round-seconds", "30", *extra, "--seconds", str(seconds),
            "--results", str(results), "--scoreboard", str(out / "s.sqlite3")]
    subprocess.run(argv, cwd=REPO, capture_output=True, text=True, timeout=seconds + 300)
    return json.loads(results.read_text())["machine"]


def _starting(m: dict) -> str:
    steps = ", ".join(f"{s['step']} {s['seconds']} s" for s in m["loading_steps"])
    return f"loading screen {m['loading_screen_s']} s, first frame {m['first_frame_s']} s ({steps})"


def _latency(m: dict) -> str:
    lat = m["latency_ms"] or {}
    return (f"capture->action median {lat.get('median')} ms, p95 {lat.get('p95')} ms over "
            f"{lat.get('frames')} frames")


def _round(label: str, url: str, out: Path, seconds: float) -> None:
    """A Pendulum round on the stream, no T: the latency and the start-up, with the load beside."""
    m = play("pendulum", url, out, seconds, "--countdown", "0")
    print(f"{label}: play pendulum {seconds:.0f} s (load {_load()}): {_latency(m)}; {_starting(m)}")


def train(env: str, budget: float, out: Path, k: int = 0) -> tuple[float, str]:
    start = time.monotonic()
    p = subprocess.run([PY, "-m", "gesture_gym", "train", "--until-competent", "--env", env, "--budget",
                        str(budget * 3), "--out", str(out / f"train-{env}-{k}")],
                       cwd=REPO, capture_output=True, text=True, timeout=budget * 3 + 300)
    line = next((x for x in p.stdout.splitlines() if "competent" in x), p.stdout.strip()[-200:])
    return time.monotonic() - start, line


def trained_seconds(env: str, out: Path, k: int = 0) -> float:
    """The run's own seconds to competence, from its manifest (the printed line rounds them whole)."""
    manifest = json.loads((out / f"train-{env}-{k}" / f"{env}.json").read_text())
    return float(manifest["competence"]["seconds"])


def _seconds(xs: list[float]) -> str:
    return ", ".join(f"{x:.2f}" for x in xs)


def _t_in_game(env: str, url: str, out: Path, budget: float) -> float:
    """One T in the game on the stream: prints the machine record; T's wall seconds."""
    m = play(env, url, out, budget + 25, "--train-budget", str(budget), "--press", "t@3")
    t = m["training"][0] if m["training"] else {}
    reasons = [s["reason"] for s in m["stalls"]]
    print(f"{env}: play (load {_load()}): {_starting(m)}; T: {t.get('episodes')} episodes in "
          f"{t.get('wall_s')} s of {t.get('budget_s')} (its CPU {t.get('cpu_s')} s, the window's other "
          f"threads {t.get('window_cpu_s')} s), competent {t.get('competent')}; stalls: "
          f"{reasons.count('no frames')} no frames, {reasons.count('tracking slow')} tracking slow; "
          f"tracking fps {m['tracking_fps']}; draw fps {m['draw_fps']}; {_latency(m)}")
    return float(t.get("wall_s", float("nan")))


def _train_beside(env: str, budget: float, out: Path, k: int) -> float:
    """One `train --until-competent` beside the same load: its seconds to competence (manifest)."""
    wall, line = train(env, budget, out, k)
    took = trained_seconds(env, out, k)
    print(f"{env}: train --until-competent (load {_load()}): {line} ({took:.2f} s by its manifest, "
          f"{wall:.0f} s with start-up)")
    return took


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", nargs="*", default=["pendulum", "cartpole"])
    ap.add_argument("--busy", type=int, default=2)
    ap.add_argument("--budget", type=float, default=60.0)
    ap.add_argument("--clip", default=str(SHARED / "media" / "one_hand_roll.mp4"))
    ap.add_argument("--latency-seconds", type=float, default=20.0)
    ap.add_argument("--repeats", type=int, default=3, help="T and train runs per env, alternating")
    args = ap.parse_args()
    out = Path(tempfile.mkdtemp(prefix="weak-laptop-"))
    os.environ["GESTURE_GYM_DATA"] = str(out / "data")  # kept agents and sessions stay out of the user's
    if args.repeats < 1:
        ap.error("--repeats must be 1 or more")
    seconds = 600.0 * len(args.envs) * args.repeats + 4 * args.latency_seconds
    camera, url = _start_camera(Path(args.clip), seconds)
    busy, spinning = None, []
    try:
        print(f"camera: {url} at 30 fps; no busy processes yet; load now {_load()}")
        _round("quiet", url, out, args.latency_seconds)
        busy = subprocess.Popen(["bash", str(SHARED / "tools" / "busy.sh"), str(args.busy), str(int(seconds))],
                                stdout=subprocess.PIPE, text=True, start_new_session=True)
        spinning = [int(busy.stdout.readline()) for _ in range(args.busy)]  # busy.sh prints their ids
        time.sleep(2.0)
        print(f"busy: {args.busy} spinning processes; load now {_load()}")
        _round("busy", url, out, args.latency_seconds)
        for env in args.envs:
            ts, trains = [], []
            for k in range(args.repeats):
                ts.append(_t_in_game(env, url, out, args.budget))
                trains.append(_train_beside(env, args.budget, out, k))
            tm, cm = statistics.median(ts), statistics.median(trains)
            print(f"{env}: T {_seconds(ts)} s; train {_seconds(trains)} s; "
                  f"medians {tm:.2f} / {cm:.2f} s: T / train {tm / cm:.2f}")
    finally:
        camera.terminate()
        for pid in spinning:  # each runs under `timeout`, in a process group of its own
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGTERM)
        if busy is not None:
            os.killpg(busy.pid, signal.SIGTERM)
        camera.wait(timeout=10)
        shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    main()
