"""`gesture-gym demo`: the shipped clip, the shipped model (offline), Pendulum; results, video, summary."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import pygame
import pytest

from gesture_gym.cli import main
from gesture_gym.vision import model as m
from tests.commands.kit import _play


def test_demo_writes_results_video_and_summary_offline(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("GESTURE_GYM_CACHE", str(tmp_path / "empty-cache"))
    monkeypatch.delenv(m.ENV_VAR, raising=False)

    def no_network(*args, **kwargs):
        raise AssertionError("the demo must run with no network")

    monkeypatch.setattr(m, "download_official", no_network)
    monkeypatch.setattr(m, "download_wheel", no_network)
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out)]) == 0
    said = capsys.readouterr().out
    for name in ("results.json", "replay.mp4", "summary.png"):
        assert str((out / name).resolve()) in said  # it says where
    r = json.loads((out / "results.json").read_text())
    assert r["env"] == "pendulum" and r["mapping"] == "roll" and r["video"].endswith("demo_open_close.mp4")
    assert r["frames"] == 443 and r["frames_with_hand"] >= 0.95 * 443  # manifest: a hand in every frame
    assert len(r["steps"]) == 300  # 14.99 s at Pendulum's 0.05 s
    torques = [s["action"][0] for s in r["steps"]]
    assert min(torques) < -0.5 and max(abs(t) for t in torques) <= 2.0  # the hand really steers
    assert f"your return {r['episode_return']:.1f}" in said
    cap = cv2.VideoCapture(str(out / "replay.mp4"))
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == 443
    assert (cap.get(cv2.CAP_PROP_FRAME_WIDTH), cap.get(cv2.CAP_PROP_FRAME_HEIGHT)) == (960, 540)
    cap.release()
    page = pygame.image.load(str(out / "summary.png"))
    assert page.get_size() == (1600, 1000)
    # the picture strip holds the replay's frames, not an empty panel
    strip = pygame.surfarray.array3d(page)[40:1560, 130:400]
    assert strip.std() > 20
    assert sorted(p.name for p in out.iterdir()) == ["replay.mp4", "results.json", "summary.png"]


def test_demo_refuses_an_unwritable_out_in_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["demo", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "choose another --out DIR" in err


# Hardening: #30 class 2: a match the clip cuts short is said before
# it starts, marked partial in the results JSON and the lesson report, and exits 2 unless --allow-partial;
# with no --rounds a clip plays the rounds it fills. Real MediaPipe on the shipped demo clip (cut short here).


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_the_readme_command_plays_the_rounds_the_demo_fills(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    """`play --headless --video demo` (what `play` does with neither camera nor display): 15 s, 3 x 10 s
    asked by default, so one round, said on stderr, a finished match and rc 0."""
    assert _play(Path("demo"), tmp_path) == 0
    cap = capsys.readouterr()
    assert "fills 1 of the default 3 rounds" in cap.err
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["rounds"] == 1 and "partial" not in report
    assert [t["finished"] for t in report["turns"]] == [True]
    assert not cap.out.startswith("Cut short")
