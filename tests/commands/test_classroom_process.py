"""`gesture-gym class` as a real process on loopback: killed mid-round (SIGKILL) it keeps every
finished round; with --https it serves TLS that a real client verifies against its certificate."""

from __future__ import annotations

import json
import os
import signal
import socket
import ssl
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

pytest.importorskip("uvicorn", reason="the class server's extra is not installed: pip install -e '.[class]'")
from websockets.sync.client import connect


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Served:
    """The class command in its own process; `lines` is what it printed before serving."""

    def __init__(self, tmp: Path, *extra: str) -> None:
        self.port = _free_port()
        self.out = tmp / "class"
        command = [sys.executable, "-m", "gesture_gym", "class", "--host", "127.0.0.1",
                   "--port", str(self.port), "--code", "KILL7", "--seconds", "1", "--out", str(self.out),
                   *extra]
        env = {**os.environ, "PYTHONUNBUFFERED": "1", "GESTURE_GYM_DATA": str(tmp / "data")}
        self.proc = subprocess.Popen(command, stdout=subprocess.PIPE, text=True, env=env)
        self.lines = []
        for line in self.proc.stdout:
            self.lines.append(line.strip())
            if line.startswith("Rounds are kept"):
                break
        self.key = next(x for x in self.lines if x.startswith("Teacher's page:")).rsplit("key=", 1)[1]
        self._wait_listening()

    def _wait_listening(self) -> None:
        for _ in range(200):
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", self.port)) == 0:
                    return
            time.sleep(0.05)
        raise AssertionError("the class server did not start listening")

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait(20)


CLOCK = time.monotonic()  # the page's frame times: they never go back


def _play_until(ws, done, limit_s: float = 20.0) -> None:
    start = time.monotonic()
    while not done() and time.monotonic() - start < limit_s:
        ws.send(json.dumps({"type": "hand", "t": time.monotonic() - CLOCK, "hands": []}))
        json.loads(ws.recv())
        time.sleep(1 / 30)


def _kept(out: Path) -> list[dict]:
    path = out / "class-rounds.json"
    return json.loads(path.read_text())["rounds"] if path.is_file() else []


def test_a_server_killed_mid_round_keeps_every_finished_round(tmp_path):
    served = Served(tmp_path)
    base = f"ws://127.0.0.1:{served.port}"
    try:
        with connect(f"{base}/ws/teacher?key={served.key}") as teacher, connect(f"{base}/ws/student") as ws:
            ws.send(json.dumps({"type": "join", "code": "KILL7", "name": "Ana", "aspect": 0.75}))
            assert json.loads(ws.recv())["type"] == "joined"
            teacher.send(json.dumps({"type": "start"}))
            _play_until(ws, lambda: len(_kept(served.out)) == 1)
            teacher.send(json.dumps({"type": "start"}))  # round 2, killed half-way
            _play_until(ws, lambda: False, limit_s=0.5)
            served.proc.send_signal(signal.SIGKILL)
            served.proc.wait(20)
    finally:
        served.stop()
    assert served.proc.returncode == -signal.SIGKILL
    (kept,) = _kept(served.out)
    assert kept["round"] == 1 and kept["name"] == "Ana" and kept["score"]["steps"] == 20
    assert sorted(p.name for p in served.out.iterdir()) == ["class-rounds.json"]  # nothing half-written


def test_https_serves_the_pages_and_sockets_over_tls_with_a_certificate_made_for_the_address(tmp_path):
    served = Served(tmp_path, "--https")
    try:
        cert = tmp_path / "data" / "class-tls" / "127.0.0.1-cert.pem"
        assert any(x.startswith("Students open: https://127.0.0.1:") for x in served.lines)
        assert any("self-signed" in x for x in served.lines)
        trusting = ssl.create_default_context(cafile=str(cert))  # the student who accepted it
        page = urllib.request.urlopen(f"https://127.0.0.1:{served.port}/", context=trusting, timeout=10)
        assert page.status == 200 and b"/static/student.js" in page.read()
        with connect(f"wss://127.0.0.1:{served.port}/ws/student", ssl=trusting) as ws:
            ws.send(json.dumps({"type": "join", "code": "KILL7", "name": "Ana", "aspect": 0.75}))
            assert json.loads(ws.recv())["type"] == "joined"
        with pytest.raises(urllib.error.URLError, match="CERTIFICATE_VERIFY_FAILED"):  # the browser's warning
            urllib.request.urlopen(f"https://127.0.0.1:{served.port}/", context=ssl.create_default_context(),
                                   timeout=10)
    finally:
        served.stop()
    assert (tmp_path / "data" / "class-tls" / "127.0.0.1-key.pem").stat().st_mode & 0o077 == 0
