"""Tests of gesture_gym/commands/replay.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gesture_gym.cli import main
from gesture_gym.outputs import special_kind
from tests.commands.kit import Cap, _one_line

# Hardening: #30 class 1: one output rule for every command. An
# output that is one of the command's inputs, or a target that exists and is not a regular file (a FIFO, a
# symlink, a device), is refused before any work, and the file there is left as it was.


@pytest.mark.hardening
def test_replay_refuses_a_fifo_as_its_results(clip: Path, tmp_path: Path, capsys: Cap) -> None:
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / "results.json")
    assert main(["replay", str(clip), "--out", str(out)]) == 2
    assert "FIFO" in _one_line(capsys.readouterr().err)
    assert special_kind(out / "results.json") == "a FIFO (named pipe)"


# Hardening: #10's faults in `replay`: a full disk, a damaged clip, an
# output that is the input, a stale video, `replay 5`, SIGTERM. Real MediaPipe on the shipped demo clip (cut
# to a short clip here).


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_an_output_that_is_the_input_is_refused(short_clip: Path, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """Class 10: `replay DIR/replay.mp4 --out DIR` would overwrite the clip."""
    clip = tmp_path / "replay.mp4"
    shutil.copy(short_clip, clip)
    before = clip.read_bytes()
    assert main(["replay", str(clip), "--out", str(tmp_path)]) == 2
    assert "choose another --out" in _one_line(capsys.readouterr().err)
    assert clip.read_bytes() == before and not (tmp_path / "results.json").exists()


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_replay_of_a_number_is_a_file_not_a_camera(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    """Class 11: `replay 5` looks for a file called 5; the hint names no flag replay lacks."""
    assert main(["replay", "5", "--out", str(tmp_path / "out")]) == 2
    line = _one_line(capsys.readouterr().err)
    assert "not found" in line and "--video" not in line and "camera 5 did not open" not in line


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_no_video_removes_an_older_replay_video(short_clip: Path, tmp_path: Path) -> None:
    """Class 11: results.json and a replay.mp4 from another run are never left side by side."""
    (tmp_path / "replay.mp4").write_bytes(b"an older run's video")
    assert main(["replay", str(short_clip), "--out", str(tmp_path), "--no-video"]) == 0
    assert (tmp_path / "results.json").is_file() and not (tmp_path / "replay.mp4").exists()


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_a_cut_clip_is_marked_partial_and_exits_2_unless_allowed(short_clip: Path, tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """Class 5: frames read against the container's count; --allow-partial accepts it."""
    data = short_clip.read_bytes()
    cut = tmp_path / "cut.avi"
    cut.write_bytes(data[: len(data) // 2])
    assert main(["replay", str(cut), "--out", str(tmp_path / "a"), "--no-video"]) == 2
    line = _one_line(capsys.readouterr().err)
    assert "of the 48 frames" in line and "--allow-partial" in line
    results = json.loads((tmp_path / "a" / "results.json").read_text())
    assert results["partial"]["frame_count"] == 48 and results["partial"]["frames_read"] < 48
    assert main(["replay", str(cut), "--out", str(tmp_path / "b"), "--no-video", "--allow-partial"]) == 0
    assert "warning" in _one_line(capsys.readouterr().err)
    assert json.loads((tmp_path / "b" / "results.json").read_text())["partial"] == results["partial"]


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_a_full_disk_leaves_no_replay_video_under_its_name(short_clip: Path, tmp_path: Path) -> None:
    """Class 2: OpenCV's writer fails silently on a full disk; the video is read back before it
    gets its name, and the run ends in one line, exit 2, with no file half-written."""
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        pytest.skip("needs root and unshare for a small tmpfs (CI runs as root)")
    disk = tmp_path / "disk"
    disk.mkdir()
    script = (f"mount -t tmpfs -o size=256k tmpfs {disk} && cd {tmp_path} && "
              f"{sys.executable} -m gesture_gym replay {short_clip} --out disk/out; echo rc=$?; ls -A disk/out")
    r = subprocess.run(["unshare", "-m", "sh", "-c", script], text=True, capture_output=True,
                       timeout=300, env={**os.environ})
    if "rc=" not in r.stdout:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    assert "rc=2" in r.stdout, r.stdout + r.stderr
    line = _one_line(r.stderr)
    assert "replay.mp4" in line and ("disk may be full" in line or "No space" in line)
    assert r.stdout.split("rc=2", 1)[1].split() == []  # no replay.mp4, no results.json, no temp file


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_sigterm_stops_a_replay_as_ctrl_c_does(demo_clip: Path, tmp_path: Path) -> None:
    """Class 9: pygame is up (drawing the video); SIGTERM still stops it, leaving no output."""
    proc = subprocess.Popen([sys.executable, "-m", "gesture_gym", "replay", str(demo_clip), "--out", "out"],
                            cwd=tmp_path, text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 60
        while not list((tmp_path / "out").glob(".replay.*")) and time.monotonic() < deadline:
            time.sleep(0.1)  # the video's temp file exists: frames are being drawn and encoded
        time.sleep(1.0)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)  # generous: CI and shared machines run loaded
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 143, err
    assert "interrupted" in _one_line(err)
    assert list((tmp_path / "out").iterdir()) == []
