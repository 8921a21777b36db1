"""A phone as the camera: CameraSource on a real MJPEG-over-HTTP stream served on loopback from a
recorded clip (tests/mjpeg.py), through OpenCV's FFmpeg; stopping the server and starting it again."""

from __future__ import annotations

import itertools
import socket
import threading
import time
from pathlib import Path

import pytest

from gesture_gym.errors import UserError
from gesture_gym.vision.camera import CameraSource, open_source
from gesture_gym.vision.frames import CameraStalled
from gesture_gym.vision.stream import is_stream_url, redact
from tests.mjpeg import MjpegServer, read_stamp


@pytest.fixture
def server(media: Path):
    with MjpegServer(media / "one_hand_sweep.mp4", limit=48, stamped=True) as srv:
        yield srv


def test_stream_urls_are_told_from_indices_and_files() -> None:
    assert is_stream_url("http://192.168.1.20:8080/video") and is_stream_url(" RTSP://cam/live")
    assert not is_stream_url("0") and not is_stream_url("clip.mp4") and not is_stream_url(3)
    assert redact("http://me:secret@10.0.0.2:8080/video") == "http://10.0.0.2:8080/video"
    assert redact("rtsp://cam.local/live") == "rtsp://cam.local/live"


def test_stream_gives_the_clip_newest_frame_first(server: MjpegServer) -> None:
    with open_source(server.url) as src:
        assert isinstance(src, CameraSource)
        assert (src.width, src.height, src.frame_count) == (640, 360, None)
        assert src.name == f"camera {server.url}"
        got = []
        for frame in itertools.islice(src, 12):
            got.append(read_stamp(frame.rgb, mirrored=True))
            if len(got) % 4 == 0:
                time.sleep(0.2)  # a slow consumer: the frames sent meanwhile are skipped
        assert got == sorted(set(got))  # each frame once, in order
        assert max(got) - min(got) > len(got)  # frames were dropped, not queued
        assert frame.rgb.shape == (360, 640, 3) and frame.rgb.flags.c_contiguous


def test_stream_that_stops_stalls_then_resumes_when_it_comes_back(server: MjpegServer) -> None:
    with CameraSource(server.url, timeout=0.8, reconnect=0.2) as src:
        first = next(iter(src))
        server.stop()
        t0 = time.monotonic()
        with pytest.raises(CameraStalled, match=r"sent no frame for 0\.8 s"):
            for _ in src:
                pass
        assert 0.7 < time.monotonic() - t0 < 3.0
        time.sleep(0.5)  # down for a while: the capture thread keeps trying
        server.start()
        frame = next(iter(src))
        assert frame.index > first.index and frame.t > first.t + 1.0
        assert src.reconnects == 1
        assert read_stamp(frame.rgb, mirrored=True) < 10  # the stream started again from its start


def test_stream_that_does_not_open_is_one_line() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # nothing listens here
    with pytest.raises(UserError) as err:
        CameraSource(f"http://user:pw@127.0.0.1:{port}/video", timeout=0.5)
    message = str(err.value)
    assert message.startswith(f"camera http://127.0.0.1:{port}/video did not open within 0.5 s")
    assert "pw" not in message and "\n" not in message


def test_record_takes_a_stream_url(server: MjpegServer, tmp_path: Path, capsys) -> None:
    from gesture_gym.cli import main
    from gesture_gym.vision.frames import VideoSource

    out = tmp_path / "phone.mp4"
    assert main(["record", "--camera", server.url, "--out", str(out), "--seconds", "1.5",
                 "--countdown", "0", "--fps", "10"]) == 0
    assert f"REC  camera {server.url}" in capsys.readouterr().err
    with VideoSource(out, mirror=False) as clip:
        assert (clip.width, clip.height) == (640, 360) and 10 <= clip.frame_count <= 16
    assert main(["record", "--camera", "phone", "--out", str(tmp_path / "x.mp4")]) == 2


def _handed_on(src: CameraSource, seconds: float) -> list[int]:
    seen, end = [], time.monotonic() + seconds
    while time.monotonic() < end:
        frame = src.latest()
        if frame is not None and (not seen or frame.index != seen[-1]):
            seen.append(frame.index)
        time.sleep(0.005)
    return seen


def test_an_idle_stream_is_closed_and_opened_afresh_after(server: MjpegServer) -> None:
    """While T trains nobody tracks: the camera reads nothing (the stream is closed, so nothing
    is decoded and no backlog builds up) and, wanted again, opens the stream afresh."""
    with CameraSource(server.url) as src:
        busy = _handed_on(src, 1.0)
        src.idle.set()
        time.sleep(0.6)
        served = server.served
        idle = _handed_on(src, 1.5)
        assert server.served - served <= 2  # the server writes into a closed connection no more
        src.idle.clear()
        back = _handed_on(src, 1.0)
    assert len(busy) >= 10 and len(back) >= 10  # the clip's 30 fps (a loaded machine: 10 or more)
    assert len(idle) <= 1  # nothing read: at most the frame in hand when it went idle
    assert len(set(back) - set(idle)) >= 10  # fresh frames again


@pytest.mark.parametrize("idle_for", [1.2, 1.0])  # 1.2 s: a wait for a frame ends as it is cleared
def test_an_idle_camera_is_not_a_stalled_one(server: MjpegServer, idle_for: float) -> None:
    """Iterating an idle camera waits (no CameraStalled for the frames it does not read), also
    in the moment it is wanted again."""
    errors: list[BaseException] = []
    got: list[int] = []

    with CameraSource(server.url, timeout=0.4) as src:
        def consume() -> None:
            try:
                for frame in src:
                    got.append(frame.index)
            except CameraStalled as exc:
                errors.append(exc)

        src.idle.set()
        time.sleep(0.2)
        reader = threading.Thread(target=consume, daemon=True)
        reader.start()
        time.sleep(idle_for)  # its timeouts, three of them with 1.2 s
        before = len(got)
        src.idle.clear()
        time.sleep(1.0)
        after = len(got)
    reader.join(timeout=2.0)
    assert not errors and before <= 1 and after >= before + 10


def test_pausing_the_tracking_makes_the_camera_idle(server: MjpegServer) -> None:
    from gesture_gym.vision.worker import TrackingWorker

    with CameraSource(server.url) as src:
        worker = TrackingWorker(src, tracker=None)  # not started: pausing is the worker's bookkeeping
        worker.pause(True)
        assert worker.paused.is_set() and src.idle.is_set()
        worker.arrived, worker.arrived_at = "a frame from before", time.monotonic() - 30.0
        worker.pause(False)
        assert not worker.paused.is_set() and not src.idle.is_set() and worker.resumed_at is not None
        assert worker.arrived is None  # taken before the pause: never tracked after it
        assert time.monotonic() - worker.arrived_at < 1.0  # the stall clock starts afresh
