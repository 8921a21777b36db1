"""The class server (gesture-gym class): real WebSocket clients on loopback (Starlette's TestClient),
landmarks from the shipped clip's tracked hand, the desktop game's own mapper, match and scoring."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("starlette", reason="the class server's extra is not installed: pip install -e '.[class]'")
pytest.importorskip("httpx2", reason="Starlette's TestClient needs httpx2 (the class extra)")

from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from gesture_gym.classroom import protocol
from gesture_gym.classroom.app import ClassServer
from gesture_gym.classroom.protocol import Refused, parse_hand, parse_join
from gesture_gym.classroom.room import Room
from gesture_gym.envs import get_spec, spaces
from gesture_gym.game.controllers import HandController
from gesture_gym.replay.run import ReplayOptions, run_replay
from gesture_gym.vision.camera import open_source
from tests.tracks import track_clip

CLIP = "one_hand_open_close.mp4"  # the same bytes as the shipped assets/demo_open_close.mp4
SHIPPED = Path(__file__).resolve().parents[2] / "assets" / "demo_open_close.mp4"
ASPECT = 544 / 960  # the clip's width / height (a phone held upright), as the page sends it


def hand_msg(t: float, landmarks) -> str:
    hands = [] if landmarks is None else [np.asarray(landmarks, dtype=float).round(6).tolist()]
    return json.dumps({"type": "hand", "t": t, "hands": hands})


def join(ws, code: str, name: str, token: str | None = None) -> dict:
    ws.send_text(json.dumps({"type": "join", "code": code, "name": name, "token": token, "aspect": ASPECT}))
    return json.loads(ws.receive_text())


@pytest.fixture()
def server(tmp_path: Path) -> ClassServer:
    return ClassServer(Room("pendulum", round_seconds=1.0, out=tmp_path, code="ACDEF"), teacher_key="k3y")


@pytest.fixture(scope="module")
def frames():
    with open_source(SHIPPED) as source:
        assert source.width / source.height == ASPECT
    return track_clip(CLIP, num_hands=1, mirror=True)


# --- the messages --------------------------------------------------------------------------------
def test_parse_refuses_what_is_not_a_hand_frame():
    good = parse_hand(hand_msg(1.5, np.full((21, 3), 0.5)))
    assert good.t == 1.5 and good.landmarks.shape == (21, 3)
    assert parse_hand(hand_msg(2.0, None)).landmarks is None
    bad = ["nope", "[1, 2]", json.dumps({"type": "hand", "t": 1, "hands": [[[0, 0, 0]] * 20]}),
           json.dumps({"type": "hand", "t": "soon", "hands": []}),
           json.dumps({"type": "hand", "t": 1, "hands": [[[0, 0, "x"]] * 21]}),
           json.dumps({"type": "hand", "t": 1, "hands": [[[0, 0, 1e9]] * 21]}),
           json.dumps({"type": "hand", "t": 1, "hands": [[[0, 0, 0]] * 21] * 3}),
           '{"type": "hand", "t": NaN, "hands": []}', "x" * (protocol.MAX_BYTES + 1)]
    for text in bad:
        with pytest.raises(Refused):
            parse_hand(text)
    with pytest.raises(Refused, match="name"):
        parse_join(json.dumps({"type": "join", "code": "A", "name": "<script>"}))
    assert parse_join(json.dumps({"type": "join", "code": " acdef ", "name": "Ana"})).code == "ACDEF"


def test_rate_limit_allows_a_camera_and_stops_a_flood():
    limit = protocol.RateLimit()
    assert all(limit.allow(i / 30) for i in range(300))  # 10 s of a 30 fps camera
    flood = protocol.RateLimit()
    assert sum(flood.allow(0.0) for _ in range(200)) == protocol.BURST


# --- the server -----------------------------------------------------------------------------------
def test_pages_are_served_from_the_app_and_the_teacher_page_needs_its_key(server):
    with TestClient(server.app) as client:
        page = client.get("/")
        assert page.status_code == 200 and "/static/student.js" in page.text
        assert "https://" not in page.text + client.get("/static/student.js").text  # nothing from the internet
        assert client.get("/static/vendor/vision_bundle.mjs").status_code == 200
        wasm = client.get("/static/vendor/wasm/vision_wasm_internal.wasm")
        assert wasm.status_code == 200 and wasm.content[:4] == b"\0asm"
        assert client.get("/model/hand_landmarker.task").content[:2] == b"PK"  # the shipped bundle (a zip)
        assert client.get("/teacher").status_code == 403
        assert client.get("/teacher?key=k3y").status_code == 200


def test_the_server_maps_the_clips_hand_as_the_desktop_replay_does(server, frames, tmp_path):
    server.rate = 10_000.0  # the clip is sent as fast as the replies come, not at its 30 fps
    with TestClient(server.app) as client, client.websocket_connect("/ws/student") as ws:
        assert join(ws, "acdef", "Ana")["type"] == "joined"
        acks = []
        for hf in frames:
            ws.send_text(hand_msg(hf.t, hf.hands[0].landmarks if hf.hands else None))
            acks.append(json.loads(ws.receive_text()))
    assert all(a["type"] == "lane" for a in acks) and sum(a["state"] == "tracking" for a in acks) > 50
    # the desktop's own controller on the same frames gives the same torques
    spec = get_spec("pendulum")
    controller = HandController(spec, spaces("pendulum").action, aspect=ASPECT)
    mine = [controller.decide(hf.t, hf.hands[0].landmarks if hf.hands else None).action[0] for hf in frames]
    np.testing.assert_allclose([a["action"][0] for a in acks], mine, atol=2e-5)
    # and the headless replay of the clip: each of its steps held the torque of the newest frame by then
    results = run_replay(ReplayOptions(video=str(SHIPPED),
                                       out=str(tmp_path / "replay"), write_video=False, progress=False))
    times = np.array([hf.t for hf in frames])
    pushed = 0
    for step in results["steps"]:
        held = acks[int(np.searchsorted(times, step["t"] + 1e-9)) - 1]["action"][0]
        assert np.sign(held) == np.sign(step["action"][0]), step
        pushed += abs(step["action"][0]) > 0.2
    assert pushed > 20  # the clip really pushes: the signs compared are not all zero


def test_wrong_code_and_hostile_clients_are_refused_while_a_student_plays_on(server, frames):
    landmarks = next(hf.hands[0].landmarks for hf in frames if hf.hands)
    with TestClient(server.app) as client, client.websocket_connect("/ws/student") as good:
        assert join(good, "ACDEF", "Ana")["type"] == "joined"
        t = 0.0

        def still_playing():
            nonlocal t
            t += 0.033
            good.send_text(hand_msg(t, landmarks))
            return json.loads(good.receive_text())["state"] == "tracking"

        with client.websocket_connect("/ws/student") as ws:
            reply = join(ws, "WRONG", "Bob")
            assert reply == {"type": "refused", "reason": "wrong join code: check the code on the projector"}
        assert still_playing()
        hostile = {"oversized": "x" * (protocol.MAX_BYTES + 10), "malformed": '{"type": "hand", "t": ',
                   "wrong shape": json.dumps({"type": "hand", "t": 1.0, "hands": [[[0.5, 0.5]] * 21]})}
        for name, text in hostile.items():
            with client.websocket_connect("/ws/student") as ws:
                assert join(ws, "ACDEF", f"Eve {name}")["type"] == "joined"
                ws.send_text(text)
                assert json.loads(ws.receive_text())["type"] == "refused", name
                with pytest.raises(WebSocketDisconnect):
                    ws.receive_text()
            assert still_playing()
        with client.websocket_connect("/ws/student") as ws:
            assert join(ws, "ACDEF", "Mallory")["type"] == "joined"
            for i in range(400):  # no waiting for the replies: a flood
                ws.send_text(hand_msg(1.0 + i * 1e-4, landmarks))
            replies = []
            with pytest.raises(WebSocketDisconnect):
                while True:
                    replies.append(json.loads(ws.receive_text()))
            assert replies[-1]["type"] == "refused" and "too many" in replies[-1]["reason"]
            assert protocol.BURST < len(replies) < 200  # the burst served, then cut off
        assert still_playing()
        with client.websocket_connect("/ws/teacher?key=guess") as ws:
            assert json.loads(ws.receive_text())["type"] == "refused"
        assert still_playing() and server.refusals == 6


def test_a_round_is_played_scored_and_kept_and_a_student_who_drops_keeps_the_lane(server, frames, tmp_path):
    held = [hf.hands[0].landmarks if hf.hands else None for hf in frames]
    with TestClient(server.app) as client:
        with client.websocket_connect("/ws/student") as ws:
            first = join(ws, "ACDEF", "Ana")
        with client.websocket_connect("/ws/student") as ws:  # the same name without the token: taken
            assert "taken" in join(ws, "ACDEF", "Ana")["reason"]
        with client.websocket_connect("/ws/teacher?key=k3y") as teacher, \
                client.websocket_connect("/ws/student") as ws:
            again = join(ws, "ACDEF", "Ana", first["token"])
            assert again["type"] == "joined" and again["lane"] == first["lane"] == 1
            teacher.send_text(json.dumps({"type": "start"}))
            start, i, views = time.monotonic(), 0, []
            while time.monotonic() - start < 3.0 and not server.room.results:
                ws.send_text(hand_msg(i / 30, held[i % len(held)]))
                views.append(json.loads(ws.receive_text()))
                i += 1
                time.sleep(1 / 30)
            snapshot = json.loads(teacher.receive_text())
    assert any(v["playing"] for v in views) and "obs" in next(v for v in views if v["playing"])
    assert snapshot["type"] == "class" and snapshot["code"] == "ACDEF" and snapshot["lanes"][0]["name"] == "Ana"
    kept = json.loads((tmp_path / "class-rounds.json").read_text())
    (result,) = kept["rounds"]
    assert result["name"] == "Ana" and result["round"] == 1
    assert result["score"]["steps"] == result["agent"]["steps"] == 20  # 1 s of Pendulum at dt 0.05
    assert result["agent"]["score"] >= 0 and result["winner"] in ("Ana", "agent")
    assert server.room.leaderboard()[0]["rounds"] == 1


@pytest.mark.parametrize("argv, says", [
    (["--port", "0"], "--port must be 1 to 65535"),
    (["--seconds", "0.1"], "--seconds must be between 1 and 600"),
    (["--code", "no!"], "--code must be 3 to 12 letters or digits"),
    (["--host", "203.0.113.5"], "cannot serve on 203.0.113.5:8765"),  # an address not of this machine
])
def test_the_command_refuses_bad_settings_in_one_line(argv, says, capsys, tmp_path):
    from gesture_gym.cli import main

    assert main(["class", "--out", str(tmp_path), *argv]) == 2
    err = capsys.readouterr().err
    assert says in err and err.count("\n") == 1 and "Traceback" not in err


def test_every_lane_races_the_same_agent_and_a_finished_round_is_kept(tmp_path, frames):
    from gesture_gym.classroom.protocol import HandMsg, Join

    room = Room("pendulum", round_seconds=2.0, out=tmp_path, code="ACDEF")
    ana, bob = (room.join(Join("ACDEF", name, None, ASPECT)) for name in ("Ana", "Bob"))
    room.start_round()
    hands = [hf.hands[0].landmarks if hf.hands else None for hf in frames]
    for k in range(80):  # 2.7 s of the round clock, Bob's hand still
        room.hand(ana, HandMsg(k / 30, hands[k]))
        room.hand(bob, HandMsg(k / 30, None))
        room.tick(1 / 30)
    a, b = room.results
    assert a["agent"] == b["agent"] and a["seed"] == b["seed"] == 0  # one agent, from the same start
    assert a["score"] != b["score"] and a["score"]["steps"] == b["score"]["steps"] == 40
    assert len(room._agent_moves) == 40  # the agent's action computed once a step, not once a lane
    assert json.loads((tmp_path / "class-rounds.json").read_text())["rounds"] == [a, b]
    assert not room.playing and room.start_round() == 2
