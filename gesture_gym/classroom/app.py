"""The class server's web side: Starlette routes, the student and teacher sockets, the room's tick.

Every message is checked (gesture_gym.classroom.protocol) before the room sees it; a page that sends
something wrong is told why and closed, and the others play on.
"""

from __future__ import annotations

import asyncio
import collections
import contextlib
import io
import json
import secrets
import time
from pathlib import Path

from starlette.applications import Starlette
from starlette.responses import FileResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from gesture_gym.classroom.protocol import (
    BURST,
    MAX_BYTES,
    RATE_PER_S,
    RateLimit,
    Refused,
    parse_hand,
    parse_join,
)
from gesture_gym.classroom.room import Room
from gesture_gym.vision.model import bundled_model_path

STATIC = Path(__file__).with_name("static")
TICK_S = 0.01  # the room's clock steps the lanes due this often (a share of them: Room.PHASES)
TEACHER_EVERY_S = 0.2  # the teacher's page is sent the class this often
POLICY_VIOLATION = 1008


async def _refuse(ws: WebSocket, reason: str) -> None:
    """Tell the page why, then close the socket (the reason also goes in the close frame)."""
    with contextlib.suppress(Exception):
        await ws.send_text(json.dumps({"type": "refused", "reason": reason}))
        await ws.close(POLICY_VIOLATION, reason[:120])


