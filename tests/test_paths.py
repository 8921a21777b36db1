from pathlib import Path

from gesture_gym import paths


def test_override_then_xdg_then_home(monkeypatch, tmp_path):
    monkeypatch.setenv("GESTURE_GYM_CACHE", str(tmp_path / "c"))
    assert paths.cache_dir() == tmp_path / "c"
    monkeypatch.delenv("GESTURE_GYM_CACHE")
    monkeypatch.delenv("GESTURE_GYM_DATA", raising=False)
    monkeypatch.setattr(paths.sys, "platform", "linux")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert paths.cache_dir() == tmp_path / "xdg" / "gesture-gym"
    monkeypatch.delenv("XDG_DATA_HOME", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert paths.data_dir() == Path(tmp_path / "home" / ".local" / "share" / "gesture-gym")
