"""The class server's pages and the teacher's socket (Starlette's TestClient, real WebSockets): the
join QR code, the env and agent-level pickers."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

pytest.importorskip("starlette", reason="the class server's extra is not installed: pip install -e '.[class]'")
pytest.importorskip("httpx2", reason="Starlette's TestClient needs httpx2 (the class extra)")
pytest.importorskip("segno", reason="the join QR code needs segno (the class extra)")

import cv2
from starlette.testclient import TestClient

from gesture_gym.classroom.app import ClassServer
from gesture_gym.classroom.room import Room
from gesture_gym.game.ladder import pick_level


def qr_text(png: bytes) -> str:
    """What a phone's camera reads in the picture (OpenCV's QR decoder)."""
    picture = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    return cv2.QRCodeDetector().detectAndDecode(picture)[0]


def class_message(ws, kind: str = "class") -> dict:
    while True:
        msg = json.loads(ws.receive_text())
        if msg["type"] in (kind, "refused"):
            return msg


def test_the_projectors_qr_code_opens_the_join_address_with_its_code(tmp_path):
    url = "http://192.168.1.20:8765/?code=ACDEF"
    given = ClassServer(Room("pendulum", out=tmp_path, code="ACDEF"), "k3y", join_url=url)
    with TestClient(given.app) as client:
        assert client.get("/join-qr.png").status_code == 403  # the code is for the room, not the network
        assert client.get("/join-qr.png?key=wrong").status_code == 403
        qr = client.get("/join-qr.png?key=k3y")
        assert qr.status_code == 200 and qr.headers["content-type"] == "image/png"
        assert qr_text(qr.content) == url
        assert "/join-qr.png?key=" in client.get("/static/teacher.js").text
    own = ClassServer(Room("pendulum", out=tmp_path, code="MX7KD"), "k3y")  # no address given: its own
    with TestClient(own.app) as client:
        assert qr_text(client.get("/join-qr.png?key=k3y").content) == "http://testserver/?code=MX7KD"


def test_the_teacher_picks_the_env_and_the_agent_level_of_the_next_round(tmp_path):
    server = ClassServer(Room("pendulum", round_seconds=1.0, out=tmp_path, code="ACDEF"), "k3y")
    with TestClient(server.app) as client, client.websocket_connect("/ws/teacher?key=k3y") as teacher, \
            client.websocket_connect("/ws/student") as ws:
        ws.send_text(json.dumps({"type": "join", "code": "ACDEF", "name": "Ana", "aspect": 0.75}))
        assert json.loads(ws.receive_text())["family"] == "pendulum"
        first = class_message(teacher)
        assert first["env"] == "pendulum" and first["level"] is None
        assert first["choices"]["cartpole"] == [1, 2, 3, 4, 5] and "cartpole-discrete" not in first["choices"]
        teacher.send_text(json.dumps({"type": "setup", "env": "cartpole", "level": 9}))
        assert "--agent-level must be 1-5" in class_message(teacher, "refused")["reason"]
        teacher.send_text(json.dumps({"type": "setup", "env": "cartpole", "level": 2}))
        after = class_message(teacher)
        while after["env"] != "cartpole":
            after = class_message(teacher)
        assert after["level"] == 2 and after["family"] == "cartpole"
        assert server.room.opponent.who.label == f"DDPG {pick_level('cartpole', 2).policy.name}"
        teacher.send_text(json.dumps({"type": "start"}))
        teacher.send_text(json.dumps({"type": "pause"}))  # paused, the round still runs: no change
        teacher.send_text(json.dumps({"type": "setup", "env": "pendulum", "level": None}))
        assert "a round is running" in class_message(teacher, "refused")["reason"]
        teacher.send_text(json.dumps({"type": "resume"}))
        start, t, seen = time.monotonic(), 0.0, []
        while time.monotonic() - start < 10.0 and not server.room.results:
            ws.send_text(json.dumps({"type": "hand", "t": t, "hands": []}))
            seen.append(json.loads(ws.receive_text()))
            t += 1 / 30
            time.sleep(1 / 30)
    playing = [v for v in seen if v["playing"]]
    assert playing and all(v["family"] == "cartpole" and len(v["obs"]) == 4 for v in playing)
    (result,) = json.loads((tmp_path / "class-rounds.json").read_text())["rounds"]
    assert result["env"] == "cartpole" and result["level"] == 2
    assert result["score"]["steps"] == 50  # 1 s of CartPole at tau 0.02