class ClassServer:
    """The app and the room it serves; `teacher_key` guards the teacher's page and controls."""

    def __init__(self, room: Room, teacher_key: str | None = None, join_url: str | None = None) -> None:
        self.room = room
        self.join_url = join_url  # what the QR code on the projector opens (None: the page's own address)
        self.teacher_key = teacher_key or secrets.token_urlsafe(8)
        self.sockets: dict[str, WebSocket] = {}  # student token -> the open socket
        self.refusals = 0
        self.rate = RATE_PER_S  # hand frames a second each page may send on average
        self.tick_ms: collections.deque[float] = collections.deque(maxlen=4000)  # the last ticks' cost
        self.tick_cpu_ms: collections.deque[float] = collections.deque(maxlen=4000)  # of it, on the CPU
        self.lane_steps = 0  # lane steps those ticks took
        routes = [
            Route("/", self.student_page),
            Route("/teacher", self.teacher_page),
            Route("/model/hand_landmarker.task", self.model),
            Route("/join-qr.png", self.join_qr),
            WebSocketRoute("/ws/student", self.student_socket),
            WebSocketRoute("/ws/teacher", self.teacher_socket),
            Mount("/static", StaticFiles(directory=STATIC), name="static"),
        ]
        self.app = Starlette(routes=routes, lifespan=self.lifespan)

    @contextlib.asynccontextmanager
    async def lifespan(self, app: Starlette):
        task = asyncio.create_task(self._ticks())
        try:
            yield
        finally:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await task

    async def _ticks(self) -> None:
        last = time.monotonic()
        while True:
            await asyncio.sleep(TICK_S)
            now, cpu, steps = time.monotonic(), time.thread_time(), self.room.steps
            self.room.tick(now - last)
            last = now
            if self.room.playing:
                self.lane_steps += self.room.steps - steps
                self.tick_ms.append((time.monotonic() - now) * 1000.0)
                self.tick_cpu_ms.append((time.thread_time() - cpu) * 1000.0)

    def load(self) -> dict[str, float | int]:
        """What stepping the lanes costs: the last ticks' median and 95th percentile, in ms (wall
        clock, and of it the time on the CPU, which other programs on the machine do not add to)."""
        ticks, cpu = sorted(self.tick_ms), sorted(self.tick_cpu_ms)
        if not ticks:
            return {"ticks": 0}
        return {"ticks": len(ticks), "tick_p50_ms": _quantile(ticks, 0.5),
                "tick_p95_ms": _quantile(ticks, 0.95), "tick_max_ms": round(ticks[-1], 3),
                "tick_cpu_p50_ms": _quantile(cpu, 0.5), "tick_cpu_p95_ms": _quantile(cpu, 0.95),
                "lane_steps": self.lane_steps, "tick_cpu_total_ms": round(sum(cpu), 3)}

    # --- pages ---------------------------------------------------------------------------------
    async def student_page(self, request) -> Response:
        return FileResponse(STATIC / "student.html")

    async def teacher_page(self, request) -> Response:
        if request.query_params.get("key") != self.teacher_key:
            return PlainTextResponse("this page needs the teacher's key: open the address the server printed",
                                     status_code=403)
        return FileResponse(STATIC / "teacher.html")

    async def join_qr(self, request) -> Response:
        """The join address with its code as a QR code, for the projector (a phone's camera reads it);
        behind the teacher's key, as the code is: only those who see the projector may join."""
        if request.query_params.get("key") != self.teacher_key:
            return PlainTextResponse("the QR code needs the teacher's key", status_code=403)
        url = self.join_url or f"{str(request.base_url).rstrip('/')}/?code={self.room.code}"
        return Response(qr_png(url), media_type="image/png", headers={"Cache-Control": "no-store"})

    async def model(self, request) -> Response:
        return FileResponse(bundled_model_path(), media_type="application/octet-stream")

    # --- sockets -------------------------------------------------------------------------------
    async def student_socket(self, ws: WebSocket) -> None:
        await ws.accept()
        try:
            student = self.room.join(parse_join(await ws.receive_text()))
        except (Refused, WebSocketDisconnect, KeyError) as exc:
            self.refusals += 1
            return await _refuse(ws, str(exc) if isinstance(exc, Refused) else "expected a join message")
        old = self.sockets.get(student.token)
        if old is not None:  # a rejoin while the old tab is open: the new one has the lane
            await _refuse(old, "this lane was opened on another page")
        self.sockets[student.token] = ws
        await ws.send_text(json.dumps({"type": "joined", "token": student.token, "lane": student.lane,
                                       "name": student.name, "env": self.room.spec.name,
                                       "family": self.room.family.name, "drawer": self.room.family.drawer,
                                       "goal": self.room.family.goal}))
        limit = RateLimit(self.rate, BURST)
        try:
            while True:
                text = await ws.receive_text()
                if not limit.allow(time.monotonic()):
                    raise Refused("too many messages: send at most one hand frame per camera frame")
                await ws.send_text(json.dumps(self.room.hand(student, parse_hand(text))))
        except Refused as exc:
            self.refusals += 1
            await _refuse(ws, str(exc))
        except (WebSocketDisconnect, KeyError, RuntimeError):
            pass  # gone (KeyError/RuntimeError: a binary frame or a socket already closed)
        finally:
            if self.sockets.get(student.token) is ws:
                del self.sockets[student.token]
                student.online = False

    async def teacher_socket(self, ws: WebSocket) -> None:
        await ws.accept()
        if ws.query_params.get("key") != self.teacher_key:
            self.refusals += 1
            return await _refuse(ws, "wrong teacher key")
        sender = asyncio.create_task(self._send_class(ws))
        try:
            while True:
                text = await ws.receive_text()
                if len(text) > MAX_BYTES:
                    continue
                try:
                    self._command(json.loads(text))
                except Refused as exc:
                    await ws.send_text(json.dumps({"type": "refused", "reason": str(exc)}))
                except (ValueError, AttributeError, TypeError):
                    await ws.send_text(json.dumps({"type": "refused", "reason": "not a command"}))
        except (WebSocketDisconnect, KeyError, RuntimeError):
            pass
        finally:
            sender.cancel()

    def _command(self, msg: dict) -> None:
        kind = msg.get("type")
        if kind == "start":
            self.room.start_round()
        elif kind in ("pause", "resume"):
            self.room.pause(kind == "pause")
        elif kind == "setup":
            level = msg.get("level")
            if not isinstance(msg.get("env"), str) or not (level is None or type(level) is int):
                raise Refused("a setup names an env and a level (a number, or null for the shipped agent)")
            self.room.setup(msg["env"], level)

    async def _send_class(self, ws: WebSocket) -> None:
        with contextlib.suppress(Exception):
            while True:
                await ws.send_text(json.dumps({**self.room.snapshot(), "server": self.load()}))
                await asyncio.sleep(TEACHER_EVERY_S)



def qr_png(url: str) -> bytes:
    """`url` as a QR code, black on white, big enough to read across a classroom."""
    import segno

    out = io.BytesIO()
    segno.make(url, error="m").save(out, kind="png", scale=12, border=4)
    return out.getvalue()


def _quantile(ordered: list[float], q: float) -> float:
    return round(ordered[min(len(ordered) - 1, int(q * len(ordered)))], 3)
