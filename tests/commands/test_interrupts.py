"""Ctrl-C in the middle of `replay` and of `play`: exit status 130 and one line, never a traceback,
and nothing half-written left behind (real runs on a real clip, interrupted by a real SIGINT)."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CLIP = "two_hands.mp4"  # 15 s: long enough to be interrupted in the middle


NATIVE = re.compile(r"^(?:[IWEF]\d{4} \d\d:\d\d:\d\d\.\d+ +\d+ \S+:\d+\]|INFO: |WARNING: All log messages)")


def _own_lines(err: str) -> list[str]:
    """stderr without the lines MediaPipe's threads log in glog's format as they are torn down (they
    come or not with the timing of the signal); a traceback or a second line of ours still shows."""
    return [ln for ln in err.strip().splitlines() if not NATIVE.match(ln)]


def threads(pid: int) -> int:
    status = Path(f"/proc/{pid}/status").read_text()
    return int(next(line for line in status.splitlines() if line.startswith("Threads:")).split()[1])


def interrupt(argv: list[str], running) -> subprocess.CompletedProcess:
    """Start `gesture-gym argv`, wait until running(pid) says it is at work, press Ctrl-C."""
    # Ctrl-C as in a terminal, even under a runner started in the background (SIGINT inherited
    # ignored, and Python then never installs its KeyboardInterrupt handler)
    p = subprocess.Popen([sys.executable, "-m", "gesture_gym", *argv], cwd=REPO, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 90
        while p.poll() is None and not running(p.pid):
            assert time.monotonic() < deadline, "the command never got going"
            time.sleep(0.05)
        assert p.poll() is None, "it finished before it could be interrupted"
        time.sleep(0.3)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        p.kill()
    return subprocess.CompletedProcess(argv, p.returncode, out, err)


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc to see the run start")
def test_ctrl_c_in_replay_exits_130_and_leaves_no_output(media, model_path, tmp_path):
    out = tmp_path / "out"
    # pressed once frames are being encoded into the video's temporary: in the middle of the replay
    done = interrupt(["replay", str(media / CLIP), "--out", str(out), "--model", str(model_path)],
                     lambda pid: out.is_dir() and any(f.stat().st_size > 20_000 for f in out.glob(".replay.*")))
    assert done.returncode == 130
    assert done.stderr.strip().splitlines() == ["gesture-gym replay: interrupted"]
    assert list(out.iterdir()) == []  # neither results.json nor replay.mp4, nor their temporaries


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc to see the run start")
def test_ctrl_c_in_play_exits_130_with_one_line(media, model_path, tmp_path):
    results = tmp_path / "play.json"
    done = interrupt(["play", "--headless", "--video", str(media / CLIP), "--mode", "solo", "--rounds", "1",
                      "--round-seconds", "14", "--results", str(results), "--scoreboard",
                      str(tmp_path / "board.sqlite3"), "--model", str(model_path)],
                     lambda pid: threads(pid) >= 8)  # MediaPipe's threads: tracking has begun
    assert done.returncode == 130
    assert _own_lines(done.stderr) == ["gesture-gym play: interrupted"]
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith("board.sqlite3")) == []
