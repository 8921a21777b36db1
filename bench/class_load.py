"""The class server under a class's load: N simulated students on loopback stream the shipped demo
clip's tracked landmarks at 30 Hz through one round; prints the server's step cost, messages sent and
answered, and the rounds kept.

    .venv/bin/python bench/class_load.py [--students 30] [--seconds 20] [--port 8766] [--env pendulum]

The server is the real command (`gesture-gym class --host 127.0.0.1`) in its own process; the
students are WebSocket clients in this one, each waiting for its reply before its next frame, as the
page does. The step cost is the server's own measure (the lanes due stepped per 10 ms tick; wall clock,
and of it the time on the CPU, which other programs on a shared machine do not add to), read from the
teacher's socket at the end of the round; the reply time is each client's, from send to answer.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import websockets

REPO = Path(__file__).resolve().parents[1]
CLIP = REPO / "assets" / "demo_open_close.mp4"
CODE = "LOAD1"


def tracked() -> list[list | None]:
    """The clip's first hand per frame (mirrored, as the page sends it)."""
    from gesture_gym.vision.camera import open_source
    from gesture_gym.vision.model import load_model
    from gesture_gym.vision.tracker import HandTracker

    with open_source(CLIP, mirror=True) as source, HandTracker(load_model(None), num_hands=1) as tracker:
        return [np.asarray(hf.hands[0].landmarks, dtype=float).round(6).tolist() if hf.hands else None
                for hf in (tracker.track(frame) for frame in source)]


async def student(url: str, i: int, frames: list, until: float, counts: dict) -> None:
    async with websockets.connect(url) as ws:
        await ws.send(json.dumps({"type": "join", "code": CODE, "name": f"student {i}", "aspect": 544 / 960}))
        assert json.loads(await ws.recv())["type"] == "joined"
        counts["joined"] += 1
        k, start = i * 7, time.monotonic()  # each student starts at another point of the clip
        while time.monotonic() < until:
            hand = frames[k % len(frames)]
            await ws.send(json.dumps({"type": "hand", "t": time.monotonic() - start,
                                      "hands": [] if hand is None else [hand]}))
            counts["sent"] += 1
            sent = time.monotonic()
            reply = json.loads(await ws.recv())
            counts["rtt_ms"].append((time.monotonic() - sent) * 1000.0)
            counts["answered"] += reply["type"] == "lane"
            k += 1
            await asyncio.sleep(max(0.0, start + (k - i * 7) / 30 - time.monotonic()))


async def run(args: argparse.Namespace, frames: list, key: str) -> dict:
    base = f"ws://127.0.0.1:{args.port}"
    counts: dict = {"joined": 0, "sent": 0, "answered": 0, "rtt_ms": []}
    until = time.monotonic() + args.seconds + 4.0
    clients = [asyncio.create_task(student(f"{base}/ws/student", i, frames, until, counts))
               for i in range(args.students)]
    async with websockets.connect(f"{base}/ws/teacher?key={key}", max_size=2**24) as teacher:
        while counts["joined"] < args.students:
            await asyncio.sleep(0.1)
        await teacher.send(json.dumps({"type": "start"}))
        latest: dict = {}

        async def listen() -> None:
            async for text in teacher:
                latest.update(json.loads(text))

        listener = asyncio.create_task(listen())
        await asyncio.gather(*clients)
        await asyncio.sleep(1.0)  # the server's next snapshot, after the last frame
        listener.cancel()
    return {"counts": counts, "snapshot": latest}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--students", type=int, default=30)
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--port", type=int, default=8766)
    p.add_argument("--env", default="pendulum")
    args = p.parse_args()
    frames = tracked()
    load_before = os.getloadavg()[0]
    out = Path(tempfile.mkdtemp(prefix="class-load-"))
    command = [sys.executable, "-m", "gesture_gym", "class", "--host", "127.0.0.1", "--port", str(args.port),
               "--code", CODE, "--env", args.env, "--seconds", str(args.seconds), "--out", str(out)]
    server = subprocess.Popen(command, stdout=subprocess.PIPE, text=True,
                              env={**os.environ, "PYTHONUNBUFFERED": "1",
                                   "GESTURE_GYM_DATA": str(out / "data")})  # not the user's scoreboard
    try:
        key = ""
        for line in server.stdout:
            if line.startswith("Teacher's page:"):
                key = line.strip().rsplit("key=", 1)[1]
            if line.startswith("Rounds are kept"):
                break
        time.sleep(1.0)
        result = asyncio.run(run(args, frames, key))
    finally:
        server.terminate()
        server.wait(20)
    counts, snap = result["counts"], result["snapshot"]
    kept = json.loads((out / "class-rounds.json").read_text())["rounds"]
    frames_seen = sum(lane["frames"] for lane in snap["lanes"])
    print(f"env {args.env}, students {args.students}, round {args.seconds:.0f} s, 30 Hz each, "
          "server on 127.0.0.1")
    print(f"hand frames sent {counts['sent']}, answered {counts['answered']}, "
          f"counted by the server {frames_seen}")
    steps = sorted({r["score"]["steps"] for r in kept})
    print(f"rounds kept {len(kept)} of {args.students} (steps each: {steps})")
    load = snap["server"]
    print(f"server step (all lanes, per tick): {load['ticks']} ticks, p50 {load.get('tick_p50_ms')} ms, "
          f"p95 {load.get('tick_p95_ms')} ms, max {load.get('tick_max_ms')} ms; on the CPU: "
          f"p50 {load.get('tick_cpu_p50_ms')} ms, p95 {load.get('tick_cpu_p95_ms')} ms")
    if load.get("lane_steps"):
        per_step = load["tick_cpu_total_ms"] / load["lane_steps"]
        print(f"on the CPU per lane step (a student's env and the agent's): {1000 * per_step:.0f} us over "
              f"{load['lane_steps']} lane steps (the ticks' total / their lane steps)")
    rtt = sorted(counts["rtt_ms"])
    if rtt:
        print(f"hand frame to reply (client side): p50 {rtt[len(rtt) // 2]:.1f} ms, "
              f"p95 {rtt[int(0.95 * len(rtt))]:.1f} ms")
    print(f"load average (1 min): {load_before:.1f} before, {os.getloadavg()[0]:.1f} after, "
          f"on {os.cpu_count()} CPUs")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
