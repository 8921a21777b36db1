"""Silence the native libraries' console chatter (MediaPipe, LiteRT, FFmpeg, OpenCV)."""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
import threading
from collections.abc import Iterator

import cv2

# Set GESTURE_GYM_VERBOSE=1 to see what the native libraries print.
VERBOSE = os.environ.get("GESTURE_GYM_VERBOSE", "") not in ("", "0")
if not VERBOSE:  # FFmpeg's own log (a network camera's "Stream ends prematurely"), read when it starts
    os.environ.setdefault("OPENCV_FFMPEG_LOGLEVEL", "-8")
    # OpenCV's own warnings come from its reader threads at any time, outside any quiet block: a
    # stream's reconnect logs "Stream timeout triggered after 30000 ms" through cv2's logger
    cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)

_lock = threading.Lock()
_depth = 0  # quiet_native blocks open now, over all threads
_saved: tuple[int | None, int] | None = None  # (the real fd 2, OpenCV's log level)


def _enter() -> None:
    global _depth, _saved
    with _lock:
        _depth += 1
        if _depth > 1:
            return
        level = cv2.utils.logging.getLogLevel()
        cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
        with contextlib.suppress(OSError, ValueError, AttributeError):
            sys.stderr.flush()
        try:
            real = os.dup(2)
            with tempfile.TemporaryFile() as sink:  # fd 2 keeps it open; it vanishes on restore
                os.dup2(sink.fileno(), 2)
        except OSError:  # no fd 2 (e.g. a windowed app): nothing to silence
            real = None
        _saved = (real, level)


def _exit() -> None:
    global _depth, _saved
    with _lock:
        _depth -= 1
        if _depth > 0 or _saved is None:
            return
        real, level = _saved
        _saved = None
        if real is not None:
            os.dup2(real, 2)
            os.close(real)
        cv2.utils.logging.setLogLevel(level)


@contextlib.contextmanager
def quiet_native() -> Iterator[None]:
    """Send what C/C++ code writes to stderr (fd 2) nowhere, and mute OpenCV, for the block.

    Safe to nest and to use from several threads at once: stderr comes back when the last ends.
    """
    if VERBOSE:
        yield
        return
    _enter()
    try:
        yield
    finally:
        _exit()
