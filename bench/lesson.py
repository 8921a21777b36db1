"""A lesson end to end, then its report in real headless Chromium: students' SB3 and CleanRL agents in
a league (headless, then in the window with a hand), a hand (the demo clip) against the agent, an agent
trained in class, `gesture-gym report`.

    .venv/bin/python bench/lesson.py [--steps 3000] [--episodes 20] [--shot docs/report.png]
                                     [--league-shot docs/league.png]

Needs the `dev` extra (SB3 trains the students' agents) and Debian's chromium. Works in a fresh data
folder of its own; prints each stage's wall time, the league table and the report's size.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--hide-scrollbars")


def gg(*args: str) -> str:
    """Run `gesture-gym ARGS` (this checkout), fail loudly, return its stdout."""
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "SDL_AUDIODRIVER": "dummy"}
    done = subprocess.run([sys.executable, "-m", "gesture_gym", *args], cwd=ROOT, env=env, capture_output=True,
                          text=True)
    if done.returncode != 0:
        raise SystemExit(f"gesture-gym {' '.join(args)} failed ({done.returncode}): {done.stderr.strip()}")
    return done.stdout


def stage(name: str, t0: float) -> float:
    now = time.perf_counter()
    print(f"{name}: {now - t0:.1f} s")
    return now


def screenshot(html: Path, png: Path, width: int, height: int) -> None:
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        raise SystemExit("chromium is not installed: apt-get install chromium")
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run([browser, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", f"--screenshot={png}",
                        f"--window-size={width},{height}", html.resolve().as_uri()],
                       check=True, capture_output=True, timeout=120)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=3000, help="SB3/CleanRL training steps per student agent")
    ap.add_argument("--episodes", type=int, default=20, help="league episodes")
    ap.add_argument("--shot", type=Path, default=ROOT / "docs" / "report.png")
    ap.add_argument("--league-shot", type=Path, default=ROOT / "docs" / "league.png")
    ap.add_argument("--height", type=int, default=2600, help="screenshot height in pixels")
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="gesture-gym-lesson-"))
    os.environ["GESTURE_GYM_DATA"] = str(work / "data")
    from tests import zoo  # the SB3 / CleanRL-style agents the tests make, trained longer here

    t = time.perf_counter()
    subs = work / "submissions"
    subs.mkdir()
    zoo.sb3_zip("TD3", subs / "ada_td3", args.steps, seed=1)
    zoo.sb3_zip("SAC", subs / "grace_sac", args.steps, seed=2)
    zoo.sb3_zip("PPO", subs / "alan_ppo", args.steps * 4, seed=3)
    zoo.cleanrl_save(subs / "edsger_ddpg.cleanrl_model", steps=args.steps, seed=4, hidden=256)
    zoo.sb3_zip("DDPG", subs / "barbara_ddpg", args.steps, seed=5)
    for suffix in (".pt", ".json"):
        shutil.copy(ROOT / "policies" / f"pendulum{suffix}", subs / f"shipped{suffix}")
    t = stage(f"students' agents ({args.steps} steps each; PPO {args.steps * 4})", t)
    print(gg("league", str(subs), "--env", "pendulum", "--episodes", str(args.episodes)))
    t = stage("league", t)
    clip = str(ROOT / "assets" / "demo_open_close.mp4")
    args.league_shot.parent.mkdir(parents=True, exist_ok=True)
    gg("play", "--headless", "--mode", "league", "--policy", str(subs), "--video", clip, "--rounds", "1",
       "--round-seconds", "6", "--seconds", "4", "--name", "Alice", "--screenshot", str(args.league_shot))
    t = stage("the same agents and a hand (the demo clip) in the window's league, 4 s", t)
    gg("train", "--env", "pendulum", "--episodes", "30", "--out", str(work / "data" / "agents"),
       "--name", "pendulum-in-class", "--eval-episodes", "10")
    t = stage("an agent trained in class (30 episodes)", t)
    results = []
    # the clip is 15 s: each match ends inside it, then the name is typed and kept on the scoreboard
    for mode, name, typed in (("turns", "Ada", 12.5), ("versus", "Grace", 7.0)):
        results.append(work / f"{mode}.json")
        gg("play", "--headless", "--video", clip, "--mode", mode, "--rounds", "1", "--round-seconds", "3",
           "--results", str(results[-1]), "--press", f"type:{name}@{typed}", "--press", f"return@{typed + 1}")
    t = stage("a hand (the demo clip) against the agent, turns and versus, headless", t)
    out = work / "report.html"
    print(gg("report", *(a for r in results for a in ("--results", str(r))), "--out", str(out)).strip())
    t = stage("report", t)
    args.shot.parent.mkdir(parents=True, exist_ok=True)
    screenshot(out, args.shot, 1280, args.height)
    stage("chromium screenshot", t)
    print(f"report {out.stat().st_size / 1024:.0f} KiB, self-contained; screenshot {args.shot}")
    print(f"(work folder {work})")


if __name__ == "__main__":
    main()
