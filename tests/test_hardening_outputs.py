"""#30 class 1: one output rule for every command. An output that is one of the command's inputs, or a
target that exists and is not a regular file (a FIFO, a symlink, a device), is refused before any work,
and the file there is left as it was."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from gesture_gym import atomic
from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.outputs import check_output, special_kind

REPO = Path(__file__).resolve().parents[1]
Cap = pytest.CaptureFixture[str]


def _one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture()
def clip(demo_clip: Path, tmp_path: Path) -> Path:
    path = tmp_path / "clip.mp4"
    shutil.copy(demo_clip, path)
    return path


@pytest.mark.parametrize("flag", ["--results", "--screenshot"])
def test_play_refuses_to_write_over_its_clip(flag: str, clip: Path, capsys: Cap) -> None:
    before = clip.read_bytes()
    assert main(["play", "--headless", "--video", str(clip), flag, str(clip)]) == 2
    line = _one_line(capsys.readouterr().err)
    assert flag in line and "input" in line
    assert clip.read_bytes() == before


def test_play_refuses_a_screenshot_that_is_its_results(tmp_path: Path, capsys: Cap) -> None:
    out = str(tmp_path / "same.json")
    assert main(["play", "--headless", "--seconds", "30", "--results", out, "--screenshot", out]) == 2
    assert "--screenshot" in _one_line(capsys.readouterr().err)


def test_league_refuses_to_write_over_an_agent(tmp_path: Path, capsys: Cap) -> None:
    agent = tmp_path / "a.zip"
    agent.write_bytes(b"PK\x05\x06" + bytes(18))  # an empty zip: the check comes before any reading
    assert main(["league", str(agent), "--out", str(agent)]) == 2
    assert "input" in _one_line(capsys.readouterr().err)
    assert agent.read_bytes() == b"PK\x05\x06" + bytes(18)


def test_league_refuses_to_write_over_a_policy_manifest(tmp_path: Path,
                                                        capsys: Cap) -> None:
    """Our .pt reads the .json beside it: that is an input too."""
    for suffix in (".pt", ".json"):
        shutil.copy(REPO / "policies" / f"pendulum{suffix}", tmp_path / f"p{suffix}")
    before = (tmp_path / "p.json").read_bytes()
    assert main(["league", str(tmp_path / "p.pt"), "--out", str(tmp_path / "p.json")]) == 2
    assert "input" in _one_line(capsys.readouterr().err)
    assert (tmp_path / "p.json").read_bytes() == before


def test_report_refuses_to_write_over_its_results(tmp_path: Path, capsys: Cap) -> None:
    results = tmp_path / "r.json"
    results.write_text('{"turns": []}')
    assert main(["report", "--results", str(results), "--out", str(results)]) == 2
    assert "input" in _one_line(capsys.readouterr().err)
    assert results.read_text() == '{"turns": []}'


def test_report_refuses_a_fifo(tmp_path: Path, capsys: Cap) -> None:
    fifo = tmp_path / "pipe.html"
    os.mkfifo(fifo)
    assert main(["report", "--out", str(fifo)]) == 2
    assert "FIFO" in _one_line(capsys.readouterr().err)
    assert special_kind(fifo) == "a FIFO (named pipe)"  # not replaced by a plain file


def test_report_refuses_a_symlink_and_leaves_its_target(tmp_path: Path, capsys: Cap) -> None:
    target = tmp_path / "mine.txt"
    target.write_text("mine")
    link = tmp_path / "report.html"
    link.symlink_to(target)
    assert main(["report", "--out", str(link)]) == 2
    assert "symbolic link" in _one_line(capsys.readouterr().err)
    assert link.is_symlink() and target.read_text() == "mine"


def test_replay_refuses_a_fifo_as_its_results(clip: Path, tmp_path: Path, capsys: Cap) -> None:
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / "results.json")
    assert main(["replay", str(clip), "--out", str(out)]) == 2
    assert "FIFO" in _one_line(capsys.readouterr().err)
    assert special_kind(out / "results.json") == "a FIFO (named pipe)"


def test_record_refuses_a_symlink(tmp_path: Path, capsys: Cap) -> None:
    (tmp_path / "kept.mp4").write_bytes(b"a clip")
    (tmp_path / "new.mp4").symlink_to(tmp_path / "kept.mp4")
    assert main(["record", "--out", str(tmp_path / "new.mp4"), "--camera", "99"]) == 2
    assert "symbolic link" in _one_line(capsys.readouterr().err)
    assert (tmp_path / "kept.mp4").read_bytes() == b"a clip"


def test_a_device_is_never_an_output() -> None:
    """`report --out /dev/full` as root replaced the device; the check refuses it (and writes nothing)."""
    assert special_kind("/dev/full") == "a device"
    with pytest.raises(UserError, match="device"):
        check_output("/dev/full", "--out")


def test_atomic_writes_hold_the_rule_for_default_paths(tmp_path: Path) -> None:
    """A default output (no flag was checked) goes through atomic_path, which refuses the same targets."""
    fifo = tmp_path / "results.json"
    os.mkfifo(fifo)
    with pytest.raises(UserError, match="FIFO"):
        atomic.write_json(fifo, {"a": 1})
    assert special_kind(fifo) is not None and not list(tmp_path.glob(".results.json.*"))


def test_a_hard_link_to_an_input_is_the_input(tmp_path: Path) -> None:
    (tmp_path / "a.json").write_text("{}")
    os.link(tmp_path / "a.json", tmp_path / "b.json")
    with pytest.raises(UserError, match="input"):
        check_output(tmp_path / "b.json", "--out", [tmp_path / "a.json"])
    assert check_output(tmp_path / "c.json", "--out", [tmp_path / "a.json"]) == tmp_path / "c.json"


def test_train_refuses_to_write_over_its_init_policy(tmp_path: Path, capsys: Cap) -> None:
    for suffix in (".pt", ".json"):
        shutil.copy(REPO / "policies" / f"pendulum{suffix}", tmp_path / f"p{suffix}")
    before = (tmp_path / "p.pt").read_bytes()
    assert main(["train", "--env", "pendulum", "--init", str(tmp_path / "p.pt"), "--out", str(tmp_path),
                 "--name", "p", "--episodes", "1", "--force"]) == 2
    assert "input" in _one_line(capsys.readouterr().err)
    assert (tmp_path / "p.pt").read_bytes() == before
