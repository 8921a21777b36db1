import os
import stat

import pytest

from app import atomic


def test_write_json_is_stable_and_readable_by_others(tmp_path):
    path = tmp_path / "r.json"
    atomic.write_json(path, {"b": 1, "a": [1.5, 2]})
    first = path.read_bytes()
    atomic.write_json(path, {"a": [1.5, 2], "b": 1})
    assert path.read_bytes() == first  # sorted keys: same object, same bytes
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
