"""Atomic writes: a file a user keeps is either the old one or the complete new one."""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_umask()  # what open() would give: mkstemp's files are 0600


def publish(tmp: str | Path, path: str | Path) -> None:
    """Move a finished temporary file onto `path` in one step, with the usual file permissions."""
    os.chmod(tmp, _FILE_MODE)
    os.replace(tmp, path)


@contextlib.contextmanager
def atomic_path(path: str | Path, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path beside `path`; on success it replaces `path`, on error it is removed.

    `suffix` defaults to the target's own (writers such as cv2.VideoWriter pick a format by it).
    A target that exists and is not a regular file (a device, a FIFO, a symlink) is refused, not replaced.
    """
    from gesture_gym.outputs import refuse_special

    path = Path(path)
    refuse_special(path)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=suffix if suffix is not None else path.suffix,
        dir=path.parent,
    )
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        with open(tmp_path, "rb+") as f:
            os.fsync(f.fileno())
        publish(tmp_path, path)
    except OSError as exc:
        tmp_path.unlink(missing_ok=True)
        if exc.filename is None or str(exc.filename) == str(tmp_path):
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc  # the user's name
        raise
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise


def write_bytes(path: str | Path, data: bytes) -> None:
    """Write `data` to `path` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)


def write_json(path: str | Path, obj: Any) -> None:
    """Write `obj` as indented, key-sorted JSON (stable bytes for the same object), atomically."""
    write_bytes(path, (json.dumps(obj, indent=1, sort_keys=True) + "\n").encode())


def check_video(tmp: str | Path, frames: int, path: str | Path) -> None:
    """Before a video is renamed into place: it must decode all `frames` frames, or UserError.

    OpenCV's VideoWriter never reports a failed write (a full disk, a vanished folder), so the file
    is read back; the caller removes `tmp` on the error."""
    import cv2

    from gesture_gym.errors import UserError
    from gesture_gym.quiet import quiet_native

    readable = 0
    with quiet_native():
        cap = cv2.VideoCapture(str(tmp))
        try:
            while cap.isOpened() and cap.grab():
                readable += 1
        finally:
            cap.release()
    if readable < frames:
        raise UserError(f"{path} could not be written completely ({readable} of {frames} frames "
                        "readable): the disk may be full or the folder not writable; free some space "
                        "and run it again (nothing was left under that name)")


_IMAGE_ENDS = {".png": b"IEND\xaeB`\x82", ".jpg": b"\xff\xd9", ".jpeg": b"\xff\xd9"}  # last bytes


def check_image(tmp: str | Path, path: str | Path) -> None:
    """Inside `atomic_path`: the PNG or JPEG at `tmp` is whole (SDL does not report a failed write),
    or UserError."""
    from gesture_gym.errors import UserError

    end = _IMAGE_ENDS.get(Path(path).suffix.lower(), _IMAGE_ENDS[".png"] if str(tmp).endswith(".png")
                          else None)
    if end is None:
        return
    with open(tmp, "rb") as f:
        f.seek(0, os.SEEK_END)
        f.seek(max(0, f.tell() - len(end)))
        whole = f.read() == end
    if not whole:
        raise UserError(f"{path} could not be written completely: the disk may be full or the folder "
                        "not writable; free some space and run it again (nothing was left under that name)")
