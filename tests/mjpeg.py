"""A real MJPEG-over-HTTP server on loopback, as phone camera apps serve, playing a recorded clip.

`with MjpegServer(clip) as server: CameraSource(server.url)`; `stop()` ends every stream and closes
the port (the phone app stopped), `start()` serves again on the same port. With `stamp=True` each
frame carries its index as a row of black/white blocks (read back by `read_stamp`) and `sent[i]`
is the time.monotonic() it was written, so a benchmark can time the stream.
"""

from __future__ import annotations

import contextlib
import socket
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import cv2
import numpy as np

BLOCK, BITS = 16, 12  # stamp: 12 blocks of 16x16 px along the top-left edge


def stamp(bgr: np.ndarray, index: int) -> np.ndarray:
    out = bgr.copy()
    for b in range(BITS):
        out[:BLOCK, b * BLOCK:(b + 1) * BLOCK] = 255 if (index >> b) & 1 else 0
    return out


def read_stamp(rgb: np.ndarray, mirrored: bool = False) -> int:
    """The index `stamp` wrote (from the frame as a FrameSource gives it)."""
    img = rgb[:, ::-1] if mirrored else rgb
    bits = [img[2:BLOCK - 2, b * BLOCK + 2:(b + 1) * BLOCK - 2].mean() > 127 for b in range(BITS)]
    return sum(1 << b for b, on in enumerate(bits) if on)


def clip_jpegs(clip: Path, limit: int | None = None, stamped: bool = False) -> tuple[list[bytes], float]:
    """The clip's frames as JPEG bytes, and its fps."""
    cap = cv2.VideoCapture(str(clip))
    fps = cap.get(cv2.CAP_PROP_FPS) or 30.0
    out: list[bytes] = []
    while limit is None or len(out) < limit:
        ok, bgr = cap.read()
        if not ok:
            break
        if stamped:
            bgr = stamp(bgr, len(out))
        out.append(cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, 85])[1].tobytes())
    cap.release()
    return out, float(fps)


class MjpegServer:
    """Serves `clip` (looping) as multipart/x-mixed-replace JPEG at its fps on 127.0.0.1."""

    def __init__(self, clip: Path, fps: float | None = None, limit: int | None = None,
                 stamped: bool = False, loop: bool = True) -> None:
        self.jpegs, clip_fps = clip_jpegs(clip, limit, stamped)
        self.fps = fps or clip_fps
        self.loop = loop
        self.sent: dict[int, float] = {}
        self.served = 0  # frames written, over every connection
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            self.port = s.getsockname()[1]
        self._server: ThreadingHTTPServer | None = None
        self._stopping = threading.Event()

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}/video"

    def start(self) -> MjpegServer:
        self._stopping.clear()
        owner = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: object) -> None:
                pass

            def do_GET(self) -> None:
                owner._stream(self)

        ThreadingHTTPServer.allow_reuse_address = True
        self._server = ThreadingHTTPServer(("127.0.0.1", self.port), Handler)
        self._server.daemon_threads = True
        threading.Thread(target=self._server.serve_forever, daemon=True).start()
        return self

    def _stream(self, req: BaseHTTPRequestHandler) -> None:
        req.send_response(200)
        req.send_header("Content-Type", "multipart/x-mixed-replace; boundary=frame")
        req.send_header("Cache-Control", "no-cache")
        req.end_headers()
        i, due = 0, time.monotonic()
        with contextlib.suppress(OSError):
            while not self._stopping.is_set() and (self.loop or i < len(self.jpegs)):
                jpg = self.jpegs[i % len(self.jpegs)]
                head = b"--frame\r\nContent-Type: image/jpeg\r\nContent-Length: %d\r\n\r\n" % len(jpg)
                self.sent[i] = time.monotonic()
                req.wfile.write(head + jpg + b"\r\n")
                req.wfile.flush()
                self.served += 1
                i += 1
                due += 1.0 / self.fps
                self._stopping.wait(max(0.0, due - time.monotonic()))
        with contextlib.suppress(OSError):
            req.connection.shutdown(socket.SHUT_RDWR)

    def stop(self) -> None:
        """End every stream and close the port, as a phone app that is switched off."""
        self._stopping.set()
        if self._server is not None:
            self._server.shutdown()
            self._server.server_close()
            self._server = None

    def __enter__(self) -> MjpegServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()
