"""The class server with a real browser: headless Chromium opens the student page with a fake camera
playing the shipped demo clip, tracks the hand with MediaPipe for the web, and the server maps it;
the teacher's page starts a round. Both pages are screenshotted (tmp_path, or $CLASS_SHOTS)."""

from __future__ import annotations

import asyncio
import base64
import json
import os
import shutil
import socket
import subprocess
import threading
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

EXTRA = "the class server's extra is not installed: pip install -e '.[class]'"
uvicorn = pytest.importorskip("uvicorn", reason=EXTRA)
websockets = pytest.importorskip("websockets", reason=EXTRA)
cv2 = pytest.importorskip("cv2")

from gesture_gym.classroom.app import ClassServer  # noqa: E402
from gesture_gym.classroom.room import Room  # noqa: E402
from gesture_gym.replay.run import ReplayOptions, run_replay  # noqa: E402

SHIPPED = Path(__file__).resolve().parents[2] / "assets" / "demo_open_close.mp4"


def _chromium() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        pytest.skip("headless Chromium is absent: apt-get install -y chromium")
    return path


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _y4m(clip: Path, out: Path, scale: float = 0.5) -> Path:
    """The clip as the Y4M file Chromium's fake camera plays (4:2:0, downscaled to keep it small)."""
    cap = cv2.VideoCapture(str(clip))
    with out.open("wb") as f:
        header = False
        while True:
            ok, bgr = cap.read()
            if not ok:
                break
            bgr = cv2.resize(bgr, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
            h, w = bgr.shape[:2]
            if not header:
                f.write(f"YUV4MPEG2 W{w} H{h} F30:1 Ip A1:1 C420jpeg\n".encode())
                header = True
            f.write(b"FRAME\n" + cv2.cvtColor(bgr, cv2.COLOR_BGR2YUV_I420).tobytes())
    cap.release()
    return out


class _Page:
    """One tab, driven over the DevTools protocol."""

    def __init__(self, ws) -> None:
        self.ws, self.n = ws, 0

    async def call(self, method: str, **params):
        self.n += 1
        await self.ws.send(json.dumps({"id": self.n, "method": method, "params": params}))
        while True:
            msg = json.loads(await self.ws.recv())
            if msg.get("id") == self.n:
                return msg.get("result", {})

    async def eval(self, expression: str):
        out = await self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        return out.get("result", {}).get("value")

    async def shot(self, path: Path) -> None:
        path.write_bytes(base64.b64decode((await self.call("Page.captureScreenshot", format="png"))["data"]))


def _tab(port: int, url_part: str) -> str:
    for _ in range(100):
        try:
            tabs = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json", timeout=2))
            for tab in tabs:
                if tab["type"] == "page" and url_part in tab["url"]:
                    return tab["webSocketDebuggerUrl"]
        except OSError:
            pass
        time.sleep(0.2)
    raise AssertionError(f"no Chromium tab for {url_part}")


@pytest.fixture()
def live(tmp_path: Path):
    """The class server on loopback (real uvicorn), in this process so the test can read its room."""
    server = ClassServer(Room("pendulum", round_seconds=40.0, out=tmp_path, code="TEST7"), teacher_key="k3y")
    port = _free_port()
    config = uvicorn.Config(server.app, host="127.0.0.1", port=port, log_level="warning", ws_max_size=65536)
    web = uvicorn.Server(config)
    thread = threading.Thread(target=web.run, daemon=True)
    thread.start()
    while not web.started:
        time.sleep(0.05)
    yield server, port
    web.should_exit = True
    thread.join(10)


def test_a_browser_joins_tracks_the_clips_hand_and_the_server_pushes_its_way(live, tmp_path):
    server, port = live
    chromium = _chromium()
    shots = Path(os.environ.get("CLASS_SHOTS", tmp_path))
    seen: list[float] = []  # every torque the server made of the page's hand frames
    hand = server.room.hand

    def spy(student, msg):
        reply = hand(student, msg)
        if msg.landmarks is not None:
            seen.append(reply["action"][0])
        return reply

    server.room.hand = spy
    devtools = _free_port()
    base = f"http://127.0.0.1:{port}"
    browser = subprocess.Popen(
        [chromium, "--headless", "--no-sandbox", "--disable-gpu", f"--user-data-dir={tmp_path / 'profile'}",
         "--use-fake-device-for-media-stream", "--use-fake-ui-for-media-stream",
         f"--use-file-for-fake-video-capture={_y4m(SHIPPED, tmp_path / 'clip.y4m')}",
         "--window-size=1000,720", f"--remote-debugging-port={devtools}",
         f"{base}/?code=TEST7&name=Chromium"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    async def drive():
        async with websockets.connect(_tab(devtools, "name=Chromium"), max_size=2**26) as ws:
            student = _Page(ws)
            start = time.monotonic()
            while len(seen) < 12 and time.monotonic() - start < 90:
                await asyncio.sleep(1.0)
            await student.call("Target.createTarget", url=f"{base}/teacher?key=k3y")
            async with websockets.connect(_tab(devtools, "/teacher"), max_size=2**26) as tws:
                teacher = _Page(tws)
                for _ in range(50):
                    if await teacher.eval("!!(window.gestureGym && window.gestureGym.last)"):
                        break
                    await asyncio.sleep(0.2)
                await teacher.eval("document.getElementById('start').click()")
                await student.call("Page.bringToFront")  # a tab behind another draws no frames: no hands
                for _ in range(120):  # the page's first reply of the round (slow on a busy machine)
                    if await student.eval("!!(window.gestureGym.last && window.gestureGym.last.playing)"):
                        break
                    await asyncio.sleep(0.25)
                await asyncio.sleep(2.0)
                await student.shot(shots / "class-student.png")
                last = await student.eval("JSON.stringify(window.gestureGym.last)")
                await teacher.call("Page.bringToFront")
                await asyncio.sleep(1.0)
                await teacher.shot(shots / "class-teacher.png")
                return last

    try:
        last = json.loads(asyncio.run(drive()))
    finally:
        browser.terminate()
        browser.wait(20)
    assert len(seen) >= 12, f"the server saw {len(seen)} hand frames from the page"
    assert server.room.round == 1 and last["playing"] and last["round"] == 1 and "obs" in last
    (student,) = server.room.students.values()
    assert student.name == "Chromium" and student.hand_frames >= 12
    # the desktop replay of the same clip pushes the same way on the whole
    results = run_replay(ReplayOptions(video=str(SHIPPED), out=str(tmp_path / "replay"), write_video=False,
                                       progress=False))
    desktop = np.mean([s["action"][0] for s in results["steps"] if s["hand"]])
    assert abs(desktop) > 0.05 and np.sign(np.mean(seen)) == np.sign(desktop), (np.mean(seen), desktop)
    for name in ("class-teacher.png", "class-student.png"):
        assert (shots / name).stat().st_size > 5000
