"""A tiny terminal progress bar on stderr, drawn only when stderr is a terminal."""

from __future__ import annotations

import shutil
import sys
import time
from typing import Any, TextIO


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}" if abs(value) < 1e4 else f"{value:.0f}"
    return str(value)


def _clock(seconds: float) -> str:
    seconds = int(max(seconds, 0))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


class Progress:
    """`Progress(total, label)`; `update(n=1, **postfix)` advances it, `close()` ends the line.

    Silent (but still counting) when the stream is not a terminal, so logs and pipes stay clean.
    """

    def __init__(
        self,
        total: int | None,
        label: str = "",
        stream: TextIO | None = None,
        min_interval: float = 0.1,
        enabled: bool | None = None,
    ) -> None:
        self.total = total
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = _isatty(self.stream) if enabled is None else enabled
        self.min_interval = min_interval
        self.n = 0
        self.postfix: dict[str, Any] = {}
        self._start = time.perf_counter()
        self._last_draw = 0.0
        self._closed = False

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def update(self, n: int = 1, **postfix: Any) -> None:
        """Advance by `n` and replace the shown key=value pairs with `postfix` (if any)."""
        self.n += n
        if postfix:
            self.postfix = postfix
        now = time.perf_counter()
        done = self.total is not None and self.n >= self.total
        if self.enabled and (done or now - self._last_draw >= self.min_interval):
            self._draw(now)

    def line(self, now: float | None = None) -> str:
        """The bar as one line of text (no carriage return)."""
        elapsed = (now if now is not None else time.perf_counter()) - self._start
        parts = [self.label] if self.label else []
        if self.total:
            frac = min(self.n / self.total, 1.0)
            width = 20
            filled = int(frac * width)
            parts.append(f"{frac * 100:3.0f}% |{'#' * filled}{'.' * (width - filled)}|")
            parts.append(f"{self.n}/{self.total}")
            eta = elapsed / self.n * (self.total - self.n) if self.n else 0.0
            parts.append(f"[{_clock(elapsed)}<{_clock(eta)}]")
        else:
            parts.append(f"{self.n} [{_clock(elapsed)}]")
        if self.postfix:
            parts.append(" ".join(f"{k}={_fmt(v)}" for k, v in self.postfix.items()))
        return " ".join(parts)

    def _draw(self, now: float) -> None:
        self._last_draw = now
        cols = shutil.get_terminal_size((100, 20)).columns
        text = self.line(now)[: max(cols - 1, 10)]
        self.stream.write("\r" + text.ljust(cols - 1))
        self.stream.flush()

    def close(self) -> None:
        """Draw the final state and end the line (once)."""
        if self._closed:
            return
        self._closed = True
        if self.enabled:
            self._draw(time.perf_counter())
            self.stream.write("\n")
            self.stream.flush()


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
