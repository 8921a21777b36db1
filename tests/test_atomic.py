import errno
import json
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import cv2
import numpy as np
import pytest

from gesture_gym import atomic
from gesture_gym.errors import UserError
from gesture_gym.outputs import special_kind

REPO = Path(__file__).resolve().parents[1]


def test_write_json_is_stable_and_readable_by_others(tmp_path):
    path = tmp_path / "r.json"
    atomic.write_json(path, {"b": 1, "a": [1.5, 2]})
    first = path.read_bytes()
    atomic.write_json(path, {"a": [1.5, 2], "b": 1})
    assert path.read_bytes() == first  # sorted keys: same object, same bytes
    assert first == b'{\n "a": [\n  1.5,\n  2\n ],\n "b": 1\n}\n'  # indented by one, a final newline
    assert json.loads(first) == {"a": [1.5, 2], "b": 1}
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "keep.txt"
    path.write_text("old")
    with pytest.raises(RuntimeError), atomic.atomic_path(path) as tmp:
        tmp.write_text("half")
        raise RuntimeError("crash mid-write")
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["keep.txt"]


# A write that fails part-way, three ways (an exception inside the write, a full disk, a kill): the
# old file stays whole and nothing is left beside it. A writer that wrote straight into the target
# would leave it half-written in each.

OLD = b"old contents a user keeps\n"
NEW = bytes(range(256)) * 8192  # 2 MiB


class _HalfThenFail:
    """A file object whose write() writes half of what it is given, then raises or blocks."""

    def __init__(self, f, then):
        self._f, self._then = f, then

    def write(self, data):
        view = memoryview(data)
        self._f.write(view[: len(view) // 2])
        self._f.flush()
        self._then()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._f.close()

    def __getattr__(self, name):
        return getattr(self._f, name)


def _fail_writes(monkeypatch, then):
    real_open = Path.open

    def half_open(self, mode="r", *args, **kwargs):
        f = real_open(self, mode, *args, **kwargs)
        return _HalfThenFail(f, then) if "w" in mode else f

    monkeypatch.setattr(Path, "open", half_open)


def _only_the_target(folder: Path, name: str) -> None:
    assert sorted(p.name for p in folder.iterdir()) == [name]


@pytest.mark.parametrize("writer", ["write_bytes", "write_json"])
def test_an_exception_inside_the_write_keeps_the_old_file(tmp_path, monkeypatch, writer):
    path = tmp_path / "policy.pt"
    path.write_bytes(OLD)

    def disk_full():
        raise OSError(errno.ENOSPC, "No space left on device")

    _fail_writes(monkeypatch, disk_full)
    with pytest.raises(OSError, match="No space"):
        if writer == "write_bytes":
            atomic.write_bytes(path, NEW)
        else:
            atomic.write_json(path, {"steps": list(range(100000))})
    monkeypatch.undo()
    assert path.read_bytes() == OLD
    _only_the_target(tmp_path, "policy.pt")


def test_a_failed_first_write_leaves_nothing(tmp_path, monkeypatch):
    def boom():
        raise OSError(errno.EIO, "I/O error")

    _fail_writes(monkeypatch, boom)
    with pytest.raises(OSError):
        atomic.write_bytes(tmp_path / "results.json", NEW)
    monkeypatch.undo()
    assert list(tmp_path.iterdir()) == []


FULL_DISK = textwrap.dedent("""
    import errno, os, sys
    from pathlib import Path
    from gesture_gym import atomic
    target = Path("/mnt/kept.bin")
    old = sys.stdin.buffer.read()
    target.write_bytes(old)
    try:
        atomic.write_bytes(target, bytes(2 * 1024 * 1024))  # 2 MiB onto a 1 MiB disk
    except OSError as e:
        assert e.errno == errno.ENOSPC, e
        print("ENOSPC")
    print(target.read_bytes() == old)
    print(*sorted(os.listdir("/mnt")))
""")


def _can_mount_tmpfs() -> bool:
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "-m", "sh", "-c", "mount -t tmpfs -o size=1m tmpfs /mnt"],
                           capture_output=True)
    return probe.returncode == 0


