"""Silence the native libraries' console chatter (MediaPipe, LiteRT, FFmpeg, OpenCV)."""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator

import cv2

# Set GESTURE_GYM_VERBOSE=1 to see what the native libraries print.
VERBOSE = os.environ.get("GESTURE_GYM_VERBOSE", "") not in ("", "0")


@contextlib.contextmanager
def quiet_native() -> Iterator[None]:
    """Send what C/C++ code writes to stderr (fd 2) into a discarded temp file, and mute OpenCV."""
    if VERBOSE:
        yield
        return
    level = cv2.utils.logging.getLogLevel()
    cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
    with contextlib.suppress(OSError, ValueError):
        sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # no fd 2 (e.g. a windowed app): nothing to silence
        saved = None
    try:
        with tempfile.TemporaryFile() as sink:
            if saved is not None:
                os.dup2(sink.fileno(), 2)
            try:
                yield
            finally:
                if saved is not None:
                    os.dup2(saved, 2)
    finally:
        if saved is not None:
            os.close(saved)
        cv2.utils.logging.setLogLevel(level)
