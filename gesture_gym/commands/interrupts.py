"""Ctrl-C in a long command: the first press asks the work to stop cleanly, a second is final."""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager


@contextmanager
def first_ctrl_c_stops(stop: Callable[[], None]) -> Iterator[list[bool]]:
    """Inside, a first Ctrl-C calls `stop()` and is recorded in the list yielded; a second raises
    KeyboardInterrupt. Off the main thread (a sweep's Ray worker) signals cannot be caught: Ray
    stops the run, and nothing is installed."""
    pressed: list[bool] = []
    if threading.current_thread() is not threading.main_thread():
        yield pressed
        return

    def on_sigint(signum: int, frame: object) -> None:
        pressed.append(True)
        stop()
        signal.signal(signal.SIGINT, signal.default_int_handler)

    old = signal.signal(signal.SIGINT, on_sigint)
    try:
        yield pressed
    finally:
        signal.signal(signal.SIGINT, old)