@pytest.mark.skipif(not _can_mount_tmpfs(), reason="needs root (unshare -m and a tmpfs mount) for a full disk")
def test_a_full_disk_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    script = tmp_path / "full.py"
    script.write_text(FULL_DISK)
    out = subprocess.run(
        ["unshare", "-m", "sh", "-c", f'mount -t tmpfs -o size=1m tmpfs /mnt && "{sys.executable}" "{script}"'],
        input=OLD, capture_output=True, cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)}, timeout=60,
    )
    assert out.returncode == 0, out.stderr.decode()
    assert out.stdout.decode().split("\n")[:3] == ["ENOSPC", "True", "kept.bin"]


KILLED = textwrap.dedent("""
    import signal, sys, time
    from pathlib import Path
    from gesture_gym import atomic
    # Ctrl-C as in a terminal, even under a runner started in the background (SIGINT inherited ignored)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    real_open = Path.open

    class Half:
        def __init__(self, f):
            self.f = f
        def write(self, data):
            self.f.write(memoryview(data)[: len(data) // 2])
            self.f.flush()
            print("HALF", flush=True)
            time.sleep(60)
        def __enter__(self):
            return self
        def __exit__(self, *exc):
            self.f.close()

    def half_open(self, mode="r", *a, **k):
        f = real_open(self, mode, *a, **k)
        return Half(f) if "w" in mode else f

    Path.open = half_open
    atomic.write_bytes(sys.argv[1], bytes(1024 * 1024))
""")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL])
def test_a_writer_killed_mid_write_leaves_the_old_file(tmp_path, sig):
    path = tmp_path / "checkpoint.ckpt"
    path.write_bytes(OLD)
    proc = subprocess.Popen([sys.executable, "-c", KILLED, str(path)], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)})
    try:
        assert proc.stdout.readline() == b"HALF\n"  # half of the new bytes are on disk somewhere
        proc.send_signal(sig)
        proc.wait(timeout=20)
    finally:
        proc.kill()
    assert proc.returncode != 0
    assert path.read_bytes() == OLD
    others = sorted(p.name for p in tmp_path.iterdir() if p != path)
    if sig == signal.SIGINT:  # Ctrl-C: the temporary is removed on the way out
        assert others == []
    else:  # SIGKILL cannot be cleaned up after: the half-written temporary is hidden beside it
        assert len(others) == 1 and others[0].startswith(".checkpoint.ckpt.")


# Mutants: What the core group's mutation run left (bench/mutation.py
# --group core): a picture or a video checked whole before it gets its name, the scoreboard's fallback board,
# leagues and day, an env closed under a live window, the rate limit's edges, the mapper's refusals and
# openness on a wide image, an episode cut by its time limit, CartPole drawn in human mode.


LOST = ("could not be written completely: the disk may be full or the folder not writable; free some "
        "space and run it again (nothing was left under that name)")


def whole(message: str) -> str:
    return "^" + re.escape(message) + "$"


def _image(ext: str) -> bytes:
    picture = np.zeros((24, 32, 3), np.uint8)
    picture[4:20, 6:26] = (40, 180, 250)
    ok, data = cv2.imencode(ext, picture)
    assert ok
    return data.tobytes()


def _video(path: Path, frames: int) -> None:
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 10.0, (32, 24))
    assert writer.isOpened()
    for i in range(frames):
        writer.write(np.full((24, 32, 3), 20 * i, np.uint8))
    writer.release()


@pytest.mark.mutant
@pytest.mark.parametrize(("name", "ext"), [("shot.png", ".png"), ("SHOT.PNG", ".png"),
                                           ("photo.jpg", ".jpg"), ("PHOTO.JPG", ".jpg"),
                                           ("photo.jpeg", ".jpg")])
