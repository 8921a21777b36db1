"""gesture_gym/progress.py: drawn on a terminal only, with the key=value postfix."""

from __future__ import annotations

import io

from gesture_gym.progress import Progress


class FakeTTY(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_silent_when_not_a_terminal() -> None:
    s = io.StringIO()
    with Progress(5, "x", stream=s) as p:
        for _ in range(5):
            p.update(ret=-1.5)
    assert s.getvalue() == "" and p.n == 5 and not p.enabled


def test_draws_bar_and_postfix_on_a_terminal() -> None:
    s = FakeTTY()
    p = Progress(4, "train", stream=s, min_interval=0.0)
    p.update(2, ret=-123.456, avg=-1500.0)
    assert "train" in s.getvalue() and " 50%" in s.getvalue() and "2/4" in s.getvalue()
    assert "ret=-123.5" in s.getvalue() and "avg=-1500" in s.getvalue()
    p.update(2)
    p.close()
    p.close()
    text = s.getvalue()
    assert text.endswith("\n") and text.count("\n") == 1
    assert "100%" in text and "4/4" in text
    assert "ret=-123.5" in p.line()  # the postfix stays until replaced


def test_unknown_total() -> None:
    p = Progress(None, "frames", stream=FakeTTY(), min_interval=0.0)
    p.update(7, fps=30.0)
    assert p.line().startswith("frames 7 [") and "fps=30" in p.line()