def test_a_picture_is_kept_whole_or_not_at_all(tmp_path: Path, name: str, ext: str) -> None:
    path, data = tmp_path / name, _image(ext)
    with atomic.atomic_path(path) as tmp:  # the temporary gets the user's suffix, as the game's does
        tmp.write_bytes(data)
        atomic.check_image(tmp, path)
    assert path.read_bytes() == data
    path.unlink()
    for cut in (1, len(data) // 2):
        with pytest.raises(UserError, match=whole(f"{path} {LOST}")), atomic.atomic_path(path) as tmp:
            tmp.write_bytes(data[:-cut])
            atomic.check_image(tmp, path)
        assert list(tmp_path.iterdir()) == []  # neither the picture nor a temporary


@pytest.mark.mutant
def test_a_png_saved_under_another_name_is_checked_by_its_temporary(tmp_path: Path) -> None:
    """The summary, the curves and the round plots are PNGs whatever the name: suffix=".png"."""
    data = _image(".png")
    for name in ("summary", "curve.out"):
        path = tmp_path / name
        with atomic.atomic_path(path, suffix=".png") as tmp:
            tmp.write_bytes(data)
            atomic.check_image(tmp, path)
        assert path.read_bytes() == data
        with pytest.raises(UserError, match=whole(f"{path} {LOST}")), \
                atomic.atomic_path(path, suffix=".png") as tmp:
            tmp.write_bytes(data[:-3])
            atomic.check_image(tmp, path)
        assert path.read_bytes() == data  # the old one kept


@pytest.mark.mutant
def test_a_format_without_a_known_end_is_not_judged(tmp_path: Path) -> None:
    path = tmp_path / "shot.bmp"  # a screenshot in another format pygame writes: nothing to check
    with atomic.atomic_path(path) as tmp:
        tmp.write_bytes(b"BM" + bytes(100))
        atomic.check_image(tmp, path)
    assert path.stat().st_size == 102


@pytest.mark.mutant
def test_a_video_must_decode_every_frame_written(tmp_path: Path) -> None:
    tmp, path = tmp_path / ".replay.mp4.tmp.mp4", tmp_path / "replay.mp4"
    _video(tmp, 5)
    atomic.check_video(tmp, 5, path)  # all five there
    atomic.check_video(tmp, 4, path)
    message = (f"{path} could not be written completely (5 of 6 frames readable): the disk may be full "
               "or the folder not writable; free some space and run it again (nothing was left under "
               "that name)")
    with pytest.raises(UserError, match=whole(message)):
        atomic.check_video(tmp, 6, path)
    tmp.write_bytes(tmp.read_bytes()[:200])  # cut by a full disk: no frame decodes
    with pytest.raises(UserError, match=r"\(0 of 5 frames readable\)"):
        atomic.check_video(tmp, 5, path)


@pytest.mark.mutant
def test_reading_the_umask_leaves_it_as_it_was() -> None:
    before = os.umask(0o027)
    try:
        assert atomic._umask() == 0o027
        assert os.umask(0o027) == 0o027  # unchanged: files made afterwards keep their permissions
    finally:
        os.umask(before)


# Hardening: #30 class 1: one output rule for every command. An
# output that is one of the command's inputs, or a target that exists and is not a regular file (a FIFO, a
# symlink, a device), is refused before any work, and the file there is left as it was.


@pytest.mark.hardening
def test_atomic_writes_hold_the_rule_for_default_paths(tmp_path: Path) -> None:
    """A default output (no flag was checked) goes through atomic_path, which refuses the same targets."""
    fifo = tmp_path / "results.json"
    os.mkfifo(fifo)
    with pytest.raises(UserError, match="FIFO"):
        atomic.write_json(fifo, {"a": 1})
    assert special_kind(fifo) is not None and not list(tmp_path.glob(".results.json.*"))
